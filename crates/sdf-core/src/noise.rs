//! Value noise with analytic derivatives, and fractal Brownian motion (slide ⑨ "Von der Ebene
//! zur Landschaft", "How to raise mountains").
//!
//! After Inigo Quilez, "value noise derivatives": a deterministic integer hash gives a value in
//! `[-1, 1)` at every integer lattice point; between them the four corner values are blended
//! with the quintic fade `u(f) = 6f⁵ − 15f⁴ + 10f³`:
//!
//! ```text
//! n(x, z) = a + (b − a)·u + (c − a)·v + (a − b − c + d)·u·v       u = fade(fx), v = fade(fz)
//! ∂n/∂x   = u'(fx) · ((b − a) + (a − b − c + d)·v)                 u'(f) = 30 f² (1 − f)²
//! ∂n/∂z   = v'(fz) · ((c − a) + (a − b − c + d)·u)
//! ```
//!
//! [`Fbm`] sums octaves, each `lacunarity` times the frequency and `gain` times the amplitude
//! of the one before, with a rotation between octaves so the lattices do not line up:
//!
//! ```text
//! h(p) = A · Σᵢ gainⁱ · n(Mᵢ p),   M₀ = F·I,  Mᵢ₊₁ = lacunarity · R · Mᵢ
//! ∇h(p) = A · Σᵢ gainⁱ · Mᵢᵀ ∇n(Mᵢ p)
//! ```
//!
//! **Lipschitz constant.** `|∇n| <= 2 · 15/8 = 3.75` ([`NOISE_GRADIENT_BOUND`]), and a rotation
//! does not change lengths, so `|∇h| <= L = Σᵢ A·gainⁱ · F·lacunarityⁱ · NOISE_GRADIENT_BOUND`
//! ([`Fbm::lipschitz_bound`]). The terrain march divides by `sqrt(1 + L²)` to turn a height
//! difference into a safe distance ([`crate::terrain`]).
//!
//! Each partial alone is at most `max u' = 15/8` times a corner difference of at most 2, which
//! gives `3.75 · √2 ≈ 5.30` when both are taken at their maximum. They cannot be at once, and
//! the bound is 3.75, reached where a cell's corners are `-1, 1` along x and its centre line
//! is crossed (tested in `noise_gradient_bound_is_tight_and_holds_on_every_corner_pattern`).
//! The proof, with `gx = (1−v)(b−a) + v(d−c)` and `gz = (1−u)(c−a) + u(d−b)`, so that
//! `∇n = (u' gx, v' gz)`:
//!
//! 1. *The fade's slope is bounded by its value:* `u'² <= (15/8)² · 4u(1−u)`. With
//!    `w = f(1−f)`: `u' = 30w²` and `u(1−u) = w³ (36w² + 15w + 10)`, so the claim is
//!    `64w <= 36w² + 15w + 10`, that is `36 (w − 1/4)(w − 10/9) >= 0`, true for `w <= 1/4`
//!    (equality at `f = 1/2`).
//! 2. So with `U = 4u(1−u)` and `V = 4v(1−v)` (both in `[0, 1]`):
//!    `|∇n|² <= (15/8)² · E` where `E = U gx² + V gz²`. For fixed `u, v`, `E` is a convex
//!    quadratic in the corners `a, b, c, d ∈ [−1, 1]`, so its largest value is at corners
//!    `±1`. Up to the symmetries of the square and `n → −n`, four patterns remain:
//!    - all equal: `gx = gz = 0`;
//!    - an edge (`a = c = −1`, `b = d = 1`): `gx = 2`, `gz = 0`, `E = 4U <= 4`;
//!    - a checkerboard (`a = d = −1`, `b = c = 1`): `gx = 2(1−2v)`, `gz = 2(1−2u)`, and
//!      `(1−2u)² = 1 − U`, so `E = 4(U + V − 2UV) = 4(1 − (1−U)(1−V) − UV) <= 4`;
//!    - one corner apart (`d = −1`, the others 1): `gx = −2v`, `gz = −2u`,
//!      `E = 16uv (u + v − 2uv)`; with `p = uv` and `u + v <= 1 + p` (as `(1−u)(1−v) >= 0`),
//!      `E <= 16p(1 − p) <= 4`.
//! 3. Hence `|∇n|² <= (15/8)² · 4`, `|∇n| <= 3.75`.

use glam::{Mat2, Vec2};

