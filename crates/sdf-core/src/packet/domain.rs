//! Eight-lane versions of the operators on space in [`crate::domain`] (and of the primitives
//! part 2's scenes need beyond [`super::primitives`]), plus [`SampleX8`], a distance with its
//! material in each lane.
//!
//! As in [`super::primitives`], each function repeats the scalar function's operations in the
//! same order, so every lane equals the scalar result bit for bit (for finite input). What
//! has no cheap lane-wise form of the same bits (the `sin_cos` of twist and bend, the
//! `atan2` of polar repetition) is computed lane by lane with the scalar call itself.

use glam::{BVec3, Vec3};
use wide::{CmpGt, CmpLt};

use super::vec::{round_x8, Vec3x8, F8, LANES};
use crate::sdf::MaterialId;

/// A distance and a material id per lane; [`SampleX8::union`] is [`crate::Sample::union`]
/// lane-wise (the nearer one, the first on a tie).
#[derive(Clone, Copy, Debug)]
pub struct SampleX8 {
    /// The distances.
    pub distance: F8,
    /// The material ids, as floats (exact for every `u16`).
    pub material: F8,
}

impl SampleX8 {
    /// Distance `distance` with material `id` in every lane.
    #[inline]
    #[must_use]
    pub fn new(distance: F8, id: MaterialId) -> SampleX8 {
        SampleX8 {
            distance,
            material: F8::splat(f32::from(id)),
        }
    }

    /// Lane-wise [`crate::Sample::union`]: `other` where it is strictly nearer.
    #[inline]
    #[must_use]
    pub fn union(self, other: SampleX8) -> SampleX8 {
        let nearer = other.distance.cmp_lt(self.distance);
        SampleX8 {
            // `minps(other, self)` is `other < self ? other : self`: the same bits as the
            // blend (NaN and signed zeros included), one instruction.
            distance: other.distance.fast_min(self.distance),
            material: nearer.blend(other.material, self.material),
        }
    }

    /// `near` where `far_mask` is clear, `self` (the far stand-in) where it is set: the
    /// lane-wise form of a scalar `if bound > margin { return bound } ...`.
    #[inline]
    #[must_use]
    pub fn or_near(self, far_mask: F8, near: SampleX8) -> SampleX8 {
        SampleX8 {
            distance: far_mask.blend(self.distance, near.distance),
            material: far_mask.blend(self.material, near.material),
        }
    }

    /// The material ids lane by lane.
    #[inline]
    #[must_use]
    pub fn materials(self) -> [MaterialId; LANES] {
        self.material.to_array().map(|x| x as MaterialId)
    }
}

/// `f32::clamp(x, lo, hi)` lane-wise, with its comparisons (so `-0.0` stays `-0.0`).
#[inline]
fn clamp_x8(x: F8, lo: f32, hi: f32) -> F8 {
    let (lo, hi) = (F8::splat(lo), F8::splat(hi));
    let x = x.cmp_lt(lo).blend(lo, x);
    x.cmp_gt(hi).blend(hi, x)
}

/// One axis of [`crate::domain::op_repeat`]: `x - period · round(x / period)`, or `x`
/// unchanged for a period that is not positive.
#[inline]
fn repeat_axis(x: F8, period: f32) -> F8 {
    if period > 0.0 {
        let s = F8::splat(period);
        x - s * round_x8(x / s)
    } else {
        x
    }
}

/// Lane-wise [`crate::domain::op_repeat`].
#[inline]
#[must_use]
pub fn op_repeat_x8(p: Vec3x8, period: Vec3) -> Vec3x8 {
    Vec3x8 {
        x: repeat_axis(p.x, period.x),
        y: repeat_axis(p.y, period.y),
        z: repeat_axis(p.z, period.z),
    }
}

/// Lane-wise [`crate::domain::repeat_cell`].
#[inline]
#[must_use]
pub fn repeat_cell_x8(p: Vec3x8, period: Vec3) -> Vec3x8 {
    let cell = |x: F8, period: f32| {
        if period > 0.0 {
            round_x8(x / F8::splat(period))
        } else {
            F8::ZERO
        }
    };
    Vec3x8 {
        x: cell(p.x, period.x),
        y: cell(p.y, period.y),
        z: cell(p.z, period.z),
    }
}

