//! Chapter 1 renders match their checked-in golden images (tolerance: `Tolerance::STRICT_RENDER`).

use clap::Parser;
use sdf_app::render_once;
use sdf_tests::golden::{assert_golden, Tolerance};

fn render(flags: &[&str]) -> sdf_app::Frame {
    let mut argv = vec!["ch01-2d"];
    argv.extend_from_slice(flags);
    let args = ch01_2d::Args::parse_from(argv);
    let mut chapter = ch01_2d::Basics2d::new(&args).unwrap();
    render_once(&mut chapter, &args.common).0
}

#[test]
fn field_and_march() {
    assert_golden(
        &render(&["--time", "1.5"]),
        "ch01-2d",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn grazing_ray() {
    assert_golden(
        &render(&["--time", "0", "--graze"]),
        "ch01-2d-graze",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn smooth_union() {
    assert_golden(
        &render(&["--time", "1.5", "--smooth", "1.5"]),
        "ch01-2d-smooth",
        &Tolerance::STRICT_RENDER,
    );
}
