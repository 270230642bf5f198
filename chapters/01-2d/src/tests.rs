//! Tests of the chapter: the picture, the march, the flags and the keys.

use super::*;
use crate::draw::{field_colour, INSIDE};
use crate::scene::*;
use clap::Parser;
use sdf_core::primitives2d::{rotate_2d, sd_round_box_2d};
use sdf_core::Outcome;

fn args(extra: &[&str]) -> Args {
    Args::try_parse_from(std::iter::once("ch01-2d").chain(extra.iter().copied())).unwrap()
}

fn render(extra: &[&str], heat: bool) -> (Basics2d, Frame, Counters) {
    let a = args(extra);
    let mut ch = Basics2d::new(&a).unwrap();
    let mut frame = Frame::new(a.common.width, a.common.height);
    let ctx = FrameContext {
        time: a.common.time,
        heat_map: heat,
        mouse: None,
    };
    let c = ch.render(&mut frame, &ctx);
    (ch, frame, c)
}

fn quantise(c: [f32; 3]) -> [u8; 3] {
    c.map(|v| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8)
}

fn luma(c: [f32; 3]) -> f32 {
    0.3 * c[0] + 0.6 * c[1] + 0.1 * c[2]
}

/// Only the rounded box is near: the circles are parked far outside the view.
fn box_only(angle: f32) -> Scene2d {
    Scene2d::new(
        Vec2::new(100.0, 100.0),
        Vec2::new(-100.0, 100.0),
        BOX_CENTRE,
        angle,
        None,
    )
}

fn settings() -> MarchSettings {
    MarchSettings {
        max_steps: 64,
        step_factor: 1.0,
        max_distance: 40.0,
        ..MarchSettings::default()
    }
}

#[test]
fn a_pixel_inside_the_union_is_the_fill_colour() {
    let (ch, frame, _) = render(&["--time", "1.5"], false);
    // Half a unit inside the mouse circle, between its faint inner iso-lines.
    let p = DEFAULT_MOUSE + Vec2::new(-1.5, 0.0);
    assert!((ch.scene.distance(p) + 0.5).abs() < 1e-4);
    let (x, y) = ch.view.to_pixel(p);
    assert_eq!(frame.rgb(x as u32, y as u32), quantise(INSIDE));
    // And a pixel far outside is not.
    let (x, y) = ch.view.to_pixel(Vec2::new(7.5, 4.2));
    assert_ne!(frame.rgb(x as u32, y as u32), quantise(INSIDE));
}

#[test]
fn an_integer_iso_line_is_darker_than_half_a_unit_away() {
    let px = VIEW_WIDTH / 640.0;
    for level in [1.0, 2.0, 3.0] {
        let on = luma(field_colour(level, px));
        let off = luma(field_colour(level + 0.5, px));
        assert!(on + 0.3 < off, "level {level}: {on} vs {off}");
    }
    // The zero contour is darker than the inside next to it.
    assert!(luma(field_colour(0.0, px)) + 0.2 < luma(field_colour(-0.5, px)));
}

#[test]
fn the_ray_toward_the_mouse_circle_hits_at_the_analytic_distance() {
    let mouse = Vec2::new(1.0, 1.5);
    let scene = Scene2d::new(
        Vec2::new(100.0, 100.0),
        mouse,
        Vec2::new(100.0, -100.0),
        0.0,
        None,
    );
    let start = DEFAULT_START;
    let mut ray = DemoRay::default();
    ray.trace(&scene, start, aim(start, mouse), &settings());
    assert_eq!(ray.result.outcome, Outcome::Hit);
    let expected = (start - mouse).length() - MOUSE_CIRCLE_RADIUS;
    assert!(
        (ray.result.t - expected).abs() < 1e-3,
        "t {} vs {expected}",
        ray.result.t
    );
    assert_eq!(ray.steps.len() as u32, ray.result.steps);
}

#[test]
fn the_grazing_ray_passes_the_box_at_the_gap() {
    for angle in [0.0, 0.25, 0.7, 1.3, 2.0] {
        let scene = box_only(angle);
        let dir = graze_dir(&scene, DEFAULT_START, GRAZE_GAP);
        let closest = (0..40_000)
            .map(|i| scene.box_distance(DEFAULT_START + dir * (i as f32 * 1e-3)))
            .fold(f32::INFINITY, f32::min);
        assert!(
            (closest - GRAZE_GAP).abs() < 2e-3,
            "angle {angle}: {closest}"
        );
    }
}

