//! Numerical stability of the march in its hard cases (issue 6), and the table of
//! `docs/stability.md`.
//!
//! Each case has an analytic expectation and a stated tolerance; it asserts the march's
//! outcome, a bound on its step count, the hit error, and that every value is finite. The
//! correctness suite in `crates/sdf-core/tests/` (`outcomes.rs`, `march_vs_analytic.rs`,
//! `properties.rs`, `normals.rs`) covers random rays against closed forms, Lipschitz
//! properties and normal accuracy; this suite is about the *edges*: grazing and tangent rays,
//! extreme distances and scales, degenerate shapes, creases, secondary rays, thin ridges,
//! horizontal fog and non-finite inputs.
//!
//! Every case returns [`Row`]s (case, what can go wrong, how the code prevents it, the
//! expectation, the measured result). `doc_table_matches_the_measurements` renders them as a
//! markdown table and compares it with the section of `docs/stability.md` between
//! [`START`] and [`END`]; `UPDATE_STABILITY_DOC=1` rewrites that section. Measured values
//! are step counts and errors in fixed precision (no timings), so the table is deterministic.
//!
//! Run: `cargo test --release -p sdf-tests --test stability`.

use glam::{Vec2, Vec3};
use sdf_core::camera::{Camera, CameraError};
use sdf_core::march::{march, MarchResult, MarchSettings, Outcome};
use sdf_core::normals::{normal, NormalMethod, DEFAULT_NORMAL_STEP};
use sdf_core::operators::{op_intersect, op_smooth_union_with, op_subtract, op_union, SmoothKind};
use sdf_core::post::{height_fog, height_fog_depth};
use sdf_core::primitives::{sd_box, sd_plane, sd_sphere};
use sdf_core::ray::Ray;
use sdf_core::scene::ShadingModel;
use sdf_core::scene::{Light, LightKind, Shadows};
use sdf_core::scenes::{BasicObjects, TerrainScene};
use sdf_core::shadows::{hard_shadow, shadow_origin, soft_shadow_improved};
use sdf_core::terrain::{march_terrain, HeightField, TerrainMarch};

const START: &str = "<!-- stability-table:start -->";
const END: &str = "<!-- stability-table:end -->";
const EPS: f32 = 1e-3;

/// One line of the table.
struct Row {
    case: String,
    risk: &'static str,
    guard: &'static str,
    expect: String,
    measured: String,
}

fn row(
    case: impl Into<String>,
    risk: &'static str,
    guard: &'static str,
    expect: impl Into<String>,
    measured: impl Into<String>,
) -> Row {
    Row {
        case: case.into(),
        risk,
        guard,
        expect: expect.into(),
        measured: measured.into(),
    }
}

/// A distance function behind a reference, for tables of cases.
type Field<'a> = &'a (dyn Fn(Vec3) -> f32 + Sync);

fn ray(o: Vec3, d: Vec3) -> Ray {
    Ray::new(o, d).expect("finite ray")
}

/// Every field of a march result is finite and the counts are consistent.
fn assert_finite(what: &str, r: &MarchResult, max_steps: u32) {
    assert!(
        r.t.is_finite() && r.distance.is_finite(),
        "{what}: non-finite result {r:?}"
    );
    assert!(r.steps >= 1 && r.steps <= max_steps, "{what}: {r:?}");
}

fn settings(max_steps: u32, max_distance: f32) -> MarchSettings {
    MarchSettings {
        max_steps,
        max_distance,
        ..MarchSettings::default()
    }
}

fn is_unit(n: Vec3) -> bool {
    n.is_finite() && (n.length() - 1.0).abs() < 1e-5
}

// ---------------------------------------------------------------------------------------
// Grazing rays along a plane.

fn grazing_plane() -> Vec<Row> {
    let plane = |p: Vec3| sd_plane(p, 0.0);
    let s = settings(10_000, 1e4);
    let sf = f64::from(s.step_factor);
    let d0 = 1.0_f64;
    let mut rows = Vec::new();
    for deg in [10.0_f64, 3.0, 1.0, 0.3, 0.1, 0.03, 0.01] {
        let a = deg.to_radians();
        let r0 = ray(Vec3::Y, Vec3::new(a.cos() as f32, -a.sin() as f32, 0.0));
        let sin = f64::from(-r0.dir.y);
        // d shrinks by (1 - sf sin a) per step: ln(d0/eps) / (sf sin a) steps, to first order.
        let pred = (d0 / f64::from(EPS)).ln() / (sf * sin);
        let r = march(&plane, &r0, &s);
        let what = format!("grazing {deg}°");
        assert_finite(&what, &r, s.max_steps);
        let steps = f64::from(r.steps);
        let measured = if pred <= f64::from(s.max_steps) {
            assert_eq!(r.outcome, Outcome::Hit, "{what}: {r:?}");
            // The first-order prediction overestimates by -ln(1-x)/x (10 % at 10°).
            assert!(
                steps >= 0.8 * pred && steps <= 1.05 * pred + 2.0,
                "{what}: {} steps, predicted {pred:.1}",
                r.steps
            );
            let y = r0.at(r.t).y;
            assert!((0.0..=EPS).contains(&y), "{what}: perpendicular error {y}");
            format!(
                "hit, {} steps (pred {pred:.0}, ratio {:.3}), perp. error {y:.2e}",
                r.steps,
                steps / pred
            )
        } else {
            // The prediction exceeds the budget: the march must say so, not claim a hit.
            assert_eq!(r.outcome, Outcome::StepLimit, "{what}: {r:?}");
            assert_eq!(r.steps, s.max_steps);
            let y = r0.at(r.t).y;
            assert!(y > 0.0, "{what}: went below the plane: {y}");
            format!(
                "step_limit, {} steps (pred {pred:.0}), still {y:.2e} above",
                r.steps
            )
        };
        rows.push(row(
            format!("grazing plane {deg}°"),
            "steps shrink as sin θ·d: the budget runs out; a tired march claims a hit",
            "outcome names step_limit; hit only when d < ε",
            if pred <= f64::from(s.max_steps) {
                format!("hit; steps in [0.8, 1.05]·ln(d0/ε)/(sf·sin θ) = {pred:.0}; 0 <= y <= ε")
            } else {
                format!("step_limit at 10000 (pred {pred:.0} > budget), y > 0")
            },
            measured,
        ));
    }
    rows
}

#[test]
fn grazing_rays_along_a_plane() {
    grazing_plane();
}

// ---------------------------------------------------------------------------------------
// Rays passing a sphere and a box tangentially.

