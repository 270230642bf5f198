//! The fbm terrain's field in eight lanes: value noise, the heights and the octave-prefix
//! bound, each lane bit for bit the scalar one (see the parent module).

use glam::Vec3;
use wide::{f32x8, i32x8, u32x8, CmpEq, CmpLe, CmpLt};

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

/// The hash's finishing rounds (`hash2` after the two multiplied coordinates are xored), in
/// unsigned lanes so the shifts are the scalar logical ones (one instruction each).
#[inline(always)]
fn finish(h: i32x8) -> f32x8 {
    let mut h: u32x8 = bytemuck::cast(h);
    h ^= h >> 15_u32;
    h = h * u32x8::splat(0x2c1b_3c6d);
    h ^= h >> 12_u32;
    // Below 2^24: the same value as a signed integer.
    let top: i32x8 = bytemuck::cast(h >> 8_u32);
    top.round_float() * f32x8::splat(2.0 / 16_777_216.0) - f32x8::ONE
}

/// The hashed corners `(a, b, c, d)` of the lattice cells of eight points and the points'
/// places `(fx, fz)` in them, as [`value_noise`](crate::noise::value_noise) finds them (for
/// `|q| < 2²²`).
#[inline(always)]
fn cell_corners(qx: f32x8, qz: f32x8) -> ([f32x8; 4], f32x8, f32x8) {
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
    let corners = [
        finish(x0 ^ z0),
        finish(x1 ^ z0),
        finish(x0 ^ z1),
        finish(x1 ^ z1),
    ];
    (corners, fx, fz)
}

/// The quintic fade lane-wise ([`fade`](crate::noise::fade)'s value).
#[inline(always)]
fn fade_x8(f: f32x8) -> f32x8 {
    f * f * f * (f * (f * f32x8::splat(6.0) - f32x8::splat(15.0)) + f32x8::splat(10.0))
}

/// [`value_noise_value`](crate::noise::value_noise_value) in eight lanes, bit for bit (for
/// `|q| < 2²²`).
#[inline(always)]
fn value_noise_value_x8(qx: f32x8, qz: f32x8) -> f32x8 {
    let ([a, b, c, d], fx, fz) = cell_corners(qx, qz);
    let ux = fade_x8(fx);
    let uy = fade_x8(fz);
    a + (b - a) * ux + (c - a) * uy + (a - b - c + d) * ux * uy
}

