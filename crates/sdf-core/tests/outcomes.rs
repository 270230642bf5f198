//! Honest march outcomes: a result never claims more than the march established.
//!
//! * Running out of steps is `StepLimit` with `steps == max_steps`, never `Hit`, and the march
//!   stopped exactly where the unlimited march was after that many steps.
//! * A ray starting inside a sphere, box or half-space is `Inside` (t = 0, one step).
//! * A ray starting on the surface is `Hit` at t = 0 in one step, whatever its direction.
//! * For random finite inputs, including coordinates of 1e6 and radii of 1e-4, every field
//!   is finite, the counts are consistent, and each outcome's claim holds against the
//!   reference: a `Hit` is within the threshold of the surface, a `Miss` had no surface
//!   before `max_distance`, `Inside` started inside, `StepLimit` used the whole budget (or
//!   stalled because the step no longer moves `t` in f32).

mod common;

use common::Rng;
use common::*;
use glam::{DVec3, Vec2, Vec3};
use proptest::prelude::*;
use sdf_core::analytic::{ray_box, ray_plane, ray_sphere};
use sdf_core::march::{march_2d, march_along, march_traced};
use sdf_core::operators::{op_smooth_union, op_union};
use sdf_core::primitives::{sd_box, sd_plane, sd_sphere};
use sdf_core::primitives2d::sd_circle;
use sdf_core::{march, MarchSettings, Outcome, Ray};

fn ray(o: Vec3, d: Vec3) -> Ray {
    Ray::new(o, d).unwrap()
}

#[test]
fn running_out_of_steps_is_step_limit_where_the_long_march_was() {
    // Grazing rays over a plane and a sphere need many steps; cut them short at every
    // budget and compare with the unlimited march's trace.
    let mut rng = Rng::new(301);
    let plane = |p: Vec3| sd_plane(p, 0.0);
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let mut checked = 0;
    for i in 0..200 {
        let r = if i % 2 == 0 {
            let h = rng.range_f32(0.2, 2.0);
            // Hit at t ~ h / slope in [17, 50], inside max_distance.
            let slope = rng.range_f32(h / 50.0, h / 17.0);
            ray(Vec3::new(0.0, h, 0.0), Vec3::new(0.0, -slope, 1.0))
        } else {
            // Closest approach 0.99..0.998 of the radius: a shallow, slow hit.
            let b = rng.range_f32(0.99, 0.998);
            ray(Vec3::new(-6.0, b, 0.0), Vec3::X)
        };
        let long = MarchSettings {
            max_steps: 100_000,
            ..MarchSettings::default()
        };
        let mut trace = Vec::new();
        let full = if i % 2 == 0 {
            march_traced(&plane, &r, &long, |t, d| trace.push((t, d)))
        } else {
            march_traced(&sphere, &r, &long, |t, d| trace.push((t, d)))
        };
        assert_eq!(full.outcome, Outcome::Hit, "{r:?}: {full:?}");
        assert!(
            full.steps > 20,
            "the ray must be slow to be a test: {full:?}"
        );
        for budget in [1, 2, 5, 10, full.steps - 1] {
            let s = MarchSettings {
                max_steps: budget,
                ..long
            };
            let res = if i % 2 == 0 {
                march(&plane, &r, &s)
            } else {
                march(&sphere, &r, &s)
            };
            assert_eq!(res.outcome, Outcome::StepLimit, "budget {budget}: {res:?}");
            assert_eq!(res.steps, budget);
            assert_eq!(res.evals, budget);
            // Like the unlimited march: `distance` is the last one evaluated (at the
            // budget-th position) and `t` is where that step led (the next position the
            // unlimited march evaluates, the same convention as a `Miss`). Both are short of
            // the hit and the distance is above epsilon.
            let b = budget as usize;
            assert_eq!(res.distance, trace[b - 1].1, "budget {budget}");
            assert_eq!(res.t, trace[b].0, "budget {budget}");
            assert!(
                res.distance >= s.epsilon && res.t <= full.t,
                "{res:?} vs {full:?}"
            );
            checked += 1;
        }
        // With exactly the steps the hit needs, it is a hit.
        let s = MarchSettings {
            max_steps: full.steps,
            ..long
        };
        let res = if i % 2 == 0 {
            march(&plane, &r, &s)
        } else {
            march(&sphere, &r, &s)
        };
        assert_eq!(res, full);
    }
    assert_eq!(checked, 1000);
}

