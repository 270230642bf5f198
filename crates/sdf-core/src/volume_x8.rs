//! The fast path of [`crate::volume`]: eight camera rays through the medium in lockstep, the
//! density noise in SIMD lanes, and the light marches of the dense samples batched eight at
//! a time.
//!
//! The plain definition is [`Volume::integrate`]; this module repeats its operations in the
//! same order, so every lane's transmittance, radiance and step counts equal the plain march
//! of that ray bit for bit (`tests/tests/volume_packets.rs`):
//!
//! - [`value_noise3_x8`] is [`value_noise3`] lane-wise: the floor by truncation and a
//!   correction (exact for `|x| < 2²³`; a packet with a larger or non-finite coordinate takes
//!   the scalar function lane by lane), the hash's wrapping products, the quintic fade and
//!   the trilinear blend in the same order.
//! - [`Volume::integrate_x8`] steps each lane by its own rule (adaptive jumps, the end of its
//!   segment, its transmittance) and evaluates the eight midpoints' density in one packet.
//! - The light march of a dense sample does not change the transmittance, only the light
//!   it adds: `L += w · albedo · (ambient + sun · T_sun · phase)` with `w = T (1 − ΔT)` known
//!   at the sample. So the dense samples are queued with their `w`, and their light-march
//!   samples are evaluated eight at a time (full packets whatever the lanes do); each lane's
//!   sums are then taken in the plain order.
//!
//! Under [`crate::accel::textbook`] the volume shader does not come here.

use glam::Vec3;
use wide::{u32x8, CmpGe, CmpGt, CmpLe, CmpLt};

use crate::counters::Counters;
use crate::packet::{Vec3x8, F8, LANES};
use crate::procedural::value_noise3;
use crate::ray::Ray;
use crate::volume::{
    henyey_greenstein, ray_box, DensityField, Volume, VolumeSample, LIGHT_OCTAVES,
};

