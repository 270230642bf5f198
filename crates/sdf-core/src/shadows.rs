//! Shadows (slide ⑦ "Licht & Schatten", "Mehr Schatten als Licht").
//!
//! The slide's hard shadow:
//!
//! ```text
//! distanceToLight  = length(L - P)
//! distanceToObject = raymarch(P, normalize(L - P))
//! isShadowed       = distanceToObject < distanceToLight
//! ```
//!
//! [`hard_shadow`] is that, with the march's [`Outcome`] instead of a bare distance (a miss is
//! not "something at `max_distance`"). [`soft_shadow`] is Inigo Quilez's penumbra estimate
//! `res = min(res, k·h/t)` over the march, and [`soft_shadow_improved`] its refinement by
//! Sebastian Aaltonen, which estimates the closest approach *between* two march samples from
//! the intersection of their spheres and so avoids the banding of the classic version.
//!
//! ## Conventions
//!
//! * `origin` is a point just above the surface: use [`shadow_origin`] (the hit point pushed
//!   `2 ε` along the normal) so the shadow ray cannot hit its own surface ("shadow acne").
//! * `to_light` is the direction toward the light (normalised here; need not be unit).
//! * `light_distance` is how far the light is from `origin`: a point light's distance, or for a
//!   directional light the march's `max_distance`. Occluders beyond it do not count.
//! * Visibility 1 = fully lit, 0 = fully shadowed; never NaN. The [`ShadowRay`] also reports
//!   the work (`steps`, `evals`) and why the ray stopped (`outcome`), so a caller can count
//!   shadow rays that ran out of budget: **a ray that runs out of steps counts as lit** (no
//!   occluder was found; a grazing ray over a floor is the common case, see [`hard_shadow`]).
//!
//! The talk's demos place "point lights" a fixed offset from the shaded point (so they act as
//! directional lights and the hard shadow only sees occluders nearer than that offset), and
//! multiply all lights by one light's shadow; here each light gets its own ray to its own
//! position.

use glam::Vec3;

use crate::counters::Counters;
use crate::march::{march, MarchSettings, Outcome};
use crate::ray::Ray;
use crate::sdf::Sdf;

/// How far [`shadow_origin`] pushes the hit point along the normal, in units of the march
/// epsilon: `2`.
///
/// A primary march stops at `d(p) < ε` and, approaching from outside with a step factor
/// below 1, never crosses the surface, so `0 <= d(p) < ε`. After the push `d >= 2ε·(n·∇d)`,
/// which is above `ε` even with a normal 45° off (a box edge), so a shadow march with the same
/// epsilon does not stop on its first step, and on a flat or convex surface `d` only grows
/// along any ray above the tangent plane: no acne even at grazing light. Larger offsets would
/// open visible gaps in contact shadows; `2ε` (2 mm at the talk's `ε = 0.001`) does not.
pub const SHADOW_OFFSET_FACTOR: f32 = 2.0;

/// The `k` used when the caller's `k` is not positive and finite: a penumbra of about
/// `1e-4` rad, i.e. hard-edged.
pub const HARD_K: f32 = 1e4;

/// Below this penumbra estimate the light counts as blocked (visibility exactly 0).
pub(crate) const RES_BLOCKED: f32 = 1e-3;

/// What a shadow ray found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowRay {
    /// Fraction of the light that arrives: 1 = fully lit, 0 = shadowed. In `[0, 1]`.
    pub visibility: f32,
    /// SDF evaluations spent (add them to [`Counters::sdf_evals`]).
    pub evals: u32,
    /// March steps taken.
    pub steps: u32,
    /// Why the ray stopped: [`Outcome::Hit`] an occluder (visibility 0), [`Outcome::Inside`]
    /// the origin is inside a solid (visibility 0), [`Outcome::Miss`] the ray reached the
    /// light, [`Outcome::StepLimit`] the budget ran out first (counted as lit, with the
    /// penumbra seen so far), [`Outcome::Invalid`] the SDF returned NaN or the direction was
    /// degenerate (counted as lit).
    pub outcome: Outcome,
}

impl ShadowRay {
    /// A light that needed no ray: visibility 1, no work.
    pub const LIT: ShadowRay = ShadowRay {
        visibility: 1.0,
        evals: 0,
        steps: 0,
        outcome: Outcome::Miss,
    };

