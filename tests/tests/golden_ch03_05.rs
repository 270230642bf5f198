//! Chapters 3-5 match their golden images (tolerance: `Tolerance::STRICT_RENDER`): every
//! lighting model, every shadow mode, reflection bounces and Fresnel.

use clap::Parser;
use sdf_app::{render_once, Chapter, CommonArgs};
use sdf_tests::golden::{assert_golden, Tolerance};

fn render<C: Chapter>(mut chapter: C, common: &CommonArgs) -> sdf_app::Frame {
    render_once(&mut chapter, common).0
}

fn ch03(flags: &[&str]) -> sdf_app::Frame {
    let args = ch03_lighting::Args::parse_from([&["ch03-lighting"], flags].concat());
    render(ch03_lighting::Demo::new(&args).unwrap(), &args.common)
}

fn ch04(flags: &[&str]) -> sdf_app::Frame {
    let args = ch04_shadows::Args::parse_from([&["ch04-shadows"], flags].concat());
    render(ch04_shadows::Demo::new(&args).unwrap(), &args.common)
}

fn ch05(flags: &[&str]) -> sdf_app::Frame {
    let args = ch05_reflections::Args::parse_from([&["ch05-reflections"], flags].concat());
    render(ch05_reflections::Demo::new(&args).unwrap(), &args.common)
}

const SMALL: [&str; 4] = ["--width", "320", "--height", "180"];

#[test]
fn ch03_default_frame() {
    assert_golden(&ch03(&[]), "ch03-lighting", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch03_every_shading_model() {
    for m in ["flat", "lambert", "blinn-phong", "pbr"] {
        let f = ch03(&[&SMALL[..], &["--shading", m]].concat());
        assert_golden(&f, &format!("ch03-lighting-{m}"), &Tolerance::STRICT_RENDER);
    }
    let f = ch03(
        &[
            &SMALL[..],
            &["--scene", "basic-objects", "--shading", "blinn-phong"],
        ]
        .concat(),
    );
    assert_golden(&f, "ch03-lighting-basic-objects", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch04_default_frame() {
    assert_golden(&ch04(&[]), "ch04-shadows", &Tolerance::STRICT_RENDER);
}

#[test]
fn ch04_every_shadow_mode() {
    for s in ["none", "hard", "soft", "improved"] {
        let f = ch04(&[&SMALL[..], &["--shadows", s]].concat());
        assert_golden(&f, &format!("ch04-shadows-{s}"), &Tolerance::STRICT_RENDER);
    }
}

#[test]
fn ch05_default_frame() {
    assert_golden(
        &ch05(&["--time", "1"]),
        "ch05-reflections",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn ch05_bounces_and_fresnel() {
    for (name, flags) in [
        ("0", &["--bounces", "0"][..]),
        ("3-fresnel", &["--bounces", "3", "--fresnel"][..]),
    ] {
        let f = ch05(&[&SMALL[..], &["--time", "1"], flags].concat());
        assert_golden(
            &f,
            &format!("ch05-reflections-{name}"),
            &Tolerance::STRICT_RENDER,
        );
    }
}
