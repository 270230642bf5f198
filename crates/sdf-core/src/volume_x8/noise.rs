//! The density noise of [`crate::volume_x8`] in SIMD lanes: [`value_noise3_x8`] and
//! [`fbm3_x8`], equal to `procedural::value_noise3` and `procedural::fbm3` lane by lane bit
//! for bit, the
//! [`CornerCache`] that keeps a cell's hashed corners while the lanes stay in it, and the
//! fbm stopped early where a bound on the octaves left settles every lane.

use glam::Vec3;
use wide::{u32x8, CmpLt};

use crate::packet::{floor_small_x8, Vec3x8, F8, LANES};
use crate::procedural::value_noise3;

use super::lattice::{Lattice, OctaveTable, TABULATED};

/// The per-axis multipliers and mixing constants of `procedural::hash3`.
const HASH_X: u32 = 0x8da6_b343;
const HASH_Y: u32 = 0xd816_3841;
const HASH_Z: u32 = 0xcb1a_b31f;
const MIX_1: u32 = 0x2c1b_3c6d;
const MIX_2: u32 = 0x297a_2d39;
/// Offset between octaves of `procedural::fbm3`.
pub(super) const OCTAVE_SHIFT: Vec3 = Vec3::new(17.13, 31.71, 5.37);
/// Coordinates below this magnitude are floored exactly by truncation (`2²³`: every float
/// above it is an integer already, and it converts to `i32` exactly).
const EXACT_FLOOR: f32 = 8_388_608.0;

/// `a · k` with wrapping, lane-wise. SSE2 has no 32-bit low multiply (`wide` falls back to
/// scalar products there): two widening products (`pmuludq`) and their low halves instead.
#[inline(always)]
fn mul_lo(a: u32x8, k: u32) -> u32x8 {
    #[cfg(all(target_arch = "x86_64", not(target_feature = "sse4.1")))]
    {
        use wide::u32x4;
        let halves: [u32x4; 2] = bytemuck::cast(a);
        let kk = u32x4::splat(k);
        let low = |h: u32x4| {
            let w: [u32; 8] = bytemuck::cast(h.mul_widen(kk));
            u32x4::from([w[0], w[2], w[4], w[6]])
        };
        bytemuck::cast([low(halves[0]), low(halves[1])])
    }
    #[cfg(not(all(target_arch = "x86_64", not(target_feature = "sse4.1"))))]
    {
        a * u32x8::splat(k)
    }
}

/// `procedural::finish_hash` lane-wise: the mixing rounds, then the value in `[-1, 1)`.
#[inline(always)]
fn finish_hash_x8(mut h: u32x8) -> F8 {
    h ^= h >> 15;
    h = mul_lo(h, MIX_1);
    h ^= h >> 12;
    h = mul_lo(h, MIX_2);
    h ^= h >> 15;
    let top: wide::i32x8 = bytemuck::cast(h >> 8);
    top.round_float() * F8::splat(2.0 / 16_777_216.0) - F8::ONE
}

/// `procedural::finish_hash`, one value.
#[inline(always)]
fn finish_hash(mut h: u32) -> f32 {
    h ^= h >> 15;
    h = h.wrapping_mul(MIX_1);
    h ^= h >> 12;
    h = h.wrapping_mul(MIX_2);
    h ^= h >> 15;
    (h >> 8) as f32 * (2.0 / 16_777_216.0) - 1.0
}

/// The lattice cell of `x` (`floor`, as an integer and as a float) and the fraction, exact
/// for `|x| < 2²³` ([`floor_small_x8`]: where it gives `floor(−0) = −0`, the cell is still 0
/// and the fraction +0).
#[inline(always)]
pub(super) fn cell(x: F8) -> (u32x8, F8) {
    let fl = floor_small_x8(x);
    let i: u32x8 = bytemuck::cast(fl.fast_trunc_int());
    // `x − floor(x)` is never −0 in the scalar form; `−0 − 0` would be, `+ 0` makes it +0.
    (i, (x - fl) + F8::ZERO)
}

/// `noise::fade`'s value, lane-wise and in the same order.
#[inline(always)]
fn fade_x8(f: F8) -> F8 {
    f * f * f * (f * (f * F8::splat(6.0) - F8::splat(15.0)) + F8::splat(10.0))
}

#[inline(always)]
fn lerp_x8(a: F8, b: F8, t: F8) -> F8 {
    a + (b - a) * t
}