    /// Add this ray to `counters` (one shadow ray, its SDF evaluations).
    #[inline]
    pub fn record(&self, counters: &mut Counters) {
        counters.shadow_rays += 1;
        counters.sdf_evals += u64::from(self.evals);
        counters.shadow_evals += u64::from(self.evals);
    }
}

/// The start of a shadow ray from hit point `p` with unit normal `n`:
/// `p + n · (SHADOW_OFFSET_FACTOR · ε)`, i.e. `p + 2ε n` ([`SHADOW_OFFSET_FACTOR`] explains
/// the factor). Pass the primary march's `epsilon`. A negative or NaN `epsilon` counts as 0;
/// a non-finite result falls back to `p`.
#[inline]
#[must_use]
pub fn shadow_origin(p: Vec3, n: Vec3, epsilon: f32) -> Vec3 {
    let o = p + n * (SHADOW_OFFSET_FACTOR * epsilon.max(0.0));
    if o.is_finite() {
        o
    } else {
        p
    }
}

/// The ray toward the light and how far to march, or the answer when no march is needed.
/// `light_distance`: positive finite = the distance; `+∞` or NaN = `fallback` (a directional
/// light); zero or negative = the light is at the origin (lit).
#[inline]
pub(crate) fn shadow_ray(
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    fallback: f32,
) -> Result<(Ray, f32), ShadowRay> {
    let Some(ray) = Ray::new(origin, to_light) else {
        return Err(ShadowRay {
            outcome: Outcome::Invalid,
            ..ShadowRay::LIT
        });
    };
    let reach = if light_distance.is_nan() || light_distance == f32::INFINITY {
        fallback
    } else {
        light_distance
    };
    if reach > 0.0 {
        Ok((ray, reach))
    } else {
        Err(ShadowRay::LIT)
    }
}

/// The slide's hard shadow: march from `origin` toward the light with `settings`, but with
/// `max_distance = light_distance`; shadowed (0) when the march hits something nearer than the
/// light, lit (1) otherwise.
///
/// | march outcome | visibility |
/// | --- | --- |
/// | `Hit` (an occluder before the light) | 0 |
/// | `Inside` (the origin is inside a solid: a contact point) | 0 |
/// | `Miss` (reached the light) | 1 |
/// | `StepLimit` (budget ran out) | 1: no occluder was found |
/// | `Invalid` (NaN distance or degenerate direction) | 1 |
///
/// `StepLimit` counting as lit is a choice: the common cause is a ray grazing a floor toward
/// a low light, which creeps along (each step only `sin θ · t` long) and is in fact lit; an
/// occluder the ray approaches also slows it, but there the march usually hits within the
/// budget. The `outcome` is reported so a caller can count these rays.
///
/// `light_distance` `+∞` or NaN means "directional": `settings.max_distance` is used; zero or
/// negative means the light is at the origin (lit, no march).
#[inline]
#[must_use]
pub fn hard_shadow<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    settings: &MarchSettings,
) -> ShadowRay {
    let (ray, reach) = match shadow_ray(origin, to_light, light_distance, settings.max_distance) {
        Ok(r) => r,
        Err(done) => return done,
    };
    let settings = MarchSettings {
        max_distance: reach,
        ..*settings
    };
    let r = march(sdf, &ray, &settings);
    let visibility = match r.outcome {
        Outcome::Hit | Outcome::Inside => 0.0,
        Outcome::Miss | Outcome::StepLimit | Outcome::Invalid => 1.0,
    };
    ShadowRay {
        visibility,
        evals: r.evals,
        steps: r.steps,
        outcome: r.outcome,
    }
}

/// How the soft-shadow march estimates the penumbra at each sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Penumbra {
    /// iq's classic estimate at the sample itself: `k · h / t`.
    #[default]
    Classic,
    /// Aaltonen's improvement: the closest approach between this sample and the previous one,
    /// `k · d / (t - y)` ([`closest_approach`]).
    Improved,
}

