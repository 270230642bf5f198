//! The sphere-tracing loop (slide ⑤ "Raymarching-Algorithmus", Hart 1996).
//!
//! ```text
//! t = 0
//! for i in 0..MAX_ITER:
//!     d = scene(ro + t * rd)
//!     if d < EPSILON: hit
//!     t += d
//! ```
//!
//! The slide's loop returns only `t`, so a ray that runs out of steps looks like a hit and a sky
//! pixel takes the floor's colour. Here the loop also has a maximum distance and returns *why*
//! it stopped ([`Outcome`]), how many steps and SDF evaluations it took, and the last distance.
//! It terminates for every input: at most `max_steps` evaluations, and a step that no longer
//! moves `t` in f32 (`t + d == t`, far from the origin) ends it as [`Outcome::StepLimit`].

use glam::Vec2;

use crate::ray::Ray;
use crate::sdf::Sdf;

/// Why a march stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The distance fell below the epsilon: `t` is on the surface (within epsilon).
    Hit,
    /// `t` passed the maximum distance: nothing along the ray.
    Miss,
    /// The step budget ran out (or the step became too small to move `t` in f32) before the
    /// ray hit or left the scene: the answer is unknown, not a hit.
    StepLimit,
    /// The ray started inside a solid (first distance below `-epsilon`).
    Inside,
    /// The distance function returned NaN: a bug in the SDF. `t` is the last good position.
    Invalid,
}

impl Outcome {
    /// The lower-case name used in JSON and tables (`hit`, `miss`, `step_limit`, `inside`,
    /// `invalid`).
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Outcome::Hit => "hit",
            Outcome::Miss => "miss",
            Outcome::StepLimit => "step_limit",
            Outcome::Inside => "inside",
            Outcome::Invalid => "invalid",
        }
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The knobs of the march loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchSettings {
    /// Absolute surface threshold: a distance below it is a hit (the talk's `EPSILON`).
    pub epsilon: f32,
    /// Distance-relative threshold: a hit also when `d < relative_epsilon * t` (the pixel
    /// footprint or f32 precision far away). `0` switches it off.
    pub relative_epsilon: f32,
    /// Most SDF evaluations along one ray (the talk's `MAX_ITER`).
    pub max_steps: u32,
    /// Past this `t` the ray is a miss.
    pub max_distance: f32,
    /// Each step moves `step_factor * d`; below 1 for bound or distorted SDFs. In `(0, 2)`.
    pub step_factor: f32,
    /// Over-relaxation `omega` in `[1, 2)`: above 1, [`march`] uses
    /// [`crate::relaxed::march_relaxed`] (step `omega * d` with the safe fallback) instead of
    /// the textbook loop. 1 (the default) is Hart's loop.
    pub relaxation: f32,
}

impl Default for MarchSettings {
    /// The talk's constants (epsilon 0.001, step factor 0.95) with a 128-step budget and a
    /// maximum distance of 100.
    fn default() -> Self {
        MarchSettings {
            epsilon: 1e-3,
            relative_epsilon: 0.0,
            max_steps: 128,
            max_distance: 100.0,
            step_factor: 0.95,
            relaxation: 1.0,
        }
    }
}

/// The largest step budget [`MarchSettings::validate`] accepts.
pub const MAX_STEPS_LIMIT: u32 = 1_000_000;

impl MarchSettings {
    /// Check every field; the error names the field and the accepted range.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.epsilon > 0.0 && self.epsilon.is_finite()) {
            return Err(format!(
                "epsilon must be a positive finite number, got {}",
                self.epsilon
            ));
        }
        if !(self.relative_epsilon >= 0.0 && self.relative_epsilon < 1.0) {
            return Err(format!(
                "relative epsilon must be in [0, 1), got {}",
                self.relative_epsilon
            ));
        }
        if self.max_steps == 0 || self.max_steps > MAX_STEPS_LIMIT {
            return Err(format!(
                "max steps must be in 1..={MAX_STEPS_LIMIT}, got {}",
                self.max_steps
            ));
        }
        if !(self.max_distance > 0.0 && self.max_distance.is_finite()) {
            return Err(format!(
                "max distance must be a positive finite number, got {}",
                self.max_distance
            ));
        }
        if !(self.step_factor > 0.0 && self.step_factor < 2.0) {
            return Err(format!(
                "step factor must be in (0, 2), got {}",
                self.step_factor
            ));
        }
        Ok(())
    }

    /// The hit threshold at parameter `t`: `max(epsilon, relative_epsilon * t)`.
    #[inline]
    #[must_use]
    pub fn threshold(&self, t: f32) -> f32 {
        self.epsilon.max(self.relative_epsilon * t)
    }
}