#[test]
fn rays_from_inside_report_inside() {
    let mut rng = Rng::new(302);
    let s = MarchSettings::default();
    for _ in 0..2000 {
        let c = rng.in_box(Vec3::splat(5.0));
        let r = rng.range_f32(0.1, 3.0);
        let b = Vec3::new(
            rng.range_f32(0.1, 3.0),
            rng.range_f32(0.1, 3.0),
            rng.range_f32(0.1, 3.0),
        );
        let dir = rng.unit_vec3();
        // Any depth below -epsilon, down to the centre.
        let o = c + rng.unit_vec3() * rng.range_f32(0.0, r - 2.0 * s.epsilon);
        let res = march(&|p: Vec3| sd_sphere(p - c, r), &ray(o, dir), &s);
        assert_eq!(
            res.outcome,
            Outcome::Inside,
            "sphere {c} {r} from {o}: {res:?}"
        );
        assert_eq!((res.t, res.steps, res.evals), (0.0, 1, 1));
        assert!(res.distance <= -s.epsilon);
        // The analytic exit exists (the library reports the exit point for inside rays).
        assert!(ray_sphere(&ray(o, dir), c, r).is_some());

        let o = c + rng.in_box(b - Vec3::splat(2.0 * s.epsilon));
        let res = march(&|p: Vec3| sd_box(p - c, b), &ray(o, dir), &s);
        assert_eq!(
            res.outcome,
            Outcome::Inside,
            "box {c} {b} from {o}: {res:?}"
        );
        assert_eq!((res.t, res.steps, res.evals), (0.0, 1, 1));
        assert!(res.distance <= -s.epsilon);
        assert!(ray_box(&ray(o, dir), c, b).is_some());

        let o = Vec3::new(o.x, -rng.range_f32(2.0 * s.epsilon, 5.0), o.z);
        let res = march(&|p: Vec3| sd_plane(p, 0.0), &ray(o, dir), &s);
        assert_eq!(res.outcome, Outcome::Inside, "half-space from {o}: {res:?}");
        assert_eq!((res.t, res.steps), (0.0, 1));
    }
}

#[test]
fn rays_from_the_surface_hit_at_zero() {
    let mut rng = Rng::new(303);
    let s = MarchSettings::default();
    for _ in 0..2000 {
        let r = rng.range_f32(0.1, 3.0);
        let b = Vec3::new(
            rng.range_f32(0.1, 3.0),
            rng.range_f32(0.1, 3.0),
            rng.range_f32(0.1, 3.0),
        );
        let dir = rng.unit_vec3();
        let sphere = |p: Vec3| sd_sphere(p, r);
        let boxed = |p: Vec3| sd_box(p, b);
        let plane = |p: Vec3| sd_plane(p, r);
        // Exactly on the surface in f32 (distance exactly 0) ...
        let axis_pt = [Vec3::X, Vec3::Y, Vec3::Z][(rng.next_u64() % 3) as usize] * r;
        let mut face = rng.in_box(b);
        let k = (rng.next_u64() % 3) as usize;
        face[k] = if rng.unit() < 0.5 { b[k] } else { -b[k] };
        let on_plane = Vec3::new(rng.range_f32(-9.0, 9.0), r, rng.range_f32(-9.0, 9.0));
        assert_eq!(sphere(axis_pt), 0.0);
        assert_eq!(boxed(face), 0.0);
        assert_eq!(plane(on_plane), 0.0);
        // ... and on it up to rounding (a normalised direction times r).
        let round = rng.unit_vec3() * r;
        assert!(sphere(round).abs() < s.epsilon);
        for (name, res) in [
            ("sphere pole", march(&sphere, &ray(axis_pt, dir), &s)),
            ("sphere", march(&sphere, &ray(round, dir), &s)),
            ("box face", march(&boxed, &ray(face, dir), &s)),
            ("plane", march(&plane, &ray(on_plane, dir), &s)),
        ] {
            assert_eq!(res.outcome, Outcome::Hit, "{name}, dir {dir}: {res:?}");
            assert_eq!((res.t, res.steps, res.evals), (0.0, 1, 1), "{name}");
        }
    }
}

