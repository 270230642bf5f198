//! The fbm terrain's field in eight lanes: value noise, the heights and the octave-prefix
//! bound, each lane bit for bit the scalar one (see the parent module).

use glam::Vec3;
use wide::{f32x8, i32x8, CmpEq, CmpLe, CmpLt};

use crate::packet::floor_small_x8;

use super::super::{FbmTerrain, HeightField};

/// Lanes of a terrain packet.
pub const TERRAIN_LANES: usize = 8;

/// Largest `|q|` (lattice units, any octave) the lane floor handles: below it a float's
/// truncation is exact and `floor` is the truncation, one less where it rounded up.
const FLOOR_LIMIT: f32 = 4_194_304.0; // 2^22

/// `floor(x)` lane-wise, as a float and as an integer; exact for `|x| < 2²²`
/// ([`floor_small_x8`]).
#[inline(always)]
fn floor_x8(x: f32x8) -> (f32x8, i32x8) {
    let f = floor_small_x8(x);
    (f, f.fast_trunc_int())
}

/// All ones in the lanes of `active` (bit `i` for lane `i`), zero elsewhere.
#[inline(always)]
pub(crate) fn lane_mask(active: u8) -> f32x8 {
    let bits = i32x8::splat(i32::from(active)) & i32x8::from([1, 2, 4, 8, 16, 32, 64, 128]);
    bytemuck::cast(bits.cmp_eq(i32x8::from([1, 2, 4, 8, 16, 32, 64, 128])))
}

/// The hash's finishing rounds (`hash2` after the two multiplied coordinates are xored).
#[inline(always)]
fn finish(h: i32x8) -> f32x8 {
    // Logical shifts of the u32 as arithmetic shifts of the i32, masked.
    let mut h = h ^ ((h >> 15_i32) & i32x8::splat(0x1_ffff));
    h *= i32x8::splat(0x2c1b_3c6d_u32 as i32);
    h ^= (h >> 12_i32) & i32x8::splat(0xf_ffff);
    let top: i32x8 = (h >> 8_i32) & i32x8::splat(0xff_ffff);
    top.round_float() * f32x8::splat(2.0 / 16_777_216.0) - f32x8::ONE
}

/// [`value_noise_value`](crate::noise::value_noise_value) in eight lanes, bit for bit (for
/// `|q| < 2²²`).
#[inline(always)]
fn value_noise_value_x8(qx: f32x8, qz: f32x8) -> f32x8 {
    let (fx0, ix) = floor_x8(qx);
    let (fz0, iz) = floor_x8(qz);
    let fx = qx - fx0;
    let fz = qz - fz0;
    // hash2(ix + i, iz + j): the coordinates' products, (k + 1)·m = k·m + m in wrapping
    // arithmetic.
    let m1 = i32x8::splat(0x8da6_b343_u32 as i32);
    let m2 = i32x8::splat(0xd816_3841_u32 as i32);
    let x0 = ix * m1;
    let x1 = x0 + m1;
    let z0 = iz * m2;
    let z1 = z0 + m2;
    let a = finish(x0 ^ z0);
    let b = finish(x1 ^ z0);
    let c = finish(x0 ^ z1);
    let d = finish(x1 ^ z1);
    let fade = |f: f32x8| {
        f * f * f * (f * (f * f32x8::splat(6.0) - f32x8::splat(15.0)) + f32x8::splat(10.0))
    };
    let ux = fade(fx);
    let uy = fade(fz);
    a + (b - a) * ux + (c - a) * uy + (a - b - c + d) * ux * uy
}

/// The octaves' lattice points of eight lanes: `q = F·p` for the first octave, then
/// `q ← lacunarity · R · q` per octave (the scalar sums' order, no fused multiply-add), and
/// each octave's amplitude.
struct OctaveWalk {
    qx: f32x8,
    qz: f32x8,
    m00: f32x8,
    m10: f32x8,
    m01: f32x8,
    m11: f32x8,
    amplitude: f32,
    gain: f32,
}