/// The step rules of the soft-shadow march (lengths in scene units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftShadowSettings {
    /// First sample at `t = t_min` (the estimate divides by `t`); default `0.01`.
    pub t_min: f32,
    /// Each step is at least this long, so a ray creeping along a surface still gets through
    /// its budget; occluders thinner than this may be missed. Default `0.005`.
    pub min_step: f32,
    /// Each step is at most this long (denser sampling of the penumbra for the classic
    /// estimate). Default `+∞`: plain sphere-tracing steps, which leave open space quickly.
    pub max_step: f32,
    /// Apply `smoothstep` (`3x² - 2x³`) to the clamped estimate: a softer-looking falloff.
    /// Default `true`.
    pub smooth: bool,
}

impl Default for SoftShadowSettings {
    fn default() -> Self {
        SoftShadowSettings {
            t_min: 0.01,
            min_step: 0.005,
            max_step: f32::INFINITY,
            smooth: true,
        }
    }
}

/// The closest approach of the ray to the scene between two samples, estimated from their
/// empty spheres (Aaltonen): the previous sample, `s` back along the ray, had distance `ph`,
/// the current one has distance `h`. Nothing lies inside either sphere, so the nearest
/// occluder can be no closer to the ray than their intersection circle, which lies
/// `y = (h² - ph² + s²) / (2s)` back from the current sample at distance
/// `d = sqrt(h² - y²)` from the ray. With plain sphere-tracing steps (`s = ph`) this is
/// iq's `y = h² / (2 ph)`.
///
/// Returns `(y, d)`, or `None` when the spheres do not intersect in a circle (`s` is not
/// strictly between `|h - ph|` and `h + ph`, e.g. a clamped step jumped past `ph`, or
/// `h² <= y²`), where the pair says nothing and the caller uses the classic estimate. iq's
/// code starts with `ph = 1e20` for "no previous sample" (`y ≈ 0`, `d ≈ h`: the classic
/// estimate); the caller here simply has no previous sample.
#[inline]
#[must_use]
pub fn closest_approach(h: f32, ph: f32, s: f32) -> Option<(f32, f32)> {
    let intersect = s > 0.0 && h > 0.0 && ph > 0.0 && s < h + ph && s > (h - ph).abs();
    if !intersect {
        return None;
    }
    let y = (h * h - ph * ph + s * s) / (2.0 * s);
    let d2 = (h - y) * (h + y);
    if d2 > 0.0 && d2.is_finite() {
        Some((y, d2.sqrt()))
    } else {
        None
    }
}

/// `smoothstep(0, 1, x) = 3x² - 2x³` for `x` in `[0, 1]`.
#[inline]
#[must_use]
pub(crate) fn smoothstep01(x: f32) -> f32 {
    x * x * (3.0 - 2.0 * x)
}

/// The soft-shadow march behind [`soft_shadow`] and [`soft_shadow_improved`], with its step
/// rules explicit.
///
/// ```text
/// res = 1; t = t_min
/// repeat max_steps times, while t < light_distance:
///     h = sdf(origin + t · dir)
///     h < 0                 -> blocked (the ray is inside an occluder: contact)
///     res = min(res, estimate)      Classic: k·h/t; Improved: k·d/(t - y)
///     res < 0.001           -> blocked
///     t += clamp(h, min_step, max_step)
/// visibility = smoothstep(clamp(res, 0, 1))   (or without smoothstep)
/// ```
///
/// The estimate `k·h/t` is the tangent of the angle by which the ray clears the nearest
/// occluder, times `k`: visibility ramps from 0 (the ray grazes an occluder) to 1 (it clears
/// everything by `1/k` rad), like a light of angular radius about `1/k` seen from the point.
/// Larger `k` = harder shadows; a floor lit from `θ` above the horizon is fully lit only when
/// `k·sin θ >= 1` (classic) or `k·sin θ·√3/2 >= 1` (improved: the pair of spheres cannot tell
/// the floor from an occluder on their intersection circle, so on open floors it is about 13%
/// darker than the classic for the same `k`; k = 16 keeps a floor lit at 5° fully lit with
/// both). The umbra (where the hard shadow is 0) stays 0. `k` not positive and
/// finite counts as [`HARD_K`] (hard-edged). Never NaN.
#[allow(clippy::too_many_arguments)]
#[must_use]
pub fn soft_shadow_with<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    k: f32,
    max_steps: u32,
    method: Penumbra,
    rules: &SoftShadowSettings,
) -> ShadowRay {
    let mut march = match SoftShadowMarch::start(origin, to_light, light_distance, k, method, rules)
    {
        Ok(m) => m,
        Err(done) => return done,
    };
    while let Some(p) = march.next_point(max_steps) {
        march.feed(sdf.distance(p));
    }
    march.finish()
}

