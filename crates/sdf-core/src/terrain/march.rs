//! Marching a height field: the Lipschitz-bounded step, bisection, and the talk's overshoot.

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;

use super::*;

/// How [`march_terrain`] steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TerrainMarch {
    /// The safe step `max((y − h) / sqrt(1 + L²), y − max h)` (times the settings' step
    /// factor, which should be 1 or less): never steps through the surface.
    Bounded,
    /// Steps of `factor · (y − h)` (at least `min_step · t`), and when a step lands below the
    /// surface, bisection of `[t_above, t_below]`. Faster, but a ridge thinner than one step
    /// can be missed: the reference test measures how often.
    Bisection {
        /// Step as a fraction of the height difference.
        factor: f32,
        /// Smallest step as a fraction of `t`.
        min_step: f32,
    },
    /// The talk's texture-terrain step, `factor · (y − h)` with `factor = 1.1`, stepping back
    /// when below: overshoots through slopes and ridges (for comparison only).
    Overshoot {
        /// Step factor (the talk's 1.1).
        factor: f32,
    },
}

impl TerrainMarch {
    /// The faster variant with default parameters: half the height difference, at least
    /// `0.2 %` of `t`.
    pub const BISECTION: TerrainMarch = TerrainMarch::Bisection {
        factor: 0.5,
        min_step: 2e-3,
    };

    /// The talk's overshooting step (factor 1.1).
    pub const TALK: TerrainMarch = TerrainMarch::Overshoot { factor: 1.1 };

    /// The command-line name (`bounded`, `bisection`, `talk`).
    #[must_use]
    pub const fn name(&self) -> &'static str {
        match self {
            TerrainMarch::Bounded => "bounded",
            TerrainMarch::Bisection { .. } => "bisection",
            TerrainMarch::Overshoot { .. } => "talk",
        }
    }

    /// Parse `bounded`, `bisection` or `talk`.
    pub fn parse(name: &str) -> Result<TerrainMarch, String> {
        match name {
            "bounded" => Ok(TerrainMarch::Bounded),
            "bisection" => Ok(TerrainMarch::BISECTION),
            "talk" => Ok(TerrainMarch::TALK),
            other => Err(format!(
                "unknown terrain march `{other}` (bounded, bisection, talk)"
            )),
        }
    }
}

/// Bisection iterations after a bracketed crossing: `2⁻³⁰` of the step, below f32 resolution.
pub(super) const BISECTION_ITERATIONS: u32 = 30;

/// March `ray` against the height field, up to `settings.max_distance` and at most
/// `settings.max_steps` height evaluations (bisection's evaluations included). A hit is
/// `y − h < max(ε, ε_rel · t)` (the height difference, not `t`); `t` is where it was found (for
/// bisection, the end of the bracket nearer the surface). `Inside` when the ray starts below the
/// terrain; `StepLimit` when the budget runs out or `t` stops moving; `Invalid` on a NaN
/// height. `distance` is the last height difference `y − h`.
#[must_use]
pub fn march_terrain<H: HeightField + ?Sized>(
    field: &H,
    ray: &Ray,
    settings: &MarchSettings,
    method: TerrainMarch,
) -> MarchResult {
    let l = field.lipschitz();
    let inv_slope = 1.0 / (1.0 + l * l).sqrt();
    let h_max = field.max_height();
    let gap_at = |t: f32| {
        let p = ray.at(t);
        p.y - field.height(p.x, p.z)
    };
    let result = |outcome, t: f32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals: steps,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut t = 0.0_f32;
    let mut t_above = 0.0_f32;
    let mut last = f32::MAX;
    let mut steps = 0;
    if method == TerrainMarch::Bounded {
        return march_bounded(field, ray, settings);
    }
    while steps < settings.max_steps {
        steps += 1;
        let gap = gap_at(t);
        if gap.is_nan() {
            return result(Outcome::Invalid, t, steps, last);
        }
        last = gap;
        let threshold = settings.threshold(t);
        if steps == 1 && gap <= -threshold {
            return result(Outcome::Inside, t, steps, gap);
        }
        let above_top = ray.at(t).y - h_max;
        let step = match method {
            TerrainMarch::Bounded => {
                // Handled by march_bounded; kept for the classic formula.
                if gap < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                (gap * inv_slope).max(above_top) * settings.step_factor
            }
            TerrainMarch::Overshoot { factor } => {
                // The talk's loop (with the termination fixed to test |d|, not |t|).
                if gap.abs() < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                factor * gap
            }
            TerrainMarch::Bisection { factor, min_step } => {
                if gap >= 0.0 && gap < threshold {
                    return result(Outcome::Hit, t, steps, gap);
                }
                if gap < 0.0 {
                    // Bracketed: t_above is above the surface, t below it.
                    let (mut lo, mut hi) = (t_above, t);
                    let mut lo_gap = f32::MAX;
                    for _ in 0..BISECTION_ITERATIONS {
                        if steps >= settings.max_steps || hi - lo <= 1e-7 * hi.max(1.0) {
                            break;
                        }
                        steps += 1;
                        let mid = 0.5 * (lo + hi);
                        let g = gap_at(mid);
                        if g >= 0.0 {
                            lo = mid;
                            lo_gap = g;
                        } else {
                            hi = mid;
                        }
                    }
                    return result(Outcome::Hit, lo, steps, lo_gap.min(last.abs()));
                }
                t_above = t;
                (factor * gap).max(min_step * t).max(above_top)
            }
        };
        let next = t + step;
        if !(next <= settings.max_distance) {
            let t = if next.is_finite() {
                next
            } else {
                settings.max_distance
            };
            return result(Outcome::Miss, t, steps, last);
        }
        if next == t {
            return result(Outcome::StepLimit, t, steps, last);
        }
        t = next.max(0.0);
    }
    result(Outcome::StepLimit, t, steps, last)
}

