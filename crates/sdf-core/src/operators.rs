//! Combining distances (slide ⑧ "Boolesche Operationen").
//!
//! The operators work on plain `f32` distances, so they serve 2D and 3D alike. hg_sdf's rule
//! applies: stay Lipschitz. `min` of two exact SDFs is exact outside both shapes and a bound
//! inside; `max` (intersection, subtraction) is only a bound in general. The march stays safe
//! with bounds; it just takes more steps near the removed parts. Domain operators (`op_repeat`)
//! transform the point instead of the distance.
//!
//! Smooth variants ([`SmoothKind`], [`op_smooth_union_with`], [`op_smooth_subtract_with`],
//! [`op_smooth_intersect_with`]) blend the two shapes where they meet. `k` is the reach of the
//! blend: the polynomial ones and the round and chamfer fillets only act where both distances
//! (or their difference) are below `k`; the exponential and root ones act everywhere a
//! little and are scaled to lower the distance by `k / 4` where `a = b`, like the quadratic.
//! Every variant is total: `k <= 0`, `k` NaN or infinite give the sharp operator exactly.
//!
//! | variant | smooth union `smin(a, b, k)` | `smin(a, a, k)` | gradient | result |
//! | --- | --- | --- | --- | --- |
//! | quadratic | `h = max(k − \|a−b\|, 0) / k`; `min − h² k / 4` | `a − k/4` | ≤ 1 | bound |
//! | cubic | `h` as above; `min − h³ k / 6` | `a − k/6` | ≤ 1 | bound |
//! | exponential | `min − c · log2(1 + 2^(−\|a−b\| / c))`, `c = k / 4` | `a − k/4` | ≤ 1 | bound |
//! | root | `min − ½ (sqrt((a−b)² + c²) − \|a−b\|)`, `c = k / 2` | `a − k/4` | ≤ 1 | bound |
//! | round | `max(k, min) − length(max((k − a, k − b), 0))` | `a − (√2−1)(k−a)` for `a<k` | ≤ √(1 + cos θ) | bound where the surfaces meet at ≥ 90° |
//! | chamfer | `min(min, (a + b − k) · √½)` | `min(a, (2a − k) √½)` | ≤ √(1 + cos θ) | bound where the surfaces meet at ≥ 90° |
//!
//! (`θ` is the angle between the two gradients; for the round and chamfer fillets the gradient
//! exceeds 1 only where the two surfaces meet at less than 90°, i.e. the gradients point the
//! same way, up to √2 for parallel surfaces.) Where both inputs are negative the fillets give
//! the distance to the corner, `−length(a, b)` as `k → 0` (exact for perpendicular faces,
//! deeper than the true depth otherwise), not `min(a, b)`: only `k = 0` itself is sharp there. Smooth intersection is `−smin(−a, −b, k)`,
//! smooth subtraction `keep − remove` is the smooth intersection of `keep` and `−remove`;
//! both keep the gradient bound of their smooth minimum.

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
/// lowers the distance, and its gradient is a convex mix of the two). `k <= 0`, NaN or
/// infinite is the sharp union `min(a, b)`, never NaN.
#[inline]
#[must_use]
pub fn op_smooth_union(a: f32, b: f32, k: f32) -> f32 {
    if !smooth_k(k) {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// A sharp boolean operator, selectable at run time (chapter 6's O key).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum BoolOp {
    /// `A ∪ B`: `min(a, b)`.
    #[default]
    Union,
    /// `A − B` (keep `A`, remove `B`): `max(a, −b)`, [`op_subtract`].
    Subtract,
    /// `A ∩ B`: `max(a, b)`.
    Intersect,
}

impl BoolOp {
    /// All operators in the order the O key cycles them.
    pub const ALL: [BoolOp; 3] = [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect];

    /// The command-line name (`union`, `subtract`, `intersect`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            BoolOp::Union => "union",
            BoolOp::Subtract => "subtract",
            BoolOp::Intersect => "intersect",
        }
    }

    /// Parse a command-line name; the error lists the known names.
    pub fn parse(name: &str) -> Result<BoolOp, String> {
        Self::ALL
            .into_iter()
            .find(|o| o.name() == name)
            .ok_or_else(|| format!("unknown operator `{name}` (union, subtract, intersect)"))
    }

    /// The next operator in the O key's cycle.
    #[must_use]
    pub const fn next(self) -> BoolOp {
        match self {
            BoolOp::Union => BoolOp::Subtract,
            BoolOp::Subtract => BoolOp::Intersect,
            BoolOp::Intersect => BoolOp::Union,
        }
    }
}

