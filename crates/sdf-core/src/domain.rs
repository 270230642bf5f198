//! Operators on space itself (part 2, "Krümmung/Faltung/Wiederholung vom Raum"): the point is
//! transformed *before* the distance function sees it.
//!
//! `sd(op(p))` draws the shape in the transformed space. Whether the result is still a
//! distance depends on the transform:
//!
//! | operator | what it does | distance | Lipschitz constant of `sd ∘ op` |
//! | --- | --- | --- | --- |
//! | [`op_repeat`] | infinite grid of copies | exact for a shape centred in its cell and symmetric (a sphere), so that a point's own cell holds the nearest copy; otherwise neither (it jumps at cell borders) | 1 within a cell |
//! | [`op_repeat_limited`] | copies in cells `-limit..=limit` only | same condition | 1 within a cell |
//! | [`op_mirror`] | `abs` per axis: the shape and its mirror images | bound (exact if the shape lies in the positive half) | 1 |
//! | [`op_plane_fold`] | reflect the negative side of a plane onto the positive | bound, same condition | 1 |
//! | [`op_fold_tetra`] | three plane folds: tetrahedral kaleidoscope | bound | 1 |
//! | [`op_polar`] | `n` copies around the y axis (hg_sdf `pModPolar`) | exact for shapes inside the wedge and symmetric about its bisector; otherwise it jumps at the wedge borders | 1 within a wedge |
//! | [`dom_twist`] | rotate each slice by `k · y` | **not** a distance | up to [`twist_lipschitz_bound`] |
//! | [`dom_bend`] | rotate by `k · x` in the xy plane (iq's cheap bend) | **not** a distance | up to [`bend_lipschitz_bound`] |
//!
//! The first six are isometries piece by piece (translations, reflections, rotations): they
//! keep `|∇ sd| <= 1` within each piece, so the march stays safe when the pieces meet
//! continuously (the conditions in the table; `tests` checks them by sampling). Twist and bend stretch space: the gradient of
//! `sd ∘ op` can reach the largest stretch of the transform's Jacobian, and a march that steps
//! the full distance can then jump through a surface. Divide the distance by the field's
//! Lipschitz constant `L` (measured with [`estimate_lipschitz`] over the region where the
//! field is used, or the analytic bound) and the march is safe again, at the price of
//! `L` times shorter steps near the object.

use glam::{BVec3, Vec2, Vec3};

pub use crate::operators::{op_repeat, op_repeat_limited, repeat_cell};

/// Mirror `p` across the coordinate planes selected in `axes` (`abs` of those components):
/// a shape defined for `p.x >= 0` appears on both sides. Distance: a bound, exact when the
/// shape lies on the positive side; 1-Lipschitz.
#[inline]
#[must_use]
pub fn op_mirror(p: Vec3, axes: BVec3) -> Vec3 {
    Vec3::select(axes, p.abs(), p)
}

/// Fold space across the plane `n · p = offset` (`n` unit): a point on the negative side is
/// reflected to the positive side, `p - 2 min(0, n · p - offset) n`. Distance: a bound, exact
/// for shapes on the positive side; 1-Lipschitz.
#[inline]
#[must_use]
pub fn op_plane_fold(p: Vec3, n: Vec3, offset: f32) -> Vec3 {
    p - 2.0 * (n.dot(p) - offset).min(0.0) * n
}

/// The tetrahedral kaleidoscope of the Sierpinski fold: folds across the planes
/// `x + y = 0`, `x + z = 0` and `y + z = 0` (keeping `x + y >= 0`, …), so a shape on the
/// positive sides appears mirrored into the tetrahedron's other corners. Three
/// [`op_plane_fold`]s: a bound, 1-Lipschitz.
#[inline]
#[must_use]
pub fn op_fold_tetra(p: Vec3) -> Vec3 {
    const S: f32 = std::f32::consts::FRAC_1_SQRT_2;
    let p = op_plane_fold(p, Vec3::new(S, S, 0.0), 0.0);
    let p = op_plane_fold(p, Vec3::new(S, 0.0, S), 0.0);
    op_plane_fold(p, Vec3::new(0.0, S, S), 0.0)
}

/// Polar repetition around the y axis (hg_sdf `pModPolar`): `n` copies of the wedge around
/// `+x`, the point rotated into it. Distance: exact for shapes inside the wedge and symmetric
/// about its bisector (else it jumps at the wedge borders); 1-Lipschitz within a wedge.
/// `n = 0` leaves `p` unchanged.
#[inline]
#[must_use]
pub fn op_polar(p: Vec3, n: u32) -> Vec3 {
    if n == 0 {
        return p;
    }
    let sector = std::f32::consts::TAU / n as f32;
    let a = p.z.atan2(p.x);
    let a = a - sector * (a / sector).round();
    let r = Vec2::new(p.x, p.z).length();
    Vec3::new(r * a.cos(), p.y, r * a.sin())
}

