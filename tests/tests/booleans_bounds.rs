//! Subtraction and intersection give **bounds**, not exact distances: measured against a
//! brute-force distance to the densely sampled surface of the CSG result. Run with
//! `--nocapture` to see the figures (ratio `sdf / true`: mean, min) the docs quote.

use glam::Vec3;
use sdf_core::operators::{
    op_intersect, op_smooth_subtract_with, op_subtract, op_union, SmoothKind,
};
use sdf_core::primitives::{sd_box, sd_sphere};
use sdf_core::{march, MarchSettings, Ray};

/// Box of half extent 1 at the origin.
fn cube(p: Vec3) -> f32 {
    sd_box(p, Vec3::ONE)
}

/// The sphere cut out of (or intersected with) the cube: radius 0.9 on the cube's edge
/// x = y = 1, so box minus sphere is a cube with a groove along z.
const CENTRE: Vec3 = Vec3::new(1.0, 1.0, 0.0);
const RADIUS: f32 = 0.9;
fn ball(p: Vec3) -> f32 {
    sd_sphere(p - CENTRE, RADIUS)
}

/// Points on the cube's faces with spacing `h`.
fn cube_surface(h: f32) -> Vec<Vec3> {
    let n = (2.0 / h).round() as i32;
    let mut v = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..=n {
                for j in 0..=n {
                    let (u, w) = (-1.0 + i as f32 * h, -1.0 + j as f32 * h);
                    let p = match axis {
                        0 => Vec3::new(sign, u, w),
                        1 => Vec3::new(u, sign, w),
                        _ => Vec3::new(u, w, sign),
                    };
                    v.push(p);
                }
            }
        }
    }
    v
}

/// About `n` evenly spread points on the sphere (Fibonacci lattice).
fn ball_surface(n: usize) -> Vec<Vec3> {
    let golden = std::f32::consts::PI * (3.0 - 5f32.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).sqrt();
            let a = golden * i as f32;
            CENTRE + RADIUS * Vec3::new(r * a.cos(), y, r * a.sin())
        })
        .collect()
}

/// Sample points of the surface of a CSG result: the cube's surface where `keep_cube` says,
/// the sphere's where `keep_ball` says.
fn surface(keep_cube: impl Fn(Vec3) -> bool, keep_ball: impl Fn(Vec3) -> bool) -> Vec<Vec3> {
    let mut s: Vec<Vec3> = cube_surface(0.01)
        .into_iter()
        .filter(|&p| keep_cube(p))
        .collect();
    s.extend(ball_surface(120_000).into_iter().filter(|&p| keep_ball(p)));
    s
}

/// Deterministic query points in [-2, 2]³.
fn queries(n: usize) -> Vec<Vec3> {
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        (x >> 40) as f32 / (1u64 << 24) as f32 * 4.0 - 2.0
    };
    (0..n).map(|_| Vec3::new(next(), next(), next())).collect()
}

/// (mean ratio, min ratio, largest excess of |sdf| over the true distance) over the query
/// points at least 0.05 from the surface.
fn measure(
    name: &str,
    sdf: impl Fn(Vec3) -> f32,
    surf: &[Vec3],
    outside_only: bool,
) -> (f64, f64, f32) {
    let mut sum = 0.0f64;
    let mut min = f64::INFINITY;
    let mut excess = f32::NEG_INFINITY;
    let mut n = 0;
    for p in queries(QUERIES) {
        if outside_only && sdf(p) <= 0.0 {
            continue;
        }
        let truth = surf
            .iter()
            .map(|s| (p - *s).length_squared())
            .fold(f32::INFINITY, f32::min)
            .sqrt();
        if truth < 0.05 {
            continue;
        }
        let d = sdf(p).abs();
        excess = excess.max(d - truth);
        let r = f64::from(d / truth);
        sum += r;
        min = min.min(r);
        n += 1;
    }
    let mean = sum / f64::from(n);
    eprintln!(
        "{name:<28} ratio sdf/true over {n} points: mean {mean:.3}, min {min:.3}; \
         largest |sdf| - true {excess:+.4}"
    );
    (mean, min, excess)
}

/// Query points per measurement.
const QUERIES: usize = 1500;