impl BoolOp {
    /// `a` combined with `b` by this operator, sharp ([`op_union`], [`op_subtract`] keeping
    /// `a`, [`op_intersect`]).
    #[inline]
    #[must_use]
    pub fn apply(self, a: f32, b: f32) -> f32 {
        match self {
            BoolOp::Union => op_union(a, b),
            BoolOp::Subtract => op_subtract(a, b),
            BoolOp::Intersect => op_intersect(a, b),
        }
    }

    /// `a` combined with `b` by this operator with the smooth minimum `kind` over reach `k`
    /// (sharp for `k <= 0`).
    #[inline]
    #[must_use]
    pub fn apply_smooth(self, kind: SmoothKind, a: f32, b: f32, k: f32) -> f32 {
        match self {
            BoolOp::Union => op_smooth_union_with(kind, a, b, k),
            BoolOp::Subtract => op_smooth_subtract_with(kind, a, b, k),
            BoolOp::Intersect => op_smooth_intersect_with(kind, a, b, k),
        }
    }
}

/// Whether `k` asks for a blend at all (positive and finite); otherwise operators are sharp.
#[inline]
pub(crate) fn smooth_k(k: f32) -> bool {
    k > 0.0 && k.is_finite()
}

/// Which smooth minimum a smooth operator uses (iq's catalogue and hg_sdf's fillets).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum SmoothKind {
    /// iq's quadratic polynomial: `min − h² k / 4`, `h = max(k − |a−b|, 0) / k`. Bound.
    #[default]
    Quadratic,
    /// iq's cubic polynomial: `min − h³ k / 6` (C2-continuous). Bound.
    Cubic,
    /// iq's exponential: `min − c log2(1 + 2^(−|a−b|/c))`, `c = k/4`; acts everywhere. Bound.
    Exponential,
    /// iq's root (sqrt): `min − ½ (sqrt((a−b)² + c²) − |a−b|)`, `c = k/2`; acts everywhere. Bound.
    Root,
    /// hg_sdf `fOpUnionRound`: a circular fillet of radius `k`. Bound at right angles.
    Round,
    /// hg_sdf `fOpUnionChamfer`: a 45° chamfer of size `k`. Bound at right angles.
    Chamfer,
}

impl SmoothKind {
    /// Every variant, in the order the S key cycles them.
    pub const ALL: [SmoothKind; 6] = [
        SmoothKind::Quadratic,
        SmoothKind::Cubic,
        SmoothKind::Exponential,
        SmoothKind::Root,
        SmoothKind::Round,
        SmoothKind::Chamfer,
    ];

    /// The command-line name (`quadratic`, `cubic`, `exponential`, `root`, `round`, `chamfer`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            SmoothKind::Quadratic => "quadratic",
            SmoothKind::Cubic => "cubic",
            SmoothKind::Exponential => "exponential",
            SmoothKind::Root => "root",
            SmoothKind::Round => "round",
            SmoothKind::Chamfer => "chamfer",
        }
    }

    /// Parse a name; `none` (no smoothing) is `Ok(None)`. The error lists the known names.
    pub fn parse(name: &str) -> Result<Option<SmoothKind>, String> {
        if name == "none" {
            return Ok(None);
        }
        Self::ALL
            .into_iter()
            .find(|s| s.name() == name)
            .map(Some)
            .ok_or_else(|| {
                format!(
                    "unknown smooth variant `{name}` (none, quadratic, cubic, exponential, root, round, chamfer)"
                )
            })
    }

    /// The next variant after `current` in the S key's cycle: none, then [`Self::ALL`], then none.
    #[must_use]
    pub fn cycle(current: Option<SmoothKind>) -> Option<SmoothKind> {
        match current {
            None => Some(Self::ALL[0]),
            Some(s) => {
                let i = Self::ALL.iter().position(|&x| x == s).unwrap_or(0);
                Self::ALL.get(i + 1).copied()
            }
        }
    }

    /// Largest gradient length the union can have when `a` and `b` are 1-Lipschitz: 1 for iq's
    /// smooth minimums (a convex mix of the two gradients), √2 for the round and chamfer
    /// fillets (reached only where the two surfaces are parallel).
    #[must_use]
    pub fn lipschitz(self) -> f32 {
        match self {
            SmoothKind::Round | SmoothKind::Chamfer => std::f32::consts::SQRT_2,
            _ => 1.0,
        }
    }
}

