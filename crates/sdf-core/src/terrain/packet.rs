//! The fbm terrain for eight rays at once: value noise, the octave-prefix bound and the bounded
//! march in the lanes of a `wide::f32x8`.
//!
//! A fast path, not a new definition: every lane repeats the scalar operations of
//! [`value_noise_value`](crate::noise::value_noise_value), [`FbmTerrain::distance_bound`] and
//! the bounded [`march_terrain`](super::march_terrain) in the same order (no fused
//! multiply-add, the same hash in wrapping 32-bit integers), so each lane's result is the
//! scalar one bit for bit (`tests/tests/terrain_packets.rs` holds them equal). A lane stops
//! adding octaves where the scalar bound would stop, and marches where the scalar march would
//! stop; the packet runs while any lane still works.
//!
//! What the packet saves is the dependent chain: one ray's octaves wait on each other, eight
//! rays' octaves fill the SIMD lanes. The `f32::floor` of the baseline x86-64 target is a
//! library call; here it is a truncation and a compare (exact for `|x| < 2²²`, which the
//! caller checks, else the lanes go one by one through the scalar code).

use glam::Vec3;
use wide::{f32x8, i32x8, CmpEq, CmpGt, CmpLe, CmpLt};

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::packet::floor_small_x8;
use crate::ray::Ray;

