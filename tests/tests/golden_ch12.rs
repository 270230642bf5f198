//! Chapter 12 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame, fixed steps, no light march, and a thinner layer later in the wind.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch12(flags: &[&str]) -> sdf_app::Frame {
    let args = ch12_clouds::Args::parse_from([&["ch12-clouds"], flags].concat());
    let mut demo = ch12_clouds::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch12_default_frame() {
    assert_golden(&ch12(&[]), "ch12-clouds", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch12_modes() {
    for (name, flags) in [
        ("fixed", &["--fixed"][..]),
        ("no-light-march", &["--no-light-march"][..]),
        ("thin", &["--density", "0.6", "--time", "20"][..]),
    ] {
        let f = ch12(&[&SMALL[..], flags].concat());
        assert_golden(
            &f,
            &format!("ch12-clouds-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