/// Smooth union of `a` and `b` with the smooth minimum `kind` over a reach `k` (formulas in
/// the module table). Never above `min(a, b)`; **bound** (gradient ≤ 1) for iq's variants,
/// for round and chamfer where the surfaces meet at 90° or more ([`SmoothKind::lipschitz`]).
/// `k <= 0`, NaN or infinite is `min(a, b)` exactly.
#[inline]
#[must_use]
pub fn op_smooth_union_with(kind: SmoothKind, a: f32, b: f32, k: f32) -> f32 {
    if !smooth_k(k) {
        return a.min(b);
    }
    let m = a.min(b);
    match kind {
        SmoothKind::Quadratic => op_smooth_union(a, b, k),
        SmoothKind::Cubic => {
            let h = (k - (a - b).abs()).max(0.0) / k;
            m - h * h * h * k * (1.0 / 6.0)
        }
        SmoothKind::Exponential => {
            // -c log2(2^(-a/c) + 2^(-b/c)), written around the minimum so it cannot overflow.
            let c = 0.25 * k;
            m - c * (-(a - b).abs() / c).exp2().ln_1p() * std::f32::consts::LOG2_E
        }
        SmoothKind::Root => {
            // ½ (a + b − sqrt((a−b)² + c²)), written as min − ½ c² / (sqrt(..) + |a−b|), which
            // neither overflows nor cancels.
            let c = 0.5 * k;
            let x = (a - b).abs();
            if !x.is_finite() {
                return m;
            }
            let den = x.hypot(c) + x;
            if den > 0.0 {
                m - 0.5 * c * c / den
            } else {
                m
            }
        }
        SmoothKind::Round => {
            // max(k, min) − length(max((k − a, k − b), 0)). With one input at or beyond k
            // that is min(a, b) exactly; the `min` guards the last rounding bit.
            if a >= k || b >= k {
                return m;
            }
            (k - (k - a).hypot(k - b)).min(m)
        }
        SmoothKind::Chamfer => m.min((a + b - k) * std::f32::consts::FRAC_1_SQRT_2),
    }
}

/// Smooth intersection `A ∩ B`: `−smin(−a, −b, k)`. Never below `max(a, b)`; a **bound** like
/// [`op_intersect`] (gradient as [`op_smooth_union_with`]). `k <= 0`, NaN or infinite is
/// `max(a, b)` exactly.
#[inline]
#[must_use]
pub fn op_smooth_intersect_with(kind: SmoothKind, a: f32, b: f32, k: f32) -> f32 {
    if !smooth_k(k) {
        return a.max(b);
    }
    -op_smooth_union_with(kind, -a, -b, k)
}

/// Smooth subtraction `keep − remove`: the smooth intersection of `keep` and `−remove`,
/// `−smin(−keep, remove, k)`. Never below [`op_subtract`]; a **bound**. `k <= 0`, NaN or
/// infinite is `op_subtract(keep, remove)` exactly.
#[inline]
#[must_use]
pub fn op_smooth_subtract_with(kind: SmoothKind, keep: f32, remove: f32, k: f32) -> f32 {
    op_smooth_intersect_with(kind, keep, -remove, k)
}

/// Smooth subtraction with iq's quadratic smooth minimum: `op_smooth_subtract_with(Quadratic, ..)`.
#[inline]
#[must_use]
pub fn op_smooth_subtract(keep: f32, remove: f32, k: f32) -> f32 {
    op_smooth_subtract_with(SmoothKind::Quadratic, keep, remove, k)
}