#[test]
fn grazing_needs_many_more_steps_than_head_on() {
    for angle in [0.0, 0.25, 0.7, 1.3, 2.0] {
        let scene = box_only(angle);
        let mut ray = DemoRay::default();
        // Head-on: straight down onto the middle of the box's top face.
        let above = BOX_CENTRE + rotate_2d(Vec2::new(0.0, 6.0), angle);
        ray.trace(&scene, above, aim(above, BOX_CENTRE), &settings());
        assert_eq!(ray.result.outcome, Outcome::Hit);
        let head_on = ray.result.steps;
        // The same face from the default start, aimed toward the box's centre.
        ray.trace(
            &scene,
            DEFAULT_START,
            aim(DEFAULT_START, BOX_CENTRE),
            &settings(),
        );
        let toward = ray.result.steps;
        let dir = graze_dir(&scene, DEFAULT_START, GRAZE_GAP);
        ray.trace(&scene, DEFAULT_START, dir, &settings());
        let graze = ray.result.steps;
        assert_ne!(
            ray.result.outcome,
            Outcome::Hit,
            "angle {angle}: the graze misses"
        );
        assert!(
            graze >= 5 * head_on && graze >= 2 * toward,
            "angle {angle}: graze {graze}, toward the centre {toward}, head-on {head_on}"
        );
    }
}

#[test]
fn the_box_rotation_is_sdf_cores() {
    let scene = box_only(0.8);
    for p in [
        Vec2::new(3.0, -1.0),
        Vec2::new(6.0, 0.0),
        Vec2::new(4.5, -1.8),
    ] {
        let want = sd_round_box_2d(rotate_2d(p - BOX_CENTRE, -0.8), BOX_HALF, BOX_ROUND);
        assert!((scene.box_distance(p) - want).abs() < 1e-5);
    }
}

#[test]
fn the_smooth_union_only_lowers_the_distance() {
    let sharp = Scene2d::at_time(1.5, DEFAULT_MOUSE, None);
    let smooth = Scene2d::at_time(1.5, DEFAULT_MOUSE, Some(1.5));
    let mut lowered = false;
    for i in 0..200 {
        let p = Vec2::new(-8.0 + i as f32 * 0.08, (i as f32 * 0.37).sin() * 4.0);
        let (a, b) = (sharp.distance(p), smooth.distance(p));
        assert!(b <= a + 1e-6);
        lowered |= b < a - 1e-3;
    }
    assert!(lowered);
}

#[test]
fn png_output_is_deterministic_and_counts_honestly() {
    let (ch, a, c) = render(&["--time", "1.5"], false);
    let (_, b, _) = render(&["--time", "1.5"], false);
    assert_eq!(a, b);
    let pixels = u64::from(a.width) * u64::from(a.height);
    assert_eq!(c.primary_rays, 1);
    assert_eq!(c.primary_steps, u64::from(ch.ray.result.steps));
    assert_eq!(c.sdf_evals, pixels + u64::from(ch.ray.result.evals));
    assert_eq!(c.nonfinite_pixels, 0);
    let (_, _, h) = render(&["--time", "1.5", "--width", "160", "--height", "90"], true);
    assert_eq!(h.primary_rays, 160 * 90 + 1);
    assert!(h.sdf_evals > h.primary_steps);
}

#[test]
fn the_mouse_moves_the_circle_and_aims_the_ray() {
    let a = args(&[]);
    let mut ch = Basics2d::new(&a).unwrap();
    let mut frame = Frame::new(640, 360);
    let ctx = FrameContext {
        time: 0.0,
        heat_map: false,
        mouse: Some((480.0, 90.0)),
    };
    ch.render(&mut frame, &ctx);
    let want = ch.view.to_world(480.0, 90.0);
    assert!((ch.scene.mouse() - want).length() < 1e-5);
    assert!((ch.ray.dir - aim(ch.start, want)).length() < 1e-5);
    // A frame of another size is fitted, not a panic.
    let mut small = Frame::new(64, 36);
    ch.render(&mut small, &ctx);
    assert_eq!(ch.view.width, 64);
}

