//! Chapter 7 matches its golden images (tolerance: `Tolerance::STRICT_RENDER`): the default
//! fbm flight at `--time 2` (640 × 360), and the height-map texture at 320 × 180.

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn ch07(flags: &[&str]) -> sdf_app::Frame {
    let args = ch07_terrain::Args::parse_from([&["ch07-terrain"], flags].concat());
    let mut demo = ch07_terrain::Demo::new(&args).unwrap();
    render_once(&mut demo, &args.common).0
}

#[test]
fn ch07_default_frame() {
    assert_golden(
        &ch07(&["--time", "2"]),
        "ch07-terrain",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn ch07_texture_source() {
    let f = ch07(&[
        "--time", "2", "--width", "320", "--height", "180", "--source", "texture",
    ]);
    assert_golden(&f, "ch07-terrain-texture", &Tolerance::STRICT_RENDER);
}
