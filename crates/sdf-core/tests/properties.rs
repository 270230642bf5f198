//! Property tests (proptest, fixed seed) over random primitives, sizes and points:
//!
//! * Lipschitz: `|f(a) - f(b)| <= |a - b| + 2 tol` for every primitive (3D and 2D) and for
//!   `op_union`, `op_intersect`, `op_subtract` and `op_smooth_union` of two primitives. `tol`
//!   is [`f32_tol`], the rounding budget of one f32 evaluation at that scale; `|a - b|` is
//!   computed exactly (f64 from the f32 points), so no relative slack is needed. Offsets are
//!   log-uniform in `[0.01, 2]`, so the rounding slack is at most ~0.2% of `|a - b|`.
//! * Exact primitives never exceed the true distance and have unit gradient (the
//!   deterministic sweep in `primitives.rs` does the same over fixed samples; here proptest
//!   explores and shrinks).
//! * The ellipsoid is a bound; the operators keep the documented bound/sign behaviour.
//! * Totality: finite inputs, including huge coordinates and tiny or zero sizes, give a finite
//!   result (never NaN or infinity).

mod common;

use common::*;
use glam::{DVec2, DVec3, Vec2, Vec3};
use proptest::prelude::*;
use sdf_core::operators::*;
use sdf_core::primitives::*;
use sdf_core::primitives2d::*;

#[derive(Clone, Debug)]
enum Prim {
    Plane(f32),
    PlaneNormal(Vec3, f32),
    Sphere(f32),
    Cylinder(f32),
    Box(Vec3),
    RoundBox(Vec3, f32),
    Torus(f32, f32),
    Capsule(Vec3, Vec3, f32),
    CappedCylinder(f32, f32),
    Cone(f32, f32),
    Octahedron(f32),
    HexPrism(Vec2),
}

impl Prim {
    fn eval(&self, p: Vec3) -> f32 {
        match *self {
            Prim::Plane(h) => sd_plane(p, h),
            Prim::PlaneNormal(n, o) => sd_plane_normal(p, n, o),
            Prim::Sphere(r) => sd_sphere(p, r),
            Prim::Cylinder(r) => sd_cylinder(p, r),
            Prim::Box(b) => sd_box(p, b),
            Prim::RoundBox(b, r) => sd_round_box(p, b, r),
            Prim::Torus(a, b) => sd_torus(p, a, b),
            Prim::Capsule(a, b, r) => sd_capsule(p, a, b, r),
            Prim::CappedCylinder(r, h) => sd_capped_cylinder(p, r, h),
            Prim::Cone(r, h) => sd_cone(p, r, h),
            Prim::Octahedron(s) => sd_octahedron(p, s),
            Prim::HexPrism(h) => sd_hex_prism(p, h),
        }
    }

    fn reference(&self, p: DVec3) -> f64 {
        let f = f64::from;
        match *self {
            Prim::Plane(h) => p.y - f(h),
            Prim::PlaneNormal(n, o) => p.dot(n.as_dvec3()) + f(o),
            Prim::Sphere(r) => ref_sphere(p, f(r)),
            Prim::Cylinder(r) => ref_cylinder(p, f(r)),
            Prim::Box(b) => ref_box(p, b.as_dvec3()),
            Prim::RoundBox(b, r) => ref_round_box(p, b.as_dvec3(), f(r)),
            Prim::Torus(a, b) => ref_torus(p, f(a), f(b)),
            Prim::Capsule(a, b, r) => ref_capsule(p, a.as_dvec3(), b.as_dvec3(), f(r)),
            Prim::CappedCylinder(r, h) => ref_capped_cylinder(p, f(r), f(h)),
            Prim::Cone(r, h) => ref_cone(p, f(r), f(h)),
            Prim::Octahedron(s) => Polytope::octahedron(f(s)).distance(p),
            Prim::HexPrism(h) => Polytope::hex_prism(f(h.x), f(h.y)).distance(p),
        }
    }
}

fn size() -> impl Strategy<Value = f32> {
    0.1f32..3.0
}

fn vec3(lo: f32, hi: f32) -> impl Strategy<Value = Vec3> {
    (lo..hi, lo..hi, lo..hi).prop_map(|(x, y, z)| Vec3::new(x, y, z))
}

fn unit3() -> impl Strategy<Value = Vec3> {
    vec3(-1.0, 1.0)
        .prop_filter("non-degenerate direction", |v| v.length() > 0.1)
        .prop_map(|v| v.normalize())
}

