//! Every primitive against an independent f64 reference (see `common/mod.rs`), at many sampled
//! points inside and outside, for many random sizes.
//!
//! Exact primitives must
//! * match the reference within [`f32_tol`] (16 ulps of the largest coordinate or size
//!   involved: the f32 evaluation rounds, the reference does not), which also means they never
//!   exceed the true distance by more than rounding;
//! * have a unit gradient: `| |grad f| - 1 | <= 1e-3`, estimated by central differences with
//!   step [`H`], wherever the same stencil applied to the reference gives a unit gradient
//!   (within [`SMOOTH`]). That filter is how "away from the medial axis and creases" is decided:
//!   where the stencil straddles a kink of the true distance (the medial axis inside, the
//!   segment itself for `sd_segment`), the reference's own estimate falls below 1 and the point
//!   is skipped. At least 80% of the points must survive the filter, so it cannot hide a broken
//!   primitive. The estimate must also point the same way as the reference's (`|g - g_ref| <=
//!   1e-3`).
//!
//! The ellipsoid is a bound: it must never exceed the true distance (Eberly's closest-point
//! distance) by more than rounding and must have the right sign.

mod common;

use common::*;
use glam::{DVec2, DVec3, Vec2, Vec3};
use sdf_core::primitives::*;
use sdf_core::primitives2d::*;

/// Finite-difference step for the gradient checks. The f32 rounding noise of one difference is
/// about `2 ulp(|p|) / (2 H)`: for `|p| < 8` that is `<= 2.4e-4`, a quarter of the 1e-3 budget.
/// The truncation error of central differences on a surface of curvature radius `rho` is
/// about `H^2 / rho^2`, `<= 1e-4` for `rho >= 0.2`; stencils with more than that are filtered
/// out by [`SMOOTH`] anyway.
const H: f32 = 2e-3;
/// A stencil is "smooth" when the f64 reference's central-difference gradient has length 1
/// within this: 1e-4 is far above f64 noise (~1e-13 / H) and the `H^2 / rho^2` curvature
/// term for features larger than 0.2, and far below the drop at a kink (the gradient
/// estimate's length falls by O(1) there).
const SMOOTH: f64 = 1e-4;
/// The required accuracy of `|grad f|` (from the brief).
const GRAD_TOL: f64 = 1e-3;

struct Case3<'a> {
    f: Box<dyn Fn(Vec3) -> f32 + 'a>,
    r: Box<dyn Fn(DVec3) -> f64 + 'a>,
    /// Centre and half extents of the solid's bounding box (where to sample).
    centre: Vec3,
    bbox: Vec3,
    /// Largest size parameter (enters the rounding budget).
    size: f64,
}

struct Expect {
    inside: bool,
    gradient: bool,
}

const SIGNED: Expect = Expect {
    inside: true,
    gradient: true,
};

/// Samples `sets` random instances with `per_set` points each: half in the solid's bounding
/// box, half in 1.6 times it.
fn check_exact_3d<'a>(
    name: &str,
    seed: u64,
    sets: usize,
    per_set: usize,
    expect: Expect,
    mut make: impl FnMut(&mut Rng) -> Case3<'a>,
) {
    let mut rng = Rng::new(seed);
    let (mut n, mut n_in, mut n_grad) = (0usize, 0usize, 0usize);
    let mut worst_val: f64 = 0.0;
    let mut worst_grad: f64 = 0.0;
    for _ in 0..sets {
        let case = make(&mut rng);
        for i in 0..per_set {
            let half = if i % 2 == 0 {
                case.bbox
            } else {
                case.bbox * 1.6
            };
            let p = case.centre + rng.in_box(half);
            let f = f64::from((case.f)(p));
            let r = (case.r)(d3(p));
            let tol = f32_tol(f64::from(p.abs().max_element()).max(case.size));
            assert!(
                (f - r).abs() <= tol,
                "{name}: f = {f}, reference = {r} (diff {:e} > tol {tol:e}) at p = {p}",
                (f - r).abs()
            );
            worst_val = worst_val.max((f - r).abs() / tol);
            n += 1;
            if r < 0.0 {
                n_in += 1;
            }
            if expect.gradient {
                let g_ref = grad_f64(&case.r, d3(p), f64::from(H));
                if (g_ref.length() - 1.0).abs() <= SMOOTH {
                    let g = grad_f32(&case.f, p, H);
                    let e = (g.length() - 1.0).abs();
                    assert!(
                        e <= GRAD_TOL,
                        "{name}: |grad f| = {} at {p} (reference {})",
                        g.length(),
                        g_ref.length()
                    );
                    let dir = (g - g_ref).length();
                    assert!(
                        dir <= GRAD_TOL,
                        "{name}: grad f = {g}, reference gradient = {g_ref} at {p}"
                    );
                    worst_grad = worst_grad.max(e.max(dir));
                    n_grad += 1;
                }
            }
        }
    }
    if expect.inside {
        assert!(
            n_in * 10 >= n && n_in * 10 <= 9 * n,
            "{name}: {n_in} of {n} samples inside: both sides must be well covered"
        );
    }
    if expect.gradient {
        assert!(
            n_grad * 10 >= n * 8,
            "{name}: only {n_grad} of {n} points passed the smoothness filter"
        );
    }
    eprintln!(
        "{name}: {n} points ({n_in} inside), worst |f-ref|/tol {worst_val:.3}, \
         {n_grad} gradient checks, worst gradient error {worst_grad:.2e}"
    );
}