/// The hashed values at the eight corners of each lane's lattice cell, in the order
/// `value_noise3` blends them: `(x0,y0,z0), (x1,y0,z0), (x0,y1,z0), (x1,y1,z0)`, then the
/// same at `z1`.
///
/// Neighbouring rays are mostly in the same cell: then the eight corners are hashed once,
/// in scalar code (the same integer operations), and shared by every lane.
#[inline(always)]
pub(super) fn corners_x8(x: u32x8, y: u32x8, z: u32x8) -> [F8; 8] {
    let (x0, y0, z0) = (
        x.as_array_ref()[0],
        y.as_array_ref()[0],
        z.as_array_ref()[0],
    );
    let shared =
        x.cmp_eq(u32x8::splat(x0)) & y.cmp_eq(u32x8::splat(y0)) & z.cmp_eq(u32x8::splat(z0));
    if shared.all() {
        let hx0 = x0.wrapping_mul(HASH_X);
        let hx1 = hx0.wrapping_add(HASH_X);
        let hy0 = y0.wrapping_mul(HASH_Y);
        let hy1 = hy0.wrapping_add(HASH_Y);
        let hz0 = z0.wrapping_mul(HASH_Z);
        let hz1 = hz0.wrapping_add(HASH_Z);
        let h = |a: u32, b: u32, c: u32| F8::splat(finish_hash(a ^ b ^ c));
        return in_corner_order([hx0, hx1], [hy0, hy1], [hz0, hz1], h);
    }
    // (x + 1) · H = x · H + H (mod 2³²): one product per axis.
    let hx0 = mul_lo(x, HASH_X);
    let hx1 = hx0 + u32x8::splat(HASH_X);
    let hy0 = mul_lo(y, HASH_Y);
    let hy1 = hy0 + u32x8::splat(HASH_Y);
    let hz0 = mul_lo(z, HASH_Z);
    let hz1 = hz0 + u32x8::splat(HASH_Z);
    let h = |a: u32x8, b: u32x8, c: u32x8| finish_hash_x8(a ^ b ^ c);
    in_corner_order([hx0, hx1], [hy0, hy1], [hz0, hz1], h)
}

/// `h` of the per-axis hash terms of the eight corners, in the order `value_noise3` blends
/// them (x fastest, then y, then z).
#[inline(always)]
fn in_corner_order<T: Copy>(x: [T; 2], y: [T; 2], z: [T; 2], h: impl Fn(T, T, T) -> F8) -> [F8; 8] {
    // Written out: an array `from_fn` closure here did not inline (6 % more instructions).
    [
        h(x[0], y[0], z[0]),
        h(x[1], y[0], z[0]),
        h(x[0], y[1], z[0]),
        h(x[1], y[1], z[0]),
        h(x[0], y[0], z[1]),
        h(x[1], y[0], z[1]),
        h(x[0], y[1], z[1]),
        h(x[1], y[1], z[1]),
    ]
}

/// The trilinear blend of the corners with the faded fractions, as `value_noise3` does it.
#[inline(always)]
fn blend_x8(k: &[F8; 8], fx: F8, fy: F8, fz: F8) -> F8 {
    let (u, v, w) = (fade_x8(fx), fade_x8(fy), fade_x8(fz));
    let x00 = lerp_x8(k[0], k[1], u);
    let x10 = lerp_x8(k[2], k[3], u);
    let x01 = lerp_x8(k[4], k[5], u);
    let x11 = lerp_x8(k[6], k[7], u);
    lerp_x8(lerp_x8(x00, x10, v), lerp_x8(x01, x11, v), w)
}

/// Whether every lane of `p` is floored exactly by [`cell`].
#[inline(always)]
fn exact_cells(p: Vec3x8) -> bool {
    within(p, EXACT_FLOOR)
}

/// Whether every coordinate of every lane of `p` is below `limit` in magnitude (false for NaN).
#[inline(always)]
fn within(p: Vec3x8, limit: f32) -> bool {
    let big = p.x.abs().fast_max(p.y.abs()).fast_max(p.z.abs());
    big.cmp_lt(F8::splat(limit)).all()
}

/// The scalar function lane by lane (far from the origin, or not finite).
#[cold]
fn value_noise3_lanes(p: Vec3x8) -> F8 {
    let lanes = p.to_lanes();
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        value_noise3(lanes[i])
    }))
}

/// [`value_noise3`] of eight points, equal to it lane by lane bit for bit.
#[inline]
#[must_use]
pub fn value_noise3_x8(p: Vec3x8) -> F8 {
    if !exact_cells(p) {
        return value_noise3_lanes(p);
    }
    let (x, fx) = cell(p.x);
    let (y, fy) = cell(p.y);
    let (z, fz) = cell(p.z);
    blend_x8(&corners_x8(x, y, z), fx, fy, fz)
}

/// Each lane's cell (`x`, `y`, `z`) and the values at its eight corners.
#[derive(Clone, Copy, Debug)]
struct CellCorners {
    x: u32x8,
    y: u32x8,
    z: u32x8,
    k: [F8; 8],
}