fn tangent_rays() -> Vec<Row> {
    let ks = [-8, -4, -2, -1, 0, 1, 2, 4, 8];
    let mut rows = Vec::new();
    // Sphere of radius 1 at the origin; the ray along +x at height 1 + k·ε passes at k·ε.
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let s = settings(1000, 20.0);
    let mut m_sphere = Vec::new();
    let mut worst_sphere = 0.0_f32;
    let mut max_steps_sphere = 0;
    for k in ks {
        let b = 1.0 + k as f32 * EPS;
        let r0 = ray(Vec3::new(-5.0, b, 0.0), Vec3::X);
        let r = march(&sphere, &r0, &s);
        let what = format!("sphere tangent k = {k}");
        assert_finite(&what, &r, s.max_steps);
        max_steps_sphere = max_steps_sphere.max(r.steps);
        // Tangential passes cost ~ sqrt(r / ε) steps around the closest approach.
        assert!(r.steps <= 200, "{what}: {r:?}");
        if k <= -2 {
            assert_eq!(r.outcome, Outcome::Hit, "{what}: {r:?}");
            let t_a = 5.0 - (1.0 - b * b).sqrt();
            let err = r0.at(r.t).length() - 1.0;
            assert!(
                (-1e-6..=EPS).contains(&err) && r.t <= t_a + 1e-5,
                "{what}: surface error {err}, t {} vs {t_a}",
                r.t
            );
            worst_sphere = worst_sphere.max(err.abs());
        } else if k >= 2 {
            assert_eq!(r.outcome, Outcome::Miss, "{what}: false hit {r:?}");
        }
        m_sphere.push(format!("{k}:{}/{}", &r.outcome.name()[..1], r.steps));
    }
    rows.push(row(
        "sphere tangent, offset k·ε, k = -8..8",
        "false hit just outside, miss just inside, endless creeping",
        "hit only when d < ε; exact SDF, step factor 0.95 never crosses",
        "k <= -2 hit (surface error in [0, ε]), k >= 2 miss, |k| < 2 either; <= 200 steps",
        format!(
            "k:outcome/steps {}; max surface error {worst_sphere:.2e}, max {max_steps_sphere} steps",
            m_sphere.join(" ")
        ),
    ));

    // Box of half size 1; the ray along +x at height 1 + k·ε: it runs parallel to the top face,
    // creeping with steps of 0.95·k·ε over its 2 units.
    let bx = |p: Vec3| sd_box(p, Vec3::ONE);
    let s = settings(5000, 20.0);
    let mut m_box = Vec::new();
    let mut worst_box = 0.0_f32;
    let mut max_steps_box = 0;
    for k in ks {
        let b = 1.0 + k as f32 * EPS;
        let r0 = ray(Vec3::new(-5.0, b, 0.3), Vec3::X);
        let r = march(&bx, &r0, &s);
        let what = format!("box tangent k = {k}");
        assert_finite(&what, &r, s.max_steps);
        max_steps_box = max_steps_box.max(r.steps);
        if k <= -1 {
            assert_eq!(r.outcome, Outcome::Hit, "{what}: {r:?}");
            // Enters the face x = -1 at t = 4.
            let err = 4.0 - r.t;
            assert!((-1e-5..=EPS).contains(&err), "{what}: t {}", r.t);
            assert!(r.steps <= 30, "{what}: {r:?}");
            worst_box = worst_box.max(err.abs());
        } else if k >= 2 {
            assert_eq!(r.outcome, Outcome::Miss, "{what}: false hit {r:?}");
            let creep = 2.0 / (0.95 * k as f32 * EPS);
            assert!(
                (r.steps as f32) <= creep + 50.0,
                "{what}: {} steps, creeping bound {creep}",
                r.steps
            );
        }
        m_box.push(format!("{k}:{}/{}", &r.outcome.name()[..1], r.steps));
    }
    rows.push(row(
        "box top face, parallel at offset k·ε, k = -8..8",
        "a ray parallel to a face creeps (steps k·ε) or stops on it",
        "hit only when d < ε; budget sized to the creep",
        "k <= -1 hit at t = 4 (error in [0, ε], <= 30 steps); k >= 2 miss within 2/(0.95·k·ε) + 50 steps",
        format!(
            "k:outcome/steps {}; max depth error {worst_box:.2e}, max {max_steps_box} steps",
            m_box.join(" ")
        ),
    ));
    rows
}

#[test]
fn tangent_rays_past_a_sphere_and_a_box() {
    tangent_rays();
}

// ---------------------------------------------------------------------------------------
// Rays starting inside, on the surface, at a corner.

