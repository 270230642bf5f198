//! Chapter 13 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame, each material on all five objects, and the default without bump mapping under a
//! turned light.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch13(flags: &[&str]) -> sdf_app::Frame {
    let args = ch13_materials::Args::parse_from([&["ch13-materials"], flags].concat());
    let mut demo = ch13_materials::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch13_default_frame() {
    assert_golden(&ch13(&[]), "ch13-materials", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch13_each_material() {
    for kind in ["wood", "marble", "brushed-metal", "plastic", "leather"] {
        let f = ch13(&[&SMALL[..], &["--all", kind]].concat());
        assert_golden(
            &f,
            &format!("ch13-materials-{kind}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}

#[test]
fn ch13_no_bump_turned_light() {
    let f = ch13(&[&SMALL[..], &["--no-bump", "--light-angle", "200"]].concat());
    assert_golden(
        &f,
        "ch13-materials-no-bump-light-200",
        &Tolerance::STRICT_RENDER,
    );
}
