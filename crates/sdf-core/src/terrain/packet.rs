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
use wide::{f32x8, i32x8, CmpEq, CmpGt, CmpLe, CmpLt};

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::{FbmTerrain, HeightField};

mod bisection;
mod field;
mod relaxed;
pub use bisection::march_bisection_x8;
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

/// `a.max(b)` of `f32` lane-wise: the other value where one is NaN.
#[inline(always)]
fn max_num(a: f32x8, b: f32x8) -> f32x8 {
    // `fast_max` gives `b` where either is NaN.
    b.is_nan().blend(a, a.fast_max(b))
}

/// The results of a packet march, filled in as its lanes stop.
struct Finished {
    out: [MarchResult; TERRAIN_LANES],
}

/// A packet march's rays in lanes: each step's points are `origin + t · dir` lane-wise, as
/// [`Ray::at`].
struct RayLanes {
    origin: (f32x8, f32x8, f32x8),
    dir: (f32x8, f32x8, f32x8),
}

impl RayLanes {
    /// The eight rays' origins and directions.
    #[inline(always)]
    fn new(rays: &[Ray; TERRAIN_LANES]) -> Self {
        let lanes = |f: fn(&Ray) -> f32| f32x8::from(rays.each_ref().map(f));
        RayLanes {
            origin: (
                lanes(|r| r.origin.x),
                lanes(|r| r.origin.y),
                lanes(|r| r.origin.z),
            ),
            dir: (lanes(|r| r.dir.x), lanes(|r| r.dir.y), lanes(|r| r.dir.z)),
        }
    }

    /// The points at `t`.
    #[inline(always)]
    fn at(&self, t: f32x8) -> (f32x8, f32x8, f32x8) {
        let ((ox, oy, oz), (dx, dy, dz)) = (self.origin, self.dir);
        (ox + t * dx, oy + t * dy, oz + t * dz)
    }
}

/// [`MarchSettings::threshold`] in lanes.
#[inline(always)]
fn threshold_x8(settings: &MarchSettings, t: f32x8) -> f32x8 {
    max_num(
        f32x8::splat(settings.epsilon),
        f32x8::splat(settings.relative_epsilon) * t,
    )
}

impl Finished {
    /// The end of a step for the lanes `going` from `t` to `next`: a miss where `next` passes
    /// `t_max` (at `next` where it is finite, else at `t_max`), a step limit where `next` is
    /// `t` (the step no longer moves it); the lanes that go on.
    #[inline(always)]
    fn step_on(
        &mut self,
        going: f32x8,
        (t, next, t_max): (f32x8, f32x8, f32x8),
        last: f32x8,
        evals: i32x8,
        steps: u32,
    ) -> f32x8 {
        let miss = going & !next.cmp_le(t_max);
        let miss_t = next.is_finite().blend(next, t_max);
        self.stop(
            miss.move_mask() as u8,
            Outcome::Miss,
            (miss_t, last),
            evals,
            steps,
        );
        let going = going & !miss;
        let stuck = going & next.cmp_eq(t);
        self.stop(
            stuck.move_mask() as u8,
            Outcome::StepLimit,
            (t, last),
            evals,
            steps,
        );
        going & !stuck
    }

    /// Every lane a zero-step miss until it stops.
    #[inline]
    fn new() -> Self {
        Finished {
            out: [MarchResult {
                outcome: Outcome::Miss,
                t: 0.0,
                steps: 0,
                evals: 0,
                distance: f32::MAX,
            }; TERRAIN_LANES],
        }
    }

    /// Lanes `bits` stop with `outcome` at `t` after `evals` evaluations and `steps` steps,
    /// `distance` their last distance (clamped to finite, as the scalar march does).
    #[inline]
    fn stop(
        &mut self,
        bits: u8,
        outcome: Outcome,
        (t, distance): (f32x8, f32x8),
        evals: i32x8,
        steps: u32,
    ) {
        if bits == 0 {
            return;
        }
        let (t, distance, evals) = (t.to_array(), distance.to_array(), evals.to_array());
        for i in 0..TERRAIN_LANES {
            if bits & (1 << i) != 0 {
                self.out[i] = MarchResult {
                    outcome,
                    t: t[i],
                    steps,
                    evals: evals[i] as u32,
                    distance: distance[i].clamp(-f32::MAX, f32::MAX),
                };
            }
        }
    }
}
