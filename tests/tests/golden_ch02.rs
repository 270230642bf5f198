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