fn rand_vec(rng: &mut Rng, lo: f32, hi: f32) -> Vec3 {
    Vec3::new(
        rng.range_f32(lo, hi),
        rng.range_f32(lo, hi),
        rng.range_f32(lo, hi),
    )
}

const SETS: usize = 50;
const PER_SET: usize = 1000;

#[test]
fn plane_is_exact() {
    check_exact_3d("sd_plane", 101, SETS, PER_SET, SIGNED, |rng| {
        let h = rng.range_f32(-2.0, 2.0);
        Case3 {
            f: Box::new(move |p| sd_plane(p, h)),
            r: Box::new(move |p| p.y - f64::from(h)),
            centre: Vec3::new(0.0, h, 0.0),
            bbox: Vec3::splat(2.0),
            size: f64::from(h),
        }
    });
}

#[test]
fn plane_normal_is_exact() {
    check_exact_3d("sd_plane_normal", 102, SETS, PER_SET, SIGNED, |rng| {
        let n = rng.unit_vec3();
        let o = rng.range_f32(-2.0, 2.0);
        // The reference uses the same (f32-normalised) n; the primitive is only defined
        // relative to it.
        let n64 = n.as_dvec3();
        Case3 {
            f: Box::new(move |p| sd_plane_normal(p, n, o)),
            r: Box::new(move |p| p.dot(n64) + f64::from(o)),
            centre: -n * o,
            bbox: Vec3::splat(2.0),
            size: f64::from(o),
        }
    });
}

#[test]
fn sphere_is_exact() {
    check_exact_3d("sd_sphere", 103, SETS, PER_SET, SIGNED, |rng| {
        let r = rng.range_f32(0.2, 2.5);
        Case3 {
            f: Box::new(move |p| sd_sphere(p, r)),
            r: Box::new(move |p| ref_sphere(p, f64::from(r))),
            centre: Vec3::ZERO,
            bbox: Vec3::splat(r),
            size: f64::from(r),
        }
    });
}

#[test]
fn infinite_cylinder_is_exact() {
    check_exact_3d("sd_cylinder", 104, SETS, PER_SET, SIGNED, |rng| {
        let r = rng.range_f32(0.2, 2.5);
        Case3 {
            f: Box::new(move |p| sd_cylinder(p, r)),
            r: Box::new(move |p| ref_cylinder(p, f64::from(r))),
            centre: Vec3::ZERO,
            bbox: Vec3::new(r, 2.0, r),
            size: f64::from(r),
        }
    });
}

#[test]
fn box_is_exact() {
    check_exact_3d("sd_box", 105, SETS, PER_SET, SIGNED, |rng| {
        let b = rand_vec(rng, 0.2, 2.0);
        Case3 {
            f: Box::new(move |p| sd_box(p, b)),
            r: Box::new(move |p| ref_box(p, b.as_dvec3())),
            centre: Vec3::ZERO,
            bbox: b,
            size: f64::from(b.max_element()),
        }
    });
}