/// Offsets with log-uniform length in `[0.01, 2]`.
fn offset3() -> impl Strategy<Value = Vec3> {
    (unit3(), -4.6f64..0.69).prop_map(|(u, l)| u * l.exp() as f32)
}

fn prim() -> impl Strategy<Value = Prim> {
    prop_oneof![
        (-2.0f32..2.0).prop_map(Prim::Plane),
        (unit3(), -2.0f32..2.0).prop_map(|(n, o)| Prim::PlaneNormal(n, o)),
        size().prop_map(Prim::Sphere),
        size().prop_map(Prim::Cylinder),
        vec3(0.1, 3.0).prop_map(Prim::Box),
        (vec3(0.1, 3.0), 0.0f32..1.0).prop_map(|(b, t)| Prim::RoundBox(b, t * b.min_element())),
        (size(), 0.05f32..0.95).prop_map(|(a, t)| Prim::Torus(a, a * t)),
        (vec3(-2.0, 2.0), vec3(-2.0, 2.0), size()).prop_map(|(a, b, r)| Prim::Capsule(a, b, r)),
        (size(), size()).prop_map(|(r, h)| Prim::CappedCylinder(r, h)),
        (size(), size()).prop_map(|(r, h)| Prim::Cone(r, h)),
        size().prop_map(Prim::Octahedron),
        (size(), size()).prop_map(|(a, h)| Prim::HexPrism(Vec2::new(a, h))),
    ]
}

/// `|f(a) - f(b)| <= |a - b| + 2 f32_tol(scale)`.
fn lipschitz(fa: f32, fb: f32, a: DVec3, b: DVec3, scale: f64) -> Result<(), TestCaseError> {
    let lhs = (f64::from(fa) - f64::from(fb)).abs();
    let rhs = (a - b).length() + 2.0 * f32_tol(scale);
    prop_assert!(
        lhs <= rhs,
        "|f(a) - f(b)| = {lhs} > |a - b| = {} (+ tol) for a = {a}, b = {b}",
        (a - b).length()
    );
    Ok(())
}

/// Scale for the rounding budget: the largest coordinate or size involved.
fn scale_of(ps: &[Vec3]) -> f64 {
    ps.iter()
        .map(|p| f64::from(p.abs().max_element()))
        .fold(3.0, f64::max)
}