impl CellCorners {
    /// The corners of the cells `(x, y, z)`: from `table` where it holds them, hashed
    /// otherwise (the same values).
    #[inline(always)]
    fn new(x: u32x8, y: u32x8, z: u32x8, table: Option<&OctaveTable>) -> CellCorners {
        let k = match table.and_then(|t| t.corners(x, y, z)) {
            Some(k) => k,
            None => corners_x8(x, y, z),
        };
        CellCorners { x, y, z, k }
    }
}

/// The corner values of the cells eight lanes were last in, per octave: a packet whose lanes
/// are all still in the same cells reuses them instead of hashing again (the values are
/// functions of the cells, so the noise is the same bit for bit).
#[derive(Clone, Copy, Debug, Default)]
pub struct CornerCache {
    octaves: [Option<CellCorners>; TABULATED],
}

/// [`value_noise3_x8`] through `slot` of a [`CornerCache`], a missing cell's corners from
/// `table` where it holds them; `exact`: `p` is known to pass [`exact_cells`].
#[inline(always)]
fn value_noise3_cached_x8(
    p: Vec3x8,
    slot: &mut Option<CellCorners>,
    table: Option<&OctaveTable>,
    exact: bool,
) -> F8 {
    if !exact && !exact_cells(p) {
        *slot = None;
        return value_noise3_lanes(p);
    }
    let (x, fx) = cell(p.x);
    let (y, fy) = cell(p.y);
    let (z, fz) = cell(p.z);
    match slot {
        Some(c) if (c.x.cmp_eq(x) & c.y.cmp_eq(y) & c.z.cmp_eq(z)).all() => {
            blend_x8(&c.k, fx, fy, fz)
        }
        _ => {
            let c = CellCorners::new(x, y, z, table);
            *slot = Some(c);
            blend_x8(&c.k, fx, fy, fz)
        }
    }
}

/// `procedural::fbm3` of eight points, equal to it lane by lane bit for bit.
#[inline]
#[must_use]
pub fn fbm3_x8(p: Vec3x8, octaves: u32) -> F8 {
    match fbm3_x8_with(p, octaves, None, None, |_, _| None) {
        Ok(v) | Err(v) => v,
    }
}

/// Room left for the float rounding of a partial sum when it bounds the full one: far above
/// the few units in the last place a handful of additions of values below 2 can lose.
pub(super) const BOUND_SLACK: f32 = 1e-4;

/// `fbm3_x8` with the corners kept in `cache` (taken from `lattice` where it holds them),
/// and stopped early where `settle` says so: before each octave past the first,
/// `settle(partial, rest)` gets the sum so far divided by the full norm and how far
/// (normalised) the octaves still missing can move it (each value noise lies in `[-1, 1]`);
/// `Err(v)` is its stand-in `v` where it returned one, `Ok` the fbm itself.
#[inline(always)]
pub(super) fn fbm3_x8_with(
    p: Vec3x8,
    octaves: u32,
    mut cache: Option<&mut CornerCache>,
    lattice: Option<&Lattice>,
    mut settle: impl FnMut(F8, f32) -> Option<F8>,
) -> Result<F8, F8> {
    let octaves = octaves.max(1);
    // Σ ½ⁱ over the octaves, 2 − 2¹⁻ⁿ: exact in binary, as the loop's own running sum.
    let total = 2.0 - f32::from_bits((128 - octaves.min(64)) << 23);
    let inv = 1.0 / total;
    let inv_total = F8::splat(inv);
    let mut q = p;
    let mut a = 1.0_f32;
    let mut sum = F8::ZERO;
    let mut norm = 0.0_f32;
    // Each octave's point is `2 q + s` of the one before (`|s| < 32`), so below
    // `2^(24 − n) − 32` at the first octave, the n-th stays below 2²³: one test for the
    // cached octaves instead of one each.
    let cached = octaves.min(TABULATED as u32);
    let exact = cache.is_some() && within(p, f32::from_bits((127 + 24 - cached) << 23) - 32.0);
    for o in 0..octaves {
        if o > 0 {
            if let Some(v) = settle(sum * inv_total, (total - norm) * inv) {
                return Err(v);
            }
        }
        let n = match cache.as_deref_mut() {
            Some(c) if (o as usize) < c.octaves.len() => {
                let table = lattice.map(|l| &l.octaves[o as usize]);
                value_noise3_cached_x8(q, &mut c.octaves[o as usize], table, exact)
            }
            _ => value_noise3_x8(q),
        };
        sum += F8::splat(a) * n;
        norm += a;
        a *= 0.5;
        q = q * F8::splat(2.0) + OCTAVE_SHIFT;
    }
    Ok(sum / F8::splat(norm))
}