#[test]
fn round_box_is_exact() {
    check_exact_3d("sd_round_box", 106, SETS, PER_SET, SIGNED, |rng| {
        let b = rand_vec(rng, 0.3, 2.0);
        // Every admissible radius, 0 <= r <= min(b); at the limit a face degenerates.
        let r = rng.range_f32(0.0, b.min_element());
        Case3 {
            f: Box::new(move |p| sd_round_box(p, b, r)),
            r: Box::new(move |p| ref_round_box(p, b.as_dvec3(), f64::from(r))),
            centre: Vec3::ZERO,
            bbox: b,
            size: f64::from(b.max_element()),
        }
    });
}

#[test]
fn torus_is_exact() {
    check_exact_3d("sd_torus", 107, SETS, PER_SET, SIGNED, |rng| {
        let major = rng.range_f32(0.5, 2.0);
        // Ring tori (minor < major): the tube radius at least 0.25 of the major so a fair
        // share of the bounding box is inside.
        let minor = rng.range_f32(0.25 * major, 0.9 * major);
        Case3 {
            f: Box::new(move |p| sd_torus(p, major, minor)),
            r: Box::new(move |p| ref_torus(p, f64::from(major), f64::from(minor))),
            centre: Vec3::ZERO,
            bbox: Vec3::new(major + minor, minor, major + minor),
            size: f64::from(major + minor),
        }
    });
}

#[test]
fn capsule_is_exact() {
    check_exact_3d("sd_capsule", 108, SETS, PER_SET, SIGNED, |rng| {
        let a = rng.in_box(Vec3::splat(1.5));
        let b = rng.in_box(Vec3::splat(1.5));
        let r = rng.range_f32(0.2, 1.0);
        let lo = a.min(b) - Vec3::splat(r);
        let hi = a.max(b) + Vec3::splat(r);
        Case3 {
            f: Box::new(move |p| sd_capsule(p, a, b, r)),
            r: Box::new(move |p| ref_capsule(p, a.as_dvec3(), b.as_dvec3(), f64::from(r))),
            centre: (lo + hi) * 0.5,
            bbox: (hi - lo) * 0.5,
            size: 3.0,
        }
    });
}

#[test]
fn degenerate_capsule_is_a_sphere() {
    let mut rng = Rng::new(109);
    for _ in 0..2000 {
        let a = rng.in_box(Vec3::splat(2.0));
        let r = rng.range_f32(0.1, 1.0);
        let p = rng.in_box(Vec3::splat(3.0));
        let f = f64::from(sd_capsule(p, a, a, r));
        let expect = ref_sphere(d3(p) - d3(a), f64::from(r));
        assert!((f - expect).abs() <= f32_tol(3.0), "{f} vs {expect}");
    }
}

#[test]
fn capped_cylinder_is_exact() {
    check_exact_3d("sd_capped_cylinder", 110, SETS, PER_SET, SIGNED, |rng| {
        let r = rng.range_f32(0.2, 2.0);
        let h = rng.range_f32(0.2, 2.0);
        Case3 {
            f: Box::new(move |p| sd_capped_cylinder(p, r, h)),
            r: Box::new(move |p| ref_capped_cylinder(p, f64::from(r), f64::from(h))),
            centre: Vec3::ZERO,
            bbox: Vec3::new(r, h, r),
            size: f64::from(r.max(h)),
        }
    });
}

#[test]
fn cone_is_exact() {
    check_exact_3d("sd_cone", 111, SETS, PER_SET, SIGNED, |rng| {
        let r = rng.range_f32(0.3, 2.0);
        let h = rng.range_f32(0.3, 2.0);
        Case3 {
            f: Box::new(move |p| sd_cone(p, r, h)),
            r: Box::new(move |p| ref_cone(p, f64::from(r), f64::from(h))),
            // The cone fills a third of its bounding cylinder; sample a tighter box.
            centre: Vec3::new(0.0, -0.6 * h, 0.0),
            bbox: Vec3::new(0.6 * r, 0.4 * h, 0.6 * r),
            size: f64::from(r.max(h)),
        }
    });
}

#[test]
fn octahedron_is_exact() {
    check_exact_3d("sd_octahedron", 112, SETS, PER_SET, SIGNED, |rng| {
        let s = rng.range_f32(0.3, 2.0);
        let poly = Polytope::octahedron(f64::from(s));
        Case3 {
            f: Box::new(move |p| sd_octahedron(p, s)),
            r: Box::new(move |p| poly.distance(p)),
            centre: Vec3::ZERO,
            bbox: Vec3::splat(0.8 * s),
            size: f64::from(s),
        }
    });
}