/// Sampling spacing 0.01: the brute-force distance is at most ~0.007 above the true one, never
/// below it, so a bound must satisfy |sdf| <= brute force (plus rounding).
const TOL: f32 = 1e-3;

#[test]
fn subtraction_is_a_bound_but_not_exact() {
    let surf = surface(|p| ball(p) >= 0.0, |p| cube(p) <= 0.0);
    let (_, min, excess) = measure(
        "box - sphere (max(a, -b))",
        |p| op_subtract(cube(p), ball(p)),
        &surf,
        false,
    );
    assert!(excess <= TOL, "never more than the true distance: {excess}");
    assert!(
        min < 0.8,
        "somewhere well below the true distance: min ratio {min}"
    );
    // The smooth variants only remove more (they round the groove's edges), so their
    // distance to the sharp result's surface is no longer the truth; they stay above the sharp.
    for kind in SmoothKind::ALL {
        for p in queries(200) {
            let s = op_smooth_subtract_with(kind, cube(p), ball(p), 0.3);
            assert!(s >= op_subtract(cube(p), ball(p)), "{kind:?}");
        }
    }
}

#[test]
fn intersection_is_a_bound_but_not_exact() {
    let surf = surface(|p| ball(p) <= 0.0, |p| cube(p) <= 0.0);
    let (_, min, excess) = measure(
        "box ∩ sphere (max(a, b))",
        |p| op_intersect(cube(p), ball(p)),
        &surf,
        false,
    );
    assert!(excess <= TOL, "never more than the true distance: {excess}");
    assert!(
        min < 0.8,
        "somewhere well below the true distance: min ratio {min}"
    );
}

#[test]
fn union_is_exact_outside() {
    let surf = surface(|p| ball(p) >= 0.0, |p| cube(p) >= 0.0);
    // Only outside points: inside a union `min(a, b)` is a bound too.
    let (mean, min, excess) = measure(
        "box ∪ sphere (min(a, b)), outside",
        |p| op_union(cube(p), ball(p)),
        &surf,
        true,
    );
    assert!(excess <= TOL, "{excess}");
    // The brute force is up to ~0.007 above the truth, hence not quite 1.
    assert!(
        mean > 0.99 && min > 0.85,
        "exact outside: mean {mean}, min {min}"
    );
}

/// Mean march steps of a 128 × 128 grid of parallel rays (along −x, from x = 4, over
/// y in [−1.5, 2.5], z in [−2, 2]: looking into the groove) at `sdf`, over all rays and over the rays that hit.
fn mean_steps(name: &str, sdf: impl Fn(Vec3) -> f32 + Sync) -> (f64, f64) {
    let settings = MarchSettings::default();
    let (mut all, mut hit, mut hits) = (0u64, 0u64, 0u64);
    let n = 128;
    for i in 0..n {
        for j in 0..n {
            let y = -1.5 + 4.0 * (i as f32 + 0.5) / n as f32;
            let z = -2.0 + 4.0 * (j as f32 + 0.5) / n as f32;
            let ray = Ray::new(Vec3::new(4.0, y, z), -Vec3::X).unwrap();
            let r = march(&sdf, &ray, &settings);
            all += u64::from(r.steps);
            if r.is_hit() {
                hit += u64::from(r.steps);
                hits += 1;
            }
        }
    }
    let (a, h) = (all as f64 / f64::from(n * n), hit as f64 / hits as f64);
    eprintln!("{name:<34} steps per ray {a:.2}, per hit {h:.2} ({hits} hits)");
    (a, h)
}

#[test]
fn bounds_cost_march_steps() {
    let union = mean_steps("box ∪ sphere", |p| op_union(cube(p), ball(p)));
    let subtract = mean_steps("box − sphere", |p| op_subtract(cube(p), ball(p)));
    let intersect = mean_steps("box ∩ sphere", |p| op_intersect(cube(p), ball(p)));
    for kind in SmoothKind::ALL {
        mean_steps(&format!("box − sphere, {} k 0.3", kind.name()), |p| {
            op_smooth_subtract_with(kind, cube(p), ball(p), 0.3)
        });
    }
    // Figures to quote; the hit sets differ, so no order between them is asserted. Every
    // variant stays far below the budget.
    for (a, h) in [union, subtract, intersect] {
        assert!(a < 32.0 && h < 32.0, "{a} {h}");
    }
}