/// Rotate the 2D vector `v` by `angle` radians (counter-clockwise).
#[inline]
#[must_use]
pub fn rotate2(v: Vec2, angle: f32) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Twist around the y axis: the slice at height `y` is rotated by `k · y` radians. **Not**
/// distance-preserving: at radius `r` from the axis the Jacobian stretches by up to
/// [`twist_lipschitz_bound`]`(k, r)`, so divide the distance by a measured or bounded `L`.
#[inline]
#[must_use]
pub fn dom_twist(p: Vec3, k: f32) -> Vec3 {
    let q = rotate2(Vec2::new(p.x, p.z), k * p.y);
    Vec3::new(q.x, p.y, q.y)
}

/// Bend in the xy plane: the point is rotated by `k · x` radians about the z axis (iq's
/// `opCheapBend`). **Not** distance-preserving: within `r` of the z axis the Jacobian stretches
/// by up to [`bend_lipschitz_bound`]`(k, r)`.
#[inline]
#[must_use]
pub fn dom_bend(p: Vec3, k: f32) -> Vec3 {
    let q = rotate2(Vec2::new(p.x, p.y), k * p.x);
    Vec3::new(q.x, q.y, p.z)
}

/// Largest stretch of [`dom_twist`]'s Jacobian within radius `r` of the axis: with
/// `a = |k| r`, the matrix `[[1, 0, a], [0, 1, 0], [0, 0, 1]]` (up to rotations) has the
/// largest singular value `(a + sqrt(a² + 4)) / 2`. An upper bound of `|∇(sd ∘ twist)|`.
#[must_use]
pub fn twist_lipschitz_bound(k: f32, r: f32) -> f32 {
    let a = k.abs() * r;
    0.5 * (a + (a * a + 4.0).sqrt())
}

/// An upper bound of [`dom_bend`]'s Jacobian stretch within distance `r` of the z axis:
/// the Jacobian is a rotation times `I + k (−y, x) e_xᵀ`, whose norm is at most `1 + |k| r`.
#[must_use]
pub fn bend_lipschitz_bound(k: f32, r: f32) -> f32 {
    1.0 + k.abs() * r
}

/// A small deterministic generator (xorshift64*) for seeded sampling.
#[derive(Clone, Debug)]
pub struct SampleRng(u64);

impl SampleRng {
    /// A generator from `seed` (0 is replaced by a fixed non-zero seed).
    #[must_use]
    pub fn new(seed: u64) -> SampleRng {
        SampleRng(if seed == 0 {
            0x9E37_79B9_7F4A_7C15
        } else {
            seed
        })
    }

    /// The next value, uniform in `[0, 1)`.
    pub fn next_f32(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 40) as f32 / (1u64 << 24) as f32
    }

    /// A point uniform in the box `lo..hi`.
    pub fn point(&mut self, lo: Vec3, hi: Vec3) -> Vec3 {
        let u = Vec3::new(self.next_f32(), self.next_f32(), self.next_f32());
        lo + (hi - lo) * u
    }
}