#[test]
fn hex_prism_is_exact() {
    check_exact_3d("sd_hex_prism", 113, SETS, PER_SET, SIGNED, |rng| {
        let a = rng.range_f32(0.3, 2.0);
        let hz = rng.range_f32(0.3, 2.0);
        let poly = Polytope::hex_prism(f64::from(a), f64::from(hz));
        Case3 {
            f: Box::new(move |p| sd_hex_prism(p, Vec2::new(a, hz))),
            r: Box::new(move |p| poly.distance(p)),
            centre: Vec3::ZERO,
            bbox: Vec3::new(1.155 * a, a, hz),
            size: f64::from(1.155 * a).max(f64::from(hz)),
        }
    });
}

// --- special points for the shapes whose references are not closed forms -----------------

/// `|f - expect| <= f32_tol(scale)`.
#[track_caller]
fn assert_close(what: &str, f: f32, expect: f64, scale: f64) {
    let tol = f32_tol(scale);
    assert!(
        (f64::from(f) - expect).abs() <= tol,
        "{what}: got {f}, expected {expect} (tol {tol:e})"
    );
}

#[test]
fn cone_special_points() {
    let mut rng = Rng::new(120);
    for _ in 0..200 {
        let r = rng.range_f32(0.3, 2.0);
        let h = rng.range_f32(0.3, 2.0);
        let t = rng.range_f32(0.0, 2.0);
        let (r64, h64, t64) = (f64::from(r), f64::from(h), f64::from(t));
        let sc = 5.0;
        let l = r64.hypot(h64);
        // Tip, base centre and rim are on the surface.
        assert_close("tip", sd_cone(Vec3::ZERO, r, h), 0.0, sc);
        assert_close(
            "base centre",
            sd_cone(Vec3::new(0.0, -h, 0.0), r, h),
            0.0,
            sc,
        );
        let phi = rng.range(0.0, std::f64::consts::TAU);
        let rim = DVec3::new(r64 * phi.cos(), -h64, r64 * phi.sin()).as_vec3();
        assert_close("rim", sd_cone(rim, r, h), 0.0, sc);
        // Above the tip on the axis: the tip is nearest.
        assert_close("above tip", sd_cone(Vec3::new(0.0, t, 0.0), r, h), t64, sc);
        // Below the base centre: the base is nearest.
        assert_close(
            "below base",
            sd_cone(Vec3::new(0.0, -h - t, 0.0), r, h),
            t64,
            sc,
        );
        // On the axis inside at depth y below the tip: nearest is the slant (at distance
        // y r / L) or the base (h - y).
        let y = rng.range_f32(0.0, h);
        let y64 = f64::from(y);
        let expect = -(y64 * r64 / l).min(h64 - y64);
        assert_close(
            "axis inside",
            sd_cone(Vec3::new(0.0, -y, 0.0), r, h),
            expect,
            sc,
        );
        // Off the slant along its outward normal (h, r)/L from its midpoint: distance t.
        let n = DVec2::new(h64, r64) / l;
        let mid = DVec2::new(0.5 * r64, -0.5 * h64) + n * t64;
        let p = DVec3::new(mid.x * phi.cos(), mid.y, mid.x * phi.sin()).as_vec3();
        assert_close("slant normal", sd_cone(p, r, h), t64, sc);
        // Beyond the rim, radially out: the rim circle is nearest.
        let p = DVec3::new((r64 + t64) * phi.cos(), -h64, (r64 + t64) * phi.sin()).as_vec3();
        assert_close("beyond rim", sd_cone(p, r, h), t64, sc);
    }
}