impl OctaveWalk {
    /// The first octave of `fbm` at the points in the lanes of `x` and `z`.
    #[inline(always)]
    fn new(fbm: &crate::noise::Fbm, x: f32x8, z: f32x8) -> Self {
        let freq = f32x8::splat(fbm.frequency);
        let step = fbm.rotation * fbm.lacunarity;
        OctaveWalk {
            qx: x * freq,
            qz: z * freq,
            m00: f32x8::splat(step.x_axis.x),
            m10: f32x8::splat(step.x_axis.y),
            m01: f32x8::splat(step.y_axis.x),
            m11: f32x8::splat(step.y_axis.y),
            amplitude: fbm.amplitude,
            gain: fbm.gain,
        }
    }

    /// This octave's amplitude times its noise.
    #[inline(always)]
    fn term(&self) -> f32x8 {
        f32x8::splat(self.amplitude) * value_noise_value_x8(self.qx, self.qz)
    }

    /// On to the next octave.
    #[inline(always)]
    fn advance(&mut self) {
        self.amplitude *= self.gain;
        let nx = self.m00 * self.qx + self.m01 * self.qz;
        let nz = self.m10 * self.qx + self.m11 * self.qz;
        self.qx = nx;
        self.qz = nz;
    }
}

/// What [`FbmTerrain::distance_bound_x8`] found for eight points.
#[derive(Clone, Copy, Debug)]
pub struct BoundX8 {
    /// The octave-prefix bound of each lane ([`FbmTerrain::distance_bound`]).
    pub bound: [f32; TERRAIN_LANES],
    /// Lanes that summed every octave: their `height` is the full height.
    pub full: [bool; TERRAIN_LANES],
    /// `base + Σ octaves` (the full [`HeightField::height`] where `full`).
    pub height: [f32; TERRAIN_LANES],
}

impl FbmTerrain {
    /// [`FbmTerrain::distance_bound`] of eight points, lane `i` equal to the scalar bound of
    /// point `i` bit for bit, and the full height where a lane summed every octave. Lanes
    /// outside `active` (bit `i` for lane `i`) are not evaluated (their entries are 0).
    #[must_use]
    pub fn distance_bound_x8(&self, p: &[Vec3; TERRAIN_LANES], active: u8) -> BoundX8 {
        let x = f32x8::from(p.map(|q| q.x));
        let y = f32x8::from(p.map(|q| q.y));
        let z = f32x8::from(p.map(|q| q.z));
        let b = self.distance_bound_lanes(x, y, z, active);
        BoundX8 {
            bound: b.bound.to_array(),
            full: std::array::from_fn(|i| b.full & (1 << i) != 0),
            height: b.height.to_array(),
        }
    }

