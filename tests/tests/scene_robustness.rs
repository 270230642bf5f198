//! No NaN anywhere: the chapters' scenes from odd viewpoints, every shading model.
//!
//! Cameras come from a fixed-seed generator (deterministic) plus hand-picked hard cases: the
//! eye inside a solid (inside a sphere, below the floor, outside the inside-out mirror room),
//! on a surface, and looking straight down. For every pixel the linear radiance from
//! `SceneShader::radiance` must be finite and non-negative, and `render_scene` must report
//! `nonfinite_pixels == 0` (its packer replaces and counts any non-finite display colour).
//! No tolerance: finiteness is exact.

use glam::{Vec2, Vec3};
use sdf_app::{render_scene, Frame};
use sdf_core::render::SceneShader;
use sdf_core::scene::{Scene, ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, MirrorRoom, PbrPlayground};
use sdf_core::{Camera, Counters, Sdf};

const W: u32 = 64;
const H: u32 = 36;

/// A small deterministic generator (64-bit LCG, Knuth's constants); the top bits as `[0, 1)`.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }

    fn in_box(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
        lo + (hi - lo) * Vec3::new(self.next(), self.next(), self.next())
    }
}

/// `(eye, target, inside)`: `inside` says the eye is inside a solid (every primary ray
/// must then report `Outcome::Inside`, counted in `other_outcomes`).
type Case = (Vec3, Vec3, bool);

/// `random` cameras in the box (not known to be inside or outside), then the hard cases.
fn cameras(seed: u64, lo: Vec3, hi: Vec3, random: usize, hard: &[Case]) -> Vec<(Camera, bool)> {
    let mut rng = Lcg(seed);
    let mut cases: Vec<(Vec3, Vec3, Option<bool>)> = (0..random)
        .map(|_| (rng.in_box(lo, hi), rng.in_box(lo, hi), None))
        .collect();
    cases.extend(hard.iter().map(|&(e, t, inside)| (e, t, Some(inside))));
    cases
        .into_iter()
        .map(|(eye, target, inside)| {
            let zoom = 0.8 + rng.next();
            let cam = Camera::look_at(eye, target, Vec3::Y, zoom).expect("eye != target");
            (cam, inside == Some(true))
        })
        .collect()
}

fn check<S: Sdf>(name: &str, scene: &Scene<S>, inside: bool) {
    scene.validate().expect("valid scene");
    let shader = SceneShader::new(scene);
    let cam = scene.camera;
    for y in 0..H {
        for x in 0..W {
            let ray = cam.ray_for_pixel(x, y, W, H);
            let lin = shader.radiance(&ray, &mut Counters::default());
            assert!(
                lin.is_finite() && lin.min_element() >= 0.0,
                "{name}: eye {} pixel ({x},{y}): radiance {lin}",
                cam.eye
            );
            let uv = Vec2::new((x as f32 + 0.5) / W as f32, (y as f32 + 0.5) / H as f32);
            let shown = shader.display(lin, uv);
            assert!(
                shown.is_finite(),
                "{name}: pixel ({x},{y}) displays {shown}"
            );
        }
    }
    let mut frame = Frame::new(W, H);
    let c = render_scene(&mut frame, scene, false);
    assert_eq!(c.nonfinite_pixels, 0, "{name}: eye {}: {c:?}", cam.eye);
    assert_eq!(c.primary_rays, u64::from(W * H));
    if inside {
        assert_eq!(
            c.other_outcomes, c.primary_rays,
            "{name}: eye {} is inside a solid",
            cam.eye
        );
    }
}

#[test]
fn basic_objects_stay_finite_from_any_viewpoint() {
    let s = BasicObjects::SPHERE_CENTRE;
    let cams = cameras(
        1,
        Vec3::new(-8.0, -1.0, -8.0),
        Vec3::new(8.0, 7.0, 8.0),
        4,
        &[
            (s, s + Vec3::X, true),                                       // in the sphere
            (Vec3::new(0.5, -1.0, -3.0), Vec3::ZERO, true),               // below the floor
            (BasicObjects::BOX_CENTRE, Vec3::new(0.0, 1.0, 0.0), true),   // in the box
            (Vec3::new(0.0, 0.0, -3.0), Vec3::new(0.0, 0.0, 3.0), false), // on the floor
            (Vec3::new(0.1, 9.0, 0.2), Vec3::new(0.1, 0.0, 0.2), false),  // straight down
        ],
    );
    let modes = [
        Shadows::Hard,
        Shadows::Soft { k: 8.0 },
        Shadows::Improved { k: 16.0 },
    ];
    for (i, &(cam, inside)) in cams.iter().enumerate() {
        for model in ShadingModel::ALL {
            let mut scene = BasicObjects::scene(model, modes[i % modes.len()]);
            scene.camera = cam;
            check(&format!("basic objects {model:?}"), &scene, inside);
        }
    }
}

#[test]
fn pbr_playground_stays_finite_from_any_viewpoint() {
    let s = PbrPlayground::ORIGIN;
    let cams = cameras(
        2,
        Vec3::new(-6.0, -1.0, -8.0),
        Vec3::new(6.0, 6.0, 4.0),
        4,
        &[
            (s, Vec3::new(0.0, 2.0, -3.0), true),        // inside a sphere
            (Vec3::new(0.0, -0.5, -2.0), Vec3::Y, true), // below the floor
            // 0.01 in front of the middle sphere, looking into it.
            (Vec3::new(0.0, 2.6, -0.43), Vec3::new(0.0, 2.6, 3.0), false),
        ],
    );
    for &(cam, inside) in &cams {
        for model in ShadingModel::ALL {
            let mut scene = PbrPlayground::scene(model);
            scene.camera = cam;
            check(&format!("pbr playground {model:?}"), &scene, inside);
        }
    }
}

#[test]
fn mirror_room_stays_finite_from_any_viewpoint() {
    let half = MirrorRoom::HALF;
    let cams = cameras(
        3,
        -half + Vec3::splat(0.6),
        half - Vec3::splat(0.6),
        3,
        &[
            // Outside the inside-out room: inside its solid.
            (Vec3::new(0.0, 0.5, -10.0), Vec3::ZERO, true),
            (Vec3::new(0.2, 0.1, 0.0), Vec3::new(3.0, 0.0, 1.0), true), // inside the sphere
            // In a corner, among the cubes.
            (Vec3::new(5.5, 3.5, 5.5), Vec3::new(-5.5, -3.5, -5.5), false),
        ],
    );
    for (i, &(cam, inside)) in cams.iter().enumerate() {
        for model in ShadingModel::ALL {
            let mut scene = MirrorRoom::scene(0.37 * i as f32, 2);
            scene.effects.shading = model;
            scene.effects.reflections.fresnel = i % 2 == 1;
            scene.camera = cam;
            check(&format!("mirror room {model:?}"), &scene, inside);
        }
    }
}