#[test]
fn octahedron_special_points() {
    let mut rng = Rng::new(121);
    let k = 1.0 / 3f64.sqrt();
    for _ in 0..200 {
        let s = rng.range_f32(0.3, 2.0);
        let t = rng.range_f32(0.0, 2.0);
        let (s64, t64) = (f64::from(s), f64::from(t));
        let sc = 5.0;
        assert_close("centre", sd_octahedron(Vec3::ZERO, s), -s64 * k, sc);
        for axis in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
            assert_close("vertex", sd_octahedron(axis * s, s), 0.0, sc);
            // Out along the axis: the vertex is nearest.
            assert_close("beyond vertex", sd_octahedron(axis * (s + t), s), t64, sc);
        }
        for sx in [-1.0f32, 1.0] {
            for sy in [-1.0f32, 1.0] {
                for sz in [-1.0f32, 1.0] {
                    let sign = Vec3::new(sx, sy, sz);
                    let c = sign * (s / 3.0);
                    assert_close("face centre", sd_octahedron(c, s), 0.0, sc);
                    // Along the face normal, out and in (inside, until the centre).
                    let n = sign * k as f32;
                    assert_close("off face", sd_octahedron(c + n * t, s), t64, sc);
                    let depth = t.min(s * k as f32);
                    assert_close(
                        "under face",
                        sd_octahedron(c - n * depth, s),
                        -f64::from(depth),
                        sc,
                    );
                    // Edge midpoint between the +x and +y vertices, pushed out along the
                    // edge's outward bisector (1,1,0)/sqrt(2): the edge is nearest.
                    let e = Vec3::new(sx * s * 0.5, sy * s * 0.5, 0.0);
                    let out = Vec3::new(sx, sy, 0.0) * std::f32::consts::FRAC_1_SQRT_2;
                    assert_close("off edge", sd_octahedron(e + out * t, s), t64, sc);
                }
            }
        }
    }
}

#[test]
fn hex_prism_special_points() {
    let mut rng = Rng::new(122);
    for _ in 0..200 {
        let a = rng.range_f32(0.3, 2.0);
        let hz = rng.range_f32(0.3, 2.0);
        let t = rng.range_f32(0.0, 2.0);
        let (a64, hz64, t64) = (f64::from(a), f64::from(hz), f64::from(t));
        let h = Vec2::new(a, hz);
        let sc = 5.0;
        assert_close("centre", sd_hex_prism(Vec3::ZERO, h), -a64.min(hz64), sc);
        let hex = Polytope::hexagon(a64);
        for i in 0..6 {
            let v = hex[i];
            let w = hex[(i + 1) % 6];
            // Corner of the hexagon at a random height within the caps: on the surface.
            let z = rng.range(-hz64, hz64);
            assert_close(
                "vertical edge",
                sd_hex_prism(v.extend(z).as_vec3(), h),
                0.0,
                sc,
            );
            // Out radially from a corner (the corner is nearest: the radial direction lies
            // between the two adjacent edge normals).
            let out = v.normalize() * (v.length() + t64);
            assert_close(
                "beyond corner",
                sd_hex_prism(out.extend(z).as_vec3(), h),
                t64,
                sc,
            );
            // Side-face centre, then along its normal.
            let m = (v + w) * 0.5;
            let n = m.normalize();
            assert_close(
                "side centre",
                sd_hex_prism(m.extend(z).as_vec3(), h),
                0.0,
                sc,
            );
            assert_close(
                "off side",
                sd_hex_prism((m + n * t64).extend(z).as_vec3(), h),
                t64,
                sc,
            );
            // Corner of the prism: a vertex.
            let c = v.extend(hz64).as_vec3();
            assert_close("prism vertex", sd_hex_prism(c, h), 0.0, sc);
        }
        // Cap centres, and above them.
        for zs in [-1.0f32, 1.0] {
            assert_close("cap centre", sd_hex_prism(Vec3::Z * zs * hz, h), 0.0, sc);
            assert_close(
                "above cap",
                sd_hex_prism(Vec3::Z * zs * (hz + t), h),
                t64,
                sc,
            );
        }
    }
}

// --- ellipsoid: a bound ---------------------------------------------------------------------

