//! The fbm height field: value-noise fbm with its per-octave distance bound.

use glam::{Vec2, Vec3};

use crate::noise::{value_noise_value, Fbm, MAX_OCTAVES};

use super::*;

/// An fbm terrain: `h(x, z) = base + fbm(x, z)`, with the per-octave constants of its
/// octave-prefix distance bound precomputed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FbmTerrain {
    fbm: Fbm,
    base: f32,
    /// `T_k`: amplitude still to come after the first `k + 1` octaves.
    tail: [f32; MAX_OCTAVES as usize],
    /// `1 / sqrt(1 + L_k²)`, `L_k` the Lipschitz bound of the first `k + 1` octaves.
    inv_slope: [f32; MAX_OCTAVES as usize],
    /// [`Fbm::max_abs`], kept (it is a sum of powers).
    max_abs: f32,
    /// A little more than the last octave's frequency: `|q| <= reach · |(x, z)|` in lattice
    /// units for every octave (the packet path's floor limit).
    reach: f32,
}

impl FbmTerrain {
    /// The terrain `base + fbm` (the fbm should pass [`Fbm::validate`]; octaves are clamped
    /// to `1..=MAX_OCTAVES`).
    #[must_use]
    pub fn new(fbm: Fbm, base: f32) -> FbmTerrain {
        let fbm = Fbm {
            octaves: fbm.octaves.clamp(1, MAX_OCTAVES),
            ..fbm
        };
        let mut tail = [0.0; MAX_OCTAVES as usize];
        let mut inv_slope = [0.0; MAX_OCTAVES as usize];
        for k in 0..fbm.octaves as usize {
            let prefix = Fbm {
                octaves: k as u32 + 1,
                ..fbm
            };
            tail[k] = fbm.max_abs() - prefix.max_abs();
            let l = prefix.lipschitz_bound();
            inv_slope[k] = 1.0 / (1.0 + l * l).sqrt();
        }
        FbmTerrain {
            fbm,
            base,
            tail,
            inv_slope,
            max_abs: fbm.max_abs(),
            reach: fbm.frequency * fbm.lacunarity.max(1.0).powi(fbm.octaves as i32 - 1) * 1.01,
        }
    }

    /// The noise sum.
    #[must_use]
    pub fn fbm(&self) -> &Fbm {
        &self.fbm
    }

    /// The height offset.
    #[must_use]
    pub fn base(&self) -> f32 {
        self.base
    }

    /// The octave-prefix bound's constants `(T_k, 1 / sqrt(1 + L_k²))`.
    #[must_use]
    pub(crate) fn prefix_constants(
        &self,
    ) -> (&[f32; MAX_OCTAVES as usize], &[f32; MAX_OCTAVES as usize]) {
        (&self.tail, &self.inv_slope)
    }

    /// Bound on the lattice coordinates' growth: `|q_k| <= reach · (|x| + |z|)`.
    #[must_use]
    pub(crate) fn reach(&self) -> f32 {
        self.reach
    }

    /// `max |fbm|` ([`Fbm::max_abs`]).
    #[must_use]
    pub(crate) fn max_abs(&self) -> f32 {
        self.max_abs
    }
}

impl HeightField for FbmTerrain {
    #[inline]
    fn height(&self, x: f32, z: f32) -> f32 {
        self.base + self.fbm.height(Vec2::new(x, z))
    }

    #[inline]
    fn height_gradient(&self, x: f32, z: f32) -> (f32, Vec2) {
        let s = self.fbm.sample(Vec2::new(x, z));
        (self.base + s.value, s.gradient)
    }

    fn lipschitz(&self) -> f32 {
        self.fbm.lipschitz_bound()
    }

    fn max_height(&self) -> f32 {
        self.base + self.max_abs
    }

    fn min_height(&self) -> f32 {
        self.base - self.max_abs
    }

    /// The octave-prefix bound: after `k` octaves the surface lies in `H_k ± T_k`, so
    /// `(y − H_k − T_k) / sqrt(1 + L_k²)` is a lower bound of the distance for every `k`
    /// (the upper envelope `H_k + T_k` has slope at most `L_k`). The largest of them is
    /// returned; octaves stop as soon as no later one can beat it, so a point far above the
    /// ground costs one or two octaves, not all. The last term is the classic
    /// `(y − h) / sqrt(1 + L²)`.
    #[inline]
    fn distance_bound(&self, p: Vec3) -> f32 {
        self.distance_bound_and_height(p).0
    }
}

impl FbmTerrain {
    /// [`HeightField::distance_bound`] and, where it summed every octave, the full height
    /// `h(p.x, p.z)` it found on the way (what the march's hit test and the local bounds'
    /// slope bound reuse).
    #[inline]
    #[must_use]
    pub fn distance_bound_and_height(&self, p: Vec3) -> (f32, Option<f32>) {
        let y = p.y - self.base;
        let mut best = y - self.max_abs;
        let mut q = Vec2::new(p.x, p.z) * self.fbm.frequency;
        let step = self.fbm.rotation * self.fbm.lacunarity;
        let mut a = self.fbm.amplitude;
        let mut h = 0.0;
        let n = self.fbm.octaves as usize;
        for k in 0..n {
            h += a * value_noise_value(q);
            let gap = y - h;
            best = best.max((gap - self.tail[k]) * self.inv_slope[k]);
            if k + 1 < n && (gap + self.tail[k]) * self.inv_slope[k + 1] <= best {
                // No later octave can give a larger bound.
                return (best, None);
            }
            a *= self.fbm.gain;
            q = step * q;
        }
        (best, Some(self.base + h))
    }
}
