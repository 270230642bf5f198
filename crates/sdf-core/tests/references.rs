//! The test references in `common/` are themselves checked here, against brute force: the
//! distance to a dense point sample of the surface (generated parametrically, independently of
//! any distance formula) and the defining inequality of each solid for the sign.
//!
//! For every query point `p`, with `cover` the sampling's covering radius (every surface point
//! lies within `cover` of some sample):
//! * `|ref(p)| <= brute(p)`: the samples lie on the surface, so the true distance can only be
//!   smaller (slack 1e-9 for f64 rounding);
//! * `brute(p) <= |ref(p)| + cover`: the nearest surface point has a sample within `cover`;
//! * the sign of `ref(p)` matches the inequality that defines the solid.

mod common;

use common::*;
use glam::{DVec2, DVec3, Vec3};
use std::f64::consts::{PI, TAU};

fn check_against_samples(
    name: &str,
    queries: &[DVec3],
    samples: &[DVec3],
    cover: f64,
    reference: impl Fn(DVec3) -> f64,
    inside: impl Fn(DVec3) -> bool,
) {
    let mut n_in = 0;
    for &p in queries {
        let r = reference(p);
        let b = brute_distance(p, samples);
        assert!(
            r.abs() <= b + 1e-9,
            "{name}: reference {r} exceeds the sampled distance {b} at {p}"
        );
        assert!(
            b <= r.abs() + cover,
            "{name}: sampled distance {b} is more than {cover} above the reference {r} at {p}"
        );
        if inside(p) {
            n_in += 1;
            assert!(r < 0.0, "{name}: inside point {p} has reference {r} >= 0");
        } else {
            assert!(r >= 0.0, "{name}: outside point {p} has reference {r} < 0");
        }
    }
    // Both sides must be exercised, or the sign checks prove nothing.
    assert!(
        n_in > 0 && n_in < queries.len(),
        "{name}: {n_in} of {} queries inside",
        queries.len()
    );
}

/// `n` query points around `centre`: half in the box `centre ± bbox` (the solid's bounding
/// box, so a fair share is inside) and half in `centre ± 1.6 bbox` (mostly outside).
fn queries(rng: &mut Rng, centre: DVec3, bbox: DVec3, n: usize) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let half = if i % 2 == 0 { bbox } else { bbox * 1.6 };
            centre + rng.in_box(half.as_vec3()).as_dvec3()
        })
        .collect()
}

#[test]
fn cone_reference_matches_sampled_surface() {
    let mut rng = Rng::new(11);
    for _ in 0..3 {
        let r = rng.range(0.3, 2.0);
        let h = rng.range(0.3, 2.0);
        let (ns, nphi, nr) = (200, 400, 100);
        let mut s = Vec::new();
        for j in 0..nphi {
            let (sin, cos) = (TAU * f64::from(j) / f64::from(nphi)).sin_cos();
            for i in 0..=ns {
                let u = f64::from(i) / f64::from(ns);
                s.push(DVec3::new(r * u * cos, -h * u, r * u * sin));
            }
            for i in 0..=nr {
                let rho = r * f64::from(i) / f64::from(nr);
                s.push(DVec3::new(rho * cos, -h, rho * sin));
            }
        }
        let slant = r.hypot(h);
        let cover = (slant / f64::from(ns)).hypot(TAU * r / f64::from(nphi))
            + (r / f64::from(nr)).hypot(TAU * r / f64::from(nphi));
        let q = queries(
            &mut rng,
            DVec3::new(0.0, -0.5 * h, 0.0),
            DVec3::new(r, 0.5 * h, r),
            40,
        );
        check_against_samples(
            "cone",
            &q,
            &s,
            cover,
            |p| ref_cone(p, r, h),
            |p| {
                let rho = p.x.hypot(p.z);
                p.y < 0.0 && p.y > -h && rho < r * (-p.y) / h
            },
        );
    }
}

#[test]
fn ellipsoid_reference_matches_sampled_surface() {
    let mut rng = Rng::new(12);
    for _ in 0..4 {
        let e = DVec3::new(
            rng.range(0.2, 2.0),
            rng.range(0.2, 2.0),
            rng.range(0.2, 2.0),
        );
        let (nt, np) = (300, 600);
        let mut s = Vec::new();
        for i in 0..=nt {
            let (st, ct) = (PI * f64::from(i) / f64::from(nt)).sin_cos();
            for j in 0..np {
                let (sp, cp) = (TAU * f64::from(j) / f64::from(np)).sin_cos();
                s.push(DVec3::new(e.x * st * cp, e.y * ct, e.z * st * sp));
            }
        }
        let m = e.max_element();
        let cover = (PI * m / f64::from(nt)).hypot(TAU * m / f64::from(np));
        let q = queries(&mut rng, DVec3::ZERO, e, 40);
        check_against_samples(
            "ellipsoid",
            &q,
            &s,
            cover,
            |p| ref_ellipsoid(p, e),
            |p| (p / e).length_squared() < 1.0,
        );
    }
}

