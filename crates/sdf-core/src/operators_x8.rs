//! The smooth operators of [`crate::operators`] for eight distances at once, in SIMD lanes.
//!
//! The scalar functions stay the definition: each lane repeats their operations in the same
//! order, so lane `i` of [`op_smooth_union_with_x8`] equals
//! [`op_smooth_union_with`](crate::operators::op_smooth_union_with)`(kind, a[i], b[i], k)` bit
//! for bit for finite inputs (tested below; the sharp packet paths make the same assumption of
//! their `min`). The kind and `k` are the same for every lane (a scene's settings), so the
//! `match` is taken once per call, not per lane. The transcendental parts (`exp2` and `ln_1p`
//! of the exponential, `hypot` of the root and the round fillet) are the scalar library calls,
//! lane by lane: a polynomial in lanes would not round the same way.

use std::f32::consts::{FRAC_1_SQRT_2, LOG2_E};

use wide::{CmpGe, CmpGt, CmpLt};

use crate::operators::{smooth_k, SmoothKind};
use crate::packet::F8;

/// `f` applied to each lane (the scalar library call the definition makes).
#[inline(always)]
fn per_lane(x: F8, f: impl Fn(f32) -> f32) -> F8 {
    F8::from(x.to_array().map(f))
}

/// `op_smooth_union_with(kind, a, b, k)` lane-wise: the smooth union of two distances.
/// **Bound** as the scalar function is (see [`SmoothKind::lipschitz`]).
#[inline]
#[must_use]
pub fn op_smooth_union_with_x8(kind: SmoothKind, a: F8, b: F8, k: f32) -> F8 {
    // `b.fast_min(a)` is `a` where the two are equal (`+0` and `−0`), as the scalar `a.min(b)`
    // compiles (`minps` gives its second operand on a tie).
    let m = b.fast_min(a);
    if !smooth_k(k) {
        return m;
    }
    let kk = F8::splat(k);
    match kind {
        SmoothKind::Quadratic => {
            let h = (kk - (a - b).abs()).fast_max(F8::ZERO) / kk;
            m - h * h * kk * F8::splat(0.25)
        }
        SmoothKind::Cubic => {
            let h = (kk - (a - b).abs()).fast_max(F8::ZERO) / kk;
            m - h * h * h * kk * F8::splat(1.0 / 6.0)
        }
        SmoothKind::Exponential => {
            let c = 0.25 * k;
            let x = -(a - b).abs() / F8::splat(c);
            let soft = per_lane(x, |x| x.exp2().ln_1p());
            m - F8::splat(c) * soft * F8::splat(LOG2_E)
        }
        SmoothKind::Root => {
            let c = 0.5 * k;
            let x = (a - b).abs();
            let den = per_lane(x, |x| x.hypot(c)) + x;
            let blended = m - F8::splat(0.5 * c * c) / den;
            // The scalar form keeps `min` where `|a − b|` is not finite or the denominator
            // is not positive.
            let finite = x.cmp_lt(F8::splat(f32::INFINITY));
            (finite & den.cmp_gt(F8::ZERO)).blend(blended, m)
        }
        SmoothKind::Round => {
            // Only lanes with both inputs below `k` are on the fillet; the others keep `min`,
            // and when no lane is on it, no `hypot` is taken.
            let sharp = a.cmp_ge(kk) | b.cmp_ge(kk);
            let on = !sharp.move_mask() as u32 & 0xff;
            if on == 0 {
                return m;
            }
            let (ka, kb) = ((kk - a).to_array(), (kk - b).to_array());
            let len = F8::from(std::array::from_fn::<f32, 8, _>(|i| {
                if on & (1 << i) != 0 {
                    ka[i].hypot(kb[i])
                } else {
                    0.0
                }
            }));
            sharp.blend(m, (kk - len).fast_min(m))
        }
        SmoothKind::Chamfer => m.fast_min((a + b - kk) * F8::splat(FRAC_1_SQRT_2)),
    }
}

/// `op_smooth_intersect_with(kind, a, b, k)` lane-wise: `−smin(−a, −b, k)`. **Bound**.
#[inline]
#[must_use]
pub fn op_smooth_intersect_with_x8(kind: SmoothKind, a: F8, b: F8, k: f32) -> F8 {
    if !smooth_k(k) {
        // `a` on a tie of `±0`, as the scalar `a.max(b)` (see the union).
        return b.fast_max(a);
    }
    -op_smooth_union_with_x8(kind, -a, -b, k)
}

/// `op_smooth_subtract_with(kind, keep, remove, k)` lane-wise: `keep − remove`. **Bound**.
#[inline]
#[must_use]
pub fn op_smooth_subtract_with_x8(kind: SmoothKind, keep: F8, remove: F8, k: f32) -> F8 {
    op_smooth_intersect_with_x8(kind, keep, -remove, k)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::operators::{
        op_smooth_intersect_with, op_smooth_subtract_with, op_smooth_union_with,
    };
    use proptest::prelude::*;

    type Lanes = fn(SmoothKind, F8, F8, f32) -> F8;
    type Scalar = fn(SmoothKind, f32, f32, f32) -> f32;

    /// The three operators, lane form and scalar definition.
    const OPERATORS: [(&str, Lanes, Scalar); 3] = [
        ("union", op_smooth_union_with_x8, op_smooth_union_with),
        (
            "intersect",
            op_smooth_intersect_with_x8,
            op_smooth_intersect_with,
        ),
        (
            "subtract",
            op_smooth_subtract_with_x8,
            op_smooth_subtract_with,
        ),
    ];

    fn check(kind: SmoothKind, a: [f32; 8], b: [f32; 8], k: f32) -> Result<(), TestCaseError> {
        for (name, lanes, scalar) in OPERATORS {
            let got = lanes(kind, F8::from(a), F8::from(b), k).to_array();
            for i in 0..8 {
                let want = scalar(kind, a[i], b[i], k);
                prop_assert_eq!(
                    got[i].to_bits(),
                    want.to_bits(),
                    "{} {:?} {} {} {}",
                    name,
                    kind,
                    a[i],
                    b[i],
                    k
                );
            }
        }
        Ok(())
    }

    proptest! {
        #[test]
        fn every_lane_equals_the_scalar_operator(
            a in prop::array::uniform8(-3.0f32..3.0),
            b in prop::array::uniform8(-3.0f32..3.0),
            k in prop::sample::select(vec![0.0f32, 1e-3, 0.1, 0.2, 0.5, 2.0, -1.0]),
            kind in prop::sample::select(SmoothKind::ALL.to_vec()),
        ) {
            check(kind, a, b, k)?;
        }
    }

    #[test]
    fn edges_equal_the_scalar_operator() {
        // Equal inputs, inputs at and beyond k, huge and infinite distances (far from a
        // shape the bound can be `f32::MAX`), a k that is not finite.
        let a = [
            0.0,
            0.2,
            0.2,
            1e30,
            f32::MAX,
            f32::INFINITY,
            -f32::INFINITY,
            0.1,
        ];
        let b = [0.0, 0.2, 0.1999, -1e30, 1.0, 1.0, 2.0, f32::INFINITY];
        for kind in SmoothKind::ALL {
            for k in [0.2, f32::INFINITY, f32::NAN] {
                check(kind, a, b, k).unwrap();
                check(kind, b, a, k).unwrap();
            }
        }
    }
}