#[test]
fn plane_hit_just_inside_max_distance_is_a_hit_and_just_beyond_is_a_miss() {
    // A ray descending at slope 1/50 from height 2 meets y = 0 at t_a = 2 * |d| / d_y.
    let dir = Vec3::new(0.0, -1.0, 50.0).normalize();
    let t_a = 2.0 / -dir.y;
    let plane = |p: Vec3| sd_plane(p, 0.0);
    let r = ray(Vec3::new(0.0, 2.0, 0.0), dir);
    let base = MarchSettings {
        max_steps: 100_000,
        ..MarchSettings::default()
    };
    let near = MarchSettings {
        max_distance: t_a + 1.0,
        ..base
    };
    let res = march(&plane, &r, &near);
    assert_eq!(res.outcome, Outcome::Hit, "{res:?}");
    // The hit is behind the analytic point by less than epsilon / |n.d| (plus rounding).
    assert!(t_a - res.t >= -1e-4 && t_a - res.t <= base.epsilon / -dir.y + 1e-4);
    let far = MarchSettings {
        max_distance: t_a - 1.0,
        ..base
    };
    let res = march(&plane, &r, &far);
    assert_eq!(res.outcome, Outcome::Miss, "{res:?}");
    assert!(res.t > far.max_distance && res.t < t_a);
}

#[test]
fn nan_distances_are_invalid_with_finite_fields() {
    // NaN after the ray passes x = 2: the march reports Invalid, never a hit or a miss.
    let s = MarchSettings::default();
    let f = |p: Vec3| if p.x > 2.0 { f32::NAN } else { 0.5 };
    let res = march(&f, &ray(Vec3::ZERO, Vec3::X), &s);
    assert_eq!(res.outcome, Outcome::Invalid, "{res:?}");
    assert!(res.t.is_finite() && res.t > 2.0 && res.distance == 0.5);
    assert_eq!(res.steps, res.evals);
}

/// Negative infinity from an SDF (e.g. `sd_plane(p, h)` with `p.y - h` overflowing, or a
/// user's closure) comes back as `distance = f32::MAX`: the sign is lost, so an `Inside`
/// (or `Hit`) result reports a distance of +3.4e38. The docs say `f32::MAX` stands for an
/// infinite distance, but `-inf` should map to `-f32::MAX`.
#[test]
fn negative_infinite_distance_keeps_its_sign() {
    let s = MarchSettings::default();
    let res = march(&|_: Vec3| f32::NEG_INFINITY, &ray(Vec3::ZERO, Vec3::X), &s);
    assert_eq!(res.outcome, Outcome::Inside);
    assert!(res.distance < 0.0, "Inside with distance {}", res.distance);
    // A finite input that makes a primitive return -inf.
    let p = Vec3::new(0.0, -3e38, 0.0);
    assert_eq!(sd_plane(p, 3e38), f32::NEG_INFINITY);
    let res = march(&|q: Vec3| sd_plane(q, 3e38), &ray(p, Vec3::X), &s);
    assert!(res.distance < 0.0, "{res:?}");
}

// --- property tests ---------------------------------------------------------------------------

#[derive(Clone, Copy, Debug)]
enum Scene {
    Sphere(Vec3, f32),
    Box(Vec3, Vec3),
    Plane(f32),
    Union(Vec3, f32, Vec3, Vec3),
    SmoothUnion(Vec3, f32, Vec3, f32, f32),
}

impl Scene {
    fn eval(&self, p: Vec3) -> f32 {
        match *self {
            Scene::Sphere(c, r) => sd_sphere(p - c, r),
            Scene::Box(c, b) => sd_box(p - c, b),
            Scene::Plane(h) => sd_plane(p, h),
            Scene::Union(c, r, d, b) => op_union(sd_sphere(p - c, r), sd_box(p - d, b)),
            Scene::SmoothUnion(c, r, d, q, k) => {
                op_smooth_union(sd_sphere(p - c, r), sd_sphere(p - d, q), k)
            }
        }
    }

