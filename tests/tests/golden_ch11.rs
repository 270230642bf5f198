//! Chapter 11 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame (depth of field and bloom), each effect alone, and the focus moved far.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch11(flags: &[&str]) -> sdf_app::Frame {
    let args = ch11_camera_effects::Args::parse_from([&["ch11-camera-effects"], flags].concat());
    let mut demo = ch11_camera_effects::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch11_default_frame() {
    assert_golden(&ch11(&[]), "ch11-camera-effects", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch11_each_effect_alone() {
    for (name, flags) in [
        ("dof", &["--no-bloom"][..]),
        ("bloom", &["--no-dof", "--threshold", "0.8"][..]),
        (
            "far-focus",
            &["--no-bloom", "--focus", "10", "--aperture", "0.2"][..],
        ),
    ] {
        let f = ch11(&[&SMALL[..], flags].concat());
        assert_golden(
            &f,
            &format!("ch11-camera-effects-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