/// Smooth intersection with iq's quadratic smooth minimum: `op_smooth_intersect_with(Quadratic, ..)`.
#[inline]
#[must_use]
pub fn op_smooth_intersect(a: f32, b: f32, k: f32) -> f32 {
    op_smooth_intersect_with(SmoothKind::Quadratic, a, b, k)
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

    /// A tiny deterministic generator (xorshift) for random samples.
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn range(&mut self, lo: f32, hi: f32) -> f32 {
            lo + (hi - lo) * self.next()
        }
        fn vec(&mut self, r: f32) -> Vec3 {
            Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
        }
    }

    type Op = fn(SmoothKind, f32, f32, f32) -> f32;
    type Sharp = fn(f32, f32) -> f32;
    const OPS: [(&str, Op, Sharp); 3] = [
        ("union", op_smooth_union_with, op_union),
        ("intersect", op_smooth_intersect_with, op_intersect),
        ("subtract", op_smooth_subtract_with, op_subtract),
    ];

    #[test]
    fn zero_negative_and_nan_k_are_the_sharp_operator_exactly() {
        let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
        for _ in 0..2000 {
            let (a, b) = (rng.range(-3.0, 3.0), rng.range(-3.0, 3.0));
            for kind in SmoothKind::ALL {
                for (name, smooth, sharp) in OPS {
                    for k in [0.0, -0.0, -1.0, f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
                        let s = smooth(kind, a, b, k);
                        assert_eq!(s.to_bits(), sharp(a, b).to_bits(), "{name} {kind:?} k={k}");
                    }
                }
            }
        }
        assert_eq!(op_smooth_subtract(1.0, 0.5, 0.0), op_subtract(1.0, 0.5));
        assert_eq!(op_smooth_intersect(1.0, 0.5, 0.0), op_intersect(1.0, 0.5));
    }

    #[test]
    fn smooth_unions_stay_below_min_and_intersections_above_max() {
        let mut rng = Rng(12345);
        for _ in 0..20_000 {
            let (a, b, k) = (
                rng.range(-4.0, 4.0),
                rng.range(-4.0, 4.0),
                rng.range(1e-4, 2.0),
            );
            for kind in SmoothKind::ALL {
                let u = op_smooth_union_with(kind, a, b, k);
                let i = op_smooth_intersect_with(kind, a, b, k);
                let s = op_smooth_subtract_with(kind, a, b, k);
                assert!(u.is_finite() && i.is_finite() && s.is_finite(), "{kind:?}");
                assert!(u <= a.min(b), "{kind:?} union {a} {b} {k}: {u}");
                assert!(i >= a.max(b), "{kind:?} intersect {a} {b} {k}: {i}");
                assert!(s >= op_subtract(a, b), "{kind:?} subtract {a} {b} {k}: {s}");
            }
        }
        // Far apart (|a − b| > k) the polynomial and fillet variants are sharp exactly.
        for kind in [
            SmoothKind::Quadratic,
            SmoothKind::Cubic,
            SmoothKind::Round,
            SmoothKind::Chamfer,
        ] {
            assert_eq!(op_smooth_union_with(kind, 1.0, 2.0, 0.5), 1.0, "{kind:?}");
        }
        // Where a = b the iq variants lower the distance by k/4 (cubic: k/6).
        for (kind, drop) in [
            (SmoothKind::Quadratic, 0.25),
            (SmoothKind::Cubic, 1.0 / 6.0),
            (SmoothKind::Exponential, 0.25),
            (SmoothKind::Root, 0.25),
        ] {
            let d = 1.0 - op_smooth_union_with(kind, 1.0, 1.0, 0.8);
            assert!((d - drop * 0.8).abs() < 1e-5, "{kind:?}: {d}");
        }
    }

    #[test]
    fn smooth_operators_are_continuous_and_k_to_zero_is_sharp() {
        for kind in SmoothKind::ALL {
            for (name, smooth, sharp) in OPS {
                // Walk a across b: no jump between neighbouring samples (gradient ≤ √2).
                let (b, k) = (0.3, 0.5);
                let step = 1e-3;
                let mut prev = smooth(kind, -2.0, b, k);
                let mut a = -2.0;
                while a < 2.0 {
                    a += step;
                    let v = smooth(kind, a, b, k);
                    assert!(
                        (v - prev).abs() <= kind.lipschitz() * step * 1.01 + 1e-6,
                        "{name} {kind:?} jumps at a = {a}: {prev} -> {v}"
                    );
                    prev = v;
                }
                // Shrinking k converges to the sharp operator (within k). The fillets do so only
                // where their smooth minimum sees an input >= 0: inside both operands they
                // give the corner distance `-length(a, b)` (see the module table).
                for k in [1e-2f32, 1e-4, 1e-6] {
                    for (a, b) in [
                        (0.3, 0.3),
                        (0.3, -0.2),
                        (-1.0, 2.0),
                        (-0.3, -0.2),
                        (0.1, 0.2),
                    ] {
                        let (sa, sb) = match name {
                            "union" => (a, b),
                            "intersect" => (-a, -b),
                            _ => (-a, b),
                        };
                        if kind.lipschitz() > 1.0 && sa < 0.0 && sb < 0.0 {
                            continue;
                        }
                        let d = (smooth(kind, a, b, k) - sharp(a, b)).abs();
                        assert!(d <= k, "{name} {kind:?} k={k}: off by {d}");
                    }
                }
            }
        }
    }

    #[test]
    fn smooth_operators_keep_the_gradient_bound_on_random_samples() {
        // Two exact SDFs meeting at all kinds of angles: a sphere and a box.
        let sphere = |p: Vec3| (p - Vec3::new(0.4, 0.1, 0.0)).length() - 0.8;
        let cube = |p: Vec3| crate::primitives::sd_box(p, Vec3::new(0.7, 0.5, 0.6));
        let mut rng = Rng(777);
        for kind in SmoothKind::ALL {
            for (name, smooth, _) in OPS {
                let f = |p: Vec3| smooth(kind, sphere(p), cube(p), 0.6);
                let mut worst = 0.0f32;
                for _ in 0..20_000 {
                    let p = rng.vec(2.0);
                    let q = p + rng.vec(0.05);
                    let dist = (p - q).length();
                    if dist < 1e-4 {
                        continue;
                    }
                    worst = worst.max((f(p) - f(q)).abs() / dist);
                }
                assert!(
                    worst <= kind.lipschitz() * 1.001 + 1e-3,
                    "{name} {kind:?}: Lipschitz ratio {worst}"
                );
            }
        }
        // On the operator itself: iq's variants never change by more than the larger input
        // change (a convex mix of the inputs' changes).
        for kind in [
            SmoothKind::Quadratic,
            SmoothKind::Cubic,
            SmoothKind::Exponential,
            SmoothKind::Root,
        ] {
            for _ in 0..20_000 {
                let (a, b) = (rng.range(-2.0, 2.0), rng.range(-2.0, 2.0));
                let (da, db) = (rng.range(-0.01, 0.01), rng.range(-0.01, 0.01));
                let d = (op_smooth_union_with(kind, a + da, b + db, 0.7)
                    - op_smooth_union_with(kind, a, b, 0.7))
                .abs();
                assert!(d <= da.abs().max(db.abs()) * 1.001 + 1e-6, "{kind:?}");
            }
        }
    }

    #[test]
    fn smooth_kinds_parse_print_and_cycle() {
        for kind in SmoothKind::ALL {
            assert_eq!(SmoothKind::parse(kind.name()), Ok(Some(kind)));
        }
        assert_eq!(SmoothKind::parse("none"), Ok(None));
        assert!(SmoothKind::parse("fuzzy").unwrap_err().contains("chamfer"));
        let mut s = None;
        let mut seen = vec![];
        for _ in 0..7 {
            s = SmoothKind::cycle(s);
            seen.push(s);
        }
        assert_eq!(seen[5], Some(SmoothKind::Chamfer));
        assert_eq!(seen[6], None);
    }

    #[test]
    fn extreme_inputs_stay_finite() {
        for kind in SmoothKind::ALL {
            for (a, b) in [(1e30, 0.0), (-1e30, 1e30), (0.0, 0.0), (1e-30, -1e-30)] {
                for k in [1e-30, 1e-6, 2.0] {
                    assert!(op_smooth_union_with(kind, a, b, k).is_finite(), "{kind:?}");
                    assert!(op_smooth_intersect_with(kind, a, b, k).is_finite());
                }
            }
        }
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
