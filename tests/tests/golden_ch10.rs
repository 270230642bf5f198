//! Chapter 10 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame (adaptive), one ray per pixel, the rotated grid, cone coverage and the adaptive mask.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch10(flags: &[&str]) -> sdf_app::Frame {
    let args = ch10_antialiasing::Args::parse_from([&["ch10-antialiasing"], flags].concat());
    let mut demo = ch10_antialiasing::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch10_default_frame() {
    assert_golden(&ch10(&[]), "ch10-antialiasing", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch10_methods_and_mask() {
    for (name, flags) in [
        ("none", &["--aa", "none"][..]),
        ("rgss", &["--aa", "rgss"][..]),
        ("cone", &["--aa", "cone"][..]),
        ("mask", &["--show-mask"][..]),
    ] {
        let f = ch10(&[&SMALL[..], flags].concat());
        assert_golden(
            &f,
            &format!("ch10-antialiasing-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
