//! Surface normals from the distance field: the normalised gradient of the SDF.
//!
//! Three finite-difference stencils, selectable ([`NormalMethod`]):
//!
//! | method | formula | evaluations |
//! | --- | --- | --- |
//! | forward (the talk's) | `(f(p + h e_i) - f(p)) / h` | 4 |
//! | central | `(f(p + h e_i) - f(p - h e_i)) / 2h` | 6 |
//! | tetrahedron | `Σ k_j f(p + h k_j) / 4h`, `k_j` the corners `(±1, ±1, ±1)` with an odd number of `+` | 4 |
//!
//! The talk uses forward differences with `h = 1e-4`; in f32 at `|p| ≈ 10` that step is only
//! ~100 ulps, so the default here is [`DEFAULT_NORMAL_STEP`] = `1e-3`. Where the gradient
//! vanishes (the mid-plane of a zero-thickness sheet `|y|`, the centre of a sphere, the medial
//! axis) no direction is defined: [`normal`] then returns the caller's fallback, never NaN.

use glam::Vec3;

use crate::sdf::Sdf;

/// The default finite-difference step `h`.
pub const DEFAULT_NORMAL_STEP: f32 = 1e-3;

/// Which finite-difference stencil estimates the gradient.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum NormalMethod {
    /// Forward differences, 4 evaluations (the talk's method; first-order accurate).
    Forward,
    /// Central differences, 6 evaluations (second-order accurate).
    #[default]
    Central,
    /// iq's tetrahedron technique, 4 evaluations: first-order accurate like forward
    /// differences (the error term is `h (H_yz, H_xz, H_xy)`, the Hessian's off-diagonal), but
    /// symmetric, with no bias toward one side of the surface.
    Tetrahedron,
}

impl NormalMethod {
    /// SDF evaluations one estimate costs.
    #[must_use]
    pub const fn evals(self) -> u32 {
        match self {
            NormalMethod::Forward | NormalMethod::Tetrahedron => 4,
            NormalMethod::Central => 6,
        }
    }

    /// Parse `forward`, `central` or `tetrahedron`.
    pub fn parse(name: &str) -> Result<NormalMethod, String> {
        match name {
            "forward" => Ok(NormalMethod::Forward),
            "central" => Ok(NormalMethod::Central),
            "tetrahedron" | "tetra" => Ok(NormalMethod::Tetrahedron),
            other => Err(format!(
                "unknown normal method `{other}` (forward, central, tetrahedron)"
            )),
        }
    }
}

/// The (unnormalised) gradient of `sdf` at `p` estimated with step `h`.
#[inline]
#[must_use]
pub fn gradient<S: Sdf + ?Sized>(sdf: &S, p: Vec3, method: NormalMethod, h: f32) -> Vec3 {
    let f = |q: Vec3| sdf.distance(q);
    match method {
        NormalMethod::Forward => {
            let d = f(p);
            Vec3::new(
                f(p + Vec3::X * h) - d,
                f(p + Vec3::Y * h) - d,
                f(p + Vec3::Z * h) - d,
            ) / h
        }
        NormalMethod::Central => {
            Vec3::new(
                f(p + Vec3::X * h) - f(p - Vec3::X * h),
                f(p + Vec3::Y * h) - f(p - Vec3::Y * h),
                f(p + Vec3::Z * h) - f(p - Vec3::Z * h),
            ) / (2.0 * h)
        }
        NormalMethod::Tetrahedron => {
            let k0 = Vec3::new(1.0, -1.0, -1.0);
            let k1 = Vec3::new(-1.0, -1.0, 1.0);
            let k2 = Vec3::new(-1.0, 1.0, -1.0);
            let k3 = Vec3::new(1.0, 1.0, 1.0);
            (k0 * f(p + k0 * h) + k1 * f(p + k1 * h) + k2 * f(p + k2 * h) + k3 * f(p + k3 * h))
                / (4.0 * h)
        }
    }
}

/// The unit surface normal of `sdf` at `p`, or `fallback` where the gradient vanishes or is
/// not finite. A good fallback for a shaded hit is `-ray.dir` (facing the viewer).
#[inline]
#[must_use]
pub fn normal<S: Sdf + ?Sized>(
    sdf: &S,
    p: Vec3,
    method: NormalMethod,
    h: f32,
    fallback: Vec3,
) -> Vec3 {
    let g = gradient(sdf, p, method, h);
    let len2 = g.length_squared();
    if len2 > 1e-12 && len2.is_finite() {
        g / len2.sqrt()
    } else {
        fallback
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{sd_box, sd_sphere};

    #[test]
    fn sphere_normals_point_outward_for_every_method() {
        let s = |p: Vec3| sd_sphere(p, 1.0);
        let p = Vec3::new(0.3, -0.5, 0.7).normalize();
        for m in [
            NormalMethod::Forward,
            NormalMethod::Central,
            NormalMethod::Tetrahedron,
        ] {
            let n = normal(&s, p, m, DEFAULT_NORMAL_STEP, Vec3::Y);
            assert!(n.dot(p) > 0.9999, "{m:?}: {n}");
        }
    }

    #[test]
    fn vanishing_gradient_falls_back() {
        let sheet = |p: Vec3| p.y.abs();
        let n = normal(&sheet, Vec3::ZERO, NormalMethod::Central, 1e-3, -Vec3::Z);
        assert_eq!(n, -Vec3::Z);
        let n = normal(
            &sheet,
            Vec3::ZERO,
            NormalMethod::Tetrahedron,
            1e-3,
            -Vec3::Z,
        );
        assert!(n.is_finite() && (n.length() - 1.0).abs() < 1e-5);
    }

    #[test]
    fn box_corner_normal_is_finite_and_diagonal() {
        let b = |p: Vec3| sd_box(p, Vec3::ONE);
        let n = normal(&b, Vec3::ONE, NormalMethod::Central, 1e-3, Vec3::Y);
        assert!(n.is_finite());
        assert!(n.dot(Vec3::ONE.normalize()) > 0.9, "{n}");
    }
}