proptest! {
    #![proptest_config(pt_config(10_000))]

    #[test]
    fn primitives_are_lipschitz(pr in prim(), a in vec3(-5.0, 5.0), d in offset3()) {
        let b = a + d;
        lipschitz(pr.eval(a), pr.eval(b), d3(a), d3(b), scale_of(&[a, b]) + 3.0)?;
    }

    #[test]
    fn exact_primitives_never_exceed_the_true_distance(pr in prim(), p in vec3(-5.0, 5.0)) {
        let f = f64::from(pr.eval(p));
        let r = pr.reference(d3(p));
        let tol = f32_tol(scale_of(&[p]) + 3.0);
        prop_assert!(f <= r + tol, "{pr:?} at {p}: {f} > true {r}");
        prop_assert!((f - r).abs() <= tol, "{pr:?} at {p}: {f} vs true {r}");
    }

    #[test]
    fn exact_primitives_have_unit_gradient(pr in prim(), p in vec3(-4.0, 4.0)) {
        // Same step, smoothness filter and 1e-3 budget as primitives.rs (see there).
        let h = 2e-3f32;
        let g_ref = grad_f64(|q| pr.reference(q), d3(p), f64::from(h));
        prop_assume!((g_ref.length() - 1.0).abs() <= 1e-4);
        let g = grad_f32(|q| pr.eval(q), p, h);
        prop_assert!((g.length() - 1.0).abs() <= 1e-3, "{pr:?} at {p}: |grad| = {}", g.length());
    }

    #[test]
    fn operators_on_two_primitives_are_lipschitz(
        pa in prim(), pb in prim(), ca in vec3(-1.5, 1.5), cb in vec3(-1.5, 1.5),
        k in 0.0f32..2.0, a in vec3(-5.0, 5.0), d in offset3(),
    ) {
        let b = a + d;
        let fa = |p: Vec3| pa.eval(p - ca);
        let fb = |p: Vec3| pb.eval(p - cb);
        // The operators add at most one rounding of values of the same magnitude.
        let sc = scale_of(&[a, b, ca, cb]) + 6.0;
        let (a64, b64) = (d3(a), d3(b));
        lipschitz(op_union(fa(a), fb(a)), op_union(fa(b), fb(b)), a64, b64, sc)?;
        lipschitz(op_intersect(fa(a), fb(a)), op_intersect(fa(b), fb(b)), a64, b64, sc)?;
        lipschitz(op_subtract(fa(a), fb(a)), op_subtract(fa(b), fb(b)), a64, b64, sc)?;
        lipschitz(
            op_smooth_union(fa(a), fb(a), k),
            op_smooth_union(fa(b), fb(b), k),
            a64,
            b64,
            sc,
        )?;
    }

    #[test]
    fn smooth_union_lies_below_union_and_blends_only_within_k(
        x in -3.0f32..3.0, y in -3.0f32..3.0, k in 0.0f32..2.0,
    ) {
        let s = op_smooth_union(x, y, k);
        let u = op_union(x, y);
        prop_assert!(s <= u);
        // The blend lowers the distance by at most k/4 (at a == b), so the field stays within
        // the union's distance minus k/4.
        prop_assert!(f64::from(s) >= f64::from(u) - f64::from(k) / 4.0 - 1e-6);
        if (x - y).abs() >= k {
            prop_assert_eq!(s, u);
        }
    }

    #[test]
    fn intersection_of_two_boxes_is_a_bound_of_their_overlap(
        ca in vec3(-1.0, 1.0), cb in vec3(-1.0, 1.0),
        ba in vec3(0.3, 2.0), bb in vec3(0.3, 2.0), p in vec3(-4.0, 4.0),
    ) {
        // Two axis-aligned boxes overlap in a box, so the true distance is known exactly.
        let lo = (ca - ba).max(cb - bb).as_dvec3();
        let hi = (ca + ba).min(cb + bb).as_dvec3();
        prop_assume!(hi.cmpgt(lo + 0.05).all());
        let truth = ref_box(d3(p) - (lo + hi) * 0.5, (hi - lo) * 0.5);
        let f = f64::from(op_intersect(sd_box(p - ca, ba), sd_box(p - cb, bb)));
        let tol = f32_tol(8.0);
        prop_assert!(f <= truth + tol, "intersection {f} exceeds the true distance {truth}");
        if truth.abs() > tol {
            prop_assert_eq!(f > 0.0, truth > 0.0);
        }
        // Inside the overlap the intersection is exact (both boxes are convex).
        if truth < -tol {
            prop_assert!((f - truth).abs() <= tol, "{f} vs {truth}");
        }
    }

    #[test]
    fn box_minus_half_space_is_a_bound_and_exact_inside(
        b in vec3(0.3, 2.0), axis in 0usize..3, flip in any::<bool>(), cut in 0.1f32..0.9,
        p in vec3(-4.0, 4.0),
    ) {
        // Removing the half-space {s x_axis > c} (c inside the box) from a box leaves a
        // shorter box, whose distance is known exactly. The half-space's SDF is c - s x.
        let s = if flip { -1.0f32 } else { 1.0 };
        let c = (2.0 * cut - 1.0) * b[axis];
        let remove = c - s * p[axis];
        let f = f64::from(op_subtract(sd_box(p, b), remove));
        let (mut lo, mut hi) = ((-b).as_dvec3(), b.as_dvec3());
        if flip {
            lo[axis] = -f64::from(c);
        } else {
            hi[axis] = f64::from(c);
        }
        let truth = ref_box(d3(p) - (lo + hi) * 0.5, (hi - lo) * 0.5);
        let tol = f32_tol(6.0);
        prop_assert!(f <= truth + tol, "subtraction {f} exceeds the true distance {truth}");
        if truth.abs() > tol {
            prop_assert_eq!(f > 0.0, truth > 0.0);
        }
        // The result is convex, and inside a convex set the max of the pieces is exact.
        if truth < -tol {
            prop_assert!((f - truth).abs() <= tol, "inside: {f} vs {truth}");
        }
    }

    #[test]
    fn subtraction_sign_is_set_difference(
        ck in vec3(-1.0, 1.0), cr in vec3(-1.0, 1.0),
        rk in 0.3f32..2.0, rr in 0.3f32..2.0, p in vec3(-3.0, 3.0),
    ) {
        let dk = ref_sphere(d3(p - ck), f64::from(rk));
        let dr = ref_sphere(d3(p - cr), f64::from(rr));
        prop_assume!(dk.abs() > 1e-4 && dr.abs() > 1e-4);
        let f = op_subtract(sd_sphere(p - ck, rk), sd_sphere(p - cr, rr));
        // Inside the result iff inside keep and outside remove.
        prop_assert_eq!(f < 0.0, dk < 0.0 && dr > 0.0);
    }

    #[test]
    fn ellipsoid_is_a_bound(
        r in vec3(0.05, 3.0), p in vec3(-6.0, 6.0),
    ) {
        let f = f64::from(sd_ellipsoid(p, r));
        let d = ref_ellipsoid(d3(p), r.as_dvec3());
        let tol = f32_tol(scale_of(&[p, r]));
        prop_assert!(f <= d + tol, "sd_ellipsoid({p}, {r}) = {f} > true {d}");
        if d.abs() > tol {
            prop_assert_eq!(f > 0.0, d > 0.0);
        }
    }

    #[test]
    fn primitives_2d_are_lipschitz(
        kind in 0u8..4, s1 in vec3(0.1, 3.0), s2 in vec3(-2.0, 2.0),
        a in vec3(-5.0, 5.0), d in offset3(),
    ) {
        let a2 = a.truncate();
        let b2 = a2 + d.truncate();
        prop_assume!(d.truncate().length() > 1e-3);
        let b_half = s1.truncate();
        let f = |p: Vec2| match kind {
            0 => sd_circle(p, s1.x),
            1 => sd_box_2d(p, b_half),
            2 => sd_round_box_2d(p, b_half, s1.z.min(b_half.min_element())),
            _ => sd_segment(p, s2.truncate(), s1.truncate()),
        };
        let lhs = (f64::from(f(a2)) - f64::from(f(b2))).abs();
        let sep = (a2.as_dvec2() - b2.as_dvec2()).length();
        prop_assert!(lhs <= sep + 2.0 * f32_tol(10.0), "kind {kind}: {lhs} > {sep}");
    }

    #[test]
    fn primitives_are_total(
        p in vec3(-1e6, 1e6), q in vec3(-1e6, 1e6), small in vec3(0.0, 1e-4),
        big in vec3(0.0, 1e3), t in 0.0f32..1.0, pick in 0u8..2,
    ) {
        // Sizes either tiny (down to exactly zero) or large; coordinates up to 1e6.
        let s = if pick == 0 { small } else { big };
        let vals = [
            sd_plane(p, s.x),
            sd_plane_normal(p, Vec3::Y, s.x),
            sd_sphere(p, s.x),
            sd_cylinder(p, s.x),
            sd_box(p, s),
            sd_round_box(p, s, t * s.min_element()),
            sd_torus(p, s.x, s.y * t),
            sd_capsule(p, q, q, s.x),
            sd_capsule(p, Vec3::ZERO, q, s.x),
            sd_capped_cylinder(p, s.x, s.y),
            sd_cone(p, s.x, s.y),
            sd_ellipsoid(p, s),
            sd_octahedron(p, s.x),
            sd_hex_prism(p, s.truncate()),
            sd_circle(p.truncate(), s.x),
            sd_box_2d(p.truncate(), s.truncate()),
            sd_round_box_2d(p.truncate(), s.truncate(), t * s.truncate().min_element()),
            sd_segment(p.truncate(), q.truncate(), Vec2::ZERO),
            sd_segment(p.truncate(), q.truncate(), q.truncate()),
        ];
        for (i, v) in vals.iter().enumerate() {
            prop_assert!(v.is_finite(), "primitive #{i} gave {v} at {p} with sizes {s}");
        }
    }
}

// --- known limitations / bugs ----------------------------------------------------------------

// `sd_ellipsoid` is left out of the Lipschitz properties on purpose: iq's bound is not
// 1-Lipschitz near flat ellipsoids (documented on the function); `primitives.rs` checks that
// it is a bound with the right sign.

#[test]
fn two_d_references_sanity() {
    // A fixed point each, so a wrong 2D reference helper would show here and not only as a
    // disagreement with the primitive.
    assert_eq!(
        ref_box_2d(DVec2::new(3.0, 4.0), DVec2::new(1.0, 1.0)),
        13f64.sqrt()
    );
    assert_eq!(ref_box_2d(DVec2::new(0.5, 0.0), DVec2::new(1.0, 2.0)), -0.5);
    assert_eq!(
        dist_segment_2d(
            DVec2::new(0.0, 1.0),
            DVec2::new(-1.0, 0.0),
            DVec2::new(1.0, 0.0)
        ),
        1.0
    );
}