/// The largest gradient magnitude of `f` found at `samples` seeded random points in the box
/// `lo..hi` (central differences, step `1e-3`), over the points where `keep(p)` holds.
/// A measured Lipschitz estimate: a lower bound of the true constant that approaches it as
/// the samples grow; multiply by a small safety margin before dividing by it.
#[must_use]
pub fn estimate_lipschitz(
    f: impl Fn(Vec3) -> f32,
    lo: Vec3,
    hi: Vec3,
    samples: u32,
    seed: u64,
    keep: impl Fn(Vec3) -> bool,
) -> f32 {
    const H: f32 = 1e-3;
    let mut rng = SampleRng::new(seed);
    let mut largest = 0.0_f32;
    for _ in 0..samples {
        let p = rng.point(lo, hi);
        if !keep(p) {
            continue;
        }
        let g = Vec3::new(
            f(p + Vec3::X * H) - f(p - Vec3::X * H),
            f(p + Vec3::Y * H) - f(p - Vec3::Y * H),
            f(p + Vec3::Z * H) - f(p - Vec3::Z * H),
        ) / (2.0 * H);
        let m = g.length();
        if m.is_finite() {
            largest = largest.max(m);
        }
    }
    largest
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{sd_box, sd_sphere};

    #[test]
    fn isometric_folds_keep_the_distance_of_points_on_the_positive_side() {
        let sphere = |p: Vec3| sd_sphere(p - Vec3::new(1.0, 0.5, 2.0), 0.4);
        for p in [
            Vec3::new(1.2, 0.4, 2.1),
            Vec3::new(3.0, 1.0, 2.0),
            Vec3::new(0.1, 0.2, 0.3),
        ] {
            let mirrored = sphere(op_mirror(p, BVec3::TRUE));
            assert_eq!(mirrored, sphere(p));
            // The mirror image at negative x has the same distance.
            let q = Vec3::new(-p.x, p.y, -p.z);
            assert_eq!(
                sphere(op_mirror(q, BVec3::new(true, false, true))),
                sphere(p)
            );
            assert_eq!(op_plane_fold(p, Vec3::X, 0.0), p);
        }
        assert_eq!(
            op_plane_fold(Vec3::new(-2.0, 1.0, 0.0), Vec3::X, 0.5),
            Vec3::new(3.0, 1.0, 0.0)
        );
        // The tetrahedral fold is a reflection piece by piece (lengths kept), leaves the
        // positive sides alone and maps a mirror image back onto its original.
        let p = Vec3::new(0.3, -0.7, 0.5);
        let f = op_fold_tetra(p);
        assert!((f.length() - p.length()).abs() < 1e-5);
        let inside = Vec3::new(0.9, 0.2, 0.4);
        assert_eq!(op_fold_tetra(inside), inside);
        let image = Vec3::new(-inside.y, -inside.x, inside.z);
        assert!((op_fold_tetra(image) - inside).length() < 1e-5);
    }

    #[test]
    fn polar_repetition_maps_rotated_copies_together() {
        let p = Vec3::new(2.0, 0.3, 0.4);
        let q = op_polar(p, 8);
        for i in 1..8 {
            let a = i as f32 * std::f32::consts::TAU / 8.0;
            let r = rotate2(Vec2::new(p.x, p.z), a);
            let rotated = Vec3::new(r.x, p.y, r.y);
            assert!((op_polar(rotated, 8) - q).length() < 1e-4, "copy {i}");
        }
        assert_eq!(op_polar(p, 0), p);
    }

    #[test]
    fn isometries_are_one_lipschitz_and_distortions_are_within_their_bounds() {
        let b = |p: Vec3| sd_box(p - Vec3::new(0.6, 0.2, 0.1), Vec3::new(0.3, 0.8, 0.25));
        let (lo, hi) = (Vec3::splat(-3.0), Vec3::splat(3.0));
        let all = |_: Vec3| true;
        for (name, l) in [
            (
                "mirror",
                estimate_lipschitz(|p| b(op_mirror(p, BVec3::TRUE)), lo, hi, 4000, 1, all),
            ),
            (
                "fold",
                estimate_lipschitz(|p| b(op_fold_tetra(p)), lo, hi, 4000, 2, all),
            ),
            // Polar repetition is continuous only for shapes inside the wedge (±30° here).
            (
                "polar",
                estimate_lipschitz(
                    |p| sd_box(op_polar(p, 6) - Vec3::X * 1.5, Vec3::new(0.2, 0.5, 0.2)),
                    lo,
                    hi,
                    4000,
                    3,
                    all,
                ),
            ),
            (
                "repeat",
                // Centred in its cell: every point's own cell holds the nearest copy.
                estimate_lipschitz(
                    |p| sd_sphere(op_repeat(p, Vec3::splat(2.5)), 0.8),
                    lo,
                    hi,
                    4000,
                    4,
                    all,
                ),
            ),
        ] {
            assert!(l <= 1.0 + 1e-2, "{name}: {l}");
        }
        let r = 2.0;
        let near = |p: Vec3| Vec2::new(p.x, p.z).length() < r;
        let twist = estimate_lipschitz(|p| b(dom_twist(p, 1.5)), lo, hi, 4000, 5, near);
        assert!(
            twist > 1.2 && twist <= twist_lipschitz_bound(1.5, r) * 1.01,
            "{twist}"
        );
        let near_z = |p: Vec3| Vec2::new(p.x, p.y).length() < r;
        let bend = estimate_lipschitz(|p| b(dom_bend(p, 0.8)), lo, hi, 4000, 6, near_z);
        assert!(
            bend > 1.1 && bend <= bend_lipschitz_bound(0.8, r) * 1.01,
            "{bend}"
        );
    }

    #[test]
    fn the_generator_is_seeded_and_in_range() {
        let mut a = SampleRng::new(7);
        let mut b = SampleRng::new(7);
        for _ in 0..1000 {
            let x = a.next_f32();
            assert_eq!(x, b.next_f32());
            assert!((0.0..1.0).contains(&x));
        }
    }
}
