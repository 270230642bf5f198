//! Normals from finite differences against analytic normals, and the fallback where the
//! gradient vanishes.
//!
//! ## Angle tolerances (step `h` = `DEFAULT_NORMAL_STEP` = 1e-3)
//! * Rounding: each of the SDF values entering a difference is off by at most ~1.5 ulp of the
//!   coordinates (half an ulp for `p + h e_i`, one for the evaluation), so a difference is off
//!   by 3 ulp, a gradient component by `3 ulp / h`, the vector by `sqrt(3)` times that:
//!   [`noise`] allows `6 ulp(scale) / h` radians (~2e-3 at `|p| <= 3`).
//! * Truncation on a sphere of radius `r` (Hessian `(I - n n^T) / r`):
//!   forward differences are off by `h/2 * diag(H)`, at most `0.87 h / r`; the tetrahedron
//!   stencil by `h * (H_yz, H_xz, H_xy)`, at most `0.58 h / r` (it is first order, like forward
//!   differences); central differences by `O(h^2 / r^2)`. So forward and tetrahedron get
//!   `h / r`, central `h^2 / r^2`. On box faces and planes the field is linear across the
//!   stencil, so only rounding remains.

mod common;

use common::*;
use glam::{DVec3, Vec3};
use sdf_core::normals::{gradient, DEFAULT_NORMAL_STEP};
use sdf_core::primitives::{sd_box, sd_plane, sd_plane_normal, sd_sphere};
use sdf_core::{normal, NormalMethod};
use std::sync::atomic::{AtomicU32, Ordering};

const METHODS: [NormalMethod; 3] = [
    NormalMethod::Forward,
    NormalMethod::Central,
    NormalMethod::Tetrahedron,
];
const H: f32 = DEFAULT_NORMAL_STEP;

/// Rounding part of the angle budget at coordinates of magnitude `scale` (see module docs).
fn noise(scale: f64) -> f64 {
    6.0 * f64::from(f32::EPSILON) * scale.max(1.0) / f64::from(H)
}

fn angle(a: Vec3, b: DVec3) -> f64 {
    let a = a.as_dvec3();
    a.cross(b).length().atan2(a.dot(b))
}

fn is_unit(n: Vec3) -> bool {
    n.is_finite() && (n.length() - 1.0).abs() < 1e-5
}

#[test]
fn sphere_normals_match_the_radial_direction() {
    let mut rng = Rng::new(401);
    let mut worst = [0.0f64; 3];
    for _ in 0..3000 {
        let c = rng.in_box(Vec3::ONE);
        let r = rng.range_f32(0.3, 2.0);
        let sdf = |p: Vec3| sd_sphere(p - c, r);
        // On the surface, or up to epsilon off it (where a march stops).
        let p = c + rng.unit_vec3() * (r + rng.range_f32(-1e-3, 1e-3));
        let exact = (p.as_dvec3() - c.as_dvec3()).normalize();
        let scale = f64::from(p.abs().max_element());
        let hr = f64::from(H / r);
        for (i, m) in METHODS.into_iter().enumerate() {
            let n = normal(&sdf, p, m, H, Vec3::Y);
            assert!(is_unit(n), "{m:?}: {n}");
            let trunc = match m {
                NormalMethod::Central => hr * hr,
                _ => hr,
            };
            let a = angle(n, exact);
            assert!(
                a <= trunc + noise(scale),
                "{m:?}: {a} rad off at {p} (sphere {c}, {r}); allowed {}",
                trunc + noise(scale)
            );
            worst[i] = worst[i].max(a);
        }
    }
    eprintln!("worst angles forward/central/tetra: {worst:?}");
}