fn start_positions() -> Vec<Row> {
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let bx = |p: Vec3| sd_box(p, Vec3::ONE);
    let s = MarchSettings::default();
    let mut out = Vec::new();
    let cases: [(&str, Field<'_>, Vec3, Vec3, Outcome); 7] = [
        (
            "sphere centre",
            &sphere,
            Vec3::ZERO,
            Vec3::X,
            Outcome::Inside,
        ),
        (
            "sphere, 2ε deep",
            &sphere,
            Vec3::new(1.0 - 2.0 * EPS, 0.0, 0.0),
            Vec3::X,
            Outcome::Inside,
        ),
        (
            "sphere surface, outward",
            &sphere,
            Vec3::X,
            Vec3::X,
            Outcome::Hit,
        ),
        (
            "sphere surface, inward",
            &sphere,
            Vec3::X,
            -Vec3::X,
            Outcome::Hit,
        ),
        (
            "box corner, outward",
            &bx,
            Vec3::ONE,
            Vec3::ONE,
            Outcome::Hit,
        ),
        (
            "box corner, along an edge",
            &bx,
            Vec3::ONE,
            -Vec3::X,
            Outcome::Hit,
        ),
        (
            "box, 2ε inside the corner",
            &bx,
            Vec3::splat(1.0 - 2.0 * EPS),
            Vec3::ONE,
            Outcome::Inside,
        ),
    ];
    for (name, f, o, d, expect) in cases {
        let r = march(&f, &ray(o, d), &s);
        assert_finite(name, &r, s.max_steps);
        assert_eq!(r.outcome, expect, "{name}: {r:?}");
        assert_eq!((r.t, r.steps), (0.0, 1), "{name}: {r:?}");
        out.push(format!(
            "{name}: {} t={} d={:.1e}",
            r.outcome, r.t, r.distance
        ));
    }
    // The normal at the exact corner is finite and unit.
    let n = normal(
        &bx,
        Vec3::ONE,
        NormalMethod::Central,
        DEFAULT_NORMAL_STEP,
        Vec3::Y,
    );
    assert!(is_unit(n) && n.dot(Vec3::ONE.normalize()) > 0.9, "{n}");
    vec![row(
        "start inside / on the surface / at a box corner",
        "a start inside marches through the solid; d = 0 divides",
        "first distance <= -ε is inside; d < ε at t = 0 is a hit",
        "inside or hit at t = 0 in 1 step; corner normal unit, · diagonal > 0.9",
        format!(
            "{}; corner normal · diagonal {:.4}",
            out.join("; "),
            n.dot(Vec3::ONE.normalize())
        ),
    )]
}

#[test]
fn rays_starting_inside_on_the_surface_and_at_a_corner() {
    start_positions();
}

// ---------------------------------------------------------------------------------------
// Large distances in f32.

fn large_distances() -> Vec<Row> {
    let mut rows = Vec::new();
    for dist in [1e4_f32, 1e5, 1e6] {
        let r_s = 0.01 * dist;
        let centre = Vec3::new(0.0, 0.0, dist);
        let sphere = move |p: Vec3| sd_sphere(p - centre, r_s);
        // Off-axis by half a radius: n·d = cos 30°.
        let r0 = ray(Vec3::new(0.5 * r_s, 0.0, 0.0), Vec3::Z);
        let t_a = f64::from(dist) - f64::from(r_s) * 0.75_f64.sqrt();
        // Absolute epsilon: below the f32 spacing of t (0.06 at 1e6): must still terminate.
        let abs = MarchSettings {
            max_steps: 100_000,
            max_distance: 2.0 * dist,
            ..MarchSettings::default()
        };
        let a = march(&sphere, &r0, &abs);
        let what = format!("far {dist:e} absolute");
        assert_finite(&what, &a, abs.max_steps);
        assert!(
            matches!(a.outcome, Outcome::Hit | Outcome::StepLimit),
            "{what}: {a:?}"
        );
        assert!(a.steps <= 100, "{what}: no stall detection? {a:?}");
        let err_a = ((f64::from(a.t) - t_a) / t_a).abs();
        assert!(err_a <= 1e-3, "{what}: rel error {err_a}");
        // Relative epsilon 1e-4: a hit, depth within 1e-3.
        let rel = MarchSettings {
            relative_epsilon: 1e-4,
            ..abs
        };
        let b = march(&sphere, &r0, &rel);
        let what = format!("far {dist:e} relative");
        assert_finite(&what, &b, rel.max_steps);
        assert_eq!(b.outcome, Outcome::Hit, "{what}: {b:?}");
        assert!(b.steps <= 30, "{what}: {b:?}");
        let err_b = ((f64::from(b.t) - t_a) / t_a).abs();
        assert!(err_b <= 1e-3, "{what}: rel error {err_b}");
        rows.push(row(
            format!("far sphere at t ≈ {dist:.0e}, r = 0.01·t"),
            "the absolute ε is meaningless at the f32 spacing of t; the depth drifts",
            "relative ε = 1e-4: the threshold grows with t",
            "absolute ε: terminates in <= 100 steps, depth rel. error <= 1e-3; relative ε: hit in <= 30 steps, rel. error <= 1e-3",
            format!(
                "absolute: {} in {} steps, rel. error {err_a:.2e}; relative: {} in {} steps, rel. error {err_b:.2e}",
                a.outcome, a.steps, b.outcome, b.steps
            ),
        ));
        // A unit sphere at the origin seen from t ≈ dist: the distances near the sphere are
        // resolved finely, but t is not, so steps of d > ε stop moving t (t + d·sf == t).
        let unit = |p: Vec3| sd_sphere(p, 1.0);
        let r0 = ray(Vec3::new(0.5, 0.0, -dist), Vec3::Z);
        let t_a = f64::from(dist) - 0.75_f64.sqrt();
        let half_ulp = f64::from(dist).log2().floor().exp2() * f64::from(f32::EPSILON) / 2.0;
        let a = march(&unit, &r0, &abs);
        let what = format!("unit sphere from {dist:e}, absolute");
        assert_finite(&what, &a, abs.max_steps);
        assert!(a.steps <= 100, "{what}: no stall detection? {a:?}");
        let stall_expected = half_ulp > f64::from(abs.step_factor * abs.epsilon);
        if stall_expected {
            // The loop detects it: step_limit long before the budget, not a spin.
            assert_eq!(a.outcome, Outcome::StepLimit, "{what}: {a:?}");
            assert!(a.distance >= abs.epsilon, "{what}: {a:?}");
        } else {
            assert_eq!(a.outcome, Outcome::Hit, "{what}: {a:?}");
        }
        let err_a = ((f64::from(a.t) - t_a) / t_a).abs();
        assert!(err_a <= 1e-3, "{what}: rel error {err_a}");
        let b = march(&unit, &r0, &rel);
        let what = format!("unit sphere from {dist:e}, relative");
        assert_finite(&what, &b, rel.max_steps);
        assert_eq!(b.outcome, Outcome::Hit, "{what}: {b:?}");
        let err_b = ((f64::from(b.t) - t_a) / t_a).abs();
        assert!(err_b <= 1e-3, "{what}: rel error {err_b}");
        rows.push(row(
            format!("unit sphere seen from t ≈ {dist:.0e}"),
            "ε below the f32 spacing of t: t + d == t, the loop spins to max_steps",
            "t + d·sf == t ends the march as step_limit (stall detection); relative ε = 1e-4",
            format!(
                "absolute ε: {} in <= 100 of 100000 steps{}, depth rel. error <= 1e-3; relative ε: hit, rel. error <= 1e-3",
                if stall_expected { "step_limit (stalled)" } else { "hit" },
                if stall_expected { ", last d >= ε" } else { "" }
            ),
            format!(
                "absolute: {} in {} steps, last d {:.2e}, rel. error {err_a:.2e}; relative: {} in {} steps, rel. error {err_b:.2e}",
                a.outcome, a.steps, a.distance, b.outcome, b.steps
            ),
        ));
    }
    rows
}

#[test]
fn large_distances_terminate_and_relative_epsilon_is_accurate() {
    large_distances();
}

// ---------------------------------------------------------------------------------------
// Tiny and huge scales.

fn scales() -> Vec<Row> {
    let mut rows = Vec::new();
    let mut steps_at_1 = None;
    for r_s in [1.0_f32, 1e-4, 1e4] {
        let sphere = move |p: Vec3| sd_sphere(p, r_s);
        let r0 = ray(Vec3::new(0.5 * r_s, 0.0, -5.0 * r_s), Vec3::Z);
        let t_a = f64::from(r_s) * (5.0 - 0.75_f64.sqrt());
        // ε scaled with the object: the march is then scale invariant.
        let s = MarchSettings {
            epsilon: EPS * r_s,
            max_distance: 100.0 * r_s,
            ..MarchSettings::default()
        };
        let r = march(&sphere, &r0, &s);
        let what = format!("scale {r_s:e}");
        assert_finite(&what, &r, s.max_steps);
        assert_eq!(r.outcome, Outcome::Hit, "{what}: {r:?}");
        let steps_1 = *steps_at_1.get_or_insert(r.steps);
        assert!(r.steps.abs_diff(steps_1) <= 1, "{what}: {r:?} vs {steps_1}");
        // Hit within ε/(n·d) in front of the surface.
        let err = (t_a - f64::from(r.t)) / f64::from(r_s);
        let tol = f64::from(EPS) / 0.75_f64.sqrt();
        assert!(
            (-1e-5..=tol).contains(&err),
            "{what}: depth error {err} (in radii)"
        );
        let mut measured = format!(
            "scaled ε: hit in {} steps, depth error {err:.2e} radii",
            r.steps
        );
        if r_s != 1.0 {
            // The talk's absolute ε = 1e-3, unscaled.
            let u = march(
                &sphere,
                &r0,
                &MarchSettings {
                    max_distance: 100.0 * r_s,
                    max_steps: 10_000,
                    ..MarchSettings::default()
                },
            );
            assert_finite(&what, &u, 10_000);
            let uerr = (t_a - f64::from(u.t)) / f64::from(r_s);
            measured.push_str(&format!(
                "; absolute ε = 1e-3: {} in {} steps at t = {:.3e}, depth error {uerr:.2e} radii",
                u.outcome, u.steps, u.t
            ));
            if r_s < 1.0 {
                // ε larger than the object: stops before it moved (the reason to scale ε).
                assert_eq!((u.outcome, u.steps), (Outcome::Hit, 1));
            } else {
                assert!(matches!(u.outcome, Outcome::Hit | Outcome::StepLimit));
                assert!(u.steps <= 100 && uerr.abs() <= 1e-3, "{u:?}");
            }
        }
        rows.push(row(
            format!("sphere of radius {r_s:e}"),
            "ε larger than the object (tiny) or below the f32 spacing (huge)",
            "ε = 1e-3·r makes the march scale invariant (the caller scales ε; the march does not)",
            "hit, same step count as r = 1 (±1), depth error in [0, ε/(n·d)] = [0, 1.15e-3] radii",
            measured,
        ));
    }
    rows
}

#[test]
fn tiny_and_huge_scales() {
    scales();
}

// ---------------------------------------------------------------------------------------
// Degenerate SDFs.

fn degenerate() -> Vec<Row> {
    let s = MarchSettings::default();
    let mut rows = Vec::new();
    // A point: zero-radius sphere and zero-size box are both |p|.
    let point = |p: Vec3| sd_sphere(p, 0.0);
    let zbox = |p: Vec3| sd_box(p, Vec3::ZERO);
    let mut m = Vec::new();
    for (name, f) in [
        ("sd_sphere(p, 0)", &point as Field<'_>),
        ("sd_box(p, 0)", &zbox),
    ] {
        let r0 = ray(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
        let r = march(&f, &r0, &s);
        assert_finite(name, &r, s.max_steps);
        assert_eq!(r.outcome, Outcome::Hit, "{name}: {r:?}");
        assert!((5.0 - r.t) < EPS && r.t <= 5.0, "{name}: {r:?}");
        let n = normal(
            &f,
            r0.at(r.t),
            NormalMethod::Central,
            DEFAULT_NORMAL_STEP,
            -r0.dir,
        );
        assert!(is_unit(n), "{name}: {n}");
        let n0 = normal(
            &f,
            Vec3::ZERO,
            NormalMethod::Central,
            DEFAULT_NORMAL_STEP,
            -r0.dir,
        );
        assert!(is_unit(n0), "{name} at the point itself: {n0}");
        let past = march(&f, &ray(Vec3::new(0.0, 0.5, -5.0), Vec3::Z), &s);
        assert_eq!(past.outcome, Outcome::Miss, "{name}: {past:?}");
        m.push(format!(
            "{name}: hit in {} steps, error {:.2e}; passing at 0.5: {} in {}",
            r.steps,
            5.0 - r.t,
            past.outcome,
            past.steps
        ));
    }
    rows.push(row(
        "zero radius sphere, zero-size box (a point)",
        "a NaN from 0/0, a normal of a point",
        "the formulas are total; normal falls back where the gradient vanishes",
        "head-on: hit within ε of the point; passing at 0.5: miss; normals unit",
        m.join("; "),
    ));
    // A flat box: a zero-thickness square.
    let flat = |p: Vec3| sd_box(p, Vec3::new(1.0, 0.0, 1.0));
    let r0 = ray(Vec3::new(0.2, 3.0, 0.1), -Vec3::Y);
    let r = march(&flat, &r0, &s);
    assert_finite("flat box", &r, s.max_steps);
    assert_eq!(r.outcome, Outcome::Hit);
    let y = r0.at(r.t).y;
    assert!((0.0..EPS).contains(&y), "flat box: {y}");
    let n = normal(
        &flat,
        r0.at(r.t),
        NormalMethod::Central,
        DEFAULT_NORMAL_STEP,
        -r0.dir,
    );
    assert!(is_unit(n) && n.y > 0.999, "flat box normal {n}");
    rows.push(row(
        "box of zero height (a square sheet)",
        "zero extent gives a NaN or an unhittable shape",
        "sd_box is total for b = 0",
        "hit from above with 0 <= y < ε, normal +y",
        format!(
            "hit in {} steps, y = {y:.2e}, normal.y = {:.6}",
            r.steps, n.y
        ),
    ));
    // The sheet |y|: its gradient vanishes on the mid-plane.
    let sheet = |p: Vec3| p.y.abs();
    let r0 = ray(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.3, -1.0, 0.0));
    let r = march(&sheet, &r0, &s);
    assert_finite("sheet", &r, s.max_steps);
    assert_eq!(r.outcome, Outcome::Hit);
    let y = r0.at(r.t).y;
    assert!((0.0..EPS).contains(&y), "sheet: {y}");
    let mut normals = Vec::new();
    for m in [
        NormalMethod::Forward,
        NormalMethod::Central,
        NormalMethod::Tetrahedron,
    ] {
        let at_hit = normal(&sheet, r0.at(r.t), m, DEFAULT_NORMAL_STEP, -r0.dir);
        let mid = normal(
            &sheet,
            Vec3::new(0.3, 0.0, 0.0),
            m,
            DEFAULT_NORMAL_STEP,
            -r0.dir,
        );
        assert!(is_unit(at_hit) && at_hit.y > 0.0, "{m:?} at hit: {at_hit}");
        assert!(is_unit(mid), "{m:?} on the mid-plane: {mid}");
        if m == NormalMethod::Central {
            assert_eq!(mid, -r0.dir, "central difference vanishes: fallback");
        }
        normals.push(format!(
            "{m:?} mid-plane ({:.3}, {:.3}, {:.3})",
            mid.x, mid.y, mid.z
        ));
    }
    rows.push(row(
        "zero-thickness sheet |y|",
        "the gradient vanishes on the sheet: normal = 0/0 = NaN",
        "normal() returns the fallback (-ray dir) when |grad|² <= 1e-12",
        "hit with 0 <= y < ε; normals finite and unit, central = fallback on the mid-plane",
        format!(
            "hit in {} steps, y = {y:.2e}; {}",
            r.steps,
            normals.join(", ")
        ),
    ));
    // Smooth minimum with k = 0 (and k < 0, NaN): exactly the sharp union.
    let a_c = Vec3::new(-0.6, 0.0, 0.0);
    let b_c = Vec3::new(0.6, 0.0, 0.0);
    let sharp = move |p: Vec3| op_union(sd_sphere(p - a_c, 0.7), sd_sphere(p - b_c, 0.7));
    let rays: Vec<Ray> = (0..9)
        .map(|i| {
            ray(
                Vec3::new(-0.8 + 0.2 * i as f32, 0.9, -4.0),
                Vec3::new(0.0, -0.2, 1.0),
            )
        })
        .collect();
    let mut identical = 0;
    for kind in SmoothKind::ALL {
        for k in [0.0_f32, -1.0, f32::NAN] {
            let smooth = move |p: Vec3| {
                op_smooth_union_with(kind, sd_sphere(p - a_c, 0.7), sd_sphere(p - b_c, 0.7), k)
            };
            for r0 in &rays {
                let a = march(&sharp, r0, &s);
                let b = march(&smooth, r0, &s);
                assert_finite("smooth k=0", &b, s.max_steps);
                assert_eq!(a, b, "{kind:?} k = {k}: differs from the sharp union");
                identical += 1;
            }
        }
    }
    rows.push(row(
        "smooth union with k = 0 (also k < 0, NaN)",
        "h = (k - |a-b|)/k divides by zero",
        "k <= 0, NaN or infinite returns min(a, b)",
        "every smooth kind: march identical to the sharp union (t, steps, outcome)",
        format!("{identical} of {identical} marches identical (6 kinds × 3 k × 9 rays)"),
    ));
    rows
}

#[test]
fn degenerate_sdfs() {
    degenerate();
}

// ---------------------------------------------------------------------------------------
// Normals on creases and corners.

fn creases() -> Vec<Row> {
    let bx = |p: Vec3| sd_box(p, Vec3::ONE);
    // Cube minus a sphere of radius 1.3: the sphere cuts each face in a circle of radius
    // sqrt(0.69).
    let minus = |p: Vec3| op_subtract(sd_box(p, Vec3::ONE), sd_sphere(p, 1.3));
    let c1 = Vec3::new(1.0, 0.69_f32.sqrt(), 0.0);
    // Sphere of radius 1.2 cut by the cube: circles of radius sqrt(0.44) on the faces.
    let and = |p: Vec3| op_intersect(sd_box(p, Vec3::ONE), sd_sphere(p, 1.2));
    let c2 = Vec3::new(1.0, 0.44_f32.sqrt(), 0.0);
    let cases: [(&str, Field<'_>, Vec3, Vec3, Vec3); 4] = [
        ("box corner", &bx, Vec3::ONE, Vec3::X, Vec3::Y + Vec3::Z),
        ("box edge", &bx, Vec3::new(1.0, 1.0, 0.3), Vec3::X, Vec3::Y),
        // Face +x and the inside of the removed sphere (normal toward its centre).
        ("box − sphere crease", &minus, c1, Vec3::X, -c1.normalize()),
        // Face +x and the sphere's outward normal.
        ("box ∩ sphere crease", &and, c2, Vec3::X, c2.normalize()),
    ];
    let mut m = Vec::new();
    let mut worst = 0.0_f32;
    for (name, f, p, na, nb) in cases {
        let bisector = (na + nb).normalize();
        let mut min_dot = 1.0_f32;
        for method in [
            NormalMethod::Forward,
            NormalMethod::Central,
            NormalMethod::Tetrahedron,
        ] {
            for h in [1e-4, DEFAULT_NORMAL_STEP, 1e-2] {
                let n = normal(&f, p, method, h, Vec3::Y);
                assert!(is_unit(n), "{name} {method:?} h={h}: {n}");
                worst = worst.max((n.length() - 1.0).abs());
                let dot = n.dot(bisector);
                assert!(dot > 0.0, "{name} {method:?} h={h}: {n} vs {bisector}");
                min_dot = min_dot.min(dot);
            }
        }
        m.push(format!("{name} min n·bisector {min_dot:.3}"));
    }
    vec![row(
        "normals on box corner/edge and boolean creases (subtract, intersect)",
        "the stencil straddles a kink: a NaN, zero or inward normal",
        "finite differences of a total SDF; fallback on a vanishing gradient",
        "3 methods × h in {1e-4, 1e-3, 1e-2}: unit (±1e-5), n·bisector of the two faces > 0",
        format!("{}; max ||n| - 1| {worst:.1e}", m.join("; ")),
    )]
}

#[test]
fn normals_on_creases_and_corners() {
    creases();
}

// ---------------------------------------------------------------------------------------
// Secondary rays: shadows and reflections from hit points.

fn secondary() -> Vec<Row> {
    let mut rows = Vec::new();
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let plane = |p: Vec3| sd_plane(p, 0.0);
    let bx = |p: Vec3| sd_box(p, Vec3::ONE);
    let s = settings(2000, 100.0);
    let k = 16.0;
    // Primary hits: the sphere from the front, off-axis; the plane from above.
    let hits: [(&str, Field<'_>, Ray); 3] = [
        ("sphere", &sphere, ray(Vec3::new(0.3, 0.4, -4.0), Vec3::Z)),
        (
            "plane",
            &plane,
            ray(Vec3::new(0.0, 2.0, -2.0), Vec3::new(0.0, -1.0, 1.0)),
        ),
        // The top face of a box, 0.1 from its edge: the grazing light passes over the edge.
        ("box", &bx, ray(Vec3::new(0.9, 3.0, 0.2), -Vec3::Y)),
    ];
    for (name, f, r0) in hits {
        let r = march(&f, &r0, &s);
        assert_eq!(r.outcome, Outcome::Hit, "{name}: {r:?}");
        let p = r0.at(r.t);
        let n = normal(&f, p, NormalMethod::Central, DEFAULT_NORMAL_STEP, -r0.dir);
        let o = shadow_origin(p, n, s.epsilon);
        assert!(o.is_finite());
        // A tangent vector of the surface at p, to build grazing light directions.
        let tangent = n.cross(Vec3::Z).try_normalize().unwrap_or(Vec3::X);
        let mut m = Vec::new();
        for deg in [90.0_f32, 10.0, 1.0] {
            let a = deg.to_radians();
            let l = (n * a.sin() + tangent * a.cos()).normalize();
            let hard = hard_shadow(&f, o, l, f32::INFINITY, &s);
            assert_eq!(
                hard.visibility, 1.0,
                "{name} {deg}°: self-shadowed {hard:?}"
            );
            assert!(
                matches!(hard.outcome, Outcome::Miss | Outcome::StepLimit),
                "{name} {deg}°: {hard:?}"
            );
            let soft = soft_shadow_improved(&f, o, l, 100.0, k, 256);
            assert!(
                soft.visibility.is_finite() && soft.outcome != Outcome::Hit,
                "{soft:?}"
            );
            // A lit open surface: full light when k·sin θ·√3/2 >= 1 (shadows.rs); below, the
            // open floor's penumbra estimate smoothstep(k·sin θ·√3/2), never a self-hit (0).
            let open = (k * a.sin() * 0.75_f32.sqrt()).min(1.0);
            let open = open * open * (3.0 - 2.0 * open);
            if open >= 1.0 {
                assert_eq!(soft.visibility, 1.0, "{name} {deg}°: {soft:?}");
            } else {
                assert!(
                    soft.visibility > 0.0 && soft.visibility >= open - 0.01,
                    "{name} {deg}°: {soft:?} darker than the open floor {open}"
                );
            }
            m.push(format!(
                "{deg}°: hard {} {} st, soft {:.3}",
                hard.outcome, hard.steps, soft.visibility
            ));
        }
        // Reflection from the same offset origin.
        let rd = r0.dir.reflect(n);
        let refl = march(&f, &ray(o, rd), &s);
        assert_finite(name, &refl, s.max_steps);
        assert_eq!(refl.outcome, Outcome::Miss, "{name} reflection: {refl:?}");
        m.push(format!(
            "reflection {} in {} steps",
            refl.outcome, refl.steps
        ));
        rows.push(row(
            format!("shadow and reflection rays from a {name} hit"),
            "the secondary ray starts within ε and hits its own surface (acne)",
            "shadow_origin pushes 2ε along the normal; convex surface: d grows along the ray",
            "light at 90°, 10°, 1° above the tangent plane: hard visibility 1 (miss or step_limit); improved soft (k = 16) 1 when k·sin θ·√3/2 >= 1, else > 0 and >= smoothstep(k·sin θ·√3/2) − 0.01 (0.147 at 1°); reflection: miss",
            m.join("; "),
        ));
    }
    // Grazing reflection: a ray 1° above the plane reflects 1° upward.
    let a = 1.0_f32.to_radians();
    let r0 = ray(Vec3::new(0.0, 0.5, 0.0), Vec3::new(a.cos(), -a.sin(), 0.0));
    let r = march(&plane, &r0, &s);
    assert_eq!(r.outcome, Outcome::Hit);
    let p = r0.at(r.t);
    let n = normal(
        &plane,
        p,
        NormalMethod::Central,
        DEFAULT_NORMAL_STEP,
        -r0.dir,
    );
    let refl = march(
        &plane,
        &ray(shadow_origin(p, n, s.epsilon), r0.dir.reflect(n)),
        &s,
    );
    assert_finite("grazing reflection", &refl, s.max_steps);
    assert!(
        matches!(refl.outcome, Outcome::Miss | Outcome::StepLimit),
        "grazing reflection self-hit: {refl:?}"
    );
    rows.push(row(
        "reflection of a ray 1° above a plane",
        "the reflected ray grazes its own plane and stops on it",
        "2ε offset; d = 2ε + t·sin θ only grows",
        "no hit (miss, or step_limit while creeping away)",
        format!(
            "primary hit in {} steps; reflection {} in {} steps, t = {:.1}",
            r.steps, refl.outcome, refl.steps, refl.t
        ),
    ));
    rows
}

#[test]
fn secondary_rays_do_not_hit_their_own_surface() {
    secondary();
}

// ---------------------------------------------------------------------------------------
// Terrain: thin ridges.

/// A tent-shaped ridge along z: `h = height · max(0, 1 − |x − x0| / half_width)`, slope
/// `height / half_width`.
struct Ridge {
    x0: f32,
    half_width: f32,
    height: f32,
}

impl HeightField for Ridge {
    fn height(&self, x: f32, _z: f32) -> f32 {
        self.height * (1.0 - (x - self.x0).abs() / self.half_width).max(0.0)
    }

    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        let h = self.height(x, z);
        let g = if h > 0.0 {
            -(x - self.x0).signum() * self.height / self.half_width
        } else {
            0.0
        };
        (h, Vec2::new(g, 0.0))
    }

    fn lipschitz(&self) -> f32 {
        self.height / self.half_width
    }

    fn max_height(&self) -> f32 {
        self.height
    }

    fn min_height(&self) -> f32 {
        0.0
    }
}

/// The first crossing of `ray` with `field` found with fixed steps of `dt`, then bisected.
fn fine_reference<H: HeightField>(field: &H, ray: &Ray, dt: f32, max_t: f32) -> Option<f32> {
    let gap = |t: f32| {
        let p = ray.at(t);
        p.y - field.height(p.x, p.z)
    };
    let n = (max_t / dt) as u32;
    let mut prev = 0.0;
    for i in 1..=n {
        let t = i as f32 * dt;
        if gap(t) < 0.0 {
            let (mut lo, mut hi) = (prev, t);
            for _ in 0..40 {
                let mid = 0.5 * (lo + hi);
                if gap(mid) >= 0.0 {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            return Some(lo);
        }
        prev = t;
    }
    None
}

fn terrain() -> Vec<Row> {
    let mut rows = Vec::new();
    let s = MarchSettings {
        epsilon: 1e-4,
        relative_epsilon: 0.0,
        max_steps: 60_000,
        max_distance: 12.0,
        step_factor: 1.0,
        relaxation: 1.0,
    };
    for half_width in [0.02_f32, 0.002] {
        let ridge = Ridge {
            x0: 5.0,
            half_width,
            height: 1.0,
        };
        let mut m = Vec::new();
        let mut talk_through = 0;
        for frac in [0.1_f32, 0.5, 0.9] {
            // Horizontal ray at height `frac`: hits the slope at x = x0 − w (1 − frac).
            let r0 = ray(Vec3::new(0.0, frac, 0.0), Vec3::X);
            let t_a = ridge.x0 - half_width * (1.0 - frac);
            let t_ref = fine_reference(&ridge, &r0, half_width / 50.0, 12.0).expect("ridge");
            assert!((t_ref - t_a).abs() < 1e-5, "reference {t_ref} vs {t_a}");
            let r = march_terrain(&ridge, &r0, &s, TerrainMarch::Bounded);
            let what = format!("ridge w = {half_width} at {frac}");
            assert_finite(&what, &r, s.max_steps);
            assert_eq!(r.outcome, Outcome::Hit, "{what}: overshot? {r:?}");
            let err = t_ref - r.t;
            // In front of the slope, within ε/L (the gap along a slope of L) + rounding.
            assert!(
                (-2e-6..=s.epsilon).contains(&err),
                "{what}: t {} vs {t_ref}",
                r.t
            );
            // Steps: the Lipschitz step is gap / sqrt(1 + L²) ≈ frac / L.
            let bound = t_a * (1.0 + ridge.lipschitz() * ridge.lipschitz()).sqrt() / frac + 100.0;
            assert!(
                (r.steps as f32) <= bound,
                "{what}: {} steps > {bound}",
                r.steps
            );
            let talk = march_terrain(&ridge, &r0, &s, TerrainMarch::TALK);
            if talk.outcome != Outcome::Hit || (talk.t - t_ref).abs() > 1e-2 {
                talk_through += 1;
            }
            m.push(format!("y {frac}: {} steps, error {err:.1e}", r.steps));
        }
        rows.push(row(
            format!("terrain ridge, slope {:.0}", ridge.lipschitz()),
            "a step of y − h jumps through a ridge thinner than the step",
            "bounded step (y − h)/sqrt(1 + L²) never leaves the cone above the surface",
            "ε = 1e-4, step factor 1: hit at the fine reference's t (step w/50 + bisection), 0 <= t_ref − t <= ε; steps <= t·sqrt(1+L²)/y + 100",
            format!(
                "{}; talk's 1.1·(y − h) step missed or overshot {talk_through} of 3",
                m.join(", ")
            ),
        ));
    }
    // The chapter's fbm terrain, a few rays of its camera, against a fine reference.
    let scene = TerrainScene::scene(2.0, TerrainScene::with_octaves(7));
    let field = TerrainScene::fbm(7);
    let cam = scene.camera;
    let s = MarchSettings {
        epsilon: 1e-5,
        relative_epsilon: 1e-6,
        max_steps: 5000,
        max_distance: 90.0,
        step_factor: 1.0,
        relaxation: 1.0,
    };
    let mut m = Vec::new();
    let mut worst = 0.0_f32;
    for (x, y) in [(80, 60), (20, 70), (140, 80), (80, 85)] {
        let r0 = cam.ray_for_pixel(x, y, 160, 90);
        let t_ref = fine_reference(&field, &r0, 2e-3, 90.0).expect("the terrain is below");
        let r = march_terrain(&field, &r0, &s, TerrainMarch::Bounded);
        assert_finite("fbm", &r, s.max_steps);
        assert_eq!(r.outcome, Outcome::Hit, "fbm pixel ({x},{y}): {r:?}");
        let e = (r.t - t_ref).abs() / t_ref;
        assert!(e <= 1e-3, "fbm pixel ({x},{y}): t {} vs {t_ref}", r.t);
        worst = worst.max(e);
        m.push(format!("({x},{y}) {} steps", r.steps));
    }
    rows.push(row(
        "chapter 7 fbm terrain, 4 camera rays",
        "a ridge between two bound steps is skipped",
        "octave-prefix Lipschitz bound (FbmTerrain::distance_bound)",
        "ε = 1e-5, relative ε = 1e-6, step factor 1: hit, depth rel. error <= 1e-3 against steps of 2e-3 + bisection",
        format!("{}; max rel. error {worst:.1e}", m.join(", ")),
    ));
    rows
}

#[test]
fn terrain_ridges_are_not_overshot() {
    terrain();
}

// ---------------------------------------------------------------------------------------
// Height fog with a horizontal ray.

fn fog() -> Vec<Row> {
    let (density, falloff) = (0.1_f32, 0.5_f32);
    let ro = Vec3::new(0.0, 1.0, 0.0);
    let colour = Vec3::new(0.2, 0.5, 0.1);
    let fog_colour = Vec3::splat(0.8);
    let mut m = Vec::new();
    let mut worst = 0.0_f64;
    for (name, rd) in [
        ("rd.y = 0", Vec3::X),
        ("rd.y = 1e-30", Vec3::new(1.0, 1e-30, 0.0)),
        ("rd.y = -1e-30", Vec3::new(1.0, -1e-30, 0.0)),
        ("rd.y = -0", Vec3::new(1.0, -0.0, 0.0)),
    ] {
        for t in [50.0_f32, 1e30] {
            let depth = height_fog_depth(ro, rd, t, density, falloff);
            let c = height_fog(colour, fog_colour, ro, rd, t, density, falloff);
            assert!(c.is_finite(), "{name} t = {t}: {c}");
            assert!(!depth.is_nan(), "{name} t = {t}: depth NaN");
            // Analytic: density · exp(−ro.y · falloff) · t · (1 − e^−x)/x, x = t · rd.y · falloff
            // (the limit 1 of the quotient at x = 0: a horizontal ray).
            let x = f64::from(t) * f64::from(rd.y) * f64::from(falloff);
            let q = if x == 0.0 { 1.0 } else { -(-x).exp_m1() / x };
            let expect = f64::from(density) * (-f64::from(ro.y * falloff)).exp() * f64::from(t) * q;
            let rel = ((f64::from(depth) - expect) / expect).abs();
            assert!(rel <= 1e-5, "{name} t = {t}: depth {depth} vs {expect}");
            worst = worst.max(rel);
            if t > 1e3 {
                assert!((c - fog_colour).abs().max_element() < 1e-6, "{name}: {c}");
            }
        }
        m.push(name.to_string());
    }
    vec![row(
        "height fog, horizontal ray",
        "(1 − exp(−t·rd.y·falloff)) / rd.y is 0/0 at rd.y = 0",
        "t·(1 − e^−x)/x with its series near x = 0: no division by rd.y",
        "depth = density·exp(−ro.y·falloff)·t·(1 − e^−x)/x (x = t·rd.y·falloff, quotient 1 at x = 0) within 1e-5 rel.; colour finite; t = 1e30 gives the fog colour",
        format!(
            "{} at t = 50 and 1e30: finite, max rel. depth error {worst:.1e}",
            m.join(", ")
        ),
    )]
}

#[test]
fn height_fog_is_finite_for_horizontal_rays() {
    fog();
}

// ---------------------------------------------------------------------------------------
// Non-finite inputs are rejected at the boundary.

fn non_finite_inputs() -> Vec<Row> {
    let mut m = Vec::new();
    let bad = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY];
    let mut camera_errs = 0;
    for v in bad {
        let cases = [
            Camera::look_at(Vec3::new(v, 0.0, 0.0), Vec3::Z, Vec3::Y, 1.0),
            Camera::look_at(Vec3::ZERO, Vec3::new(0.0, v, 1.0), Vec3::Y, 1.0),
            Camera::look_at(Vec3::ZERO, Vec3::Z, Vec3::new(0.0, v, 0.0), 1.0),
            Camera::look_at(Vec3::ZERO, Vec3::Z, Vec3::Y, v),
        ];
        for c in cases {
            assert!(c.is_err(), "camera accepted {v}: {c:?}");
            camera_errs += 1;
        }
        assert_eq!(
            Camera::look_at(Vec3::splat(v), Vec3::Z, Vec3::Y, 1.0),
            Err(CameraError::NotFinite)
        );
    }
    m.push(format!(
        "Camera::look_at: {camera_errs} of {camera_errs} Err"
    ));
    let mut ray_none = 0;
    for v in bad {
        for (o, d) in [
            (Vec3::new(v, 0.0, 0.0), Vec3::Z),
            (Vec3::ZERO, Vec3::new(0.0, 0.0, v)),
            (Vec3::ZERO, Vec3::ZERO),
        ] {
            assert!(Ray::new(o, d).is_none(), "Ray::new({o}, {d})");
            ray_none += 1;
        }
    }
    m.push(format!("Ray::new: {ray_none} of {ray_none} None"));
    // Scene::validate on a NaN light position and direction.
    let mut scene = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard);
    scene.validate().expect("the chapter scene is valid");
    let mut scene_errs = Vec::new();
    for v in bad {
        scene.lights[0] = Light::point(Vec3::new(v, 6.0, 0.0), Vec3::ONE, 1.0, 8.0, Shadows::Hard);
        let e = scene.validate().expect_err("NaN light position");
        assert!(e.contains("position"), "{e}");
        scene_errs.push(e);
        scene.lights[0] = Light {
            kind: LightKind::Directional {
                direction: Vec3::new(0.0, v, 0.0),
            },
            ..scene.lights[0]
        };
        let e = scene.validate().expect_err("NaN light direction");
        assert!(e.contains("direction"), "{e}");
    }
    m.push(format!("Scene::validate: Err \"{}\"", scene_errs[0]));
    // The constructor keeps a direction it cannot normalise, so validation rejects it.
    for v in [Vec3::NAN, Vec3::ZERO, Vec3::new(f32::INFINITY, 1.0, 0.0)] {
        scene.lights[0] = Light::directional(v, Vec3::ONE, 1.0, Shadows::Hard);
        let e = scene
            .validate()
            .expect_err("a directional light toward NaN, zero or inf");
        assert!(e.contains("direction"), "{e}");
    }
    m.push("Light::directional(NaN | 0 | inf) → validate Err".to_string());
    // A shadow ray toward a NaN light direction: invalid, lit, never NaN.
    let sphere = |p: Vec3| sd_sphere(p, 1.0);
    let sh = hard_shadow(
        &sphere,
        Vec3::new(0.0, 1.002, 0.0),
        Vec3::NAN,
        5.0,
        &MarchSettings::default(),
    );
    assert_eq!((sh.outcome, sh.visibility), (Outcome::Invalid, 1.0));
    let soft = soft_shadow_improved(
        &sphere,
        Vec3::new(0.0, 1.002, 0.0),
        Vec3::splat(f32::INFINITY),
        f32::NAN,
        8.0,
        64,
    );
    assert!((0.0..=1.0).contains(&soft.visibility));
    m.push(format!(
        "shadow toward NaN: {} visibility {}",
        sh.outcome, sh.visibility
    ));
    // An SDF returning NaN: the march reports invalid with finite fields.
    let nan = |_: Vec3| f32::NAN;
    let r = march(&nan, &ray(Vec3::ZERO, Vec3::Z), &MarchSettings::default());
    assert_eq!(r.outcome, Outcome::Invalid);
    assert_finite("nan sdf", &r, 128);
    m.push(format!("NaN SDF: march {}", r.outcome));
    vec![row(
        "NaN / ±inf camera, light, direction inputs",
        "a NaN enters a ray and every pixel it touches",
        "Camera::look_at → Err(NotFinite), Ray::new → None, Scene::validate → Err naming the field",
        "every non-finite input rejected at its constructor or validate; shadows and marches stay finite",
        m.join("; "),
    )]
}

#[test]
fn non_finite_inputs_are_rejected_at_the_boundary() {
    non_finite_inputs();
}

/// The issue asks for a clear error at the boundary for a NaN light direction. The struct
/// literal is rejected by `Scene::validate`, but the constructor `Light::directional`
/// normalises with `normalize_or(Vec3::Y)`, so a NaN (or zero) direction silently becomes the
/// sun straight overhead, and the scene validates. No NaN reaches a pixel, but the input error
/// is hidden.
#[test]
fn nan_directional_light_from_the_constructor_is_an_error() {
    let mut scene = BasicObjects::scene(ShadingModel::BlinnPhong, Shadows::Hard);
    for toward in [Vec3::NAN, Vec3::splat(f32::INFINITY), Vec3::ZERO] {
        scene.lights[0] = Light::directional(toward, Vec3::ONE, 1.0, Shadows::Hard);
        assert!(
            scene.validate().is_err(),
            "Light::directional({toward}) was accepted as {:?}",
            scene.lights[0].kind
        );
    }
}

// ---------------------------------------------------------------------------------------
// The table in docs/stability.md.

fn all_rows() -> Vec<Row> {
    let mut rows = Vec::new();
    rows.extend(grazing_plane());
    rows.extend(tangent_rays());
    rows.extend(start_positions());
    rows.extend(large_distances());
    rows.extend(scales());
    rows.extend(degenerate());
    rows.extend(creases());
    rows.extend(secondary());
    rows.extend(terrain());
    rows.extend(fog());
    rows.extend(non_finite_inputs());
    rows
}

fn cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

fn render_table(rows: &[Row]) -> String {
    let mut out = String::from(
        "| case | what can go wrong | how the code prevents it | expectation (tolerance) | measured |\n\
         | --- | --- | --- | --- | --- |\n",
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            cell(&r.case),
            cell(r.risk),
            cell(r.guard),
            cell(&r.expect),
            cell(&r.measured)
        ));
    }
    out
}

#[test]
fn doc_table_matches_the_measurements() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/stability.md");
    let table = render_table(&all_rows());
    let doc = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    let (Some(a), Some(b)) = (doc.find(START), doc.find(END)) else {
        panic!("{path} lacks the markers {START} and {END}");
    };
    assert!(a < b, "{path}: {START} must come before {END}");
    let current = &doc[a + START.len()..b];
    let wanted = format!("\n{table}");
    if current == wanted {
        return;
    }
    if std::env::var_os("UPDATE_STABILITY_DOC").is_some_and(|v| v == "1") {
        let new = format!("{}{START}{wanted}{}", &doc[..a], &doc[b..]);
        std::fs::write(path, new).unwrap_or_else(|e| panic!("cannot write {path}: {e}"));
        eprintln!("rewrote the table in {path}");
        return;
    }
    let first = current
        .lines()
        .zip(wanted.lines())
        .position(|(x, y)| x != y)
        .unwrap_or(current.lines().count().min(wanted.lines().count()));
    panic!(
        "the stability table in docs/stability.md differs from the measurements (first at \
         line {first} of the table):\n  doc:      {}\n  measured: {}\nrun \
         `UPDATE_STABILITY_DOC=1 cargo test --release -p sdf-tests --test stability` to \
         rewrite it, and review the diff",
        current.lines().nth(first).unwrap_or("<missing>"),
        wanted.lines().nth(first).unwrap_or("<missing>")
    );
}
