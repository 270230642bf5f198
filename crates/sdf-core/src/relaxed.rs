//! Over-relaxed sphere tracing (Keinert et al. 2014, "Enhanced Sphere Tracing").
//!
//! The textbook loop steps by `d`, the radius of an empty sphere around the current point.
//! Along a ray that heads at a surface the next empty sphere is usually much larger than the
//! gap between them, so stepping by `omega · d` (`1 <= omega < 2`) is usually safe and cuts the
//! steps on grazing rays by about a third. It is safe exactly when the empty spheres of two
//! consecutive points overlap along the ray (`|d_prev| + |d| >= step`); when they do not, the
//! relaxed step may have jumped over a surface, so the march goes back to the previous point,
//! takes the plain step `d_prev` and continues with `omega = 1`.
//!
//! Like the textbook loop it returns why it stopped. Two details keep it honest:
//! - a relaxed step that passes `max_distance` is not a miss until the plain step from the
//!   same point passes it too (otherwise a surface just before the limit would be skipped);
//! - a ray that runs out of steps reports `step_limit` at the best candidate seen, the point
//!   with the smallest `d / t` (the one most likely on a surface), as the paper suggests.

use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::ray::Ray;
use crate::sdf::Sdf;

/// The relaxation factors [`march_relaxed_along`] accepts: `[1, 2)`.
pub const OMEGA_RANGE: std::ops::Range<f32> = 1.0..2.0;

/// Over-relaxed march along a ray given as "distance at parameter t", with relaxation
/// `omega` in `[1, 2)` (clamped; NaN counts as 1), calling `observe(t, d)` at every
/// evaluation. `settings.step_factor` is not used: `omega` takes its place.
pub fn march_relaxed_along<D, O>(
    mut distance_at: D,
    settings: &MarchSettings,
    omega: f32,
    mut observe: O,
) -> MarchResult
where
    D: FnMut(f32) -> f32,
    O: FnMut(f32, f32),
{
    let finite = |d: f32| d.clamp(-f32::MAX, f32::MAX);
    let mut omega = if omega.is_nan() {
        1.0
    } else {
        omega.clamp(OMEGA_RANGE.start, 1.999)
    };
    let mut t = 0.0_f32;
    let mut prev_t = 0.0_f32;
    let mut prev_d = 0.0_f32;
    let mut step = 0.0_f32;
    let mut best = (f32::INFINITY, 0.0_f32, f32::MAX); // (d / t, t, d)
    let mut last = f32::MAX;
    for i in 1..=settings.max_steps {
        let d = distance_at(t);
        if d.is_nan() {
            return MarchResult::stopped(Outcome::Invalid, t, i, last);
        }
        observe(t, d);
        last = finite(d);
        let threshold = settings.threshold(t);
        if i == 1 && d <= -threshold {
            return MarchResult::stopped(Outcome::Inside, t, i, last);
        }
        // Did the relaxed step leave a gap between the two empty spheres?
        if omega > 1.0 && i > 1 && prev_d.abs() + d.abs() < step {
            omega = 1.0;
            t = prev_t + prev_d;
            step = prev_d;
            if !(t <= settings.max_distance) {
                return MarchResult::stopped(Outcome::Miss, t, i, last);
            }
            continue;
        }
        if d < threshold {
            return MarchResult::stopped(Outcome::Hit, t, i, last);
        }
        let error = d / t.max(f32::MIN_POSITIVE);
        if error < best.0 {
            best = (error, t, last);
        }
        step = d * omega;
        let next = t + step;
        if !(next <= settings.max_distance) {
            // A relaxed step may overshoot the limit while a surface lies just before it:
            // only the plain step from here decides a miss.
            let safe = t + d;
            if !(safe <= settings.max_distance) || omega == 1.0 {
                let t_end = if safe.is_finite() {
                    safe
                } else {
                    settings.max_distance
                };
                return MarchResult::stopped(Outcome::Miss, t_end, i, last);
            }
            omega = 1.0;
            step = d;
            prev_t = t;
            prev_d = d;
            t = safe;
            continue;
        }
        if next == t {
            return MarchResult::stopped(Outcome::StepLimit, t, i, last);
        }
        prev_t = t;
        prev_d = d;
        t = next;
    }
    let n = settings.max_steps;
    let (t, distance) = if best.0.is_finite() {
        (best.1, best.2)
    } else {
        (t, last)
    };
    MarchResult::stopped(Outcome::StepLimit, t, n, distance)
}