#[test]
fn box_face_normals_are_the_face_normal() {
    let mut rng = Rng::new(402);
    for _ in 0..3000 {
        let c = rng.in_box(Vec3::ONE);
        let b = Vec3::new(
            rng.range_f32(0.3, 1.5),
            rng.range_f32(0.3, 1.5),
            rng.range_f32(0.3, 1.5),
        );
        let sdf = |p: Vec3| sd_box(p - c, b);
        let axis = (rng.next_u64() % 3) as usize;
        let sign = if rng.unit() < 0.5 { -1.0f32 } else { 1.0 };
        // A face point at least 3h from the face's edges (so every stencil point sees only
        // this face), up to epsilon inside or outside.
        let mut q = rng.in_box(b - Vec3::splat(3.0 * H));
        q[axis] = sign * (b[axis] + rng.range_f32(-1e-3, 1e-3));
        let p = c + q;
        let mut exact = DVec3::ZERO;
        exact[axis] = f64::from(sign);
        let scale = f64::from(p.abs().max_element());
        for m in METHODS {
            let n = normal(&sdf, p, m, H, Vec3::Y);
            assert!(is_unit(n), "{m:?}: {n}");
            let a = angle(n, exact);
            assert!(
                a <= noise(scale),
                "{m:?}: {a} rad off the face normal {exact} at {p}"
            );
        }
    }
}

#[test]
fn plane_normals_are_the_plane_normal() {
    let mut rng = Rng::new(403);
    for _ in 0..3000 {
        let nrm = rng.unit_vec3();
        let off = rng.range_f32(-2.0, 2.0);
        let sdf = |p: Vec3| sd_plane_normal(p, nrm, off);
        let lateral = rng.unit_vec3() * rng.range_f32(0.0, 2.0);
        let p = -nrm * off + (lateral - nrm * lateral.dot(nrm));
        let scale = f64::from(p.abs().max_element());
        let h = rng.range_f32(-1.0, 1.0);
        let flat = |q: Vec3| sd_plane(q, h);
        let on_flat = Vec3::new(p.x, h, p.z);
        for m in METHODS {
            let n = normal(&sdf, p, m, H, Vec3::X);
            assert!(is_unit(n));
            assert!(
                angle(n, nrm.as_dvec3()) <= noise(scale),
                "{m:?}: {n} vs {nrm}"
            );
            let n = normal(&flat, on_flat, m, H, Vec3::X);
            assert!(angle(n, DVec3::Y) <= noise(scale), "{m:?}: {n}");
        }
    }
}

#[test]
fn box_edge_and_corner_normals_are_finite_unit_and_outward() {
    let mut rng = Rng::new(404);
    let mut fallbacks = 0;
    for _ in 0..2000 {
        let b = Vec3::new(
            rng.range_f32(0.3, 1.5),
            rng.range_f32(0.3, 1.5),
            rng.range_f32(0.3, 1.5),
        );
        let sdf = |p: Vec3| sd_box(p, b);
        let s = Vec3::new(
            if rng.unit() < 0.5 { -1.0 } else { 1.0 },
            if rng.unit() < 0.5 { -1.0 } else { 1.0 },
            if rng.unit() < 0.5 { -1.0 } else { 1.0 },
        );
        let corner = b * s;
        // An edge point: two coordinates at the box's extent, the third free.
        let free = (rng.next_u64() % 3) as usize;
        let mut edge = corner;
        edge[free] = rng.range_f32(-b[free] * 0.9, b[free] * 0.9);
        let mut edge_dir = s;
        edge_dir[free] = 0.0;
        let fallback = rng.unit_vec3();
        for m in METHODS {
            for (p, outward) in [(corner, s), (edge, edge_dir)] {
                let n = normal(&sdf, p, m, H, fallback);
                assert!(is_unit(n), "{m:?} at {p}: {n}");
                let g = gradient(&sdf, p, m, H);
                if g.length_squared() <= 1e-12 {
                    // Forward differences only look in +x, +y, +z: at an edge or corner on
                    // the negative side every probe stays on the surface (distance 0), the
                    // gradient vanishes and the fallback is used.
                    assert_eq!(n, fallback, "{m:?} at {p}");
                    assert_eq!(m, NormalMethod::Forward, "{m:?} at {p}: vanishing gradient");
                    fallbacks += 1;
                } else {
                    // Outward: positive along the bisector of the faces meeting there.
                    assert!(
                        n.dot(outward.normalize()) > 0.5,
                        "{m:?} at {p}: {n} does not point out along {outward}"
                    );
                }
            }
        }
    }
    eprintln!("{fallbacks} fallbacks at edges/corners");
}