/// Lane-wise [`crate::domain::op_repeat_limited`].
#[inline]
#[must_use]
pub fn op_repeat_limited_x8(p: Vec3x8, period: Vec3, limit: Vec3) -> Vec3x8 {
    let axis = |x: F8, period: f32, limit: f32| {
        if period > 0.0 {
            let s = F8::splat(period);
            // glam's `clamp` is `max(min).min(max)`.
            let cell = round_x8(x / s)
                .fast_max(F8::splat(-limit))
                .fast_min(F8::splat(limit));
            x - s * cell
        } else {
            x
        }
    };
    Vec3x8 {
        x: axis(p.x, period.x, limit.x),
        y: axis(p.y, period.y, limit.y),
        z: axis(p.z, period.z, limit.z),
    }
}

/// Lane-wise [`crate::domain::op_mirror`].
#[inline]
#[must_use]
pub fn op_mirror_x8(p: Vec3x8, axes: BVec3) -> Vec3x8 {
    Vec3x8 {
        x: if axes.x { p.x.abs() } else { p.x },
        y: if axes.y { p.y.abs() } else { p.y },
        z: if axes.z { p.z.abs() } else { p.z },
    }
}

/// Lane-wise [`crate::domain::op_plane_fold`].
#[inline]
#[must_use]
pub fn op_plane_fold_x8(p: Vec3x8, n: Vec3, offset: f32) -> Vec3x8 {
    let s = F8::splat(2.0) * (Vec3x8::splat(n).dot(p) - F8::splat(offset)).fast_min(F8::ZERO);
    Vec3x8 {
        x: p.x - s * F8::splat(n.x),
        y: p.y - s * F8::splat(n.y),
        z: p.z - s * F8::splat(n.z),
    }
}

/// Lane-wise [`crate::domain::op_fold_tetra`].
#[inline]
#[must_use]
pub fn op_fold_tetra_x8(p: Vec3x8) -> Vec3x8 {
    const S: f32 = std::f32::consts::FRAC_1_SQRT_2;
    let p = op_plane_fold_x8(p, Vec3::new(S, S, 0.0), 0.0);
    let p = op_plane_fold_x8(p, Vec3::new(S, 0.0, S), 0.0);
    op_plane_fold_x8(p, Vec3::new(0.0, S, S), 0.0)
}

/// [`crate::domain::op_polar`] of each lane (its `atan2`, `cos` and `sin` are the scalar
/// calls, lane by lane).
#[inline]
#[must_use]
pub fn op_polar_x8(p: Vec3x8, n: u32) -> Vec3x8 {
    Vec3x8::from_lanes(&p.to_lanes().map(|q| crate::domain::op_polar(q, n)))
}

/// `(sin, cos)` of each lane of `angle` by the scalar `sin_cos`, for the lanes in `wanted`
/// (bit `i`); the other lanes get `(0, 1)`.
#[inline]
fn sin_cos_lanes(angle: F8, wanted: u32) -> (F8, F8) {
    let a = angle.to_array();
    let mut s = [0.0_f32; LANES];
    let mut c = [1.0_f32; LANES];
    for i in 0..LANES {
        if wanted & (1 << i) != 0 {
            (s[i], c[i]) = a[i].sin_cos();
        }
    }
    (F8::from(s), F8::from(c))
}

/// Lane-wise [`crate::domain::dom_twist`] for the lanes in `wanted` (bit `i`; the others are
/// left unrotated): the angle `k · y` lane-wise, its `sin_cos` per lane.
#[inline]
#[must_use]
pub fn dom_twist_x8(p: Vec3x8, k: f32, wanted: u32) -> Vec3x8 {
    let (s, c) = sin_cos_lanes(F8::splat(k) * p.y, wanted);
    Vec3x8 {
        x: c * p.x - s * p.z,
        y: p.y,
        z: s * p.x + c * p.z,
    }
}

/// Lane-wise [`crate::domain::dom_bend`] for the lanes in `wanted` (bit `i`).
#[inline]
#[must_use]
pub fn dom_bend_x8(p: Vec3x8, k: f32, wanted: u32) -> Vec3x8 {
    let (s, c) = sin_cos_lanes(F8::splat(k) * p.x, wanted);
    Vec3x8 {
        x: c * p.x - s * p.y,
        y: s * p.x + c * p.y,
        z: p.z,
    }
}

