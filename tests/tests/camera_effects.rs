//! Chapter 11's effects measured on its scene: a pinhole lens is the plain render exactly, the
//! focus plane stays sharp while far objects blur, bloom changes nothing below its threshold,
//! and every effect that is off does no work.

use ch11_camera_effects::{render_effects, HdrBuffers};
use glam::{Vec2, Vec3};
use sdf_app::frame::pack;
use sdf_app::{render_scene, Counters, Frame};
use sdf_core::bloom::Bloom;
use sdf_core::camera_effects::{lens_ray, DepthOfField};
use sdf_core::scene::Scene;
use sdf_core::scenes::CameraEffectsScene;
use sdf_core::Camera;

const W: u32 = 320;
const H: u32 = 180;

fn render(scene: &Scene<CameraEffectsScene>) -> (Frame, Counters) {
    scene.validate().unwrap();
    scene.effects.validate_part2().unwrap();
    let mut f = Frame::new(W, H);
    let c = render_effects(&mut f, scene, false, &mut HdrBuffers::default());
    (f, c)
}

fn plain() -> (Frame, Counters) {
    let s = CameraEffectsScene::scene(None, None);
    let mut f = Frame::new(W, H);
    let c = render_scene(&mut f, &s, false);
    (f, c)
}

/// Depth of a point along the default camera's view.
fn depth(p: Vec3) -> f32 {
    let cam = CameraEffectsScene::orbit().camera().unwrap();
    (p - cam.eye).dot(cam.forward)
}

/// Pixel position and radius in pixels of a sphere of radius `r` at `c` (small-angle).
fn project(cam: &Camera, c: Vec3, r: f32) -> (f32, f32, f32) {
    let q = c - cam.eye;
    let z = q.dot(cam.forward);
    let uv = glam::Vec2::new(q.dot(cam.right), q.dot(cam.up)) * (cam.zoom / z);
    let h = H as f32;
    let x = (uv.x * h + W as f32) / 2.0 - 0.5;
    let y = (h - uv.y * h) / 2.0 - 0.5;
    (x, y, r * cam.zoom / z * h / 2.0)
}

/// Mean luminance gradient (levels per pixel) in a ring around a sphere's projected
/// silhouette (within 15 % of its radius, at least 3 pixels): the sharper its edge, the
/// larger.
fn edge_sharpness(f: &Frame, c: Vec3, r: f32) -> f64 {
    let cam = CameraEffectsScene::orbit().camera().unwrap();
    let (cx, cy, pr) = project(&cam, c, r);
    let lum = |x: u32, y: u32| {
        let p = f.rgb(x, y);
        0.2126 * f64::from(p[0]) + 0.7152 * f64::from(p[1]) + 0.0722 * f64::from(p[2])
    };
    let band = (0.15 * pr).max(3.0);
    let reach = pr + band;
    let (x0, x1) = (
        (cx - reach).max(1.0) as u32,
        (cx + reach).min(W as f32 - 2.0) as u32,
    );
    let (y0, y1) = (
        (cy - reach).max(1.0) as u32,
        (cy + reach).min(H as f32 - 2.0) as u32,
    );
    let mut sum = 0.0;
    let mut n = 0.0;
    for y in y0..=y1 {
        for x in x0..=x1 {
            let d = ((x as f32 - cx).powi(2) + (y as f32 - cy).powi(2)).sqrt();
            if (d - pr).abs() > band {
                continue;
            }
            let gx = lum(x + 1, y) - lum(x - 1, y);
            let gy = lum(x, y + 1) - lum(x, y - 1);
            sum += (gx * gx + gy * gy).sqrt();
            n += 1.0;
        }
    }
    assert!(n > 20.0, "the ring is on screen");
    sum / n
}

#[test]
fn a_pinhole_lens_is_the_plain_render_exactly() {
    let (plain, pc) = plain();
    for samples in [1, 9] {
        let dof = DepthOfField {
            aperture: 0.0,
            focus_distance: 3.0,
            samples,
        };
        let (f, c) = render(&CameraEffectsScene::scene(Some(dof), None));
        assert_eq!(f, plain, "samples {samples}");
        assert_eq!(c, pc);
        assert_eq!(c.dof_samples, 0);
    }
}