/// Largest `|∇n|` of [`value_noise`]: `2 · 15/8 = 3.75`, a corner difference of 2 times the
/// quintic fade's largest slope 15/8 (tight; the module docs prove that the two partials
/// cannot both be at their maximum, which would give `3.75 · √2`).
pub const NOISE_GRADIENT_BOUND: f32 = 2.0 * 1.875;

/// The rotation between octaves iq uses (`[[0.8, -0.6], [0.6, 0.8]]`, about 36.9°).
pub const OCTAVE_ROTATION: Mat2 = Mat2::from_cols_array(&[0.8, 0.6, -0.6, 0.8]);

/// Largest number of octaves an [`Fbm`] accepts.
pub const MAX_OCTAVES: u32 = 12;

/// A noise value and its gradient `(∂/∂x, ∂/∂z)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseSample {
    /// The value.
    pub value: f32,
    /// The gradient: `x` is `∂/∂x`, `y` is `∂/∂z`.
    pub gradient: Vec2,
}

/// A deterministic hash of the lattice point `(ix, iz)` to a value in `[-1, 1)`.
#[inline]
#[must_use]
pub fn hash2(ix: i32, iz: i32) -> f32 {
    // Two odd multipliers mix the coordinates, one xorshift-multiply round finishes.
    let mut h = (ix as u32).wrapping_mul(0x8da6_b343) ^ (iz as u32).wrapping_mul(0xd816_3841);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0
}

/// `x.floor()` (the same value for every `x`, the sign of zero included) without the library
/// call `f32::floor` is on the baseline x86-64 target (SSE2 has no rounding instruction): below
/// `2²³` in magnitude a truncation to `i32` is exact, and one less where it rounded a negative
/// number up. Larger floats are whole already.
#[inline]
#[must_use]
pub fn floor(x: f32) -> f32 {
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        if t == x {
            x
        } else if t > x {
            t - 1.0
        } else {
            t
        }
    } else {
        x.floor()
    }
}

#[inline]
fn floor2(p: Vec2) -> Vec2 {
    Vec2::new(floor(p.x), floor(p.y))
}

/// The quintic fade `6f⁵ − 15f⁴ + 10f³` and its derivative `30 f² (1 − f)²`.
#[inline]
#[must_use]
pub fn fade(f: f32) -> (f32, f32) {
    let u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    let du = 30.0 * f * f * (f * (f - 2.0) + 1.0);
    (u, du)
}

#[inline]
fn blend(a: f32, b: f32, c: f32, d: f32, f: Vec2) -> NoiseSample {
    let (u, du) = fade(f.x);
    let (v, dv) = fade(f.y);
    let k1 = b - a;
    let k2 = c - a;
    let k4 = a - b - c + d;
    NoiseSample {
        value: a + k1 * u + k2 * v + k4 * u * v,
        gradient: Vec2::new(du * (k1 + k4 * v), dv * (k2 + k4 * u)),
    }
}

/// 2D value noise at `p = (x, z)` with its analytic gradient; value in `[-1, 1]`.
#[inline]
#[must_use]
pub fn value_noise(p: Vec2) -> NoiseSample {
    let i = floor2(p);
    let f = p - i;
    let (ix, iz) = (i.x as i32, i.y as i32);
    blend(
        hash2(ix, iz),
        hash2(ix.wrapping_add(1), iz),
        hash2(ix, iz.wrapping_add(1)),
        hash2(ix.wrapping_add(1), iz.wrapping_add(1)),
        f,
    )
}

/// The value of [`value_noise`] alone (no gradient: cheaper, for the march).
#[inline]
#[must_use]
pub fn value_noise_value(p: Vec2) -> f32 {
    let i = floor2(p);
    let f = p - i;
    let (ix, iz) = (i.x as i32, i.y as i32);
    let a = hash2(ix, iz);
    let b = hash2(ix.wrapping_add(1), iz);
    let c = hash2(ix, iz.wrapping_add(1));
    let d = hash2(ix.wrapping_add(1), iz.wrapping_add(1));
    let u = f * f * f * (f * (f * 6.0 - 15.0) + 10.0);
    a + (b - a) * u.x + (c - a) * u.y + (a - b - c + d) * u.x * u.y
}

/// [`value_noise`] whose lattice repeats every `period` cells in x and z (for tileable
/// height maps). `period` below 1 counts as 1.
#[inline]
#[must_use]
pub fn value_noise_periodic(p: Vec2, period: i32) -> NoiseSample {
    let period = period.max(1);
    let i = floor2(p);
    let f = p - i;
    let w = |k: i32| k.rem_euclid(period);
    let (ix, iz) = (i.x as i32, i.y as i32);
    let (x0, x1, z0, z1) = (w(ix), w(ix + 1), w(iz), w(iz + 1));
    blend(
        hash2(x0, z0),
        hash2(x1, z0),
        hash2(x0, z1),
        hash2(x1, z1),
        f,
    )
}