/// Lane-wise [`crate::primitives::sd_capsule`] (exact).
#[inline]
#[must_use]
pub fn sd_capsule_x8(p: Vec3x8, a: Vec3, b: Vec3, r: f32) -> F8 {
    let pa = p - a;
    let ba = b - a;
    let len2 = ba.length_squared();
    let h = if len2 > 0.0 {
        clamp_x8(pa.dot(Vec3x8::splat(ba)) / F8::splat(len2), 0.0, 1.0)
    } else {
        F8::ZERO
    };
    let d = Vec3x8 {
        x: pa.x - F8::splat(ba.x) * h,
        y: pa.y - F8::splat(ba.y) * h,
        z: pa.z - F8::splat(ba.z) * h,
    };
    d.length() - F8::splat(r)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::domain::{
        dom_bend, dom_twist, op_fold_tetra, op_mirror, op_plane_fold, op_polar, op_repeat,
        op_repeat_limited, repeat_cell,
    };
    use crate::primitives::sd_capsule;
    use proptest::prelude::*;

    fn lanes(seed: [f32; 24]) -> [Vec3; 8] {
        std::array::from_fn(|i| Vec3::new(seed[3 * i], seed[3 * i + 1], seed[3 * i + 2]))
    }

    fn same3(
        x8: Vec3x8,
        scalar: impl Fn(Vec3) -> Vec3,
        p: &[Vec3; 8],
    ) -> Result<(), TestCaseError> {
        let got = x8.to_lanes();
        for (i, q) in p.iter().enumerate() {
            let want = scalar(*q);
            for (g, w) in got[i].to_array().iter().zip(want.to_array()) {
                prop_assert_eq!(g.to_bits(), w.to_bits(), "lane {} at {}", i, q);
            }
        }
        Ok(())
    }

    proptest! {
        #[test]
        fn every_lane_equals_the_scalar_operator(seed in prop::array::uniform24(-6.0f32..6.0)) {
            let p = lanes(seed);
            let v = Vec3x8::from_lanes(&p);
            let period = Vec3::new(1.6, 0.0, 0.7);
            let limit = Vec3::new(2.0, 0.0, 1.0);
            same3(op_repeat_x8(v, period), |q| op_repeat(q, period), &p)?;
            same3(repeat_cell_x8(v, period), |q| repeat_cell(q, period), &p)?;
            same3(op_repeat_limited_x8(v, period, limit), |q| op_repeat_limited(q, period, limit), &p)?;
            let axes = BVec3::new(true, false, true);
            same3(op_mirror_x8(v, axes), |q| op_mirror(q, axes), &p)?;
            let n = Vec3::new(0.6, 0.0, 0.8);
            same3(op_plane_fold_x8(v, n, 0.3), |q| op_plane_fold(q, n, 0.3), &p)?;
            same3(op_fold_tetra_x8(v), op_fold_tetra, &p)?;
            same3(op_polar_x8(v, 8), |q| op_polar(q, 8), &p)?;
            same3(dom_twist_x8(v, 2.5, 0xFF), |q| dom_twist(q, 2.5), &p)?;
            same3(dom_bend_x8(v, 0.6, 0xFF), |q| dom_bend(q, 0.6), &p)?;
            let (a, b) = (Vec3::new(0.0, 0.3, 0.0), Vec3::new(1.3, 1.6, 0.7));
            let got = sd_capsule_x8(v, a, b, 0.18).to_array();
            for (i, q) in p.iter().enumerate() {
                prop_assert_eq!(got[i].to_bits(), sd_capsule(*q, a, b, 0.18).to_bits());
            }
            let got = sd_capsule_x8(v, a, a, 0.3).to_array();
            for (i, q) in p.iter().enumerate() {
                prop_assert_eq!(got[i].to_bits(), sd_capsule(*q, a, a, 0.3).to_bits());
            }
        }
    }

    #[test]
    fn union_takes_the_first_on_a_tie_like_sample_union() {
        let a = SampleX8::new(F8::from([1.0, 2.0, 3.0, 0.0, 1.0, 1.0, 1.0, 1.0]), 1);
        let b = SampleX8::new(F8::from([1.0, 1.0, 4.0, -0.0, 1.0, 1.0, 1.0, 0.5]), 2);
        assert_eq!(a.union(b).materials(), [1, 2, 1, 1, 1, 1, 1, 2]);
        // The distance is exactly `Sample::union`'s, signed zeros and NaN included.
        let c = SampleX8::new(F8::from([f32::NAN, 1.0, -0.0, 0.0, 2.0, 2.0, 2.0, 2.0]), 3);
        let d = SampleX8::new(F8::from([1.0, f32::NAN, 0.0, -0.0, 2.0, 2.0, 2.0, 2.0]), 4);
        let (cd, cs, ds) = (c.union(d), c.distance.to_array(), d.distance.to_array());
        for (i, got) in cd.distance.to_array().iter().enumerate() {
            let want = crate::Sample::new(cs[i], 3).union(crate::Sample::new(ds[i], 4));
            assert_eq!(got.to_bits(), want.distance.to_bits(), "lane {i}");
            assert_eq!(cd.materials()[i], want.material, "lane {i}");
        }
    }
}