/// [`value_noise`](crate::noise::value_noise)'s gradient in eight lanes, bit for bit (for
/// `|q| < 2²²`).
#[inline(always)]
fn value_noise_gradient_x8(qx: f32x8, qz: f32x8) -> (f32x8, f32x8) {
    let ([a, b, c, d], fx, fz) = cell_corners(qx, qz);
    // `fade`'s derivative `30 f² (f (f − 2) + 1)`, in its order.
    let slope = |f: f32x8| f32x8::splat(30.0) * f * f * (f * (f - f32x8::splat(2.0)) + f32x8::ONE);
    let (u, du) = (fade_x8(fx), slope(fx));
    let (v, dv) = (fade_x8(fz), slope(fz));
    let (k1, k2, k4) = (b - a, c - a, a - b - c + d);
    (du * (k1 + k4 * v), dv * (k2 + k4 * u))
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

    /// [`HeightField::shading_gradient`] (the fbm's [`Fbm::sample`](crate::noise::Fbm::sample)
    /// gradient) at eight points in lanes, lane `i` bit for bit the scalar one where `active`;
    /// the other lanes may hold anything (their gradients are anything).
    #[must_use]
    pub(crate) fn gradient_lanes(&self, x: f32x8, z: f32x8, active: u8) -> (f32x8, f32x8) {
        if active == 0 {
            return (f32x8::ZERO, f32x8::ZERO);
        }
        let inside =
            ((x.abs() + z.abs()) * f32x8::splat(self.reach())).cmp_lt(f32x8::splat(FLOOR_LIMIT));
        if (inside.move_mask() as u8) & active != active {
            let (xs, zs) = (x.to_array(), z.to_array());
            let (mut gx, mut gz) = ([0.0; TERRAIN_LANES], [0.0; TERRAIN_LANES]);
            for i in 0..TERRAIN_LANES {
                if active & (1 << i) != 0 {
                    let g = self.shading_gradient(xs[i], zs[i]);
                    (gx[i], gz[i]) = (g.x, g.y);
                }
            }
            return (f32x8::from(gx), f32x8::from(gz));
        }
        // `Fbm::sample`'s sum: the octave matrices are the same for every lane, so they are
        // the scalar ones, splatted.
        let fbm = self.fbm();
        let mut m = glam::Mat2::from_diagonal(glam::Vec2::splat(fbm.frequency));
        let step = fbm.rotation * fbm.lacunarity;
        let mut a = fbm.amplitude;
        let (mut gx, mut gz) = (f32x8::ZERO, f32x8::ZERO);
        for _ in 0..fbm.octaves {
            let e = |v: f32| f32x8::splat(v);
            let (c0, c1) = (m.x_axis, m.y_axis);
            // `m * p` and `a * (mᵀ * n.gradient)`, in glam's order.
            let qx = e(c0.x) * x + e(c1.x) * z;
            let qz = e(c0.y) * x + e(c1.y) * z;
            let (nx, nz) = value_noise_gradient_x8(qx, qz);
            gx += e(a) * (e(c0.x) * nx + e(c0.y) * nz);
            gz += e(a) * (e(c1.x) * nx + e(c1.y) * nz);
            a *= fbm.gain;
            m = step * m;
        }
        (gx, gz)
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec2;
    use wide::f32x8;

    use crate::noise::tests::lcg;
    use crate::scenes::TerrainScene;
    use crate::terrain::HeightField;

    /// Every active lane of `gradient_lanes` is the scalar `shading_gradient` bit for bit: over
    /// the flight's region, at `(-0, -0)`, far out (the lanes go one by one) and with NaN
    /// points and idle lanes holding NaN.
    #[test]
    fn gradients_in_lanes_are_the_scalar_gradients() {
        for octaves in [1, 7, 12] {
            let f = TerrainScene::fbm(octaves);
            let mut s = 11u64;
            for round in 0..4_000 {
                let scale = if round % 97 == 0 { 1e6 } else { 300.0 };
                let mut p: [Vec2; 8] = std::array::from_fn(|_| {
                    Vec2::new(lcg(&mut s) - 0.5, lcg(&mut s) - 0.5) * scale
                });
                if round == 0 {
                    p[0] = Vec2::new(-0.0, -0.0);
                }
                if round % 53 == 0 {
                    p[round % 8] = Vec2::splat(f32::NAN);
                }
                let active = if round % 3 == 0 {
                    (lcg(&mut s) * 255.0) as u8
                } else {
                    0xff
                };
                for (i, q) in p.iter_mut().enumerate() {
                    if active & (1 << i) == 0 {
                        *q = Vec2::splat(f32::NAN);
                    }
                }
                let x = f32x8::from(p.map(|q| q.x));
                let z = f32x8::from(p.map(|q| q.y));
                let (gx, gz) = f.gradient_lanes(x, z, active);
                let (gx, gz) = (gx.to_array(), gz.to_array());
                for i in 0..8 {
                    if active & (1 << i) != 0 {
                        let want = f.shading_gradient(p[i].x, p[i].y);
                        let same = |a: f32, b: f32| a.to_bits() == b.to_bits();
                        assert!(
                            same(gx[i], want.x) && same(gz[i], want.y),
                            "{} octaves at {}: ({}, {}) vs {want}",
                            octaves,
                            p[i],
                            gx[i],
                            gz[i]
                        );
                    }
                }
            }
        }
    }
}