/// Over-relaxed sphere tracing of `sdf` along `ray` with relaxation `omega` (1.2 to 1.6 are
/// typical; 1 is the textbook loop without its step factor).
#[inline]
#[must_use]
pub fn march_relaxed<S: Sdf + ?Sized>(
    sdf: &S,
    ray: &Ray,
    settings: &MarchSettings,
    omega: f32,
) -> MarchResult {
    march_relaxed_along(|t| sdf.distance(ray.at(t)), settings, omega, |_, _| {})
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::{ray_box, ray_plane, ray_sphere};
    use crate::march::march;
    use crate::primitives::{sd_box, sd_plane, sd_sphere};
    use glam::Vec3;

    /// A tiny deterministic generator for test rays.
    struct Xorshift(u64);
    impl Xorshift {
        fn next(&mut self) -> f32 {
            self.0 ^= self.0 << 13;
            self.0 ^= self.0 >> 7;
            self.0 ^= self.0 << 17;
            (self.0 >> 40) as f32 / (1u64 << 24) as f32
        }
        fn unit(&mut self) -> Vec3 {
            loop {
                let v = Vec3::new(self.next(), self.next(), self.next()) * 2.0 - 1.0;
                if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
                    return v.normalize();
                }
            }
        }
    }

    fn settings() -> MarchSettings {
        MarchSettings {
            max_steps: 5000,
            max_distance: 50.0,
            step_factor: 1.0,
            ..MarchSettings::default()
        }
    }

    #[test]
    fn agrees_with_the_closed_form_on_random_rays() {
        let mut rng = Xorshift(0x9e37_79b9_7f4a_7c15);
        let s = settings();
        let sphere = |p: Vec3| sd_sphere(p, 1.0);
        let cube = |p: Vec3| sd_box(p, Vec3::splat(0.8));
        let floor = |p: Vec3| sd_plane(p, -1.0);
        let mut checked = 0;
        for _ in 0..3000 {
            let origin = rng.unit() * (2.0 + 6.0 * rng.next());
            let toward = rng.unit() * 0.9;
            let Some(ray) = Ray::new(origin, toward - origin) else {
                continue;
            };
            for omega in [1.2, 1.6, 1.9] {
                for (name, exact, sdf) in [
                    (
                        "sphere",
                        ray_sphere(&ray, Vec3::ZERO, 1.0),
                        &sphere as &(dyn Fn(Vec3) -> f32 + Sync),
                    ),
                    ("box", ray_box(&ray, Vec3::ZERO, Vec3::splat(0.8)), &cube),
                    ("plane", ray_plane(&ray, Vec3::Y, 1.0), &floor),
                ] {
                    if origin.y < -1.0 && name == "plane" {
                        continue;
                    }
                    let r = march_relaxed(&|p: Vec3| sdf(p), &ray, &s, omega);
                    match exact {
                        Some(t) if t < 49.0 => {
                            assert_eq!(
                                r.outcome,
                                Outcome::Hit,
                                "{name} omega {omega}: {r:?}, exact {t}"
                            );
                            // The hit is before the surface, within epsilon / |n.d| (the march
                            // stops once the distance is below epsilon, which along the ray is
                            // epsilon / cos of the incidence angle), plus f32 rounding.
                            let n = crate::normals::normal(
                                &|p: Vec3| sdf(p),
                                ray.at(t),
                                crate::NormalMethod::Central,
                                1e-3,
                                Vec3::Y,
                            );
                            let tol =
                                s.epsilon / n.dot(ray.dir).abs().max(1e-3) + 1e-4 * t.max(1.0);
                            assert!(
                                r.t <= t + 1e-4 * t.max(1.0) && t - r.t <= tol,
                                "{name} omega {omega}: t {} vs {t}, tol {tol}",
                                r.t
                            );
                            checked += 1;
                        }
                        None if r.outcome == Outcome::Hit => {
                            // Only a ray that passes within a few epsilon of the surface (the
                            // tangent band) may report a hit the closed form does not have:
                            // the SDFs are exact, so a dense scan finds the closest approach.
                            let closest = (0..=50_000)
                                .map(|k| sdf(ray.at(k as f32 * 1e-3)))
                                .fold(f32::INFINITY, f32::min);
                            assert!(
                                closest < 2.0 * s.epsilon,
                                "{name} omega {omega}: false hit {r:?}, closest {closest}"
                            );
                        }
                        _ => {}
                    }
                }
            }
        }
        assert!(checked > 5000, "enough hits were compared: {checked}");
    }

    #[test]
    fn grazing_rays_take_fewer_steps_than_the_textbook_loop() {
        let floor = |p: Vec3| sd_plane(p, 0.0);
        let ray = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -0.05, 1.0)).unwrap();
        let s = settings();
        let plain = march(&floor, &ray, &s);
        let relaxed = march_relaxed(&floor, &ray, &s, 1.6);
        assert_eq!(plain.outcome, Outcome::Hit);
        assert_eq!(relaxed.outcome, Outcome::Hit);
        assert!(
            (plain.t - relaxed.t).abs() < 0.03,
            "{} vs {}",
            plain.t,
            relaxed.t
        );
        assert!(
            (relaxed.steps as f32) < 0.7 * plain.steps as f32,
            "relaxed {} steps, plain {}",
            relaxed.steps,
            plain.steps
        );
    }

    #[test]
    fn a_surface_just_before_max_distance_is_not_skipped() {
        // A wall at z = 9.9 with the limit at 10: the relaxed step from far away overshoots
        // the limit, but the plain step does not, so the march must still find the wall.
        let wall = |p: Vec3| 9.9 - p.z;
        let wall = |p: Vec3| wall(p).min(9.9 + p.z + 100.0);
        let ray = Ray::new(Vec3::ZERO, Vec3::Z).unwrap();
        let s = MarchSettings {
            max_distance: 10.0,
            ..settings()
        };
        let r = march_relaxed(&wall, &ray, &s, 1.9);
        assert_eq!(r.outcome, Outcome::Hit, "{r:?}");
        assert!((r.t - 9.9).abs() < 2e-3);
    }

    #[test]
    fn out_of_steps_reports_the_best_candidate_and_nan_is_invalid() {
        let floor = |p: Vec3| sd_plane(p, 0.0);
        let ray = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.0, -0.01, 1.0)).unwrap();
        let s = MarchSettings {
            max_steps: 12,
            ..settings()
        };
        let r = march_relaxed(&floor, &ray, &s, 1.5);
        assert_eq!(r.outcome, Outcome::StepLimit);
        assert_eq!(r.steps, 12);
        assert!(r.t.is_finite() && r.distance.is_finite() && r.distance > 0.0);
        let nan = |_: Vec3| f32::NAN;
        assert_eq!(march_relaxed(&nan, &ray, &s, 1.5).outcome, Outcome::Invalid);
        let inside = |p: Vec3| sd_sphere(p, 5.0);
        assert_eq!(
            march_relaxed(&inside, &ray, &s, 1.5).outcome,
            Outcome::Inside
        );
    }
}
