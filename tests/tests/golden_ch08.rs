//! Chapter 8 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame (twisted column, corrected), the uncorrected twist, and every other operator.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch08(flags: &[&str]) -> sdf_app::Frame {
    let args = ch08_domain::Args::parse_from([&["ch08-domain"], flags].concat());
    let mut demo = ch08_domain::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch08_default_frame() {
    assert_golden(&ch08(&[]), "ch08-domain", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch08_uncorrected_twist_and_its_heat_map() {
    let f = ch08(&[&SMALL[..], &["--uncorrected"]].concat());
    assert_golden(&f, "ch08-domain-uncorrected", &Tolerance::STRICT_RENDER);
    let f = ch08(&[&SMALL[..], &["--heat"]].concat());
    assert_golden(&f, "ch08-domain-heat", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch08_every_operator() {
    for mode in [
        "repeat",
        "repeat-limited",
        "mirror",
        "fold",
        "polar",
        "bend",
    ] {
        let f = ch08(&[&SMALL[..], &["--mode", mode]].concat());
        assert_golden(
            &f,
            &format!("ch08-domain-{mode}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