/// What a march found, and what it cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchResult {
    /// Why the march stopped.
    pub outcome: Outcome,
    /// Ray parameter where it stopped (always finite).
    pub t: f32,
    /// Loop iterations (one SDF evaluation each).
    pub steps: u32,
    /// SDF evaluations spent by the march (equal to `steps` for sphere tracing).
    pub evals: u32,
    /// The last distance evaluated (finite; `±f32::MAX` stands for an infinite distance).
    pub distance: f32,
}

impl MarchResult {
    /// A march that stopped with `outcome` at `t` after `steps` steps of one evaluation each,
    /// the last distance being `distance`.
    #[inline]
    #[must_use]
    pub(crate) const fn stopped(
        outcome: Outcome,
        t: f32,
        steps: u32,
        distance: f32,
    ) -> MarchResult {
        MarchResult {
            outcome,
            t,
            steps,
            evals: steps,
            distance,
        }
    }

    /// True when the march found a surface.
    #[inline]
    #[must_use]
    pub fn is_hit(&self) -> bool {
        self.outcome == Outcome::Hit
    }
}

/// March along a ray given only as "distance at parameter t", calling `observe(t, d)` for
/// every evaluation. The 3D ([`march`]) and 2D ([`march_2d`]) loops are this one.
#[inline]
pub fn march_along<D, O>(
    mut distance_at: D,
    settings: &MarchSettings,
    mut observe: O,
) -> MarchResult
where
    D: FnMut(f32) -> f32,
    O: FnMut(f32, f32),
{
    let mut t = 0.0_f32;
    let mut last = f32::MAX;
    for step in 1..=settings.max_steps {
        let d = distance_at(t);
        if d.is_nan() {
            return MarchResult::stopped(Outcome::Invalid, t, step, last);
        }
        observe(t, d);
        last = finite(d);
        match settle(settings, step, t, d, last) {
            Ok(next) => t = next,
            Err(stopped) => return stopped,
        }
    }
    let n = settings.max_steps;
    MarchResult::stopped(Outcome::StepLimit, t, n, last)
}

/// `d` clamped to the finite range (`±f32::MAX` stands for an infinite distance).
#[inline]
pub(crate) fn finite(d: f32) -> f32 {
    d.clamp(-f32::MAX, f32::MAX)
}

/// One step of the loop after a (non-NaN) distance `d` at `t`, the `step`-th evaluation:
/// `Ok(next t)` to go on, or `Err(result)` when the march stops here (inside, hit, miss, or
/// no progress in f32). `last` is `d` made finite. The packet march ([`crate::packet`]) calls
/// this too, so both loops decide the same way.
#[inline]
pub(crate) fn settle(
    settings: &MarchSettings,
    step: u32,
    t: f32,
    d: f32,
    last: f32,
) -> Result<f32, MarchResult> {
    let threshold = settings.threshold(t);
    if step == 1 && d <= -threshold {
        return Err(MarchResult::stopped(Outcome::Inside, t, step, last));
    }
    if d < threshold {
        return Err(MarchResult::stopped(Outcome::Hit, t, step, last));
    }
    let next = t + d * settings.step_factor;
    if !(next <= settings.max_distance) {
        let t = if next.is_finite() {
            next
        } else {
            settings.max_distance
        };
        return Err(MarchResult::stopped(Outcome::Miss, t, step, last));
    }
    if next == t {
        // The step is below f32 resolution at this t: no further progress is possible.
        return Err(MarchResult::stopped(Outcome::StepLimit, t, step, last));
    }
    Ok(next)
}

/// Sphere-trace `sdf` along `ray` (the slide's `raymarch(ro, rd)`). With
/// `settings.relaxation > 1` this is the over-relaxed march of [`crate::relaxed`].
#[inline]
#[must_use]
pub fn march<S: Sdf + ?Sized>(sdf: &S, ray: &Ray, settings: &MarchSettings) -> MarchResult {
    if settings.relaxation > 1.0 {
        return crate::relaxed::march_relaxed(sdf, ray, settings, settings.relaxation);
    }
    march_along(|t| sdf.distance(ray.at(t)), settings, |_, _| {})
}