/// The soft-shadow march of [`soft_shadow_with`] as a state machine: ask it for the next point
/// ([`SoftShadowMarch::next_point`]), feed it the distance there ([`SoftShadowMarch::feed`]),
/// and [`SoftShadowMarch::finish`] it. [`soft_shadow_with`] is this loop; the packet path
/// runs eight of them in lock step with one SIMD evaluation per step, so both give the same
/// result bit for bit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SoftShadowMarch {
    pub(crate) ray: Ray,
    pub(crate) reach: f32,
    pub(crate) k: f32,
    pub(crate) method: Penumbra,
    pub(crate) min_step: f32,
    pub(crate) max_step: f32,
    pub(crate) smooth: bool,
    pub(crate) res: f32,
    pub(crate) t: f32,
    pub(crate) previous: Option<(f32, f32)>,
    pub(crate) steps: u32,
    pub(crate) outcome: Outcome,
    pub(crate) done: bool,
}

impl SoftShadowMarch {
    /// A march from `origin` toward the light, or the answer when none is needed.
    pub fn start(
        origin: Vec3,
        to_light: Vec3,
        light_distance: f32,
        k: f32,
        method: Penumbra,
        rules: &SoftShadowSettings,
    ) -> Result<SoftShadowMarch, ShadowRay> {
        let (ray, reach) = shadow_ray(origin, to_light, light_distance, f32::MAX)?;
        Ok(Self::along(ray, reach, k, method, rules))
    }

    /// The march along `ray` up to `reach`, as [`SoftShadowMarch::start`] sets it up once it
    /// has them.
    pub(crate) fn along(
        ray: Ray,
        reach: f32,
        k: f32,
        method: Penumbra,
        rules: &SoftShadowSettings,
    ) -> SoftShadowMarch {
        let k = if k > 0.0 && k.is_finite() { k } else { HARD_K };
        let t_min = if rules.t_min > 0.0 && rules.t_min.is_finite() {
            rules.t_min
        } else {
            1e-3
        };
        let min_step = if rules.min_step > 0.0 {
            rules.min_step
        } else {
            1e-4
        };
        SoftShadowMarch {
            ray,
            reach,
            k,
            method,
            min_step,
            max_step: rules.max_step.max(min_step),
            smooth: rules.smooth,
            res: 1.0,
            t: t_min,
            previous: None, // (ph, step to the current sample)
            steps: 0,
            outcome: Outcome::StepLimit,
            done: false,
        }
    }

    /// Where the next distance is needed, or `None` when the march is over (at most
    /// `max_steps` evaluations).
    #[inline]
    pub fn next_point(&mut self, max_steps: u32) -> Option<Vec3> {
        if self.done || self.steps >= max_steps {
            self.done = true;
            return None;
        }
        if !(self.t < self.reach) {
            self.outcome = Outcome::Miss;
            self.done = true;
            return None;
        }
        Some(self.ray.at(self.t))
    }

    /// The distance `h` at the point [`SoftShadowMarch::next_point`] gave.
    #[inline]
    pub fn feed(&mut self, h: f32) {
        self.steps += 1;
        if h.is_nan() {
            self.outcome = Outcome::Invalid;
            self.done = true;
            return;
        }
        if h < 0.0 {
            self.res = 0.0;
            self.outcome = Outcome::Hit;
            self.done = true;
            return;
        }
        if h == f32::INFINITY {
            self.outcome = Outcome::Miss;
            self.done = true;
            return;
        }
        let (k, t) = (self.k, self.t);
        let classic = k * h / t;
        let estimate = match (self.method, self.previous) {
            (Penumbra::Improved, Some((ph, s))) => match closest_approach(h, ph, s) {
                Some((y, d)) if t - y > 0.0 => k * d / (t - y),
                _ => classic,
            },
            _ => classic,
        };
        self.res = self.res.min(estimate);
        if self.res < RES_BLOCKED {
            self.res = 0.0;
            self.outcome = Outcome::Hit;
            self.done = true;
            return;
        }
        let step = h.max(self.min_step).min(self.max_step);
        self.previous = Some((h, step));
        self.t += step;
    }

