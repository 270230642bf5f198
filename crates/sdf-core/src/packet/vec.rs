//! Eight 3D vectors in structure-of-arrays form.

use std::ops::{Add, Mul, Neg, Sub};

use glam::Vec3;

/// Eight `f32` lanes.
pub type F8 = wide::f32x8;

/// Number of lanes in a packet.
pub const LANES: usize = 8;

/// Eight 3D vectors, one per lane: `x`, `y` and `z` each hold eight components.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vec3x8 {
    /// The x components.
    pub x: F8,
    /// The y components.
    pub y: F8,
    /// The z components.
    pub z: F8,
}

impl Vec3x8 {
    /// The same vector in every lane.
    #[inline]
    #[must_use]
    pub fn splat(v: Vec3) -> Vec3x8 {
        Vec3x8 {
            x: F8::splat(v.x),
            y: F8::splat(v.y),
            z: F8::splat(v.z),
        }
    }

    /// Lane `i` holds `v[i]`.
    #[inline]
    #[must_use]
    pub fn from_lanes(v: &[Vec3; LANES]) -> Vec3x8 {
        Vec3x8 {
            x: F8::from(std::array::from_fn::<f32, LANES, _>(|i| v[i].x)),
            y: F8::from(std::array::from_fn::<f32, LANES, _>(|i| v[i].y)),
            z: F8::from(std::array::from_fn::<f32, LANES, _>(|i| v[i].z)),
        }
    }

    /// The eight vectors, lane by lane.
    #[inline]
    #[must_use]
    pub fn to_lanes(self) -> [Vec3; LANES] {
        let (x, y, z) = (self.x.to_array(), self.y.to_array(), self.z.to_array());
        std::array::from_fn(|i| Vec3::new(x[i], y[i], z[i]))
    }

    /// Lane-wise dot product, summed in glam's order `x·x + y·y + z·z`.
    #[inline]
    #[must_use]
    pub fn dot(self, o: Vec3x8) -> F8 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Lane-wise length (`sqrt(dot(self, self))`, as glam computes it).
    #[inline]
    #[must_use]
    pub fn length(self) -> F8 {
        self.dot(self).sqrt()
    }

    /// Lane-wise absolute value of each component.
    #[inline]
    #[must_use]
    pub fn abs(self) -> Vec3x8 {
        Vec3x8 {
            x: self.x.abs(),
            y: self.y.abs(),
            z: self.z.abs(),
        }
    }

    /// Component-wise maximum with a scalar in every lane.
    #[inline]
    #[must_use]
    pub fn max_scalar(self, s: f32) -> Vec3x8 {
        let s = F8::splat(s);
        Vec3x8 {
            x: self.x.fast_max(s),
            y: self.y.fast_max(s),
            z: self.z.fast_max(s),
        }
    }

    /// Each lane divided by its length where the squared length is in `(1e-12, ∞)`, else
    /// `fallback`'s lane (as [`crate::lighting::half_vector`] and [`crate::normal`] do it).
    #[inline]
    #[must_use]
    pub fn normalized_or(self, fallback: Vec3x8) -> Vec3x8 {
        use wide::{CmpGt, CmpLt};
        let len2 = self.dot(self);
        let ok = len2.cmp_gt(F8::splat(1e-12)) & len2.cmp_lt(F8::splat(f32::INFINITY));
        let len = len2.sqrt();
        Vec3x8 {
            x: ok.blend(self.x / len, fallback.x),
            y: ok.blend(self.y / len, fallback.y),
            z: ok.blend(self.z / len, fallback.z),
        }
    }

    /// The largest component of each lane (glam's `max_element` order: `max(max(x, y), z)`).
    #[inline]
    #[must_use]
    pub fn max_element(self) -> F8 {
        self.x.fast_max(self.y).fast_max(self.z)
    }
}

impl Add for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn add(self, o: Vec3x8) -> Vec3x8 {
        Vec3x8 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl Sub for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn sub(self, o: Vec3x8) -> Vec3x8 {
        Vec3x8 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

impl Add<Vec3> for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn add(self, o: Vec3) -> Vec3x8 {
        Vec3x8 {
            x: self.x + F8::splat(o.x),
            y: self.y + F8::splat(o.y),
            z: self.z + F8::splat(o.z),
        }
    }
}

impl Sub<Vec3> for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn sub(self, o: Vec3) -> Vec3x8 {
        Vec3x8 {
            x: self.x - F8::splat(o.x),
            y: self.y - F8::splat(o.y),
            z: self.z - F8::splat(o.z),
        }
    }
}