use super::{FbmTerrain, HeightField, LocalBounds, TileRay};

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
fn lane_mask(active: u8) -> f32x8 {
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
        self.distance_bound_lanes(x, y, z, active)
    }

    /// [`FbmTerrain::distance_bound_x8`] of points already in lanes (what the march keeps):
    /// the lanes outside `active` may hold anything, even NaN; they count as settled from
    /// the start, so they never hold the octave loop up, and their entries are 0.
    #[must_use]
    pub(crate) fn distance_bound_lanes(&self, x: f32x8, y: f32x8, z: f32x8, active: u8) -> BoundX8 {
        let mut out = BoundX8 {
            bound: [0.0; TERRAIN_LANES],
            full: [false; TERRAIN_LANES],
            height: [0.0; TERRAIN_LANES],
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
            for i in 0..TERRAIN_LANES {
                if active & (1 << i) != 0 {
                    out.bound[i] = self.distance_bound(Vec3::new(xs[i], ys[i], zs[i]));
                }
            }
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
        let mask = done.move_mask();
        let lanes = lane_mask(active);
        let height = f32x8::splat(base) + h;
        out.bound = (lanes & best).to_array();
        out.height = (lanes & height).to_array();
        for i in 0..TERRAIN_LANES {
            out.full[i] = mask & (1 << i) == 0;
        }
        out
    }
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

/// [`terrain_shadow`](super::terrain_shadow) from eight origins toward one light: lane `i` is
/// `terrain_shadow(field, origins[i], to_light, k, max_steps)` bit for bit; lanes outside
/// `active` give `(1, 0)`.
#[must_use]
pub fn terrain_shadow_x8(
    field: &FbmTerrain,
    origins: &[Vec3; TERRAIN_LANES],
    to_light: Vec3,
    k: f32,
    max_steps: u32,
    active: u8,
) -> [(f32, u32); TERRAIN_LANES] {
    // Every lane's state in lanes; a lane's arithmetic is the scalar loop's, in its order.
    let top = f32x8::splat(field.max_height());
    let lanes = |f: fn(&Vec3) -> f32| f32x8::from(origins.each_ref().map(f));
    let (ox, oy, oz) = (lanes(|o| o.x), lanes(|o| o.y), lanes(|o| o.z));
    let (lx, ly, lz) = (
        f32x8::splat(to_light.x),
        f32x8::splat(to_light.y),
        f32x8::splat(to_light.z),
    );
    let (kv, limit) = (f32x8::splat(k), f32x8::splat(1e-3));
    let (half, base_step, per_t) = (f32x8::splat(0.5), f32x8::splat(0.02), f32x8::splat(0.005));
    let mut res = f32x8::ONE;
    let mut t = f32x8::splat(0.02);
    let mut evals = i32x8::ZERO;
    // Running and dark lanes, all ones.
    let mut running = lane_mask(active);
    let mut dark = f32x8::ZERO;
    for _ in 0..max_steps {
        let (px, py, pz) = (ox + lx * t, oy + ly * t, oz + lz * t);
        // Lanes above the highest ground are lit (up to their penumbra).
        running &= !py.cmp_gt(top);
        let mask = running.move_mask() as u8;
        if mask == 0 {
            break;
        }
        let h = field.height_lanes(px, pz, mask);
        evals += bytemuck::cast::<f32x8, i32x8>(running) & i32x8::ONE;
        let gap = py - h;
        let below = running & gap.cmp_lt(f32x8::ZERO);
        dark |= below;
        running &= !below;
        // `res.min(c)` and `a.max(b)` of the scalar loop take the other value at a NaN.
        let c = kv * gap / t;
        let m = c.is_nan().blend(res, res.fast_min(c));
        res = running.blend(m, res);
        let faint = running & res.cmp_lt(limit);
        dark |= faint;
        running &= !faint;
        let a = half * gap;
        let b = base_step + per_t * t;
        let step = a.is_nan().blend(b, a.fast_max(b));
        t = running.blend(t + step, t);
    }
    let (res, evals, dark) = (res.to_array(), evals.to_array(), dark.move_mask() as u8);
    let mut out = [(1.0, 0); TERRAIN_LANES];
    // Lanes that left the loop lit: above the top, or out of steps.
    for i in 0..TERRAIN_LANES {
        if active & (1 << i) != 0 {
            let n = evals[i] as u32;
            out[i] = if dark & (1 << i) != 0 {
                (0.0, n)
            } else {
                (super::smoothstep(0.0, 1.0, res[i]), n)
            };
        }
    }
    out
}

/// The bounded [`march_terrain`](super::march_terrain) of eight rays (lane `i` up to
/// `max_distance[i]`, the other settings shared) over an fbm terrain: lane `i`'s result is
/// `march_terrain(field, &rays[i], settings with max_distance[i], TerrainMarch::Bounded)`
/// bit for bit. Lanes outside `active` return a zero-step miss.
#[must_use]
pub fn march_bounded_x8(
    field: &FbmTerrain,
    rays: &[Ray; TERRAIN_LANES],
    max_distance: &[f32; TERRAIN_LANES],
    settings: &MarchSettings,
    active: u8,
) -> [MarchResult; TERRAIN_LANES] {
    march_bounded_relaxed_x8(field, rays, max_distance, settings, 1.0, active)
}

/// [`march_bounded_x8`] with over-relaxed steps (Keinert et al. 2014): each step is `ω` times
/// the bound; where the sphere at the new point and the one before it do not overlap (`d +
/// d_prev < step`, always so when the new point is below the ground), the segment between is
/// not known to be empty: the lane goes back to the safe step from the point before, takes
/// one more safe step (`ω = 1`) and relaxes again. A hit is only taken at a point whose
/// segment is known empty, and a miss only when the safe step passes `max_distance`. `ω = 1`
/// is [`march_bounded_x8`] bit for bit; `ω > 1` ends on the same surface by the same test, at other steps (not bit-equal:
/// `tests/tests/terrain_packets.rs` states the tolerance).
#[must_use]
pub fn march_bounded_relaxed_x8(
    field: &FbmTerrain,
    rays: &[Ray; TERRAIN_LANES],
    max_distance: &[f32; TERRAIN_LANES],
    settings: &MarchSettings,
    relaxation: f32,
    active: u8,
) -> [MarchResult; TERRAIN_LANES] {
    march_local_relaxed_x8(
        field,
        None,
        rays,
        max_distance,
        settings,
        relaxation,
        active,
    )
}

/// [`march_bounded_relaxed_x8`] with each step's bound raised by the terrain's
/// [`LocalBounds`] ([`LocalBounds::refine`]), and each step at least the segment the ray is
/// known to run above the tiles ([`LocalBounds::clear_ahead`], not relaxed). `None`, or bounds
/// of another terrain, is [`march_bounded_relaxed_x8`] bit for bit. The raised bound never
/// exceeds `y − h`, so the same hit test and the same overlap test hold; the steps are other
/// ones (not bit-equal: `tests/tests/terrain_packets.rs` holds the frames to the plain ones,
/// `tests/tests/terrain_local.rs` the bounds to the terrain).
#[must_use]
pub fn march_local_relaxed_x8(
    field: &FbmTerrain,
    bounds: Option<&LocalBounds>,
    rays: &[Ray; TERRAIN_LANES],
    max_distance: &[f32; TERRAIN_LANES],
    settings: &MarchSettings,
    relaxation: f32,
    active: u8,
) -> [MarchResult; TERRAIN_LANES] {
    let bounds = bounds.filter(|g| g.terrain() == field);
    let mut out = [MarchResult {
        outcome: Outcome::Miss,
        t: 0.0,
        steps: 0,
        evals: 0,
        distance: f32::MAX,
    }; TERRAIN_LANES];
    let result = |outcome, t: f32, evals: u32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut t = [0.0_f32; TERRAIN_LANES];
    let mut last = [f32::MAX; TERRAIN_LANES];
    let mut evals = [0_u32; TERRAIN_LANES];
    let mut running = active;
    let mut p = [Vec3::ZERO; TERRAIN_LANES];
    let mut step = 1;
    // Over-relaxation: each lane's factor, the point before, its safe step and the step taken.
    let mut omega = [relaxation.max(1.0); TERRAIN_LANES];
    let tile_rays = rays.map(|r| TileRay::new(&r));
    // Safe steps still to take after a failed overlap test before relaxing again.
    let mut cool = [0_u32; TERRAIN_LANES];
    let mut t_prev = [0.0_f32; TERRAIN_LANES];
    let mut safe_prev = [0.0_f32; TERRAIN_LANES];
    let mut taken = [0.0_f32; TERRAIN_LANES];
    // The rays in lanes: each step's points are `origin + t · dir` lane-wise, as `Ray::at`.
    let lanes = |f: fn(&Ray) -> f32| f32x8::from(rays.each_ref().map(f));
    let (ox, oy, oz) = (
        lanes(|r| r.origin.x),
        lanes(|r| r.origin.y),
        lanes(|r| r.origin.z),
    );
    let (dx, dy, dz) = (lanes(|r| r.dir.x), lanes(|r| r.dir.y), lanes(|r| r.dir.z));
    while running != 0 && step <= settings.max_steps {
        let tv = f32x8::from(t);
        let (x, y, z) = (ox + tv * dx, oy + tv * dy, oz + tv * dz);
        let b = field.distance_bound_lanes(x, y, z, running);
        let (xs, ys, zs) = (x.to_array(), y.to_array(), z.to_array());
        for i in 0..TERRAIN_LANES {
            p[i] = Vec3::new(xs[i], ys[i], zs[i]);
        }
        // The local bounds and the tiles under the points, in lanes.
        let (refined, cells) = match bounds {
            Some(g) => g.refine_x8((x, y, z), &b.bound, &b.full, &b.height, running),
            None => (b.bound, [None; TERRAIN_LANES]),
        };
        for i in 0..TERRAIN_LANES {
            if running & (1 << i) == 0 {
                continue;
            }
            let (d, cell) = (refined[i], cells[i]);
            evals[i] += 1;
            let mut stop = |r: MarchResult, running: &mut u8| {
                out[i] = r;
                *running &= !(1 << i);
            };
            if d.is_nan() {
                stop(
                    result(Outcome::Invalid, t[i], evals[i], step, last[i]),
                    &mut running,
                );
                continue;
            }
            if omega[i] > 1.0
                && step > 1
                && d.max(0.0) * settings.step_factor + safe_prev[i] < taken[i]
            {
                // The spheres do not overlap: back to the safe step, no more relaxing.
                omega[i] = 1.0;
                cool[i] = RELAX_COOLDOWN;
                t[i] = t_prev[i] + safe_prev[i];
                continue;
            }
            last[i] = d;
            let threshold = settings.threshold(t[i]);
            if d < threshold {
                let pi = p[i];
                let height = if b.full[i] {
                    b.height[i]
                } else {
                    field.height(pi.x, pi.z)
                };
                let gap = pi.y - height;
                evals[i] += 1;
                if gap.is_nan() {
                    stop(
                        result(Outcome::Invalid, t[i], evals[i], step, last[i]),
                        &mut running,
                    );
                    continue;
                }
                last[i] = gap;
                if step == 1 && gap <= -threshold {
                    stop(
                        result(Outcome::Inside, t[i], evals[i], step, gap),
                        &mut running,
                    );
                    continue;
                }
                if gap < threshold {
                    stop(
                        result(Outcome::Hit, t[i], evals[i], step, gap),
                        &mut running,
                    );
                    continue;
                }
            }
            let sphere = d.max(0.0) * settings.step_factor;
            // The segment the local bounds know to be clear may be longer (not relaxed: past
            // its end the ground may be near).
            let safe = match bounds {
                Some(g) => sphere.max(
                    g.clear_ahead_in(cell, &tile_rays[i], t[i], max_distance[i])
                        * settings.step_factor,
                ),
                None => sphere,
            };
            let mut next = t[i] + safe;
            if omega[i] == 1.0 && relaxation > 1.0 {
                if cool[i] == 0 {
                    omega[i] = relaxation;
                } else {
                    cool[i] -= 1;
                }
            }
            if omega[i] > 1.0 {
                let relaxed = t[i] + (sphere * omega[i]).max(safe);
                if relaxed <= max_distance[i] {
                    next = relaxed;
                }
                (t_prev[i], safe_prev[i], taken[i]) = (t[i], safe, next - t[i]);
            }
            if !(next <= max_distance[i]) {
                let t = if next.is_finite() {
                    next
                } else {
                    max_distance[i]
                };
                stop(
                    result(Outcome::Miss, t, evals[i], step, last[i]),
                    &mut running,
                );
                continue;
            }
            if next == t[i] {
                stop(
                    result(Outcome::StepLimit, t[i], evals[i], step, last[i]),
                    &mut running,
                );
                continue;
            }
            t[i] = next;
        }
        step += 1;
    }
    for i in 0..TERRAIN_LANES {
        if running & (1 << i) != 0 {
            out[i] = result(
                Outcome::StepLimit,
                t[i],
                evals[i],
                settings.max_steps,
                last[i],
            );
        }
    }
    out
}

/// Safe steps a lane of [`march_local_relaxed_x8`] takes after a failed overlap test before
/// it relaxes again (1 took 5 % fewer steps than never relaxing again, 0 and 3 about 2 %).
const RELAX_COOLDOWN: u32 = 1;

/// Where a lane of [`march_bisection_x8`] is.
#[derive(Clone, Copy, Debug)]
enum Phase {
    /// Stepping from `t`.
    Step,
    /// Bisecting `[lo, hi]` after `iterations` evaluations; `lo_gap` is the gap at `lo`.
    Bisect {
        lo: f32,
        hi: f32,
        lo_gap: f32,
        iterations: u32,
    },
}

/// [`march_terrain`](super::march_terrain) with [`TerrainMarch::Bisection`] of eight rays over
/// an fbm terrain (lane `i` up to `max_distance[i]`, the other settings shared): lane `i` is
/// `march_terrain(field, &rays[i], settings with max_distance[i], Bisection { factor,
/// min_step })` bit for bit. Each lane is stepping or bisecting; either way it needs one height
/// per round, and the eight heights are one [`FbmTerrain::height_x8`]. Lanes outside `active`
/// return a zero-step miss.
#[must_use]
pub fn march_bisection_x8(
    field: &FbmTerrain,
    rays: &[Ray; TERRAIN_LANES],
    max_distance: &[f32; TERRAIN_LANES],
    settings: &MarchSettings,
    factor: f32,
    min_step: f32,
    active: u8,
) -> [MarchResult; TERRAIN_LANES] {
    let result = |outcome, t: f32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals: steps,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut out = [result(Outcome::Miss, 0.0, 0, f32::MAX); TERRAIN_LANES];
    let h_max = field.max_height();
    let mut t = [0.0_f32; TERRAIN_LANES];
    let mut t_above = [0.0_f32; TERRAIN_LANES];
    let mut last = [f32::MAX; TERRAIN_LANES];
    let mut steps = [0_u32; TERRAIN_LANES];
    let mut phase = [Phase::Step; TERRAIN_LANES];
    let mut at = [0.0_f32; TERRAIN_LANES];
    let mut p = [Vec3::ZERO; TERRAIN_LANES];
    let mut running = active;
    loop {
        // Each running lane names the parameter it needs the gap at, or finishes.
        for i in 0..TERRAIN_LANES {
            if running & (1 << i) == 0 {
                continue;
            }
            match &mut phase[i] {
                Phase::Step => {
                    if steps[i] >= settings.max_steps {
                        out[i] = result(Outcome::StepLimit, t[i], steps[i], last[i]);
                        running &= !(1 << i);
                        continue;
                    }
                    steps[i] += 1;
                    at[i] = t[i];
                }
                Phase::Bisect {
                    lo,
                    hi,
                    lo_gap,
                    iterations,
                } => {
                    if *iterations >= super::march::BISECTION_ITERATIONS
                        || steps[i] >= settings.max_steps
                        || *hi - *lo <= 1e-7 * hi.max(1.0)
                    {
                        out[i] = result(Outcome::Hit, *lo, steps[i], lo_gap.min(last[i].abs()));
                        running &= !(1 << i);
                        continue;
                    }
                    *iterations += 1;
                    steps[i] += 1;
                    at[i] = 0.5 * (*lo + *hi);
                }
            }
            p[i] = rays[i].at(at[i]);
        }
        if running == 0 {
            break;
        }
        let xs = p.map(|q| q.x);
        let zs = p.map(|q| q.z);
        let h = field.height_x8(&xs, &zs, running);
        for i in 0..TERRAIN_LANES {
            if running & (1 << i) == 0 {
                continue;
            }
            let gap = p[i].y - h[i];
            if let Phase::Bisect { lo, hi, lo_gap, .. } = &mut phase[i] {
                if gap >= 0.0 {
                    *lo = at[i];
                    *lo_gap = gap;
                } else {
                    *hi = at[i];
                }
                continue;
            }
            let ti = t[i];
            let mut stop = |r: MarchResult, running: &mut u8| {
                out[i] = r;
                *running &= !(1 << i);
            };
            if gap.is_nan() {
                stop(
                    result(Outcome::Invalid, ti, steps[i], last[i]),
                    &mut running,
                );
                continue;
            }
            last[i] = gap;
            let threshold = settings.threshold(ti);
            if steps[i] == 1 && gap <= -threshold {
                stop(result(Outcome::Inside, ti, steps[i], gap), &mut running);
                continue;
            }
            let above_top = p[i].y - h_max;
            if gap >= 0.0 && gap < threshold {
                stop(result(Outcome::Hit, ti, steps[i], gap), &mut running);
                continue;
            }
            if gap < 0.0 {
                // Bracketed: t_above is above the surface, t below it.
                phase[i] = Phase::Bisect {
                    lo: t_above[i],
                    hi: ti,
                    lo_gap: f32::MAX,
                    iterations: 0,
                };
                continue;
            }
            t_above[i] = ti;
            let step = (factor * gap).max(min_step * ti).max(above_top);
            let next = ti + step;
            if !(next <= max_distance[i]) {
                let t = if next.is_finite() {
                    next
                } else {
                    max_distance[i]
                };
                stop(result(Outcome::Miss, t, steps[i], last[i]), &mut running);
                continue;
            }
            if next == ti {
                stop(
                    result(Outcome::StepLimit, ti, steps[i], last[i]),
                    &mut running,
                );
                continue;
            }
            t[i] = next.max(0.0);
        }
    }
    out
}
