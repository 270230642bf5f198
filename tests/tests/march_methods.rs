//! The march methods against each other: over-relaxation never skips thin geometry the
//! textbook loop hits, and the pixel-footprint epsilon saves evaluations on a wide scene.

use glam::Vec3;
use sdf_app::{render_shader, Frame};
use sdf_core::march::{march, MarchSettings, Outcome};
use sdf_core::primitives::sd_box;
use sdf_core::scenes::BasicObjects;
use sdf_core::shading::{SimpleMode, SimpleShader};
use sdf_core::{NormalMethod, Ray};

/// A plate 2e-3 thick (two epsilons), seen from many directions, some nearly edge-on.
#[test]
fn over_relaxation_never_skips_a_thin_plate_the_textbook_loop_hits() {
    let plate = |p: Vec3| sd_box(p, Vec3::new(2.0, 1e-3, 2.0));
    let textbook = MarchSettings {
        step_factor: 1.0,
        max_steps: 4000,
        ..MarchSettings::default()
    };
    let mut seed = 0x1234_5678_9abc_def0_u64;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 40) as f32 / (1u64 << 24) as f32
    };
    let (mut hits, mut grazing) = (0, 0);
    for _ in 0..20_000 {
        let origin = Vec3::new(next() * 8.0 - 4.0, 0.05 + next() * 3.0, -6.0);
        let target = Vec3::new(next() * 4.0 - 2.0, 0.0, next() * 4.0 - 2.0);
        let Some(ray) = Ray::new(origin, target - origin) else {
            continue;
        };
        let plain = march(&plate, &ray, &textbook);
        if plain.outcome != Outcome::Hit {
            continue;
        }
        hits += 1;
        if ray.dir.y.abs() < 0.1 {
            grazing += 1;
        }
        for omega in [1.2, 1.6, 1.9] {
            let relaxed = march(
                &plate,
                &ray,
                &MarchSettings {
                    relaxation: omega,
                    ..textbook
                },
            );
            assert_eq!(
                relaxed.outcome,
                Outcome::Hit,
                "omega {omega} skipped the plate: {ray:?} {relaxed:?}"
            );
            // Both stop within epsilon of the same face: along the ray that is eps / |dir.y|.
            let tol = 2.0 * textbook.epsilon / ray.dir.y.abs().max(1e-3);
            assert!(
                (relaxed.t - plain.t).abs() <= tol,
                "omega {omega}: t {} vs {} (tol {tol})",
                relaxed.t,
                plain.t
            );
        }
    }
    assert!(
        hits > 10_000 && grazing > 100,
        "enough hits ({hits}) and grazing hits ({grazing})"
    );
}

/// Chapter 2's scene: stopping at a pixel's footprint (`d < t / height`) needs fewer
/// evaluations than a fixed epsilon of 1e-4 for the same frame.
#[test]
fn the_pixel_footprint_epsilon_saves_evaluations_on_a_wide_scene() {
    let evals = |relative: f32| {
        let shader = SimpleShader {
            sdf: BasicObjects,
            camera: BasicObjects::camera(),
            march: MarchSettings {
                epsilon: 1e-4,
                relative_epsilon: relative,
                max_distance: 60.0,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Central,
            mode: SimpleMode::Light,
            light_dir: Vec3::new(-0.4, 0.8, -0.4).normalize(),
            palette: BasicObjects::PALETTE.to_vec(),
            march_less: false,
        };
        let mut frame = Frame::new(320, 180);
        let c = render_shader(&mut frame, &shader, false);
        assert_eq!(c.nonfinite_pixels, 0);
        (c.sdf_evals, c.step_limits)
    };
    let (fixed, fixed_limits) = evals(0.0);
    let (footprint, footprint_limits) = evals(1.0 / 180.0);
    eprintln!("evals: fixed 1e-4 {fixed} ({fixed_limits} out of steps), footprint {footprint} ({footprint_limits})");
    assert!(
        (footprint as f64) < 0.85 * fixed as f64,
        "footprint {footprint} vs fixed {fixed}"
    );
    assert!(
        footprint_limits <= fixed_limits,
        "the footprint never makes more rays run out"
    );
}

/// Every method agrees with the closed-form sphere within its stated error: textbook and
/// relaxed within `eps / |n·d|` of the surface, the pixel footprint within
/// `relative_epsilon · t / |n·d|` (it stops once the distance is below that).
#[test]
fn every_method_agrees_with_the_closed_form_within_its_stated_error() {
    use sdf_core::analytic::ray_sphere;
    use sdf_core::primitives::sd_sphere;
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let base = MarchSettings {
        step_factor: 1.0,
        max_steps: 2000,
        ..MarchSettings::default()
    };
    let methods = [
        ("textbook", base),
        (
            "relaxed-1.6",
            MarchSettings {
                relaxation: 1.6,
                ..base
            },
        ),
        (
            "footprint",
            MarchSettings {
                relative_epsilon: 1.0 / 180.0,
                ..base
            },
        ),
    ];
    let mut checked = 0;
    for i in 0..4000 {
        let a = i as f32 * 2.399_963; // golden-angle spiral of origins around the sphere
        let z = 1.0 - 2.0 * ((i as f32 + 0.5) / 4000.0);
        let dir_out = Vec3::new(
            a.cos() * (1.0 - z * z).sqrt(),
            z,
            a.sin() * (1.0 - z * z).sqrt(),
        );
        let origin = dir_out * (3.0 + (i % 7) as f32);
        let target = Vec3::new(
            ((i * 37) % 100) as f32 / 100.0 - 0.5,
            ((i * 53) % 100) as f32 / 100.0 - 0.5,
            0.0,
        ) * 1.8;
        let Some(ray) = Ray::new(origin, target - origin) else {
            continue;
        };
        let Some(t) = ray_sphere(&ray, Vec3::ZERO, 1.0) else {
            continue;
        };
        let n = ray.at(t).normalize();
        let cos = n.dot(ray.dir).abs();
        if cos < 0.05 {
            continue; // the tangent band, where hit and miss are both honest answers
        }
        for (name, s) in methods {
            let r = march(&sphere, &ray, &s);
            assert_eq!(r.outcome, Outcome::Hit, "{name}: {ray:?}");
            let stated = s.threshold(t) / cos + 1e-5 * t;
            assert!(
                r.t <= t + 1e-5 * t && t - r.t <= stated,
                "{name}: t {} vs {t}, stated {stated}",
                r.t
            );
        }
        checked += 1;
    }
    assert!(checked > 2000, "{checked}");
}