/// The per-axis multipliers and mixing constants of `procedural::hash3`.
const HASH_X: u32 = 0x8da6_b343;
const HASH_Y: u32 = 0xd816_3841;
const HASH_Z: u32 = 0xcb1a_b31f;
const MIX_1: u32 = 0x2c1b_3c6d;
const MIX_2: u32 = 0x297a_2d39;
/// Offset between octaves of `procedural::fbm3`.
const OCTAVE_SHIFT: Vec3 = Vec3::new(17.13, 31.71, 5.37);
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
/// for `|x| < 2²³`.
#[inline(always)]
fn cell(x: F8) -> (u32x8, F8) {
    let t = x.fast_trunc_int().round_float();
    let fl = t.cmp_gt(x).blend(t - F8::ONE, t);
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
fn corners_x8(x: u32x8, y: u32x8, z: u32x8) -> [F8; 8] {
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
        return [
            h(hx0, hy0, hz0),
            h(hx1, hy0, hz0),
            h(hx0, hy1, hz0),
            h(hx1, hy1, hz0),
            h(hx0, hy0, hz1),
            h(hx1, hy0, hz1),
            h(hx0, hy1, hz1),
            h(hx1, hy1, hz1),
        ];
    }
    // (x + 1) · H = x · H + H (mod 2³²): one product per axis.
    let hx0 = mul_lo(x, HASH_X);
    let hx1 = hx0 + u32x8::splat(HASH_X);
    let hy0 = mul_lo(y, HASH_Y);
    let hy1 = hy0 + u32x8::splat(HASH_Y);
    let hz0 = mul_lo(z, HASH_Z);
    let hz1 = hz0 + u32x8::splat(HASH_Z);
    let h = |a: u32x8, b: u32x8, c: u32x8| finish_hash_x8(a ^ b ^ c);
    [
        h(hx0, hy0, hz0),
        h(hx1, hy0, hz0),
        h(hx0, hy1, hz0),
        h(hx1, hy1, hz0),
        h(hx0, hy0, hz1),
        h(hx1, hy0, hz1),
        h(hx0, hy1, hz1),
        h(hx1, hy1, hz1),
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
    let big = p.x.abs().fast_max(p.y.abs()).fast_max(p.z.abs());
    big.cmp_lt(F8::splat(EXACT_FLOOR)).all()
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
type CellCorners = (u32x8, u32x8, u32x8, [F8; 8]);

/// The corner values of the cells eight lanes were last in, per octave: a packet whose lanes
/// are all still in the same cells reuses them instead of hashing again (the values are
/// functions of the cells, so the noise is the same bit for bit).
#[derive(Clone, Copy, Debug, Default)]
pub struct CornerCache {
    octaves: [Option<CellCorners>; 4],
}

/// [`value_noise3_x8`] through `slot` of a [`CornerCache`].
#[inline]
fn value_noise3_cached_x8(p: Vec3x8, slot: &mut Option<CellCorners>) -> F8 {
    if !exact_cells(p) {
        *slot = None;
        return value_noise3_lanes(p);
    }
    let (x, fx) = cell(p.x);
    let (y, fy) = cell(p.y);
    let (z, fz) = cell(p.z);
    match slot {
        Some((cx, cy, cz, k)) if (cx.cmp_eq(x) & cy.cmp_eq(y) & cz.cmp_eq(z)).all() => {
            blend_x8(k, fx, fy, fz)
        }
        _ => {
            let k = corners_x8(x, y, z);
            *slot = Some((x, y, z, k));
            blend_x8(&k, fx, fy, fz)
        }
    }
}

/// `procedural::fbm3` of eight points, equal to it lane by lane bit for bit.
#[inline]
#[must_use]
pub fn fbm3_x8(p: Vec3x8, octaves: u32) -> F8 {
    match fbm3_x8_with(p, octaves, None, |_, _| None) {
        Ok(v) | Err(v) => v,
    }
}

/// Room left for the float rounding of a partial sum when it bounds the full one: far above
/// the few units in the last place a handful of additions of values below 2 can lose.
const BOUND_SLACK: f32 = 1e-4;

/// `fbm3_x8` with the corners kept in `cache`, and stopped early where `settle` says so:
/// before each octave past the first, `settle(partial, rest)` gets the sum so far divided by
/// the full norm and how far (normalised) the octaves still missing can move it (each value
/// noise lies in `[-1, 1]`); `Err(v)` is its stand-in `v` where it returned one, `Ok` the
/// fbm itself.
#[inline(always)]
fn fbm3_x8_with(
    p: Vec3x8,
    octaves: u32,
    mut cache: Option<&mut CornerCache>,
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
    for o in 0..octaves {
        if o > 0 {
            if let Some(v) = settle(sum * inv_total, (total - norm) * inv) {
                return Err(v);
            }
        }
        let n = match cache.as_deref_mut() {
            Some(c) if (o as usize) < c.octaves.len() => {
                value_noise3_cached_x8(q, &mut c.octaves[o as usize])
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

/// The lanes whose bit is set in `bits`, as a mask.
#[inline]
fn lane_mask(bits: u32) -> F8 {
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        if bits & (1 << i) != 0 {
            f32::from_bits(u32::MAX)
        } else {
            0.0
        }
    }))
}

/// A dense sample waiting for its light march: its lane, midpoint and weight `T (1 − ΔT)`.
#[derive(Clone, Copy, Debug, Default)]
struct Dense {
    lane: usize,
    p: Vec3,
    w: f32,
}

/// Most dense samples queued before their light is worked out.
const QUEUE: usize = 64;

/// Light-march steps whose noise corners are kept between groups (step `j` of one group of
/// eight dense samples lies next to step `j` of the group before).
const LIGHT_CACHED: usize = 4;

/// Queued dense samples of a packet, and the corner caches of their light marches.
struct LightQueue {
    dense: [Dense; QUEUE],
    n: usize,
    corners: [CornerCache; LIGHT_CACHED],
}

impl Volume {
    /// [`Volume::raw_octaves`] of eight points, equal to it lane by lane bit for bit.
    #[inline]
    #[must_use]
    pub fn raw_octaves_x8(&self, p: Vec3x8, max_octaves: u32) -> F8 {
        self.raw_octaves_x8_with(p, max_octaves, None, |_, _, _| None)
    }

    /// [`Volume::raw_octaves_x8`] with the noise's corners kept in `cache` between calls
    /// (the camera rays' march, whose lanes stay in a cell for several steps).
    #[inline]
    #[must_use]
    pub fn raw_cached_x8(&self, p: Vec3x8, cache: &mut CornerCache) -> F8 {
        self.raw_octaves_x8_with(p, u32::MAX, Some(cache), |_, _, _| None)
    }

    /// The clouds' field of eight points with the noise's octaves summed only as far as
    /// needed: before each octave past the first, `settle(lo, hi)` gets bounds of every
    /// lane's `raw` (`lo <= raw <= hi`, from the octaves so far and the most the others can
    /// add); where it returns a stand-in, the rest is not evaluated and the stand-in is the
    /// result. With a `settle` that returns `None` it is `raw_octaves_x8`, bit for bit.
    #[inline(always)]
    fn raw_octaves_x8_with(
        &self,
        p: Vec3x8,
        max_octaves: u32,
        cache: Option<&mut CornerCache>,
        mut settle: impl FnMut(F8, F8, f32) -> Option<F8>,
    ) -> F8 {
        match self.field {
            DensityField::Slab { .. } => {
                let lanes = p.to_lanes();
                F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                    self.raw_octaves(lanes[i], max_octaves)
                }))
            }
            DensityField::Clouds {
                frequency,
                octaves,
                coverage,
                falloff,
                offset,
            } => {
                let h = ((p.y - F8::splat(self.min.y)) / F8::splat(self.max.y - self.min.y))
                    .fast_max(F8::ZERO)
                    .fast_min(F8::ONE);
                let shape = F8::splat(4.0) * h * (F8::ONE - h);
                let q = p * F8::splat(frequency) + offset;
                let height = F8::splat(falloff) * (F8::ONE - shape);
                let base = F8::splat(coverage) - height;
                let bounds = |partial: F8, rest: f32| {
                    let reach = F8::splat(rest + BOUND_SLACK);
                    settle(partial + base - reach, partial + base + reach, rest)
                };
                match fbm3_x8_with(q, octaves.min(max_octaves), cache, bounds) {
                    Ok(fbm) => fbm + F8::splat(coverage) - height,
                    Err(stand_in) => stand_in,
                }
            }
        }
    }

    /// [`Volume::integrate`] of up to eight rays at once (lanes whose bit is set in
    /// `active`), each up to its own `t_max`: equal to the plain march of each ray bit for
    /// bit, with the same counts.
    #[must_use]
    pub fn integrate_x8(
        &self,
        rays: &[Ray; LANES],
        t_max: &[f32; LANES],
        active: u32,
        sun: Option<(Vec3, Vec3)>,
        c: &mut Counters,
    ) -> [VolumeSample; LANES] {
        let mut out = [VolumeSample {
            transmittance: 1.0,
            radiance: Vec3::ZERO,
            steps: 0,
        }; LANES];
        let mut t = [0.0_f32; LANES];
        let mut end = [0.0_f32; LANES];
        let mut phase = [0.0_f32; LANES];
        let mut live = 0u32;
        for i in (0..LANES).filter(|i| active & (1 << i) != 0) {
            let Some(span) = ray_box(&rays[i], self.min, self.max) else {
                continue;
            };
            (t[i], end[i]) = (span.x, span.y.min(t_max[i]));
            phase[i] = sun.map_or(0.0, |(l, _)| {
                henyey_greenstein(rays[i].dir.dot(l), self.phase_g)
            });
            if t[i] < end[i] && self.max_steps > 0 {
                live |= 1 << i;
            }
        }
        let inv_l = 1.0 / self.lipschitz();
        let mut queue = LightQueue {
            dense: [Dense::default(); QUEUE],
            n: 0,
            corners: [CornerCache::default(); LIGHT_CACHED],
        };
        // The lanes' rays, positions and step counts in SIMD lanes; each line below is the
        // plain loop's arithmetic lane-wise (`Ray::at`, `step.min(end − t)`, the jump).
        // Lanes that are not marching follow a live one (same ray, same steps), so the
        // eight points stay together and share noise cells.
        let follow = live.trailing_zeros() as usize % LANES;
        let lane = |i: usize| if live & (1 << i) != 0 { i } else { follow };
        let mut o = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[lane(i)].origin));
        let mut d = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[lane(i)].dir));
        let mut tv = F8::from(std::array::from_fn::<f32, LANES, _>(|i| t[lane(i)]));
        let mut endv = F8::from(std::array::from_fn::<f32, LANES, _>(|i| end[lane(i)]));
        let (step, half, inv) = (F8::splat(self.step), F8::splat(0.5), F8::splat(inv_l));
        let most = F8::splat(self.max_steps as f32); // exact: at most 100 000
        let mut steps = F8::ZERO;
        let mut livem = lane_mask(live);
        let mut corners = CornerCache::default();
        // The widest interval of `raw` that can still settle a sample as a plain empty step.
        let reach = 0.5 * self.step / inv_l;
        while live != 0 {
            let dt = step.fast_min(endv - tv);
            let pm = o + d * (tv + half * dt);
            // A packet whose live lanes are all empty and take the plain step there (`dt`,
            // not a jump: `raw` above −dt·L/2) needs no more octaves; −0 acts the same.
            let raw = self.raw_octaves_x8_with(pm, u32::MAX, Some(&mut corners), |lo, hi, rest| {
                if 2.0 * rest >= reach {
                    return None; // the octaves left could still decide between dense and a jump
                }
                let empty = hi.cmp_lt(F8::ZERO);
                let plain = if self.adaptive {
                    empty & (half * dt - lo * inv).cmp_le(dt)
                } else {
                    empty
                };
                (plain | !livem).all().then_some(F8::splat(-0.0))
            });
            steps += livem & F8::ONE;
            let dense = raw.cmp_gt(F8::ZERO) & livem;
            let mut bits = dense.move_mask() as u32;
            let mut spent = 0u32;
            if bits != 0 {
                let (raw, dt, pm) = (raw.to_array(), dt.to_array(), pm.to_lanes());
                while bits != 0 {
                    let i = bits.trailing_zeros() as usize;
                    bits &= bits - 1;
                    let rho = self.density_of(raw[i]);
                    let dtr = (-self.sigma * rho * dt[i]).exp();
                    if sun.is_some() {
                        let w = out[i].transmittance * (1.0 - dtr);
                        self.queue_dense(&mut queue, i, pm[i], w, sun, &phase, &mut out, c);
                    } else {
                        let o = &mut out[i];
                        o.radiance += o.transmittance * (1.0 - dtr) * self.albedo * self.ambient;
                    }
                    let o = &mut out[i];
                    o.transmittance *= dtr;
                    if o.transmittance < self.min_transmittance {
                        spent |= 1 << i;
                    }
                }
            }
            // Dense: the fixed step; empty: the jump past the empty ball (adaptive).
            let empty_step = if self.adaptive {
                dt.fast_max(half * dt - raw * inv)
            } else {
                dt
            };
            // Every lane steps by its own sample (a follower as the lane it follows).
            tv = raw.cmp_gt(F8::ZERO).blend(tv + dt, tv + empty_step);
            livem = livem & tv.cmp_lt(endv) & steps.cmp_lt(most);
            if spent != 0 {
                livem &= !lane_mask(spent);
            }
            let was = live;
            live = livem.move_mask() as u32;
            if live != was && live != 0 {
                // Lanes that stopped follow a live lane from here.
                let f = live.trailing_zeros() as usize;
                let dead = !livem;
                let pick = |v: F8| dead.blend(F8::splat(v.as_array_ref()[f]), v);
                o = Vec3x8 {
                    x: pick(o.x),
                    y: pick(o.y),
                    z: pick(o.z),
                };
                d = Vec3x8 {
                    x: pick(d.x),
                    y: pick(d.y),
                    z: pick(d.z),
                };
                tv = pick(tv);
                endv = pick(endv);
            }
        }
        let steps = steps.to_array();
        for (o, s) in out.iter_mut().zip(steps) {
            o.steps = s as u32;
        }
        self.flush(&mut queue, sun, &phase, &mut out, c);
        for o in &out {
            c.volume_steps += u64::from(o.steps);
        }
        out
    }

    /// Queue the dense sample of lane `lane` at `p` (weight `w`); a full queue is worked
    /// out first.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    fn queue_dense(
        &self,
        q: &mut LightQueue,
        lane: usize,
        p: Vec3,
        w: f32,
        sun: Option<(Vec3, Vec3)>,
        phase: &[f32; LANES],
        out: &mut [VolumeSample; LANES],
        c: &mut Counters,
    ) {
        if q.n == QUEUE {
            self.flush(q, sun, phase, out, c);
        }
        q.dense[q.n] = Dense { lane, p, w };
        q.n += 1;
    }

    /// Work out the light of every queued dense sample, eight samples' light marches in
    /// lockstep (`sun_transmittance`'s loop lane-wise, each lane's optical depth summed in
    /// its own order), and add it to its lane, in the order the samples were queued.
    fn flush(
        &self,
        q: &mut LightQueue,
        sun: Option<(Vec3, Vec3)>,
        phase: &[f32; LANES],
        out: &mut [VolumeSample; LANES],
        c: &mut Counters,
    ) {
        let n = std::mem::take(&mut q.n);
        let Some((l, radiance)) = sun else {
            return;
        };
        for group in (0..n).step_by(LANES) {
            let g = LANES.min(n - group);
            let dense: [Dense; LANES] = std::array::from_fn(|k| q.dense[group + k.min(g - 1)]);
            let mut depth = [0.0_f32; LANES];
            if self.light_march {
                depth = self.light_depths_x8(&dense, g, l, &mut q.corners, c);
            }
            for (d, depth) in dense.iter().zip(depth).take(g) {
                let ts = if self.light_march {
                    (-self.sigma * depth).exp()
                } else {
                    1.0
                };
                let mut light = self.ambient;
                light += radiance * (ts * phase[d.lane]);
                out[d.lane].radiance += d.w * self.albedo * light;
            }
        }
    }

    /// The optical depths of the light marches of the first `g` of `dense` toward `l`:
    /// `sun_transmittance`'s loop with the eight marches in SIMD lanes (each lane's step,
    /// midpoint and sum are the plain one's operations in the plain order, so every depth is
    /// the plain one bit for bit), step `j`'s noise corners kept in `corners[j]`.
    fn light_depths_x8(
        &self,
        dense: &[Dense; LANES],
        g: usize,
        l: Vec3,
        corners: &mut [CornerCache; LIGHT_CACHED],
        c: &mut Counters,
    ) -> [f32; LANES] {
        let exit = F8::from(std::array::from_fn::<f32, LANES, _>(|k| {
            let ray = Ray {
                origin: dense[k].p,
                dir: l,
            };
            ray_box(&ray, self.min, self.max).map_or(0.0, |t| t.y)
        }));
        let origin = Vec3x8::from_lanes(&std::array::from_fn(|k| dense[k].p));
        let (dir, step, half) = (Vec3x8::splat(l), F8::splat(self.light_step), F8::splat(0.5));
        let lanes = lane_mask((1u32 << g) - 1);
        let mut t = F8::ZERO;
        let mut depth = F8::ZERO;
        for j in 0..self.light_steps as usize {
            let marching = t.cmp_lt(exit) & lanes;
            let bits = marching.move_mask() as u32;
            if bits == 0 {
                break;
            }
            let dl = step.fast_min(exit - t);
            let at = origin + dir * (t + half * dl);
            // Lanes that are done take a marching lane's point (their value is not used; the
            // eight points stay together and share noise cells).
            let f = bits.trailing_zeros() as usize;
            let pick = |v: F8| marching.blend(v, F8::splat(v.as_array_ref()[f]));
            let p = Vec3x8 {
                x: pick(at.x),
                y: pick(at.y),
                z: pick(at.z),
            };
            // Where every marching lane is surely empty (density 0) or surely at `raw >= 1`
            // (density `density`), the octaves left cannot change the sum: 0 and 1 act the same.
            let raw =
                self.raw_octaves_x8_with(p, LIGHT_OCTAVES, corners.get_mut(j), |lo, hi, _| {
                    let (empty, full) = (hi.cmp_le(F8::ZERO), lo.cmp_ge(F8::ONE));
                    (empty | full | !marching)
                        .all()
                        .then(|| full.blend(F8::ONE, F8::ZERO))
                });
            depth = marching.blend(depth + self.density_of_x8(raw) * dl, depth);
            t = marching.blend(t + dl, t);
            c.volume_light_steps += u64::from(bits.count_ones());
        }
        depth.to_array()
    }

    /// [`Volume::density_of`] lane-wise, bit for bit.
    #[inline]
    fn density_of_x8(&self, raw: F8) -> F8 {
        let rho = match self.field {
            DensityField::Slab { .. } => F8::splat(self.density),
            DensityField::Clouds { .. } => F8::splat(self.density) * raw.fast_min(F8::ONE),
        };
        raw.cmp_gt(F8::ZERO).blend(rho, F8::ZERO)
    }
}
