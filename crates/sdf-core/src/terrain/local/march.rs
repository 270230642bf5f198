//! The over-relaxed terrain march with local bounds for one ray: the definition that each
//! lane of [`march_local_relaxed_x8`](crate::terrain::march_local_relaxed_x8) equals bit for
//! bit (`tests/tests/terrain_local.rs`).

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::super::march::gap_test;
use super::super::{FbmTerrain, HeightField};
use super::{LocalBounds, TileRay};

/// Safe steps the relaxed march takes after a failed overlap test before it relaxes again (1
/// took 5 % fewer steps than never relaxing again, 0 and 3 about 2 %).
pub(crate) const RELAX_COOLDOWN: u32 = 1;

/// The bounded march of one ray over an fbm terrain up to `t_max`, over-relaxed (Keinert et
/// al. 2014) by `relaxation` and with each step's bound raised by `bounds` (`None`, or bounds
/// of another terrain: the octave-prefix bound alone).
///
/// Each step is `ω` times the bound (the raised one: [`LocalBounds::refine`]), and at least
/// the segment the ray is known to run above the tiles ([`LocalBounds::clear_ahead`], not
/// relaxed). Where the sphere at the new point and the one before it do not overlap (`d +
/// d_prev < step`), the segment between is not known to be empty: the march goes back to the
/// safe step from the point before, takes [`RELAX_COOLDOWN`] more safe steps and relaxes
/// again. A hit is only taken where `y − h` is within the threshold, and a miss only when the
/// safe step passes `t_max`. `relaxation` 1 without bounds is
/// [`march_terrain`](crate::terrain::march_terrain)'s bounded march bit for bit.
#[must_use]
pub fn march_local_relaxed(
    field: &FbmTerrain,
    bounds: Option<&LocalBounds>,
    ray: &Ray,
    t_max: f32,
    settings: &MarchSettings,
    relaxation: f32,
) -> MarchResult {
    let bounds = bounds.filter(|g| g.terrain() == field);
    let result = |outcome, t: f32, evals: u32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let tile_ray = TileRay::new(ray);
    let (mut t, mut last, mut evals) = (0.0_f32, f32::MAX, 0_u32);
    // Over-relaxation: the factor, the point before, its safe step and the step taken.
    let mut omega = relaxation.max(1.0);
    let mut cool = 0;
    let (mut t_prev, mut safe_prev, mut taken) = (0.0_f32, 0.0_f32, 0.0_f32);
    for step in 1..=settings.max_steps {
        let p = ray.at(t);
        let (bound, full) = field.distance_bound_and_height(p);
        let cell = bounds.and_then(|g| g.locate(p.x, p.z));
        let d = match (bounds, cell) {
            (Some(g), Some(c)) => g.refine_in(c, p, bound, full),
            _ => bound,
        };
        evals += 1;
        if d.is_nan() {
            return result(Outcome::Invalid, t, evals, step, last);
        }
        if omega > 1.0 && step > 1 && d.max(0.0) * settings.step_factor + safe_prev < taken {
            // The spheres do not overlap: back to the safe step, no more relaxing.
            omega = 1.0;
            cool = RELAX_COOLDOWN;
            t = t_prev + safe_prev;
            continue;
        }
        last = d;
        let threshold = settings.threshold(t);
        if d < threshold {
            let gap = p.y - full.unwrap_or_else(|| field.height(p.x, p.z));
            evals += 1;
            if let Some(r) = gap_test(gap, t, evals, step, threshold, &mut last) {
                return r;
            }
        }
        let sphere = d.max(0.0) * settings.step_factor;
        // The segment the local bounds know to be clear may be longer (not relaxed: past its
        // end the ground may be near).
        let safe = match bounds {
            Some(g) => {
                sphere.max(g.clear_ahead_in(cell, &tile_ray, t, t_max) * settings.step_factor)
            }
            None => sphere,
        };
        let mut next = t + safe;
        if omega == 1.0 && relaxation > 1.0 {
            if cool == 0 {
                omega = relaxation;
            } else {
                cool -= 1;
            }
        }
        if omega > 1.0 {
            let relaxed = t + (sphere * omega).max(safe);
            if relaxed <= t_max {
                next = relaxed;
            }
            (t_prev, safe_prev, taken) = (t, safe, next - t);
        }
        if !(next <= t_max) {
            let t = if next.is_finite() { next } else { t_max };
            return result(Outcome::Miss, t, evals, step, last);
        }
        if next == t {
            return result(Outcome::StepLimit, t, evals, step, last);
        }
        t = next;
    }
    result(Outcome::StepLimit, t, evals, settings.max_steps, last)
}