impl Mul<F8> for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn mul(self, s: F8) -> Vec3x8 {
        Vec3x8 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }
}

impl Mul for Vec3x8 {
    type Output = Vec3x8;
    /// Component by component, as glam's `Vec3 * Vec3`.
    #[inline]
    fn mul(self, o: Vec3x8) -> Vec3x8 {
        Vec3x8 {
            x: self.x * o.x,
            y: self.y * o.y,
            z: self.z * o.z,
        }
    }
}

impl Neg for Vec3x8 {
    type Output = Vec3x8;
    #[inline]
    fn neg(self) -> Vec3x8 {
        Vec3x8 {
            x: -self.x,
            y: -self.y,
            z: -self.z,
        }
    }
}

/// `floor` of non-negative lanes with SSE2 only (`wide`'s `floor` calls libm per lane on
/// the baseline x86-64 target): truncate through i32, step down where that rounded up;
/// lanes of 2^23 and more are integers already.
#[inline]
fn floor_nonnegative(a: F8) -> F8 {
    use wide::{CmpGe, CmpGt};
    let t = a.fast_trunc_int().round_float();
    let t = t - (t.cmp_gt(a) & F8::ONE);
    a.cmp_ge(F8::splat(8_388_608.0)).blend(a, t)
}

/// Lane-wise `floor`, exact for `|x| < 2²³` (the lattice cells of the noises): one rounding
/// instruction where the CPU has it (SSE4.1, AVX), otherwise a truncation stepped one down
/// where it rounded up. The two agree on every value but zero's sign: the instruction keeps
/// `floor(−0) = −0` as `f32::floor` does, the truncation gives `+0`.
#[inline(always)]
#[must_use]
pub fn floor_small_x8(x: F8) -> F8 {
    #[cfg(target_feature = "sse4.1")]
    let f = x.floor();
    #[cfg(not(target_feature = "sse4.1"))]
    let f = {
        use wide::CmpGt;
        let t = x.fast_trunc_int().round_float();
        t - (t.cmp_gt(x) & F8::ONE)
    };
    f
}

/// Lane-wise `f32::round` (halves away from zero), bit for bit: `floor(|x|)`, plus one when
/// the fraction is at least a half, with the sign of `x`.
#[inline]
#[must_use]
pub fn round_x8(x: F8) -> F8 {
    use wide::CmpGe;
    let a = x.abs();
    let t = floor_nonnegative(a);
    let up = (a - t).cmp_ge(F8::splat(0.5));
    (t + (up & F8::ONE)).copysign(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_floor_is_f32_floor() {
        let mut xs = vec![
            0.0f32,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999_999_8,
            -2.999_999_8,
        ];
        xs.extend([8_388_607.0f32, -8_388_607.0, 4_194_303.5, -4_194_303.5]);
        xs.extend((0..4000).map(|i| (i as f32 - 2000.0) * 0.013_7));
        for chunk in xs.chunks(LANES) {
            let mut lanes = [0.0f32; LANES];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let got = floor_small_x8(F8::from(lanes)).to_array();
            for (x, f) in lanes.iter().zip(got) {
                // The value, and zero's sign aside the bits.
                assert_eq!(f, x.floor(), "{x}");
                assert!(f == 0.0 || f.to_bits() == x.floor().to_bits(), "{x}");
            }
        }
    }

    #[test]
    fn round_matches_f32_round() {
        let mut xs = vec![
            0.5f32,
            -0.5,
            1.5,
            -2.5,
            0.49999997,
            -0.49999997,
            2.4999998,
            0.0,
            -0.0,
            1e7 + 0.5,
            8388609.0,
        ];
        let mut seed = 3u32;
        for _ in 0..10_000 {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            xs.push((seed >> 8) as f32 / 65536.0 - 128.0);
        }
        for chunk in xs.chunks(8) {
            let mut lanes = [0.0f32; 8];
            lanes[..chunk.len()].copy_from_slice(chunk);
            let got = round_x8(F8::from(lanes)).to_array();
            for (g, x) in got.iter().zip(lanes) {
                assert_eq!(g.to_bits(), x.round().to_bits(), "{x}");
            }
        }
    }
}
