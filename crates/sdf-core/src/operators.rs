//! Combining distances (slide ⑧ "Boolesche Operationen").
//!
//! The operators work on plain `f32` distances, so they serve 2D and 3D alike. hg_sdf's rule
//! applies: stay Lipschitz. `min` of two exact SDFs is exact outside both shapes and a bound
//! inside; `max` (intersection, subtraction) is only a bound in general. The march stays safe
//! with bounds; it just takes more steps near the removed parts.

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
}
