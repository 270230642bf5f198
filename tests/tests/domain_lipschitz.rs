//! Twist and bend stretch space: their raw distance is not 1-Lipschitz, and sphere tracing it
//! overshoots. Divided by the measured constant (`DomainScene::lipschitz`) it is safe again.
//!
//! Everything is measured: gradients by central differences at seeded random points (other
//! seeds than the scene's own measurement), overshoot against a reference march with a
//! step factor of 0.02 (safe for any constant below 50) and a 1e-4 threshold.

use glam::{Vec2, Vec3};
use sdf_core::domain::estimate_lipschitz;
use sdf_core::march::march_along;
use sdf_core::scenes::{DomainMode, DomainScene};
use sdf_core::{MarchSettings, Outcome, Ray, Sdf};

/// Points within the band where the scene uses the distorted field, away from the switch to
/// the bounding shape's distance by a few finite-difference steps.
fn in_band(s: &DomainScene, q: Vec3) -> bool {
    s.distorted_bound(q) <= DomainScene::BOUNDING_MARGIN - 0.01
}

#[test]
fn corrected_fields_are_one_lipschitz_and_raw_fields_are_not() {
    let reach = Vec3::new(2.4, 2.0, 1.2);
    for (mode, k) in [
        (DomainMode::Twist, 1.0),
        (DomainMode::Twist, 2.0),
        (DomainMode::Twist, 3.0),
        (DomainMode::Bend, 0.6),
        (DomainMode::Bend, 1.2),
    ] {
        let corrected = DomainScene::new(mode, k, true);
        let raw = DomainScene::new(mode, k, false);
        for seed in [11, 12, 13] {
            let lc = estimate_lipschitz(
                |q| corrected.distorted(q),
                -reach,
                reach,
                30_000,
                seed,
                |q| in_band(&corrected, q),
            );
            let lr = estimate_lipschitz(
                |q| raw.distorted(q),
                -reach,
                reach,
                30_000,
                seed,
                |q| in_band(&raw, q),
            );
            eprintln!(
                "{mode:?} k {k} seed {seed}: corrected {lc:.4}, raw {lr:.4}, L {:.4}",
                corrected.lipschitz
            );
            assert!(lc <= 1.0 + 1e-3, "{mode:?} k {k}: corrected gradient {lc}");
            assert!(lr > 1.15, "{mode:?} k {k}: raw gradient only {lr}");
        }
    }
}

/// The first crossing of the column along `ray` by tiny steps on the corrected field.
fn reference_t(scene: &DomainScene, ray: &Ray) -> Option<f32> {
    let settings = MarchSettings {
        epsilon: 1e-4,
        relative_epsilon: 0.0,
        max_steps: 1_000_000,
        max_distance: 30.0,
        step_factor: 0.02,
        relaxation: 1.0,
    };
    let r = march_along(|t| scene.distance(ray.at(t)), &settings, |_, _| {});
    (r.outcome == Outcome::Hit).then_some(r.t)
}

/// Rays through a grid over the column's screen area; how many marches on `scene` end
/// past the reference crossing (stepped through a surface) or miss it.
fn overshoots(scene: &DomainScene, reference: &DomainScene) -> (usize, usize) {
    let camera = DomainScene::camera();
    let settings = DomainScene::scene(*scene).march;
    let (mut bad, mut rays) = (0, 0);
    for j in 0..48 {
        for i in 0..48 {
            // The column spans about x in [-0.25, 0.25], y in [-0.7, 0.5] of the image plane.
            let uv = Vec2::new(-0.3 + 0.6 * i as f32 / 47.0, -0.75 + 1.3 * j as f32 / 47.0);
            let ray = camera.ray(uv);
            let Some(t_ref) = reference_t(reference, &ray) else {
                continue;
            };
            rays += 1;
            let r = march_along(|t| scene.distance(ray.at(t)), &settings, |_, _| {});
            // Past the first crossing, out of the scene, or inside a solid: an overshoot. (A
            // march that stops short, by its threshold or its step budget, is not one.)
            let overshot = match r.outcome {
                Outcome::Hit => r.t > t_ref + 0.01,
                Outcome::Miss | Outcome::Inside | Outcome::Invalid => true,
                Outcome::StepLimit => r.t > t_ref + 0.01,
            };
            bad += usize::from(overshot);
        }
    }
    (bad, rays)
}

#[test]
fn the_uncorrected_twist_overshoots_and_the_corrected_one_does_not() {
    for k in [2.0, 3.0] {
        let corrected = DomainScene::new(DomainMode::Twist, k, true);
        let raw = DomainScene::new(DomainMode::Twist, k, false);
        let (bad_raw, rays) = overshoots(&raw, &corrected);
        let (bad_corrected, _) = overshoots(&corrected, &corrected);
        eprintln!("twist k {k}: {bad_raw} of {rays} uncorrected rays overshoot, {bad_corrected} corrected");
        assert!(
            rays > 500,
            "the grid must cover the column: {rays} rays hit"
        );
        assert!(
            bad_raw > 0,
            "k {k}: the uncorrected twist should overshoot somewhere"
        );
        assert_eq!(
            bad_corrected, 0,
            "k {k}: the corrected twist must not overshoot"
        );
    }
}