/// Fractal Brownian motion of [`value_noise`]: octaves of rising frequency and falling
/// amplitude, rotated between octaves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fbm {
    /// Number of octaves, `1..=MAX_OCTAVES`.
    pub octaves: u32,
    /// Frequency factor from one octave to the next (about 2).
    pub lacunarity: f32,
    /// Amplitude factor from one octave to the next (about 0.5).
    pub gain: f32,
    /// Frequency of the first octave (lattice cells per world unit).
    pub frequency: f32,
    /// Amplitude of the first octave (world units).
    pub amplitude: f32,
    /// Rotation applied between octaves (must be orthonormal for the Lipschitz bound).
    pub rotation: Mat2,
}

impl Default for Fbm {
    /// Six octaves, lacunarity 2, gain 0.5, frequency and amplitude 1, iq's rotation.
    fn default() -> Self {
        Fbm {
            octaves: 6,
            lacunarity: 2.0,
            gain: 0.5,
            frequency: 1.0,
            amplitude: 1.0,
            rotation: OCTAVE_ROTATION,
        }
    }
}

impl Fbm {
    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(1..=MAX_OCTAVES).contains(&self.octaves) {
            return Err(format!(
                "octaves must be in 1..={MAX_OCTAVES}, got {}",
                self.octaves
            ));
        }
        for (name, v) in [
            ("lacunarity", self.lacunarity),
            ("gain", self.gain),
            ("frequency", self.frequency),
            ("amplitude", self.amplitude),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(format!("fbm {name} must be positive and finite, got {v}"));
            }
        }
        let r = self.rotation;
        let orthonormal = (r.transpose() * r - Mat2::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|e| e.abs() < 1e-4);
        if !orthonormal {
            return Err("fbm rotation must be orthonormal".into());
        }
        Ok(())
    }

    /// Height and gradient `(∂h/∂x, ∂h/∂z)` at `p = (x, z)`.
    #[inline]
    #[must_use]
    pub fn sample(&self, p: Vec2) -> NoiseSample {
        let mut m = Mat2::from_diagonal(Vec2::splat(self.frequency));
        let step = self.rotation * self.lacunarity;
        let mut a = self.amplitude;
        let mut value = 0.0;
        let mut gradient = Vec2::ZERO;
        for _ in 0..self.octaves {
            let n = value_noise(m * p);
            value += a * n.value;
            gradient += a * (m.transpose() * n.gradient);
            a *= self.gain;
            m = step * m;
        }
        NoiseSample { value, gradient }
    }

    /// Height only (the same sum as [`Fbm::sample`]).
    #[inline]
    #[must_use]
    pub fn height(&self, p: Vec2) -> f32 {
        let mut q = p * self.frequency;
        let step = self.rotation * self.lacunarity;
        let mut a = self.amplitude;
        let mut value = 0.0;
        for _ in 0..self.octaves {
            value += a * value_noise_value(q);
            a *= self.gain;
            q = step * q;
        }
        value
    }

    /// Bound on `|h|`: `Σ amplitude · gainⁱ` (every octave's noise is in `[-1, 1]`).
    #[must_use]
    pub fn max_abs(&self) -> f32 {
        (0..self.octaves)
            .map(|i| self.amplitude * self.gain.powi(i as i32))
            .sum()
    }

    /// The Lipschitz bound `L = Σᵢ amplitude·gainⁱ · frequency·lacunarityⁱ ·
    /// NOISE_GRADIENT_BOUND`: `|∇h| <= L` everywhere.
    #[must_use]
    pub fn lipschitz_bound(&self) -> f32 {
        (0..self.octaves)
            .map(|i| {
                let i = i as i32;
                self.amplitude * self.gain.powi(i) * self.frequency * self.lacunarity.powi(i)
            })
            .sum::<f32>()
            * NOISE_GRADIENT_BOUND
    }
}

