//! Chapter 9 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! frame with ambient occlusion, the same without, the occlusion alone, and 16 samples.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch09(flags: &[&str]) -> sdf_app::Frame {
    let args = ch09_occlusion::Args::parse_from([&["ch09-occlusion"], flags].concat());
    let mut demo = ch09_occlusion::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch09_default_frame() {
    assert_golden(&ch09(&[]), "ch09-occlusion", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch09_modes() {
    for (name, flags) in [
        ("no-ao", &["--no-ao"][..]),
        ("ao-only", &["--ao-only"][..]),
        ("16-samples", &["--samples", "16", "--step", "0.05"][..]),
    ] {
        let f = ch09(&[&SMALL[..], flags].concat());
        assert_golden(
            &f,
            &format!("ch09-occlusion-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