#[test]
fn ellipsoid_is_a_bound_with_the_right_sign() {
    let mut rng = Rng::new(130);
    let (mut n, mut n_in) = (0usize, 0usize);
    for _ in 0..200 {
        // Log-uniform semi-axes over a 60:1 range, so flat and needle-like ones occur.
        let r = Vec3::new(
            rng.range(-3.0, 1.1).exp() as f32,
            rng.range(-3.0, 1.1).exp() as f32,
            rng.range(-3.0, 1.1).exp() as f32,
        );
        let r64 = r.as_dvec3();
        for i in 0..500 {
            let p = match i % 3 {
                0 => rng.in_box(r),
                1 => rng.in_box(r * 2.5),
                // Near the surface, where a bound is tightest.
                _ => rng.unit_vec3() * r * rng.range_f32(0.9, 1.1),
            };
            let f = f64::from(sd_ellipsoid(p, r));
            let d = ref_ellipsoid(d3(p), r64);
            let tol = f32_tol(f64::from(r.max_element().max(p.abs().max_element())));
            assert!(
                f <= d + tol,
                "sd_ellipsoid({p}, {r}) = {f} exceeds the true distance {d}"
            );
            if d.abs() > tol {
                assert_eq!(
                    f > 0.0,
                    d > 0.0,
                    "sd_ellipsoid({p}, {r}) = {f} has the wrong sign (true {d})"
                );
            }
            n += 1;
            if d < 0.0 {
                n_in += 1;
            }
        }
    }
    assert!(n_in * 10 >= n && n_in * 10 <= 9 * n, "{n_in} of {n} inside");
}

#[test]
fn ellipsoid_special_points() {
    let mut rng = Rng::new(131);
    for _ in 0..500 {
        let r = rand_vec(&mut rng, 0.2, 2.0);
        let t = rng.range_f32(0.0, 3.0);
        let sc = 6.0;
        for (axis, ri) in [(Vec3::X, r.x), (Vec3::Y, r.y), (Vec3::Z, r.z)] {
            for s in [-1.0f32, 1.0] {
                // Poles are on the surface; out along an axis the formula is exact.
                assert_close("pole", sd_ellipsoid(axis * s * ri, r), 0.0, sc);
                assert_close(
                    "beyond pole",
                    sd_ellipsoid(axis * s * (ri + t), r),
                    f64::from(t),
                    sc,
                );
            }
        }
        // The centre: the true distance is the smallest semi-axis.
        assert_close(
            "centre",
            sd_ellipsoid(Vec3::ZERO, r),
            -f64::from(r.min_element()),
            sc,
        );
        // A sphere is the exact special case.
        let s = Vec3::splat(r.x);
        let p = rng.in_box(Vec3::splat(3.0));
        assert_close(
            "sphere case",
            sd_ellipsoid(p, s),
            ref_sphere(d3(p), f64::from(r.x)),
            sc,
        );
    }
}

// --- 2D primitives ----------------------------------------------------------------------------

struct Case2<'a> {
    f: Box<dyn Fn(Vec2) -> f32 + 'a>,
    r: Box<dyn Fn(DVec2) -> f64 + 'a>,
    centre: Vec2,
    bbox: Vec2,
    size: f64,
}

fn check_exact_2d<'a>(
    name: &str,
    seed: u64,
    expect_inside: bool,
    mut make: impl FnMut(&mut Rng) -> Case2<'a>,
) {
    let mut rng = Rng::new(seed);
    let (mut n, mut n_in, mut n_grad) = (0usize, 0usize, 0usize);
    let h = f64::from(H);
    for _ in 0..SETS {
        let case = make(&mut rng);
        for i in 0..PER_SET {
            let half = if i % 2 == 0 {
                case.bbox
            } else {
                case.bbox * 1.6
            };
            let p = case.centre + rng.in_box_2d(half);
            let f = f64::from((case.f)(p));
            let r = (case.r)(p.as_dvec2());
            let tol = f32_tol(f64::from(p.abs().max_element()).max(case.size));
            assert!(
                (f - r).abs() <= tol,
                "{name}: f = {f}, reference = {r} at p = {p}"
            );
            n += 1;
            if r < 0.0 {
                n_in += 1;
            }
            let q = p.as_dvec2();
            let g_ref = DVec2::new(
                (case.r)(q + DVec2::X * h) - (case.r)(q - DVec2::X * h),
                (case.r)(q + DVec2::Y * h) - (case.r)(q - DVec2::Y * h),
            ) / (2.0 * h);
            if (g_ref.length() - 1.0).abs() <= SMOOTH {
                let e = |v: Vec2| f64::from((case.f)(v));
                let g = DVec2::new(
                    (e(p + Vec2::X * H) - e(p - Vec2::X * H)) / f64::from((p.x + H) - (p.x - H)),
                    (e(p + Vec2::Y * H) - e(p - Vec2::Y * H)) / f64::from((p.y + H) - (p.y - H)),
                );
                assert!(
                    (g.length() - 1.0).abs() <= GRAD_TOL && (g - g_ref).length() <= GRAD_TOL,
                    "{name}: grad {g} (|.| = {}), reference {g_ref} at {p}",
                    g.length()
                );
                n_grad += 1;
            }
        }
    }
    if expect_inside {
        assert!(
            n_in * 10 >= n && n_in * 10 <= 9 * n,
            "{name}: {n_in} of {n} inside"
        );
    }
    assert!(
        n_grad * 10 >= n * 8,
        "{name}: only {n_grad} of {n} passed the smoothness filter"
    );
}