    /// [`FbmTerrain::distance_bound_x8`] of points already in lanes (what the march keeps):
    /// the lanes outside `active` may hold anything, even NaN; they count as settled from
    /// the start, so they never hold the octave loop up, and their entries are 0.
    #[must_use]
    pub(crate) fn distance_bound_lanes(
        &self,
        x: f32x8,
        y: f32x8,
        z: f32x8,
        active: u8,
    ) -> BoundLanes {
        let mut out = BoundLanes {
            bound: f32x8::ZERO,
            full: 0,
            height: f32x8::ZERO,
        };
        if active == 0 {
            return out;
        }
        let fbm = self.fbm();
        let n = fbm.octaves as usize;
        // The lattice coordinates of the last octave stay below the lane floor's limit, and
        // every point is finite? (False for NaN; an infinite y makes `|y| < ∞` false.)
        let inside = ((x.abs() + z.abs()) * f32x8::splat(self.reach()))
            .cmp_lt(f32x8::splat(FLOOR_LIMIT))
            & y.abs().cmp_lt(f32x8::splat(f32::INFINITY));
        if (inside.move_mask() as u8) & active != active {
            let (xs, ys, zs) = (x.to_array(), y.to_array(), z.to_array());
            let mut bound = [0.0; TERRAIN_LANES];
            for i in 0..TERRAIN_LANES {
                if active & (1 << i) != 0 {
                    bound[i] = self.distance_bound(Vec3::new(xs[i], ys[i], zs[i]));
                }
            }
            out.bound = f32x8::from(bound);
            return out;
        }
        let base = self.base();
        let y = y - f32x8::splat(base);
        let mut best = y - f32x8::splat(self.max_abs());
        let mut walk = OctaveWalk::new(fbm, x, z);
        let mut h = f32x8::ZERO;
        // Lanes whose bound is settled (all ones), the inactive ones from the start.
        let mut done = !lane_mask(active);
        let (tail, inv_slope) = self.prefix_constants();
        for k in 0..n {
            // A settled lane's `h` is no longer needed (it is not `full`).
            h += walk.term();
            let gap = y - h;
            let cand = (gap - f32x8::splat(tail[k])) * f32x8::splat(inv_slope[k]);
            // Finite lanes (checked above): `fast_max` is the scalar `max`.
            best = done.blend(best, best.fast_max(cand));
            if k + 1 < n {
                let stop =
                    ((gap + f32x8::splat(tail[k])) * f32x8::splat(inv_slope[k + 1])).cmp_le(best);
                done |= stop;
                if done.move_mask() == 0xff {
                    break;
                }
            }
            walk.advance();
        }
        let lanes = lane_mask(active);
        out.bound = lanes & best;
        out.height = lanes & (f32x8::splat(base) + h);
        out.full = !(done.move_mask() as u8);
        out
    }
}

/// [`BoundX8`] in lanes, as the march keeps it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct BoundLanes {
    /// The octave-prefix bound of each lane.
    pub(crate) bound: f32x8,
    /// Lanes that summed every octave (bit `i` for lane `i`): their `height` is the full one.
    pub(crate) full: u8,
    /// `base + Σ octaves`.
    pub(crate) height: f32x8,
}

impl FbmTerrain {
    /// [`HeightField::height`] at eight points `(x[i], z[i])`, bit for bit; lanes outside
    /// `active` give 0.
    #[must_use]
    pub fn height_x8(
        &self,
        x: &[f32; TERRAIN_LANES],
        z: &[f32; TERRAIN_LANES],
        active: u8,
    ) -> [f32; TERRAIN_LANES] {
        let h = self.height_lanes(f32x8::from(*x), f32x8::from(*z), active);
        (lane_mask(active) & h).to_array()
    }

    /// [`FbmTerrain::height_x8`] of points already in lanes; the lanes outside `active` may
    /// hold anything (their heights are anything).
    #[must_use]
    pub(crate) fn height_lanes(&self, x: f32x8, z: f32x8, active: u8) -> f32x8 {
        if active == 0 {
            return f32x8::ZERO;
        }
        // Below the lane floor's limit in every octave? (False for NaN and infinities.)
        let inside =
            ((x.abs() + z.abs()) * f32x8::splat(self.reach())).cmp_lt(f32x8::splat(FLOOR_LIMIT));
        if (inside.move_mask() as u8) & active != active {
            let (xs, zs) = (x.to_array(), z.to_array());
            let mut out = [0.0; TERRAIN_LANES];
            for i in 0..TERRAIN_LANES {
                if active & (1 << i) != 0 {
                    out[i] = self.height(xs[i], zs[i]);
                }
            }
            return f32x8::from(out);
        }
        let fbm = self.fbm();
        let mut walk = OctaveWalk::new(fbm, x, z);
        let mut h = f32x8::ZERO;
        for _ in 0..fbm.octaves {
            h += walk.term();
            walk.advance();
        }
        f32x8::splat(self.base()) + h
    }
}
