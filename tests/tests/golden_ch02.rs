//! Chapter 2 renders match their checked-in golden images (tolerance: `Tolerance::STRICT_RENDER`).

use clap::Parser;
use sdf_app::{render_once, CommonArgs};
use sdf_tests::golden::{assert_golden, compare, frame_image, Tolerance};

fn render(flags: &[&str]) -> sdf_app::Frame {
    let mut argv = vec!["ch02-3d"];
    argv.extend_from_slice(flags);
    let args = ch02_3d::Args::parse_from(argv);
    let mut chapter = ch02_3d::BasicObjectsChapter::new(&args).unwrap();
    render_once(&mut chapter, &args.common).0
}

#[test]
fn basic_objects_lit() {
    assert_golden(
        &render(&["--time", "0"]),
        "ch02-3d",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn basic_objects_normals() {
    assert_golden(
        &render(&["--shading", "normals"]),
        "ch02-3d-normals",
        &Tolerance::STRICT_RENDER,
    );
}

#[test]
fn basic_objects_heat_map() {
    assert_golden(
        &render(&["--heat"]),
        "ch02-3d-heat",
        &Tolerance::STRICT_RENDER,
    );
}

/// The textbook loop (`--plain-march`, 128 steps): its horizon runs out of steps and shows
/// sky, and its heat map is red there.
#[test]
fn basic_objects_plain_march() {
    assert_golden(
        &render(&["--time", "0", "--plain-march"]),
        "ch02-3d-plain",
        &Tolerance::STRICT_RENDER,
    );
    assert_golden(
        &render(&["--heat", "--plain-march"]),
        "ch02-3d-plain-heat",
        &Tolerance::STRICT_RENDER,
    );
}

/// Marching less (analytic floor, bounding box) draws what the plain loop draws once it has
/// steps enough to converge everywhere: the fast path and the definition cannot drift apart.
#[test]
fn march_less_equals_the_converged_plain_loop() {
    for shading in ["light", "normals"] {
        let fast = frame_image(&render(&["--shading", shading]));
        let plain = frame_image(&render(&[
            "--shading",
            shading,
            "--plain-march",
            "--max-steps",
            "4096",
        ]));
        let cmp = compare(&fast, &plain, &Tolerance::STRICT_RENDER);
        assert!(
            cmp.within(&Tolerance::STRICT_RENDER),
            "{shading}: march-less vs plain loop with 4096 steps: {cmp:?}"
        );
    }
    // And it is not the 128-step textbook image, which gives up at the horizon.
    let fast = frame_image(&render(&[]));
    let textbook = frame_image(&render(&["--plain-march"]));
    let cmp = compare(&fast, &textbook, &Tolerance::STRICT_RENDER);
    assert!(!cmp.within(&Tolerance::STRICT_RENDER), "{cmp:?}");
}

/// The tolerance is not so loose that a visible change passes: the light moved by half a
/// second of animation, or the camera nudged, must fail it.
#[test]
fn golden_tolerance_catches_small_changes() {
    let base = frame_image(&render(&["--time", "0"]));
    let later = frame_image(&render(&["--time", "0.5"]));
    let cmp = compare(&later, &base, &Tolerance::STRICT_RENDER);
    assert!(
        !cmp.within(&Tolerance::STRICT_RENDER),
        "a moved light passed: {cmp:?}"
    );
    let forward = frame_image(&render(&["--normals", "forward"]));
    let cmp = compare(&forward, &base, &Tolerance::STRICT_RENDER);
    // Forward and central normals differ by well under a level on flat faces: the
    // tolerance accepts a change nobody can see.
    assert!(
        cmp.within(&Tolerance::STRICT_RENDER),
        "invisible change failed: {cmp:?}"
    );
}

#[test]
fn same_flags_same_pixels() {
    let a = render(&["--time", "1.25", "--width", "200", "--height", "120"]);
    let b = render(&["--time", "1.25", "--width", "200", "--height", "120"]);
    assert_eq!(a, b);
    let _ = CommonArgs::default();
}

/// The sky is sky and the floor is floor: a miss never takes the floor's colour.
#[test]
fn misses_show_sky_not_floor() {
    let f = render(&[]);
    let top = f.rgb(320, 5);
    assert!(
        top[2] > top[0] && top[2] > 150,
        "top row is sky blue: {top:?}"
    );
    let bottom = f.rgb(320, 355);
    assert!(
        (bottom[0] as i32 - bottom[2] as i32).abs() < 40 && bottom[0] > 120,
        "bottom is the grey floor: {bottom:?}"
    );
}