#[test]
fn circle_is_exact() {
    check_exact_2d("sd_circle", 140, true, |rng| {
        let r = rng.range_f32(0.2, 2.5);
        Case2 {
            f: Box::new(move |p| sd_circle(p, r)),
            r: Box::new(move |p| p.length() - f64::from(r)),
            centre: Vec2::ZERO,
            bbox: Vec2::splat(r),
            size: f64::from(r),
        }
    });
}

#[test]
fn box_2d_is_exact() {
    check_exact_2d("sd_box_2d", 141, true, |rng| {
        let b = Vec2::new(rng.range_f32(0.2, 2.0), rng.range_f32(0.2, 2.0));
        Case2 {
            f: Box::new(move |p| sd_box_2d(p, b)),
            r: Box::new(move |p| ref_box_2d(p, b.as_dvec2())),
            centre: Vec2::ZERO,
            bbox: b,
            size: f64::from(b.max_element()),
        }
    });
}

#[test]
fn round_box_2d_is_exact() {
    check_exact_2d("sd_round_box_2d", 142, true, |rng| {
        let b = Vec2::new(rng.range_f32(0.3, 2.0), rng.range_f32(0.3, 2.0));
        let r = rng.range_f32(0.0, b.min_element());
        Case2 {
            f: Box::new(move |p| sd_round_box_2d(p, b, r)),
            r: Box::new(move |p| ref_round_box_2d(p, b.as_dvec2(), f64::from(r))),
            centre: Vec2::ZERO,
            bbox: b,
            size: f64::from(b.max_element()),
        }
    });
}

#[test]
fn segment_is_exact() {
    check_exact_2d("sd_segment", 143, false, |rng| {
        let a = rng.in_box_2d(Vec2::splat(2.0));
        let b = rng.in_box_2d(Vec2::splat(2.0));
        let (a64, b64) = (a.as_dvec2(), b.as_dvec2());
        Case2 {
            f: Box::new(move |p| sd_segment(p, a, b)),
            r: Box::new(move |p| dist_segment_2d(p, a64, b64)),
            centre: (a + b) * 0.5,
            bbox: (a - b).abs() * 0.5 + Vec2::splat(0.5),
            size: 3.0,
        }
    });
}

#[test]
fn degenerate_segment_is_a_point() {
    let mut rng = Rng::new(144);
    for _ in 0..2000 {
        let a = rng.in_box_2d(Vec2::splat(2.0));
        let p = rng.in_box_2d(Vec2::splat(3.0));
        let expect = (p.as_dvec2() - a.as_dvec2()).length();
        let f = f64::from(sd_segment(p, a, a));
        assert!((f - expect).abs() <= f32_tol(3.0), "{f} vs {expect}");
    }
}

#[test]
fn rotate_2d_keeps_distances() {
    let mut rng = Rng::new(145);
    for _ in 0..2000 {
        let p = rng.in_box_2d(Vec2::splat(3.0));
        let ang = rng.range_f32(-7.0, 7.0);
        let q = rotate_2d(p, ang);
        assert!(
            (f64::from(q.length()) - f64::from(p.length())).abs() <= f32_tol(3.0),
            "rotation changed the length: {p} -> {q}"
        );
        // Counter-clockwise: rotating +x by a lands at (cos a, sin a).
        let x = rotate_2d(Vec2::X, ang);
        let (s, c) = f64::from(ang).sin_cos();
        assert!((f64::from(x.x) - c).abs() < 1e-6 && (f64::from(x.y) - s).abs() < 1e-6);
    }
}
