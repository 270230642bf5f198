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
//! library call; here it is one rounding instruction where the CPU has it, else a truncation
//! and a compare ([`floor_small_x8`](crate::packet::floor_small_x8), exact for `|x| < 2²²`,
//! which the caller checks, else the lanes go one by one through the scalar code). The field
//! in lanes is `field.rs`; the shadows and the marches are here.

use glam::Vec3;
use wide::{f32x8, i32x8, CmpGt, CmpLt};

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::{FbmTerrain, HeightField};

mod field;
mod relaxed;
pub(crate) use field::lane_mask;
pub use field::{BoundX8, TERRAIN_LANES};
pub use relaxed::march_local_relaxed_x8;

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