#[test]
fn keys_change_the_state_and_report_it() {
    let mut ch = Basics2d::new(&args(&[])).unwrap();
    assert!(ch.status().starts_with("union |"));
    assert!(ch.key(Key::S).unwrap().starts_with("smooth k=1.00"));
    let k = ch.k;
    ch.key(Key::Equal);
    assert!(ch.k > k);
    for _ in 0..50 {
        ch.key(Key::Minus);
    }
    assert_eq!(ch.k, K_RANGE.0);
    assert!(ch.key(Key::G).unwrap().contains("graze"));
    for _ in 0..100 {
        ch.key(Key::Left);
    }
    assert!(ch.view.contains(ch.start));
    assert_eq!(ch.key(Key::Q), None);
}

#[test]
fn bad_flags_are_errors_naming_the_flag() {
    let err = |extra: &[&str]| Basics2d::new(&args(extra)).err().unwrap();
    assert!(err(&["--smooth", "0"]).contains("--smooth"));
    assert!(err(&["--smooth", "-1"]).contains("--smooth"));
    assert!(err(&["--start", "100,0"]).contains("--start"));
    assert!(err(&["--step-factor", "3"]).contains("--step-factor"));
    assert!(Args::try_parse_from(["ch01-2d", "--target", "nope"]).is_err());
    assert!(Args::try_parse_from(["ch01-2d", "--max-steps", "0"]).is_err());
    assert!(parse_point("1").is_err());
    assert!(parse_point("a,b").is_err());
    assert!(parse_point("1,inf").is_err());
    assert_eq!(parse_point("-1.5, 2"), Ok(Vec2::new(-1.5, 2.0)));
    // The flags' defaults are the documented constants.
    let a = args(&[]);
    assert_eq!((a.mouse, a.start), (DEFAULT_MOUSE, DEFAULT_START));
}

#[test]
fn the_view_maps_pixels_to_world_units_y_up() {
    let v = View::new(640, 360);
    assert!((v.half_extent() - Vec2::new(8.0, 4.5)).length() < 1e-6);
    assert!(v.to_world(320.0, 180.0).length() < 1e-6);
    assert!(v.to_world(320.0, 0.0).y > 0.0);
    let (x, y) = v.to_pixel(v.to_world(17.25, 300.5));
    assert!((x - 17.25).abs() < 1e-3 && (y - 300.5).abs() < 1e-3);
    let t = v.exit_distance(Vec2::ZERO, Vec2::X);
    assert!((t - 8.0).abs() < 1e-5);
}

#[test]
fn the_overlay_layer_is_laid_over_the_field_source_over() {
    use tiny_skia::{Color, Pixmap, PremultipliedColorU8};
    let mut field = Pixmap::new(3, 1).unwrap();
    field.fill(Color::from_rgba8(200, 100, 0, 255));
    let mut overlay = Pixmap::new(3, 1).unwrap();
    // Pixel 0 transparent, pixel 1 opaque blue, pixel 2 white at half alpha (premultiplied).
    let px = overlay.pixels_mut();
    px[1] = PremultipliedColorU8::from_rgba(0, 0, 255, 255).unwrap();
    px[2] = PremultipliedColorU8::from_rgba(128, 128, 128, 128).unwrap();
    let mut out = [0u32; 3];
    draw::compose_to_frame(&field, &overlay, &mut out);
    assert_eq!(out[0], 0x00c8_6400, "transparent: the field");
    assert_eq!(out[1], 0x0000_00ff, "opaque: the overlay");
    // 128 + f · 127/255: 200 -> 228, 100 -> 178, 0 -> 128.
    assert_eq!(out[2], (228 << 16) | (178 << 8) | 128, "half: the mix");
}

#[test]
fn the_march_is_drawn_over_the_field() {
    // The demo ray's start marker (a dark dot) covers the pixel at the start.
    let (ch, frame, _) = render(&["--time", "1.5"], false);
    let (x, y) = ch.view.to_pixel(ch.start);
    let p = frame.pixels[y as usize * frame.width as usize + x as usize];
    let luma = ((p >> 16) & 255) + ((p >> 8) & 255) + (p & 255);
    assert!(luma < 3 * 60, "start marker missing: {p:06x}");
}
