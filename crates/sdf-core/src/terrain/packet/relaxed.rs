//! The terrain's over-relaxed march with local bounds for eight rays, its state in lanes: the
//! overlap, hit and miss tests and the relaxation's bookkeeping are lane-wise arithmetic in
//! the order of [`march_local_relaxed`](super::super::march_local_relaxed) (the one-ray
//! definition each lane equals bit for bit); only the tile walk
//! ([`LocalBounds::clear_ahead_in`]) goes lane by lane, and only where the ray is above its own
//! tile's bound.

use wide::{f32x8, i32x8, CmpEq, CmpGe, CmpGt, CmpLe, CmpLt};

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::super::local::RELAX_COOLDOWN;
use super::super::{FbmTerrain, HeightField, LocalBounds, TileRay};
use super::field::lane_mask;
use super::{max_num, threshold_x8, Finished, RayLanes, TERRAIN_LANES};

/// [`march_local_relaxed`](super::super::march_local_relaxed) of eight rays (lane `i` up to
/// `max_distance[i]`), lane `i` equal to it bit for bit; lanes outside `active` return a
/// zero-step miss. That is [`march_bounded_relaxed_x8`](super::march_bounded_relaxed_x8) with
/// each step's bound raised by the terrain's [`LocalBounds`] ([`LocalBounds::refine`]), and
/// each step at least the segment the ray is known to run above the tiles
/// ([`LocalBounds::clear_ahead`], not relaxed). `None`, or bounds of another terrain, is
/// `march_bounded_relaxed_x8` bit for bit.
/// The raised bound never exceeds `y − h`, so the same hit test and the same overlap test
/// hold; the steps are other ones (not bit-equal: `tests/tests/terrain_packets.rs` holds the
/// frames to the plain ones, `tests/tests/terrain_local.rs` the bounds to the terrain).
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
    let mut done = Finished::new();
    // The rays in lanes: each step's points are `origin + t · dir` lane-wise, as `Ray::at`.
    let ray_lanes = RayLanes::new(rays);
    let tile_rays = rays.map(|r| TileRay::new(&r));
    let t_max = f32x8::from(*max_distance);
    let factor = f32x8::splat(settings.step_factor);
    let (one, zero) = (f32x8::ONE, f32x8::ZERO);
    let relaxing = relaxation > 1.0;
    let relax = f32x8::splat(relaxation.max(1.0));
    let mut t = zero;
    let mut last = f32x8::splat(f32::MAX);
    let mut evals = i32x8::ZERO;
    // Over-relaxation: each lane's factor, the point before, its safe step and the step taken.
    let mut omega = relax;
    // Safe steps still to take after a failed overlap test before relaxing again.
    let mut cool = i32x8::ZERO;
    let (mut t_prev, mut safe_prev, mut taken) = (zero, zero, zero);
    let mut bits = active;
    let mut running = lane_mask(active);
    let mut step = 1;
    while bits != 0 && step <= settings.max_steps {
        let (x, y, z) = ray_lanes.at(t);
        let b = field.distance_bound_lanes(x, y, z, bits);
        // The local bounds, the tiles under the points and their own height bounds, in lanes.
        let (d, cells, own_top) = match bounds {
            Some(g) => g.refine_x8((x, y, z), b.bound, b.full, b.height, bits),
            None => (b.bound, [None; TERRAIN_LANES], f32x8::splat(f32::INFINITY)),
        };
        let count = |m: f32x8| bytemuck::cast::<f32x8, i32x8>(m) & i32x8::ONE;
        evals += count(running);
        let invalid = running & d.is_nan();
        done.stop(
            invalid.move_mask() as u8,
            Outcome::Invalid,
            (t, last),
            evals,
            step,
        );
        let running_ok = running & !invalid;
        // Where `d` is not NaN `fast_max` is the scalar `max` (up to the sign of a zero,
        // which no sum or comparison below sees).
        let sphere = d.fast_max(zero) * factor;
        // The spheres do not overlap: back to the safe step, no more relaxing.
        let back = if relaxing && step > 1 {
            running_ok & omega.cmp_gt(one) & (sphere + safe_prev).cmp_lt(taken)
        } else {
            zero
        };
        omega = back.blend(one, omega);
        cool =
            bytemuck::cast::<f32x8, i32x8>(back).blend(i32x8::splat(RELAX_COOLDOWN as i32), cool);
        t = back.blend(t_prev + safe_prev, t);
        let mut go = running_ok & !back;
        last = go.blend(d, last);
        let threshold = threshold_x8(settings, t);
        let near = go & d.cmp_lt(threshold);
        let near_bits = near.move_mask() as u8;
        if near_bits != 0 {
            // The height where the bound did not sum every octave (the scalar `height`).
            let need = near_bits & !b.full;
            let height = if need == 0 {
                b.height
            } else {
                lane_mask(need).blend(field.height_lanes(x, z, need), b.height)
            };
            let gap = y - height;
            evals += count(near);
            let bad = near & gap.is_nan();
            done.stop(
                bad.move_mask() as u8,
                Outcome::Invalid,
                (t, last),
                evals,
                step,
            );
            let near = near & !bad;
            last = near.blend(gap, last);
            let inside = if step == 1 {
                near & gap.cmp_le(-threshold)
            } else {
                zero
            };
            done.stop(
                inside.move_mask() as u8,
                Outcome::Inside,
                (t, gap),
                evals,
                step,
            );
            let hit = near & !inside & gap.cmp_lt(threshold);
            done.stop(hit.move_mask() as u8, Outcome::Hit, (t, gap), evals, step);
            go &= !(bad | inside | hit);
        }
        // The segment the local bounds know to be clear may be longer (not relaxed: past its
        // end the ground may be near).
        let safe = match bounds {
            Some(_) if go.move_mask() == 0 => sphere,
            Some(g) => {
                // `clear_ahead_in` in lanes where it is quick: infinite above all the ground
                // and not coming down, 0 at or below the own tile's bound (the walk's first
                // test; infinite without a tile), else the walk, lane by lane.
                let above =
                    ray_lanes.dir.1.cmp_ge(zero) & y.cmp_gt(f32x8::splat(field.max_height()));
                let walking = (go & !above & y.cmp_gt(own_top)).move_mask() as u8;
                let mut clear = above.blend(f32x8::splat(f32::INFINITY), zero);
                if walking != 0 {
                    let (ts, ends) = (t.to_array(), t_max.to_array());
                    let mut walked = clear.to_array();
                    for i in 0..TERRAIN_LANES {
                        if walking & (1 << i) != 0 {
                            walked[i] = g.clear_ahead_in(cells[i], &tile_rays[i], ts[i], ends[i]);
                        }
                    }
                    clear = f32x8::from(walked);
                }
                max_num(sphere, clear * factor)
            }
            None => sphere,
        };
        let mut next = t + safe;
        if relaxing {
            let plain = go & omega.cmp_eq(one);
            let cooled = bytemuck::cast::<i32x8, f32x8>(cool.cmp_eq(i32x8::ZERO));
            omega = (plain & cooled).blend(relax, omega);
            cool = bytemuck::cast::<f32x8, i32x8>(plain & !cooled).blend(cool - i32x8::ONE, cool);
            let relaxed_lanes = go & omega.cmp_gt(one);
            let relaxed = t + max_num(sphere * omega, safe);
            next = (relaxed_lanes & relaxed.cmp_le(t_max)).blend(relaxed, next);
            t_prev = relaxed_lanes.blend(t, t_prev);
            safe_prev = relaxed_lanes.blend(safe, safe_prev);
            taken = relaxed_lanes.blend(next - t, taken);
        }
        let go = done.step_on(go, (t, next, t_max), last, evals, step);
        t = go.blend(next, t);
        running = go | back;
        bits = running.move_mask() as u8;
        step += 1;
    }
    done.stop(
        bits,
        Outcome::StepLimit,
        (t, last),
        evals,
        settings.max_steps,
    );
    done.out
}