/// A tileable fbm in `[-1, 1]` (normalised by its amplitude sum) over `p` in lattice units of
/// the first octave: the first octave repeats every `period` cells, octave `i` every
/// `period · 2ⁱ` of its cells (lacunarity 2, no rotation), so the sum repeats every `period`.
#[must_use]
pub fn fbm_tileable(p: Vec2, period: i32, octaves: u32, gain: f32) -> f32 {
    let mut sum = 0.0;
    let mut norm = 0.0;
    let mut a = 1.0;
    let mut q = p;
    let mut per = period.max(1);
    for _ in 0..octaves.max(1) {
        sum += a * value_noise_periodic(q, per).value;
        norm += a;
        a *= gain;
        q *= 2.0;
        per = per.saturating_mul(2);
    }
    sum / norm
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small deterministic generator for sample points (no rand crate).
    pub(crate) fn lcg(state: &mut u64) -> f32 {
        *state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((*state >> 40) as f32) / (1u64 << 24) as f32
    }

    #[test]
    fn floor_is_f32_floor() {
        let mut s = 17u64;
        let special = [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            8_388_607.5,
            -8_388_607.5,
            8_388_608.0,
            -8_388_609.0,
            3e9,
            -3e9,
            f32::MAX,
            f32::MIN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::MIN_POSITIVE,
            -f32::MIN_POSITIVE,
            1e-40,
            -1e-40,
        ];
        for x in special
            .into_iter()
            .chain((0..200_000).map(|i| (lcg(&mut s) - 0.5) * [4.0, 300.0, 1e5, 3e7][i % 4]))
        {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "{x}");
        }
        assert!(floor(f32::NAN).is_nan());
    }

    #[test]
    fn hash_is_deterministic_and_in_range() {
        assert_eq!(hash2(3, -7), hash2(3, -7));
        assert_ne!(hash2(3, -7), hash2(-7, 3));
        let mut mean = 0.0;
        for i in -50..50 {
            for j in -50..50 {
                let h = hash2(i, j);
                assert!((-1.0..1.0).contains(&h));
                mean += h;
            }
        }
        assert!((mean / 10_000.0f32).abs() < 0.03, "mean {mean}");
    }

    #[test]
    fn noise_interpolates_the_lattice_values() {
        for (i, j) in [(0, 0), (5, -3), (-12, 40)] {
            let n = value_noise(Vec2::new(i as f32, j as f32));
            assert!((n.value - hash2(i, j)).abs() < 1e-6);
            assert_eq!(n.value, value_noise_value(Vec2::new(i as f32, j as f32)));
            assert!(n.gradient.length() < 1e-6, "flat at lattice points");
        }
    }

    #[test]
    fn analytic_derivatives_match_finite_differences() {
        let fbm = Fbm {
            frequency: 0.3,
            amplitude: 2.0,
            ..Fbm::default()
        };
        let mut s = 1u64;
        let h = 1e-3;
        for _ in 0..500 {
            let p = Vec2::new(lcg(&mut s) * 40.0 - 20.0, lcg(&mut s) * 40.0 - 20.0);
            let n = value_noise(p);
            let fd = Vec2::new(
                value_noise(p + Vec2::X * h).value - value_noise(p - Vec2::X * h).value,
                value_noise(p + Vec2::Y * h).value - value_noise(p - Vec2::Y * h).value,
            ) / (2.0 * h);
            assert!(
                (n.gradient - fd).length() < 2e-2,
                "{p}: {} vs {fd}",
                n.gradient
            );
            let f = fbm.sample(p);
            assert!((f.value - fbm.height(p)).abs() < 1e-5);
            let fd = Vec2::new(
                fbm.height(p + Vec2::X * h) - fbm.height(p - Vec2::X * h),
                fbm.height(p + Vec2::Y * h) - fbm.height(p - Vec2::Y * h),
            ) / (2.0 * h);
            let tol = 3e-2 * (1.0 + fd.length());
            assert!(
                (f.gradient - fd).length() < tol,
                "{p}: {} vs {fd}",
                f.gradient
            );
        }
    }

    #[test]
    fn measured_gradient_stays_below_the_lipschitz_bound() {
        let mut s = 7u64;
        let mut noise_max = 0.0f32;
        for _ in 0..200_000 {
            let p = Vec2::new(lcg(&mut s) * 200.0 - 100.0, lcg(&mut s) * 200.0 - 100.0);
            noise_max = noise_max.max(value_noise(p).gradient.length());
        }
        eprintln!(
            "value noise: measured max |grad| {noise_max:.3}, bound {NOISE_GRADIENT_BOUND:.3}"
        );
        assert!(noise_max <= NOISE_GRADIENT_BOUND);
        for octaves in [1, 4, 8, 12] {
            let fbm = Fbm {
                octaves,
                frequency: 0.1,
                amplitude: 3.0,
                gain: 0.47,
                lacunarity: 1.97,
                ..Fbm::default()
            };
            let mut max = 0.0f32;
            for _ in 0..100_000 {
                let p = Vec2::new(lcg(&mut s) * 400.0 - 200.0, lcg(&mut s) * 400.0 - 200.0);
                max = max.max(fbm.sample(p).gradient.length());
            }
            let bound = fbm.lipschitz_bound();
            eprintln!(
                "fbm {octaves:2} octaves: measured max |grad| {max:.3}, bound L {bound:.3} ({:.0} %)",
                100.0 * max / bound
            );
            assert!(max <= bound, "{octaves} octaves: {max} > {bound}");
        }
    }

    /// A check of the proof in the module docs, not the proof: its lemma and its final
    /// inequality on a fine grid of the cell, for all 16 corner patterns, and the bound
    /// reached on the edge pattern.
    #[test]
    fn noise_gradient_bound_is_tight_and_holds_on_every_corner_pattern() {
        const N: u32 = 400;
        let grid = |i: u32| f64::from(i) / f64::from(N);
        let fade64 = |f: f64| {
            (
                f * f * f * (f * (f * 6.0 - 15.0) + 10.0),
                30.0 * f * f * (1.0 - f) * (1.0 - f),
            )
        };
        // The lemma: u'² <= (15/8)² · 4u(1−u), with equality at f = 1/2.
        for i in 0..=N {
            let (u, du) = fade64(grid(i));
            assert!(
                du * du <= 1.875 * 1.875 * 4.0 * u * (1.0 - u) + 1e-12,
                "f = {}",
                grid(i)
            );
        }
        let (u, du) = fade64(0.5);
        assert!((du * du - 1.875 * 1.875 * 4.0 * u * (1.0 - u)).abs() < 1e-12);
        // |∇n| over the cell for every pattern of corners ±1.
        let mut largest = 0.0f64;
        for pattern in 0..16u32 {
            let c = |k: u32| if pattern & (1 << k) != 0 { 1.0 } else { -1.0 };
            let (a, b, cc, d) = (c(0), c(1), c(2), c(3));
            for i in 0..=N {
                let (u, du) = fade64(grid(i));
                for j in 0..=N {
                    let (v, dv) = fade64(grid(j));
                    let gx = (1.0 - v) * (b - a) + v * (d - cc);
                    let gz = (1.0 - u) * (cc - a) + u * (d - b);
                    let e = 4.0 * u * (1.0 - u) * gx * gx + 4.0 * v * (1.0 - v) * gz * gz;
                    assert!(e <= 4.0 + 1e-9, "E = {e} for {pattern:04b} at {i}, {j}");
                    largest = largest.max((du * gx).hypot(dv * gz));
                }
            }
        }
        assert!(
            largest <= f64::from(NOISE_GRADIENT_BOUND) + 1e-9,
            "{largest}"
        );
        assert!(
            largest >= f64::from(NOISE_GRADIENT_BOUND) - 1e-9,
            "not reached: {largest}"
        );
    }

    #[test]
    fn max_abs_bounds_the_height() {
        let fbm = Fbm {
            amplitude: 2.5,
            ..Fbm::default()
        };
        let mut s = 3u64;
        for _ in 0..20_000 {
            let p = Vec2::new(lcg(&mut s) * 100.0, lcg(&mut s) * 100.0);
            assert!(fbm.height(p).abs() <= fbm.max_abs());
        }
    }

    #[test]
    fn tileable_fbm_repeats() {
        for (x, z) in [(0.3, 0.7), (2.9, 5.1), (7.99, 0.01)] {
            let a = fbm_tileable(Vec2::new(x, z), 8, 5, 0.5);
            let b = fbm_tileable(Vec2::new(x + 8.0, z - 8.0), 8, 5, 0.5);
            assert!((a - b).abs() < 1e-5, "{a} vs {b}");
            assert!(a.abs() <= 1.0);
        }
    }

    #[test]
    fn validate_names_the_field() {
        assert!(Fbm::default().validate().is_ok());
        let bad = Fbm {
            octaves: 13,
            ..Fbm::default()
        };
        assert!(bad.validate().unwrap_err().contains("octaves"));
        let bad = Fbm {
            gain: f32::NAN,
            ..Fbm::default()
        };
        assert!(bad.validate().unwrap_err().contains("gain"));
        let bad = Fbm {
            rotation: Mat2::from_diagonal(Vec2::splat(2.0)),
            ..Fbm::default()
        };
        assert!(bad.validate().unwrap_err().contains("rotation"));
    }
}