    /// Exact distance where one is known (f64), for checking the claims of an outcome.
    fn exact(&self, p: DVec3) -> Option<f64> {
        match *self {
            Scene::Sphere(c, r) => Some(ref_sphere(p - c.as_dvec3(), f64::from(r))),
            Scene::Box(c, b) => Some(ref_box(p - c.as_dvec3(), b.as_dvec3())),
            Scene::Plane(h) => Some(p.y - f64::from(h)),
            _ => None,
        }
    }
}

fn v3(lim: f32) -> impl Strategy<Value = Vec3> {
    (-lim..lim, -lim..lim, -lim..lim).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

/// Radii / half extents log-uniform in `[1e-4, 1e3]`.
fn radius() -> impl Strategy<Value = f32> {
    (-9.2f64..6.9).prop_map(|l| l.exp() as f32)
}

fn scene(lim: f32) -> impl Strategy<Value = Scene> {
    let ext = || (radius(), radius(), radius()).prop_map(|(x, y, z)| Vec3::new(x, y, z));
    prop_oneof![
        (v3(lim), radius()).prop_map(|(c, r)| Scene::Sphere(c, r)),
        (v3(lim), ext()).prop_map(|(c, b)| Scene::Box(c, b)),
        (-lim..lim).prop_map(Scene::Plane),
        (v3(lim), radius(), v3(lim), ext()).prop_map(|(c, r, d, b)| Scene::Union(c, r, d, b)),
        (v3(lim), radius(), v3(lim), radius(), 0.0f32..2.0)
            .prop_map(|(c, r, d, q, k)| Scene::SmoothUnion(c, r, d, q, k)),
    ]
}

fn settings() -> impl Strategy<Value = MarchSettings> {
    (
        -6.0f64..0.0,
        prop_oneof![Just(0.0f32), 0.0f32..0.01],
        1u32..300,
        (0.0f64..7.0),
        0.3f32..1.0,
    )
        .prop_map(|(eps, rel, steps, dist, sf)| MarchSettings {
            epsilon: 10f64.powf(eps) as f32,
            relative_epsilon: rel,
            max_steps: steps,
            max_distance: 10f64.powf(dist) as f32,
            step_factor: sf,
            relaxation: 1.0,
        })
}

fn dir3() -> impl Strategy<Value = Vec3> {
    v3(1.0).prop_filter("direction", |v| v.length() > 0.01)
}

/// Huge coordinates (1e6) and tiny radii (1e-4): nothing non-finite leaks out, and the
/// bookkeeping is consistent.
fn check_finite(sc: Scene, o: Vec3, d: Vec3, s: MarchSettings) -> Result<(), TestCaseError> {
    prop_assert!(s.validate().is_ok());
    let r = Ray::new(o, d).unwrap();
    let f = |p: Vec3| sc.eval(p);
    let res = march(&f, &r, &s);
    prop_assert!(res.t.is_finite() && res.t >= 0.0, "{res:?}");
    prop_assert!(res.distance.is_finite(), "{res:?}");
    prop_assert!(res.steps >= 1 && res.steps <= s.max_steps && res.evals == res.steps);
    match res.outcome {
        Outcome::Hit => {
            prop_assert!(res.distance < s.threshold(res.t), "{res:?}");
            prop_assert!(res.t <= s.max_distance, "{res:?}");
        }
        Outcome::Miss => prop_assert!(res.t >= s.max_distance, "{res:?}"),
        Outcome::Inside => {
            prop_assert!(res.steps == 1 && res.t == 0.0, "{res:?}");
            prop_assert!(res.distance <= -s.epsilon, "{res:?}");
        }
        Outcome::StepLimit => {
            // Either the budget is spent, or the step no longer moves t in f32.
            let stalled = res.t + res.distance * s.step_factor == res.t;
            prop_assert!(res.steps == s.max_steps || stalled, "{res:?}");
        }
        Outcome::Invalid => prop_assert!(false, "no primitive returns NaN: {res:?}"),
    }
    // The 2D march shares the loop: the same holds for a tiny circle far away.
    let centre = o.truncate() * 0.5;
    let dir = d.truncate().normalize_or(Vec2::X);
    let c = march_2d(
        |p: Vec2| sd_circle(p - centre, 1e-4),
        o.truncate(),
        dir,
        &s,
        |_, _| {},
    );
    prop_assert!(c.t.is_finite() && c.distance.is_finite() && c.steps <= s.max_steps);
    Ok(())
}

/// Each outcome's claim holds against the exact distance (moderate coordinates, where f32
/// resolves epsilon).
fn check_claims(sc: Scene, o: Vec3, d: Vec3, s: MarchSettings) -> Result<(), TestCaseError> {
    if sc.exact(DVec3::ZERO).is_none() {
        return Ok(());
    }
    let r = Ray::new(o, d).unwrap();
    let f = |p: Vec3| sc.eval(p);
    let res = march(&f, &r, &s);
    let exact = |t: f32| sc.exact(r.at(t).as_dvec3()).unwrap();
    // Rounding of the f32 SDF at these coordinates (the scene may be 1e3 in size).
    let scale = f64::from(o.abs().max_element() + res.t) + 1e3;
    let tol = f32_tol(scale);
    let threshold = f64::from(s.threshold(res.t));
    match res.outcome {
        Outcome::Hit => {
            let e = exact(res.t);
            prop_assert!(e < threshold + tol, "hit {e} from the surface: {res:?}");
            // After the first step the march cannot have passed into the solid (exact SDF,
            // step factor <= 1); a first-step hit may start up to epsilon inside.
            if res.steps > 1 {
                prop_assert!(e > -tol, "hit {e} inside the solid: {res:?}");
            }
        }
        Outcome::Inside => prop_assert!(exact(0.0) <= -f64::from(s.epsilon) + tol),
        Outcome::Miss => {
            // Each sample's ball is empty, so with an exact SDF and step factor <= 1 the
            // segment [0, t] with t > max_distance has no surface.
            let t_a = match sc {
                Scene::Sphere(c, rad) => ray_sphere(&r, c, rad),
                Scene::Box(c, b) => ray_box(&r, c, b),
                Scene::Plane(h) => ray_plane(&r, Vec3::Y, -h),
                _ => None,
            };
            if let Some(t_a) = t_a {
                // SDF rounding, plus the f32 rounding of t_a and of max_distance.
                let slack = tol + 4.0 * f64::from(f32::EPSILON) * f64::from(s.max_distance);
                prop_assert!(
                    f64::from(t_a) >= f64::from(s.max_distance) - slack,
                    "miss, but surface at {t_a}: {res:?}"
                );
            }
            // A miss starts at least epsilon outside.
            prop_assert!(exact(0.0) >= f64::from(s.epsilon) - tol);
        }
        Outcome::StepLimit => {
            let stalled = res.t + res.distance * s.step_factor == res.t;
            prop_assert!(res.steps == s.max_steps || stalled, "{res:?}");
            // The march has not passed into the solid.
            prop_assert!(exact(res.t) > -tol, "{res:?}");
        }
        Outcome::Invalid => prop_assert!(false, "{res:?}"),
    }
    Ok(())
}

proptest! {
    #![proptest_config(pt_config(10_000))]

    #[test]
    fn results_are_finite_for_finite_inputs(
        sc in scene(1e6), o in v3(1e6), d in dir3(), s in settings(),
    ) {
        check_finite(sc, o, d, s)?;
    }

    #[test]
    fn outcomes_claim_only_what_holds(sc in scene(5.0), o in v3(10.0), d in dir3(), s in settings()) {
        check_claims(sc, o, d, s)?;
    }
}

#[test]
fn stall_far_away_is_step_limit_before_the_budget() {
    // At t ~ 1e7 a step of 0.1 does not change t in f32: the march must stop with StepLimit
    // (not loop for the whole budget, not claim a hit).
    let s = MarchSettings {
        epsilon: 1e-3,
        max_distance: 1e9,
        max_steps: 1_000_000,
        ..MarchSettings::default()
    };
    let res = march_along(|t| if t < 1e7 { 1e7 } else { 0.1 }, &s, |_, _| {});
    assert_eq!(res.outcome, Outcome::StepLimit, "{res:?}");
    assert!(res.steps < 10 && res.t + res.distance * s.step_factor == res.t);
}