#[test]
fn octahedron_reference_matches_sampled_surface() {
    let mut rng = Rng::new(13);
    for _ in 0..3 {
        let size = rng.range(0.3, 2.0);
        let poly = Polytope::octahedron(size);
        let (s, cover) = poly.surface_samples(150);
        let q = queries(&mut rng, DVec3::ZERO, DVec3::splat(size), 40);
        check_against_samples(
            "octahedron",
            &q,
            &s,
            cover,
            |p| poly.distance(p),
            |p| p.x.abs() + p.y.abs() + p.z.abs() < size,
        );
    }
}

#[test]
fn hex_prism_reference_matches_sampled_surface() {
    let mut rng = Rng::new(14);
    for _ in 0..3 {
        let a = rng.range(0.3, 2.0);
        let hz = rng.range(0.3, 2.0);
        let poly = Polytope::hex_prism(a, hz);
        let (s, cover) = poly.surface_samples(100);
        let q = queries(
            &mut rng,
            DVec3::ZERO,
            DVec3::new(2.0 * a / 3f64.sqrt(), a, hz),
            40,
        );
        // Inside: within the three slabs of the hexagon (edge normals at 90°, 30°, -30°) and
        // within the caps.
        let normals = [90.0f64, 30.0, -30.0].map(|deg| {
            let (s, c) = deg.to_radians().sin_cos();
            DVec2::new(c, s)
        });
        check_against_samples(
            "hex prism",
            &q,
            &s,
            cover,
            |p| poly.distance(p),
            |p| p.z.abs() < hz && normals.iter().all(|n| n.dot(p.truncate()).abs() < a),
        );
    }
}

#[test]
fn polytope_distance_agrees_with_box_reference() {
    // The face-by-face polytope distance, applied to a box, must agree with the clamp-based
    // box reference: a cross-check of two independent constructions (f64, so 1e-12).
    let mut rng = Rng::new(15);
    for _ in 0..5 {
        let b = DVec3::new(
            rng.range(0.2, 2.0),
            rng.range(0.2, 2.0),
            rng.range(0.2, 2.0),
        );
        let c = |x: f64, y: f64, z: f64| DVec3::new(x * b.x, y * b.y, z * b.z);
        let faces = vec![
            vec![
                c(1., -1., -1.),
                c(1., 1., -1.),
                c(1., 1., 1.),
                c(1., -1., 1.),
            ],
            vec![
                c(-1., -1., -1.),
                c(-1., 1., -1.),
                c(-1., 1., 1.),
                c(-1., -1., 1.),
            ],
            vec![
                c(-1., 1., -1.),
                c(1., 1., -1.),
                c(1., 1., 1.),
                c(-1., 1., 1.),
            ],
            vec![
                c(-1., -1., -1.),
                c(1., -1., -1.),
                c(1., -1., 1.),
                c(-1., -1., 1.),
            ],
            vec![
                c(-1., -1., 1.),
                c(1., -1., 1.),
                c(1., 1., 1.),
                c(-1., 1., 1.),
            ],
            vec![
                c(-1., -1., -1.),
                c(1., -1., -1.),
                c(1., 1., -1.),
                c(-1., 1., -1.),
            ],
        ];
        let poly = Polytope::new(faces);
        for _ in 0..500 {
            let p = rng.in_box((b * 2.0).as_vec3()).as_dvec3();
            let (a, r) = (poly.distance(p), ref_box(p, b));
            assert!(
                (a - r).abs() < 1e-12,
                "box {b} at {p}: polytope {a}, clamp {r}"
            );
        }
    }
}

#[test]
fn rng_is_deterministic_and_spread() {
    let mut a = Rng::new(3);
    let mut b = Rng::new(3);
    let mut sum = 0.0;
    for _ in 0..10_000 {
        let x = a.unit();
        assert_eq!(x, b.unit());
        assert!((0.0..1.0).contains(&x));
        sum += x;
    }
    // Mean of 10k uniforms: standard deviation 0.29 / 100, so 0.02 is ~7 sigma.
    assert!(
        (sum / 10_000.0 - 0.5).abs() < 0.02,
        "mean {}",
        sum / 10_000.0
    );
    let v: Vec3 = a.unit_vec3();
    assert!((v.length() - 1.0).abs() < 1e-6);
}
