//! The terrain's bisection march (the lake's reflections) for eight rays, its state in lanes:
//! each lane is stepping or bisecting, and either way needs one height per round, so a round
//! is one height packet and lane-wise arithmetic in the scalar march's order.

use wide::{f32x8, i32x8, CmpEq, CmpGe, CmpLe, CmpLt};

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::super::march::BISECTION_ITERATIONS;
use super::super::{FbmTerrain, HeightField};
use super::field::lane_mask;
use super::{max_num, threshold_x8, Finished, RayLanes, TERRAIN_LANES};

/// [`march_terrain`](super::super::march_terrain) with
/// [`TerrainMarch::Bisection`](super::super::TerrainMarch::Bisection) of eight rays over an fbm
/// terrain (lane `i` up to `max_distance[i]`, the other settings shared): lane `i` is
/// `march_terrain(field, &rays[i], settings with max_distance[i], Bisection { factor,
/// min_step })` bit for bit. Lanes outside `active` return a zero-step miss.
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
    let mut done = Finished::new();
    let ray_lanes = RayLanes::new(rays);
    let t_max = f32x8::from(*max_distance);
    let top = f32x8::splat(field.max_height());
    let (factor, min_step) = (f32x8::splat(factor), f32x8::splat(min_step));
    let (zero, one, half) = (f32x8::ZERO, f32x8::ONE, f32x8::splat(0.5));
    let (mut t, mut t_above, mut last) = (zero, zero, f32x8::splat(f32::MAX));
    // The bisecting lanes (all ones) with their brackets, the gap at `lo` and their rounds.
    let mut bisecting = zero;
    let (mut lo, mut hi, mut lo_gap) = (zero, zero, zero);
    let mut iterations = i32x8::ZERO;
    let mut running = lane_mask(active);
    // Every running lane takes one evaluation a round, so the lanes' step counts are the
    // rounds.
    let mut steps = 0_u32;
    loop {
        // Each running lane names the parameter it needs the gap at, or finishes.
        let bits = running.move_mask() as u8;
        if bits == 0 {
            break;
        }
        let out_of_steps = steps >= settings.max_steps;
        if out_of_steps {
            let stepping = running & !bisecting;
            done.stop(
                stepping.move_mask() as u8,
                Outcome::StepLimit,
                (t, last),
                i32x8::splat(steps as i32),
                steps,
            );
        }
        let narrow = (hi - lo).cmp_le(f32x8::splat(1e-7) * max_num(hi, one));
        let settled = iterations.cmp_eq(i32x8::splat(BISECTION_ITERATIONS as i32));
        let mut closed = bisecting & (narrow | bytemuck::cast::<i32x8, f32x8>(settled));
        if out_of_steps {
            closed = bisecting;
        }
        closed &= running;
        // `lo_gap.min(|last|)`, the other value where one is NaN (`fast_min` gives `|last|`).
        let distance = {
            let a = last.abs();
            a.is_nan().blend(lo_gap, lo_gap.fast_min(a))
        };
        done.stop(
            closed.move_mask() as u8,
            Outcome::Hit,
            (lo, distance),
            i32x8::splat(steps as i32),
            steps,
        );
        if out_of_steps {
            break;
        }
        running &= !closed;
        if running.move_mask() == 0 {
            break;
        }
        let bisect = running & bisecting;
        iterations += bytemuck::cast::<f32x8, i32x8>(bisect) & i32x8::ONE;
        steps += 1;
        let at = bisect.blend(half * (lo + hi), t);
        let (x, y, z) = ray_lanes.at(at);
        let h = field.height_lanes(x, z, running.move_mask() as u8);
        let gap = y - h;
        let count = i32x8::splat(steps as i32);
        // Bisecting lanes narrow their bracket.
        let above = bisect & gap.cmp_ge(zero);
        lo = above.blend(at, lo);
        lo_gap = above.blend(gap, lo_gap);
        hi = (bisect & !above).blend(at, hi);
        // Stepping lanes test the gap and step on, or bracket the crossing.
        let stepping = running & !bisecting;
        let invalid = stepping & gap.is_nan();
        done.stop(
            invalid.move_mask() as u8,
            Outcome::Invalid,
            (t, last),
            count,
            steps,
        );
        let stepping = stepping & !invalid;
        last = stepping.blend(gap, last);
        let threshold = threshold_x8(settings, t);
        let inside = if steps == 1 {
            stepping & gap.cmp_le(-threshold)
        } else {
            zero
        };
        done.stop(
            inside.move_mask() as u8,
            Outcome::Inside,
            (t, gap),
            count,
            steps,
        );
        let stepping = stepping & !inside;
        let hit = stepping & gap.cmp_ge(zero) & gap.cmp_lt(threshold);
        done.stop(hit.move_mask() as u8, Outcome::Hit, (t, gap), count, steps);
        let stepping = stepping & !hit;
        // Bracketed: t_above is above the surface, t below it.
        let crossed = stepping & gap.cmp_lt(zero);
        lo = crossed.blend(t_above, lo);
        hi = crossed.blend(t, hi);
        lo_gap = crossed.blend(f32x8::splat(f32::MAX), lo_gap);
        iterations = bytemuck::cast::<f32x8, i32x8>(crossed).blend(i32x8::ZERO, iterations);
        bisecting |= crossed;
        let stepping = stepping & !crossed;
        t_above = stepping.blend(t, t_above);
        let step = max_num(max_num(factor * gap, min_step * t), y - top);
        let next = t + step;
        let stepping = done.step_on(stepping, (t, next, t_max), last, count, steps);
        t = stepping.blend(max_num(next, zero), t);
        running = (running & bisecting) | stepping;
    }
    done.out
}
