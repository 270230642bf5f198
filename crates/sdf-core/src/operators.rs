//! Combining distances (slide ⑧ "Boolesche Operationen").
//!
//! The operators work on plain `f32` distances, so they serve 2D and 3D alike. hg_sdf's rule
//! applies: stay Lipschitz. `min` of two exact SDFs is exact outside both shapes and a bound
//! inside; `max` (intersection, subtraction) is only a bound in general. The march stays safe
//! with bounds; it just takes more steps near the removed parts. Domain operators (`op_repeat`)
//! transform the point instead of the distance.

use glam::Vec3;

/// Union `A ∪ B`: `min(a, b)`. Exact outside both shapes, a bound inside.
#[inline]
#[must_use]
pub fn op_union(a: f32, b: f32) -> f32 {
    a.min(b)
}

/// Intersection `A ∩ B`: `max(a, b)`. **Bound.**
#[inline]
#[must_use]
pub fn op_intersect(a: f32, b: f32) -> f32 {
    a.max(b)
}

/// Subtraction `keep − remove`: the shape `keep` with `remove` cut out, `max(keep, -remove)`.
/// **Bound.**
///
/// The slide writes `opSubtract: A - B = max(-A, B)`, which removes *A from B*: the slide's
/// `A` is our `remove`, its `B` our `keep`. Named arguments keep the order from being misread.
#[inline]
#[must_use]
pub fn op_subtract(keep: f32, remove: f32) -> f32 {
    keep.max(-remove)
}

/// Smooth union (iq's quadratic polynomial smooth minimum) blending over a width `k`:
/// with `h = max(k - |a - b|, 0) / k`, `min(a, b) - h² k / 4`. **Bound** (the blend only
/// lowers the distance). `k <= 0` is the sharp union `min(a, b)`, never NaN.
#[inline]
#[must_use]
pub fn op_smooth_union(a: f32, b: f32, k: f32) -> f32 {
    if !(k > 0.0) {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// Infinite domain repetition: fold `p` into the cell of size `period` around the origin,
/// `p - period · round(p / period)`. A shape evaluated at the result repeats forever. The
/// distance stays a bound as long as the shape fits inside half a cell (it only sees the
/// nearest copy). A zero period component leaves that axis unrepeated.
#[inline]
#[must_use]
pub fn op_repeat(p: Vec3, period: Vec3) -> Vec3 {
    let safe = Vec3::select(period.cmpgt(Vec3::ZERO), period, Vec3::ONE);
    let folded = p - safe * (p / safe).round();
    Vec3::select(period.cmpgt(Vec3::ZERO), folded, p)
}

/// The cell index `op_repeat` folded `p` into: `round(p / period)` (0 on unrepeated axes).
#[inline]
#[must_use]
pub fn repeat_cell(p: Vec3, period: Vec3) -> Vec3 {
    let safe = Vec3::select(period.cmpgt(Vec3::ZERO), period, Vec3::ONE);
    Vec3::select(period.cmpgt(Vec3::ZERO), (p / safe).round(), Vec3::ZERO)
}

/// Limited repetition: copies only in cells `-limit ..= limit` on each axis,
/// `p - period · clamp(round(p / period), -limit, limit)`. A bound under the same condition
/// as [`op_repeat`].
#[inline]
#[must_use]
pub fn op_repeat_limited(p: Vec3, period: Vec3, limit: Vec3) -> Vec3 {
    let safe = Vec3::select(period.cmpgt(Vec3::ZERO), period, Vec3::ONE);
    let cell = (p / safe).round().clamp(-limit, limit);
    Vec3::select(period.cmpgt(Vec3::ZERO), p - safe * cell, p)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn subtract_removes_the_second_argument_from_the_first() {
        // A point inside `keep` but also inside `remove` is outside the result.
        let keep = -1.0;
        let remove = -0.5;
        assert!(op_subtract(keep, remove) > 0.0);
        // Inside keep, outside remove: still inside.
        assert!(op_subtract(-1.0, 0.5) < 0.0);
    }

    #[test]
    fn smooth_union_with_zero_k_is_min() {
        for (a, b) in [(0.3, -0.2), (1.0, 1.0), (-2.0, 5.0)] {
            assert_eq!(op_smooth_union(a, b, 0.0), a.min(b));
            assert_eq!(op_smooth_union(a, b, -1.0), a.min(b));
        }
        assert!(op_smooth_union(0.1, 0.1, 0.5) < 0.1);
        assert!(op_smooth_union(0.1, 0.1, f32::NAN).is_finite());
    }

    #[test]
    fn repetition_folds_into_the_cell() {
        let p = op_repeat(Vec3::new(2.3, -0.4, 7.0), Vec3::new(1.0, 1.0, 0.0));
        assert!((p - Vec3::new(0.3, -0.4, 7.0)).length() < 1e-5, "{p}");
        let cell = repeat_cell(Vec3::new(2.3, -0.6, 7.0), Vec3::new(1.0, 1.0, 0.0));
        assert_eq!(cell, Vec3::new(2.0, -1.0, 0.0));
        let q = op_repeat_limited(Vec3::new(5.2, 0.0, 0.0), Vec3::ONE, Vec3::splat(2.0));
        assert!((q.x - 3.2).abs() < 1e-5, "{q}");
    }
}
