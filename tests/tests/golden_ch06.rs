//! Chapter 6 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame, each operator on the sphere pairs, and two smooth variants.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch06(flags: &[&str]) -> sdf_app::Frame {
    let args = ch06_booleans::Args::parse_from([&["ch06-booleans"], flags].concat());
    let mut demo = ch06_booleans::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch06_default_frame() {
    assert_golden(&ch06(&[]), "ch06-booleans", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch06_every_operator() {
    for op in ["union", "subtract", "intersect"] {
        let f = ch06(&[&SMALL[..], &["--op", op]].concat());
        assert_golden(
            &f,
            &format!("ch06-booleans-{op}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}

#[test]
fn ch06_smooth_variants() {
    for (name, flags) in [
        (
            "quadratic",
            &["--op", "union", "--smooth", "quadratic", "--k", "0.3"][..],
        ),
        (
            "round",
            &["--op", "subtract", "--smooth", "round", "--k", "0.2"][..],
        ),
    ] {
        let f = ch06(&[&SMALL[..], flags].concat());
        assert_golden(
            &f,
            &format!("ch06-booleans-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