#[test]
fn zero_thickness_sheet_falls_back_where_the_gradient_vanishes() {
    // The sheet |y| has no defined normal at y = 0: central and tetrahedron gradients cancel
    // exactly, so the fallback is returned; forward differences see +y. Off the sheet the
    // normal is +-y.
    let sheet = |p: Vec3| p.y.abs();
    let mut rng = Rng::new(405);
    for _ in 0..2000 {
        let fallback = rng.unit_vec3();
        let p = Vec3::new(rng.range_f32(-3.0, 3.0), 0.0, rng.range_f32(-3.0, 3.0));
        for m in METHODS {
            let g = gradient(&sheet, p, m, H);
            let n = normal(&sheet, p, m, H, fallback);
            assert!(is_unit(n), "{m:?}: {n}");
            if g.length_squared() <= 1e-12 {
                assert_eq!(n, fallback, "{m:?}");
            } else {
                assert_eq!(
                    m,
                    NormalMethod::Forward,
                    "only forward sees a gradient: {g}"
                );
                assert!(angle(n, DVec3::Y) < 1e-3, "{m:?}: {n}");
            }
        }
        assert_eq!(
            normal(&sheet, p, NormalMethod::Central, H, fallback),
            fallback
        );
        assert_eq!(
            normal(&sheet, p, NormalMethod::Tetrahedron, H, fallback),
            fallback
        );
        // Off the sheet by more than the stencil: a clean +-y.
        let y = rng.range_f32(2.0 * H, 1.0) * if rng.unit() < 0.5 { -1.0 } else { 1.0 };
        let q = Vec3::new(p.x, y, p.z);
        for m in METHODS {
            let n = normal(&sheet, q, m, H, fallback);
            assert!(
                angle(n, DVec3::Y * f64::from(y.signum())) <= noise(3.0),
                "{m:?}: {n}"
            );
        }
    }
}

#[test]
fn sphere_centre_is_finite_unit() {
    // At a sphere's centre the distance has a cone-shaped minimum: no normal exists.
    let mut rng = Rng::new(406);
    for _ in 0..500 {
        let c = rng.in_box(Vec3::splat(2.0));
        let r = rng.range_f32(0.1, 2.0);
        let sdf = |p: Vec3| sd_sphere(p - c, r);
        let fallback = rng.unit_vec3();
        for m in METHODS {
            let n = normal(&sdf, c, m, H, fallback);
            assert!(is_unit(n), "{m:?}: {n}");
        }
    }
}

#[test]
fn evaluation_counts_match_the_documentation() {
    let count = AtomicU32::new(0);
    let sdf = |p: Vec3| {
        count.fetch_add(1, Ordering::Relaxed);
        p.length() - 1.0
    };
    for m in METHODS {
        count.store(0, Ordering::Relaxed);
        let _ = normal(&sdf, Vec3::X, m, H, Vec3::Y);
        assert_eq!(count.load(Ordering::Relaxed), m.evals(), "{m:?}");
        let name = format!("{m:?}").to_lowercase();
        assert_eq!(NormalMethod::parse(&name), Ok(m));
    }
    assert!(NormalMethod::parse("sobel").is_err());
}

/// The tetrahedron technique is first order (as `NormalMethod::Tetrahedron` documents):
/// with corners `k_j` (odd number of `+`), `sum_j k_j f(p + h k_j) / 4h = grad f + h (H_yz,
/// H_xz, H_xy) + O(h^2)`, because `k_x k_y = k_z` on those corners. Halving `h` halves the
/// error (like forward differences), where central differences quarter it.
#[test]
fn tetrahedron_normal_is_first_order_as_documented() {
    let sdf = |p: Vec3| sd_sphere(p, 1.0);
    let p = Vec3::new(0.3, -0.5, 0.7).normalize();
    let err = |h: f32| {
        let n = normal(&sdf, p, NormalMethod::Tetrahedron, h, Vec3::Y);
        angle(n, p.as_dvec3())
    };
    // Steps large enough that rounding (~1e-7 / h) is negligible.
    let ratio = err(0.04) / err(0.02);
    let central = {
        let e = |h: f32| {
            angle(
                normal(&sdf, p, NormalMethod::Central, h, Vec3::Y),
                p.as_dvec3(),
            )
        };
        e(0.04) / e(0.02)
    };
    assert!(
        central > 3.5,
        "central differences are second order: ratio {central}"
    );
    assert!(
        (1.6..2.5).contains(&ratio),
        "halving h divides the tetrahedron's error by {ratio}, expected ~2 (first order)"
    );
}