#[test]
fn the_focus_plane_stays_sharp_and_far_objects_blur() {
    let s = CameraEffectsScene::SPHERES;
    let r = CameraEffectsScene::RADIUS;
    let (pin, _) = plain();
    let dof = DepthOfField {
        aperture: 0.3,
        focus_distance: depth(s[1]),
        samples: 16,
    };
    let (blurred, c) = render(&CameraEffectsScene::scene(Some(dof), None));
    assert_eq!(c.dof_samples, 15 * u64::from(W * H));
    assert_eq!(c.primary_rays, 16 * u64::from(W * H));
    let focus_ratio = edge_sharpness(&blurred, s[1], r) / edge_sharpness(&pin, s[1], r);
    let near_ratio = edge_sharpness(&blurred, s[0], r) / edge_sharpness(&pin, s[0], r);
    let far_ratio = edge_sharpness(&blurred, s[3], r) / edge_sharpness(&pin, s[3], r);
    eprintln!("sharpness kept: near {near_ratio:.3}, focus {focus_ratio:.3}, far {far_ratio:.3}");
    assert!(focus_ratio > 0.85, "in focus: {focus_ratio}");
    // The pixel at the centre of the sphere in focus barely changes; the far sphere's
    // silhouette pixels change a lot (measured at the ring, above).
    let cam = CameraEffectsScene::orbit().camera().unwrap();
    let (cx, cy, _) = project(&cam, s[1], r);
    let (a, b) = (
        pin.rgb(cx as u32, cy as u32),
        blurred.rgb(cx as u32, cy as u32),
    );
    let centre_change = (0..3).map(|i| a[i].abs_diff(b[i])).max().unwrap();
    eprintln!("centre pixel of the sphere in focus changes by {centre_change} levels");
    assert!(centre_change <= 4, "{a:?} -> {b:?}");
    // Out of focus, both lose at least a fifth more of their edge than the focused one.
    assert!(far_ratio < 0.8 * focus_ratio, "far: {far_ratio}");
    assert!(near_ratio < 0.8 * focus_ratio, "near: {near_ratio}");
    // Moving the focus to the far sphere swaps the roles.
    let far_focus = DepthOfField {
        focus_distance: depth(s[3]),
        ..dof
    };
    let (f2, _) = render(&CameraEffectsScene::scene(Some(far_focus), None));
    let focus2 = edge_sharpness(&f2, s[3], r) / edge_sharpness(&pin, s[3], r);
    assert!(focus2 > far_ratio + 0.2, "{focus2} vs {far_ratio}");
}

#[test]
fn bloom_below_its_threshold_changes_nothing_and_costs_no_rays() {
    let (plain, pc) = plain();
    let off = Bloom {
        threshold: 1e3,
        ..CameraEffectsScene::BLOOM
    };
    let (f, c) = render(&CameraEffectsScene::scene(None, Some(off)));
    assert_eq!(f, plain);
    assert_eq!(c.bloom_pixels, 0);
    assert_eq!(c, pc);
    // At the default threshold the bulbs bloom: more pixels change than are above it, and no
    // extra ray is cast.
    let (b, bc) = render(&CameraEffectsScene::scene(
        None,
        Some(CameraEffectsScene::BLOOM),
    ));
    assert!(bc.bloom_pixels > 0);
    let changed = b
        .pixels
        .iter()
        .zip(&plain.pixels)
        .filter(|(a, b)| a != b)
        .count() as u64;
    assert!(
        changed > bc.bloom_pixels,
        "{changed} vs {}",
        bc.bloom_pixels
    );
    assert_eq!(
        Counters {
            bloom_pixels: 0,
            ..bc
        },
        pc
    );
}

#[test]
fn no_effect_means_no_effect_work_and_heat_maps_work() {
    let (_, c) = plain();
    assert_eq!((c.dof_samples, c.bloom_pixels), (0, 0));
    let s = CameraEffectsScene::scene(
        Some(CameraEffectsScene::DOF),
        Some(CameraEffectsScene::BLOOM),
    );
    let mut f = Frame::new(W, H);
    let heat = render_effects(&mut f, &s, true, &mut HdrBuffers::default());
    assert_eq!(
        heat.bloom_pixels, 0,
        "the heat map shows steps, not the bloomed image"
    );
    assert_eq!(heat.nonfinite_pixels, 0);
    assert_eq!(
        heat.dof_samples,
        u64::from(CameraEffectsScene::DOF.samples - 1) * u64::from(W * H)
    );
}

#[test]
fn marching_the_balls_boxes_only_equals_the_converged_plain_loop() {
    // The layout's parts (a box per ball or pair) against the whole ray marched with steps
    // enough to converge: the pinhole frame, and lens rays 0, 3 and 5 of every pixel (one
    // frame each; the depth-of-field frame is their mean).
    use sdf_core::render::SceneShader;
    use sdf_tests::golden::{assert_frames_within, Tolerance};
    let scene = CameraEffectsScene::scene(None, None);
    let mut converged = scene.clone();
    converged.march.max_steps = 4096;
    let fast = SceneShader::new(&scene);
    let plain = SceneShader::new(&converged).with_march_less(false);
    let (fast_img, fc) = sdf_tests::render::render_packets(&fast, W, H);
    let (plain_img, pc) = sdf_tests::render::render_packets(&plain, W, H);
    assert_frames_within(&fast_img, &plain_img, &Tolerance::STRICT_RENDER, "pinhole");
    assert!(fc.primary_steps * 3 < pc.primary_steps, "{fc:?} {pc:?}");
    assert_eq!(fc.nonfinite_pixels, 0);
    let dof = CameraEffectsScene::DOF;
    let lens_frame = |shader: &SceneShader<'_, CameraEffectsScene>, i: u32| {
        let mut f = Frame::new(W, H);
        let mut c = Counters::default();
        for y in 0..H {
            for x in 0..W {
                let ray = lens_ray(shader.camera(), &dof, x, y, W, H, i);
                let colour = scene
                    .effects
                    .display(shader.radiance(&ray, &mut c), Vec2::ZERO);
                f.pixels[(y * W + x) as usize] = pack(colour, &mut c);
            }
        }
        f
    };
    for i in [0, 3, 5] {
        let (a, b) = (lens_frame(&fast, i), lens_frame(&plain, i));
        assert_frames_within(&a, &b, &Tolerance::STRICT_RENDER, &format!("lens ray {i}"));
    }
}