/// Sphere-trace `sdf` along `ray`, calling `observe(t, d)` at every step (for `sdf trace`
/// and for drawing the march).
#[inline]
pub fn march_traced<S, O>(sdf: &S, ray: &Ray, settings: &MarchSettings, observe: O) -> MarchResult
where
    S: Sdf + ?Sized,
    O: FnMut(f32, f32),
{
    march_along(|t| sdf.distance(ray.at(t)), settings, observe)
}

/// Sphere-trace a 2D distance field from `origin` along the unit direction `dir`, calling
/// `observe(t, d)` at every step (chapter 1 draws a circle of radius `d` at each one).
#[inline]
pub fn march_2d<F, O>(
    sdf: F,
    origin: Vec2,
    dir: Vec2,
    settings: &MarchSettings,
    observe: O,
) -> MarchResult
where
    F: Fn(Vec2) -> f32,
    O: FnMut(f32, f32),
{
    march_along(|t| sdf(origin + t * dir), settings, observe)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{sd_plane, sd_sphere};
    use glam::Vec3;

    fn ray(o: Vec3, d: Vec3) -> Ray {
        Ray::new(o, d).unwrap()
    }

    #[test]
    fn hits_a_sphere_in_front() {
        let s = |p: Vec3| sd_sphere(p, 1.0);
        let r = march(
            &s,
            &ray(Vec3::new(0.0, 0.0, -5.0), Vec3::Z),
            &MarchSettings::default(),
        );
        assert_eq!(r.outcome, Outcome::Hit);
        assert!((r.t - 4.0).abs() < 2e-3, "t = {}", r.t);
    }

    #[test]
    fn misses_when_leaving_max_distance() {
        let s = |p: Vec3| sd_sphere(p, 1.0);
        let r = march(
            &s,
            &ray(Vec3::new(0.0, 3.0, -5.0), Vec3::Z),
            &MarchSettings::default(),
        );
        assert_eq!(r.outcome, Outcome::Miss);
        assert!(r.t.is_finite());
    }

    #[test]
    fn running_out_of_steps_is_not_a_hit() {
        // A grazing ray over a plane with 8 steps cannot reach the plane.
        let s = |p: Vec3| sd_plane(p, 0.0);
        let settings = MarchSettings {
            max_steps: 8,
            ..MarchSettings::default()
        };
        let r = march(
            &s,
            &ray(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -0.05, 1.0)),
            &settings,
        );
        assert_eq!(r.outcome, Outcome::StepLimit);
        assert_eq!(r.steps, 8);
    }

    #[test]
    fn starting_inside_is_reported() {
        let s = |p: Vec3| sd_sphere(p, 1.0);
        let r = march(&s, &ray(Vec3::ZERO, Vec3::X), &MarchSettings::default());
        assert_eq!(r.outcome, Outcome::Inside);
        assert_eq!(r.steps, 1);
    }

    #[test]
    fn nan_and_infinite_distances_do_not_leak() {
        let nan = |_: Vec3| f32::NAN;
        let r = march(&nan, &ray(Vec3::ZERO, Vec3::X), &MarchSettings::default());
        assert_eq!(r.outcome, Outcome::Invalid);
        assert!(r.t.is_finite() && r.distance.is_finite());
        let inf = |_: Vec3| f32::INFINITY;
        let r = march(&inf, &ray(Vec3::ZERO, Vec3::X), &MarchSettings::default());
        assert_eq!(r.outcome, Outcome::Miss);
        assert!(r.t.is_finite() && r.distance.is_finite());
    }

    #[test]
    fn stalls_far_away_end_as_step_limit() {
        // A constant tiny distance far from the origin cannot move t in f32.
        let s = |_: Vec3| 1e-2;
        let settings = MarchSettings {
            max_distance: 1e9,
            max_steps: 1_000_000,
            ..Default::default()
        };
        let far = Ray {
            origin: Vec3::ZERO,
            dir: Vec3::X,
        };
        let r = march_along(
            |t| if t < 1e6 { 1e6 } else { s(far.at(t)) },
            &settings,
            |_, _| {},
        );
        assert_eq!(r.outcome, Outcome::StepLimit);
        assert!(
            r.steps < 10,
            "stall must be detected, took {} steps",
            r.steps
        );
    }

    #[test]
    fn validate_names_the_field() {
        let bad = MarchSettings {
            epsilon: -1.0,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("epsilon"));
        let bad = MarchSettings {
            max_steps: 0,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("max steps"));
        let bad = MarchSettings {
            max_distance: f32::INFINITY,
            ..Default::default()
        };
        assert!(bad.validate().unwrap_err().contains("max distance"));
        assert!(MarchSettings::default().validate().is_ok());
    }
}