    /// The shadow ray's answer.
    #[must_use]
    pub fn finish(&self) -> ShadowRay {
        let res = self.res.clamp(0.0, 1.0);
        let visibility = if self.smooth { smoothstep01(res) } else { res };
        ShadowRay {
            visibility,
            evals: self.steps,
            steps: self.steps,
            outcome: self.outcome,
        }
    }
}

/// iq's classic soft shadow: `res = min(res, k·h/t)` along a march toward the light, with the
/// [`SoftShadowSettings::default`] step rules (first sample at `t = 0.01`, steps
/// `max(h, 0.005)`, smoothstep on the result). `k` larger = harder (about `1/k` rad of
/// penumbra; 8–32 are typical); `k <= 0` counts as hard-edged ([`HARD_K`]). At most
/// `max_steps` evaluations; a ray that runs out counts as lit with the penumbra seen so far.
/// See [`soft_shadow_with`].
#[inline]
#[must_use]
pub fn soft_shadow<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    k: f32,
    max_steps: u32,
) -> ShadowRay {
    soft_shadow_with(
        sdf,
        origin,
        to_light,
        light_distance,
        k,
        max_steps,
        Penumbra::Classic,
        &SoftShadowSettings::default(),
    )
}

/// The improved soft shadow (Sebastian Aaltonen, popularised by iq): like [`soft_shadow`], but
/// each estimate uses the previous sample too, `res = min(res, k·d/(t - y))` with `y`, `d`
/// from [`closest_approach`] (`y = h²/(2·ph)` for plain steps), so the closest approach
/// between two samples is not missed and the penumbra has no bands. Falls back to `k·h/t`
/// at the first sample and wherever the two spheres do not intersect. Same arguments and
/// defaults as [`soft_shadow`]; see [`soft_shadow_with`].
#[inline]
#[must_use]
pub fn soft_shadow_improved<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    k: f32,
    max_steps: u32,
) -> ShadowRay {
    soft_shadow_with(
        sdf,
        origin,
        to_light,
        light_distance,
        k,
        max_steps,
        Penumbra::Improved,
        &SoftShadowSettings::default(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{sd_box, sd_plane, sd_sphere};

    const EPS: f32 = 1e-3;

    fn settings() -> MarchSettings {
        MarchSettings::default()
    }

    /// All three shadow kinds from a surface point `p` with normal `n`.
    fn all_three<S: Sdf>(
        sdf: &S,
        p: Vec3,
        n: Vec3,
        to_light: Vec3,
        dist: f32,
        k: f32,
    ) -> [ShadowRay; 3] {
        let o = shadow_origin(p, n, EPS);
        [
            hard_shadow(sdf, o, to_light, dist, &settings()),
            soft_shadow(sdf, o, to_light, dist, k, 256),
            soft_shadow_improved(sdf, o, to_light, dist, k, 256),
        ]
    }

    /// Sphere of radius 1 centred at (0, 2, 0) floating over the floor y = 0.
    const CENTRE: Vec3 = Vec3::new(0.0, 2.0, 0.0);
    fn sphere_over_plane(p: Vec3) -> f32 {
        sd_plane(p, 0.0).min(sd_sphere(p - CENTRE, 1.0))
    }

    /// Distance from `c` to the segment `p + s·dir`, `s` in `[0, len]`, and the `s` of the
    /// closest point.
    fn segment_distance(p: Vec3, dir: Vec3, len: f32, c: Vec3) -> (f32, f32) {
        let s = (c - p).dot(dir).clamp(0.0, len);
        ((p + dir * s - c).length(), s)
    }

    #[test]
    fn shadow_origin_lifts_off_the_surface() {
        let o = shadow_origin(Vec3::new(1.0, 0.0, 2.0), Vec3::Y, EPS);
        assert_eq!(o, Vec3::new(1.0, 2.0 * EPS, 2.0));
        assert!(sd_plane(o, 0.0) > EPS, "must start above the hit threshold");
        let p = Vec3::new(0.0, 0.0, -1.0);
        let o = shadow_origin(p, -Vec3::Z, EPS);
        assert!(sd_sphere(o, 1.0) > EPS);
        assert_eq!(shadow_origin(p, Vec3::splat(f32::NAN), EPS), p);
        assert_eq!(shadow_origin(p, Vec3::Y, f32::NAN), p);
    }

    #[test]
    fn grazing_light_on_a_flat_floor_has_no_acne() {
        let floor = |p: Vec3| sd_plane(p, 0.0);
        let elevation = 5.0_f32.to_radians();
        for i in 0..50 {
            let azimuth = i as f32 * 0.7;
            let l = Vec3::new(
                elevation.cos() * azimuth.cos(),
                elevation.sin(),
                elevation.cos() * azimuth.sin(),
            );
            let p = Vec3::new(i as f32 * 0.37 - 9.0, 0.0, (i * 7 % 13) as f32 - 6.0);
            // k = 16: 16 sin 5° = 1.39 >= 1, so the floor must be fully lit.
            for (j, s) in all_three(&floor, p, Vec3::Y, l, 100.0, 16.0)
                .iter()
                .enumerate()
            {
                assert!(s.visibility > 0.999, "kind {j} at {p}: {s:?}");
            }
            // A point light low over the floor.
            let light = p + l * 20.0;
            for s in all_three(&floor, p, Vec3::Y, light - p, 20.0, 16.0) {
                assert!(s.visibility > 0.999, "point light at {p}: {s:?}");
            }
        }
    }

    #[test]
    fn classic_penumbra_is_the_angle_times_k() {
        // On a floor lit from θ above the horizon, k·h/t tends to k·sin θ: with k = 8 and
        // θ = 5° the light is partly below the horizon (an area light of ~1/8 rad), by design.
        let floor = |p: Vec3| sd_plane(p, 0.0);
        let th = 5.0_f32.to_radians();
        let l = Vec3::new(th.cos(), th.sin(), 0.0);
        let o = shadow_origin(Vec3::ZERO, Vec3::Y, EPS);
        let raw = SoftShadowSettings {
            smooth: false,
            ..Default::default()
        };
        let s = soft_shadow_with(&floor, o, l, 1000.0, 8.0, 10_000, Penumbra::Classic, &raw);
        let expected = 8.0 * th.sin();
        assert!(
            (s.visibility - expected).abs() < 0.01,
            "{s:?} vs {expected}"
        );
        // The improved estimate cannot tell the floor from an occluder on the two spheres'
        // intersection circle: for plain steps at a small angle that circle's radius is
        // √3/2 of h, so the floor gets √3/2 of the classic estimate (conservative).
        let s = soft_shadow_with(&floor, o, l, 1000.0, 8.0, 10_000, Penumbra::Improved, &raw);
        let improved = expected * 3.0_f32.sqrt() / 2.0;
        assert!(
            (s.visibility - improved).abs() < 0.02,
            "{s:?} vs {improved}"
        );
    }

    #[test]
    fn sphere_over_plane_matches_the_analytic_footprint() {
        let sdf = sphere_over_plane;
        let k = 8.0;
        let dir_light = Vec3::new(0.3, 1.0, 0.2).normalize();
        let point_light = Vec3::new(1.5, 6.0, -1.0);
        let (mut umbra, mut lit) = (0, 0);
        for i in 0..41 {
            for j in 0..41 {
                let p = Vec3::new(-4.0 + i as f32 * 0.2, 0.0, -4.0 + j as f32 * 0.2);
                for point in [false, true] {
                    let (l, dist) = if point {
                        ((point_light - p).normalize(), (point_light - p).length())
                    } else {
                        (dir_light, 100.0)
                    };
                    let (m, s) = segment_distance(p, l, dist, CENTRE);
                    let [hard, soft, improved] = all_three(&sdf, p, Vec3::Y, l, dist, k);
                    if m < 1.0 - 0.02 {
                        umbra += 1;
                        assert_eq!(hard.visibility, 0.0, "hard umbra at {p} ({hard:?})");
                        assert_eq!(soft.visibility, 0.0, "soft umbra at {p} ({soft:?})");
                        assert_eq!(improved.visibility, 0.0, "improved umbra at {p}");
                    } else if m > 1.0 + 0.02 {
                        assert_eq!(hard.visibility, 1.0, "hard lit at {p} ({hard:?})");
                        // Clear of the sphere by more than 1/k rad (plus margin): fully lit.
                        if (m - 1.0) / s > 1.5 / k {
                            lit += 1;
                            assert!(soft.visibility > 0.99, "soft lit at {p}: {soft:?}");
                            assert!(improved.visibility > 0.99, "improved lit at {p}");
                        }
                    }
                }
            }
        }
        assert!(umbra > 50 && lit > 1000, "umbra {umbra}, lit {lit}");
    }

    #[test]
    fn penumbra_opens_monotonically_and_k_hardens_it() {
        let sdf = sphere_over_plane;
        let l = Vec3::Y;
        for method in [Penumbra::Classic, Penumbra::Improved] {
            let rules = SoftShadowSettings::default();
            let vis = |x: f32, k: f32| {
                let o = shadow_origin(Vec3::new(x, 0.0, 0.0), Vec3::Y, EPS);
                soft_shadow_with(&sdf, o, l, 100.0, k, 512, method, &rules).visibility
            };
            let mut last = 0.0;
            for i in 0..=60 {
                let x = 0.9 + i as f32 * 0.01; // from inside the umbra (r = 1) outward
                let v = vis(x, 8.0);
                assert!(v >= last - 0.02, "{method:?}: {v} after {last} at x = {x}");
                last = v;
            }
            assert_eq!(vis(0.95, 8.0), 0.0);
            assert!(vis(1.5, 8.0) > 0.99);
            // In the penumbra, a larger k (a smaller light) lets more light through.
            let x = 1.1;
            assert!(
                vis(x, 4.0) < vis(x, 8.0) && vis(x, 8.0) < vis(x, 32.0),
                "{method:?}"
            );
            // k <= 0 counts as hard-edged: lit just outside the hard shadow.
            assert!(vis(1.05, 0.0) > 0.99 && vis(1.05, -3.0) > 0.99);
            assert_eq!(vis(0.95, 0.0), 0.0);
        }
    }

    #[test]
    fn no_light_leaks_at_contact() {
        // A sphere resting on the floor at the origin, and a box standing on it.
        let sdf = |p: Vec3| {
            sd_plane(p, 0.0)
                .min(sd_sphere(p - Vec3::Y, 1.0))
                .min(sd_box(p - Vec3::new(3.0, 0.5, 0.0), Vec3::splat(0.5)))
        };
        let cases = [
            // Right at the sphere's contact point, light from above.
            (Vec3::ZERO, Vec3::Y),
            (Vec3::new(0.05, 0.0, 0.0), Vec3::Y),
            (Vec3::new(0.0, 0.0, -0.1), Vec3::new(0.0, 1.0, 0.2)),
            // Floor at the foot of the box wall, light behind the box.
            (Vec3::new(2.49, 0.0, 0.0), Vec3::new(1.0, 1.0, 0.0)),
            (Vec3::new(2.45, 0.0, 0.3), Vec3::new(1.0, 0.3, 0.0)),
        ];
        for (p, l) in cases {
            for (j, s) in all_three(&sdf, p, Vec3::Y, l, 100.0, 16.0)
                .iter()
                .enumerate()
            {
                assert!(s.visibility < 1e-3, "kind {j} at {p}: {s:?}");
            }
        }
        // The box wall itself, lit from the far side: its own solid is in the way.
        let p = Vec3::new(2.5, 0.5, 0.0);
        for s in all_three(&sdf, p, -Vec3::X, Vec3::new(1.0, 0.2, 0.0), 100.0, 16.0) {
            assert!(s.visibility < 1e-3, "{s:?}");
        }
    }

    #[test]
    fn hard_shadow_counts_step_limit_as_lit_and_says_so() {
        let floor = |p: Vec3| sd_plane(p, 0.0);
        let th = 5.0_f32.to_radians();
        let l = Vec3::new(th.cos(), th.sin(), 0.0);
        let o = shadow_origin(Vec3::ZERO, Vec3::Y, EPS);
        let few = MarchSettings {
            max_steps: 16,
            ..settings()
        };
        let s = hard_shadow(&floor, o, l, 100.0, &few);
        assert_eq!(s.outcome, Outcome::StepLimit);
        assert_eq!(s.visibility, 1.0);
        assert_eq!((s.steps, s.evals), (16, 16));
        // With budget enough it reaches the light.
        let s = hard_shadow(&floor, o, l, 100.0, &settings());
        assert_eq!(s.outcome, Outcome::Miss);
        // An occluder beyond a point light does not shadow.
        let wall = |p: Vec3| 5.0 - p.x;
        let s = hard_shadow(&wall, Vec3::ZERO, Vec3::X, 3.0, &settings());
        assert_eq!((s.visibility, s.outcome), (1.0, Outcome::Miss));
        let s = hard_shadow(&wall, Vec3::ZERO, Vec3::X, 8.0, &settings());
        assert_eq!((s.visibility, s.outcome), (0.0, Outcome::Hit));
        let s = soft_shadow(&wall, Vec3::ZERO, Vec3::X, 3.0, 8.0, 64);
        assert_eq!((s.visibility, s.outcome), (1.0, Outcome::Miss));
        // Directional: +∞ uses the settings' max distance.
        let s = hard_shadow(&wall, Vec3::ZERO, Vec3::X, f32::INFINITY, &settings());
        assert_eq!(s.visibility, 0.0);
        // Counting.
        let mut c = Counters::default();
        s.record(&mut c);
        assert_eq!((c.shadow_rays, c.sdf_evals), (1, u64::from(s.evals)));
    }

    #[test]
    fn improved_estimate_reduces_to_iq_and_never_nans() {
        // s = ph: y = h²/(2 ph).
        let (h, ph) = (0.3_f32, 0.5_f32);
        let (y, d) = closest_approach(h, ph, ph).unwrap();
        assert!((y - h * h / (2.0 * ph)).abs() < 1e-6);
        assert!((d - (h * h - y * y).sqrt()).abs() < 1e-6);
        // Spheres that do not intersect in a circle: no estimate.
        assert_eq!(closest_approach(1.0, 0.1, 2.0), None); // gap
        assert_eq!(closest_approach(3.0, 0.5, 0.5), None); // h > 2 ph (h² < y² in iq's)
        assert_eq!(closest_approach(0.1, 3.0, 0.5), None);
        assert_eq!(closest_approach(0.0, 1.0, 1.0), None);
        assert_eq!(closest_approach(1.0, 1e20, 1.0), None);
        for (h, ph, s) in [
            (1e-30, 1e-30, 1e-30),
            (1e30, 1e30, 1e30),
            (f32::NAN, 1.0, 1.0),
        ] {
            if let Some((y, d)) = closest_approach(h, ph, s) {
                assert!(y.is_finite() && d.is_finite());
            }
        }
    }

    #[test]
    fn never_nan_on_degenerate_input() {
        let sdf = sphere_over_plane;
        let nan_sdf = |_: Vec3| f32::NAN;
        let inf_sdf = |_: Vec3| f32::INFINITY;
        let o = Vec3::new(0.5, 0.01, 0.5);
        let dirs = [
            Vec3::Y,
            Vec3::ZERO,
            Vec3::splat(f32::NAN),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, -1.0, 0.0),
        ];
        let dists = [0.0, -1.0, f32::NAN, f32::INFINITY, 1e-9, 5.0, f32::MAX];
        let ks = [0.0, -1.0, f32::NAN, f32::INFINITY, 1e-9, 8.0, 1e30];
        for d in dirs {
            for dist in dists {
                let h = hard_shadow(&sdf, o, d, dist, &settings());
                assert!((0.0..=1.0).contains(&h.visibility), "{d} {dist}: {h:?}");
                for k in ks {
                    for steps in [0, 1, 64] {
                        for s in [
                            soft_shadow(&sdf, o, d, dist, k, steps),
                            soft_shadow_improved(&sdf, o, d, dist, k, steps),
                            soft_shadow(&nan_sdf, o, d, dist, k, steps),
                            soft_shadow_improved(&inf_sdf, o, d, dist, k, steps),
                        ] {
                            assert!((0.0..=1.0).contains(&s.visibility), "{d} {dist} {k}: {s:?}");
                            assert!(s.steps <= steps);
                        }
                    }
                }
            }
        }
        assert_eq!(
            hard_shadow(&nan_sdf, o, Vec3::Y, 5.0, &settings()).outcome,
            Outcome::Invalid
        );
        assert_eq!(
            soft_shadow(&sdf, o, Vec3::ZERO, 5.0, 8.0, 64).outcome,
            Outcome::Invalid
        );
    }
}