/// The bounded marches' test where the bound is below the threshold: the height difference
/// `gap` decides (invalid at a NaN, inside at the first step at or below `−threshold`, a hit
/// below `threshold`), else `None` and the march steps on; `last` becomes `gap`. `evals`
/// counts the height already.
#[inline]
pub(super) fn gap_test(
    gap: f32,
    t: f32,
    evals: u32,
    step: u32,
    threshold: f32,
    last: &mut f32,
) -> Option<MarchResult> {
    let result = |outcome, distance: f32| MarchResult {
        outcome,
        t,
        steps: step,
        evals,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    if gap.is_nan() {
        return Some(result(Outcome::Invalid, *last));
    }
    *last = gap;
    if step == 1 && gap <= -threshold {
        return Some(result(Outcome::Inside, gap));
    }
    (gap < threshold).then(|| result(Outcome::Hit, gap))
}

/// The bounded march: step by [`HeightField::distance_bound`] (times the step factor); the
/// height difference `y − h` is evaluated only where the bound is below the threshold (a bound
/// never exceeds `y − h`, so no hit is missed), and is the hit test.
fn march_bounded<H: HeightField + ?Sized>(
    field: &H,
    ray: &Ray,
    settings: &MarchSettings,
) -> MarchResult {
    let result = |outcome, t: f32, evals: u32, steps: u32, distance: f32| MarchResult {
        outcome,
        t,
        steps,
        evals,
        distance: distance.clamp(-f32::MAX, f32::MAX),
    };
    let mut t = 0.0_f32;
    let mut last = f32::MAX;
    let mut evals = 0;
    for step in 1..=settings.max_steps {
        let p = ray.at(t);
        let d = field.distance_bound(p);
        evals += 1;
        if d.is_nan() {
            return result(Outcome::Invalid, t, evals, step, last);
        }
        last = d;
        let threshold = settings.threshold(t);
        if d < threshold {
            let gap = p.y - field.height(p.x, p.z);
            evals += 1;
            if let Some(r) = gap_test(gap, t, evals, step, threshold, &mut last) {
                return r;
            }
        }
        let next = t + d.max(0.0) * settings.step_factor;
        if !(next <= settings.max_distance) {
            let t = if next.is_finite() {
                next
            } else {
                settings.max_distance
            };
            return result(Outcome::Miss, t, evals, step, last);
        }
        if next == t {
            return result(Outcome::StepLimit, t, evals, step, last);
        }
        t = next;
    }
    result(Outcome::StepLimit, t, evals, settings.max_steps, last)
}
