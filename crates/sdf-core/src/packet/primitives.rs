//! Eight-lane versions of the primitives in [`crate::primitives`]: the same formulas, with
//! the operations in the same order, so each lane equals the scalar function bit for bit
//! (for finite input). Exactness (exact or bound) is that of the scalar function.

use glam::Vec3;

use super::vec::{Vec3x8, F8};

/// Lane-wise [`crate::primitives::sd_plane`] (exact): `p.y - height`.
#[inline]
#[must_use]
pub fn sd_plane_x8(p: Vec3x8, height: f32) -> F8 {
    p.y - F8::splat(height)
}

/// Lane-wise [`crate::primitives::sd_sphere`] (exact): `|p| - r`.
#[inline]
#[must_use]
pub fn sd_sphere_x8(p: Vec3x8, r: f32) -> F8 {
    p.length() - F8::splat(r)
}

/// The union (`min`) of [`sd_sphere_x8`] over balls of one radius `r` at `centres`, bit for
/// bit, with one square root: `sqrt(x) - r` is a monotone function of `x` (both operations
/// are correctly rounded, so never decreasing), and a monotone function commutes with `min`,
/// so the nearest ball's distance is that of the smallest squared length (exact: each ball
/// is). For finite input, as the primitives are.
#[inline]
#[must_use]
pub fn sd_spheres_x8(p: Vec3x8, centres: &[Vec3], r: f32) -> F8 {
    let mut squared = F8::splat(f32::INFINITY);
    for &c in centres {
        let q = p - c;
        squared = squared.fast_min(q.dot(q));
    }
    squared.sqrt() - F8::splat(r)
}

/// Lane-wise [`crate::primitives::sd_box`] (exact).
#[inline]
#[must_use]
pub fn sd_box_x8(p: Vec3x8, b: Vec3) -> F8 {
    let q = p.abs() - b;
    q.max_scalar(0.0).length() + q.max_element().fast_min(F8::ZERO)
}

/// Lane-wise [`crate::primitives::sd_round_box`] (exact).
#[inline]
#[must_use]
pub fn sd_round_box_x8(p: Vec3x8, b: Vec3, r: f32) -> F8 {
    sd_box_x8(p, b - Vec3::splat(r)) - F8::splat(r)
}

/// Lane-wise [`crate::primitives::sd_torus`] (exact).
#[inline]
#[must_use]
pub fn sd_torus_x8(p: Vec3x8, major: f32, minor: f32) -> F8 {
    let a = (p.x * p.x + p.z * p.z).sqrt() - F8::splat(major);
    (a * a + p.y * p.y).sqrt() - F8::splat(minor)
}

/// Lane-wise [`crate::primitives::sd_capped_cylinder`] (exact).
#[inline]
#[must_use]
pub fn sd_capped_cylinder_x8(p: Vec3x8, r: f32, h: f32) -> F8 {
    let dx = (p.x * p.x + p.z * p.z).sqrt().abs() - F8::splat(r);
    let dy = p.y.abs() - F8::splat(h);
    let mx = dx.fast_max(F8::ZERO);
    let my = dy.fast_max(F8::ZERO);
    dx.fast_max(dy).fast_min(F8::ZERO) + (mx * mx + my * my).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{
        sd_box, sd_capped_cylinder, sd_plane, sd_round_box, sd_sphere, sd_torus,
    };
    use proptest::prelude::*;

    fn lanes(seed: [f32; 24]) -> [Vec3; 8] {
        std::array::from_fn(|i| Vec3::new(seed[3 * i], seed[3 * i + 1], seed[3 * i + 2]))
    }

    fn same(x8: F8, scalar: impl Fn(Vec3) -> f32, p: &[Vec3; 8]) -> Result<(), TestCaseError> {
        let got = x8.to_array();
        for (i, q) in p.iter().enumerate() {
            let want = scalar(*q);
            prop_assert_eq!(got[i].to_bits(), want.to_bits(), "lane {} at {}", i, q);
        }
        Ok(())
    }

    #[test]
    fn one_root_for_many_balls_keeps_ties_and_near_ties() {
        // Points equally far from two balls, and a hair nearer to either: squared lengths
        // that differ in the last bits while their roots round to the same distance.
        let c = [Vec3::new(-1.0, 0.0, 0.0), Vec3::new(1.0, 0.0, 0.0)];
        let p: [Vec3; 8] = std::array::from_fn(|i| {
            Vec3::new(
                (i as f32 - 3.5) * 1e-7,
                0.3 + i as f32,
                2.0 - 0.1 * i as f32,
            )
        });
        let got = sd_spheres_x8(Vec3x8::from_lanes(&p), &c, 0.25).to_array();
        for (i, q) in p.iter().enumerate() {
            let want = sd_sphere(*q - c[0], 0.25).min(sd_sphere(*q - c[1], 0.25));
            assert_eq!(got[i].to_bits(), want.to_bits(), "lane {i}");
        }
        // One ball: the primitive itself.
        let one = sd_spheres_x8(Vec3x8::from_lanes(&p), &c[..1], 0.25);
        let want = sd_sphere_x8(Vec3x8::from_lanes(&p) - c[0], 0.25);
        assert_eq!(
            one.to_array().map(f32::to_bits),
            want.to_array().map(f32::to_bits)
        );
    }

    proptest! {
        #[test]
        fn every_lane_equals_the_scalar_primitive(seed in prop::array::uniform24(-4.0f32..4.0)) {
            let p = lanes(seed);
            let v = Vec3x8::from_lanes(&p);
            let b = Vec3::new(0.7, 0.4, 1.1);
            same(sd_plane_x8(v, 0.3), |q| sd_plane(q, 0.3), &p)?;
            same(sd_sphere_x8(v, 1.2), |q| sd_sphere(q, 1.2), &p)?;
            same(sd_box_x8(v, b), |q| sd_box(q, b), &p)?;
            let c = [Vec3::new(0.5, -1.0, 2.0), Vec3::ZERO, Vec3::new(-2.5, 1.5, 0.25)];
            let union = |q: Vec3| c.iter().fold(f32::MAX, |d, c| d.min(sd_sphere(q - *c, 0.7)));
            same(sd_spheres_x8(v, &c, 0.7), union, &p)?;
            same(sd_round_box_x8(v, b, 0.2), |q| sd_round_box(q, b, 0.2), &p)?;
            same(sd_torus_x8(v, 1.0, 0.3), |q| sd_torus(q, 1.0, 0.3), &p)?;
            same(sd_capped_cylinder_x8(v, 0.45, 1.4), |q| sd_capped_cylinder(q, 0.45, 1.4), &p)?;
        }
    }
}
