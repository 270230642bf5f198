//! Shadow rays of eight pixels at once: the same answers as [`crate::shadows`], ray by ray.

use glam::Vec3;

use super::march::march_x8_between;
use super::vec::{Vec3x8, F8, LANES};
use crate::accel::{march_layout_until_x8, Layout};
use crate::march::{MarchSettings, Outcome};
use crate::ray::Ray;
use crate::sdf::Sdf;
use crate::shadows::{shadow_ray, Penumbra, ShadowRay, SoftShadowMarch, SoftShadowSettings};

/// A shadow ray to trace: from `origin` toward a light in direction `dir`, `distance` away
/// (`+inf` for a directional light), as the shading asks for it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShadowQuery {
    /// Where the ray starts (already lifted off the surface).
    pub origin: Vec3,
    /// Unit direction toward the light.
    pub dir: Vec3,
    /// Distance to the light.
    pub distance: f32,
}

/// [`crate::shadows::hard_shadow`] (or [`crate::accel::hard_shadow_layout`] with a `layout`)
/// for up to eight queries, one packet march. `None` lanes stay `None`.
#[must_use]
pub fn hard_shadows_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: Option<&Layout>,
    queries: &[Option<ShadowQuery>; LANES],
    settings: &MarchSettings,
) -> [Option<ShadowRay>; LANES] {
    let mut out = [None; LANES];
    let mut rays = [None::<Ray>; LANES];
    let mut reach = [0.0_f32; LANES];
    let mut live = 0u32;
    for (i, q) in queries.iter().enumerate() {
        let Some(q) = q else { continue };
        match shadow_ray(q.origin, q.dir, q.distance, settings.max_distance) {
            Ok((ray, r)) => {
                rays[i] = Some(ray);
                reach[i] = r;
                live |= 1 << i;
            }
            Err(done) => out[i] = Some(done),
        }
    }
    let Some(any) = rays.iter().flatten().next().copied() else {
        return out;
    };
    let rays: [Ray; LANES] = std::array::from_fn(|i| rays[i].unwrap_or(any));
    let results = match layout {
        Some(l) => march_layout_until_x8(sdf, l, &rays, live, settings, &reach),
        None => {
            let o = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].origin));
            let d = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].dir));
            let end = F8::from(reach);
            march_x8_between(sdf, o, d, F8::ZERO, end, live, settings).results
        }
    };
    for (i, r) in results.iter().enumerate() {
        if live & (1 << i) != 0 {
            out[i] = Some(ShadowRay {
                visibility: match r.outcome {
                    Outcome::Hit | Outcome::Inside => 0.0,
                    Outcome::Miss | Outcome::StepLimit | Outcome::Invalid => 1.0,
                },
                evals: r.evals,
                steps: r.steps,
                outcome: r.outcome,
            });
        }
    }
    out
}

/// [`crate::shadows::soft_shadow_with`] for up to eight queries: eight
/// [`SoftShadowMarch`]es in lock step, one `distance_x8` per step.
#[must_use]
pub fn soft_shadows_x8<S: Sdf + ?Sized>(
    sdf: &S,
    queries: &[Option<ShadowQuery>; LANES],
    k: f32,
    max_steps: u32,
    method: Penumbra,
    rules: &SoftShadowSettings,
) -> [Option<ShadowRay>; LANES] {
    let mut out = [None; LANES];
    let mut marches = [None::<SoftShadowMarch>; LANES];
    for (i, q) in queries.iter().enumerate() {
        let Some(q) = q else { continue };
        match SoftShadowMarch::start(q.origin, q.dir, q.distance, k, method, rules) {
            Ok(m) => marches[i] = Some(m),
            Err(done) => out[i] = Some(done),
        }
    }
    loop {
        let mut points = [Vec3::ZERO; LANES];
        let mut live = 0u32;
        for (i, slot) in marches.iter_mut().enumerate() {
            let Some(m) = slot else { continue };
            match m.next_point(max_steps) {
                Some(p) => {
                    points[i] = p;
                    live |= 1 << i;
                }
                None => {
                    out[i] = Some(m.finish());
                    *slot = None;
                }
            }
        }
        if live == 0 {
            return out;
        }
        // Idle lanes evaluate a live lane's point (finite, and cheap to ignore).
        let any = points[live.trailing_zeros() as usize];
        for (i, p) in points.iter_mut().enumerate() {
            if live & (1 << i) == 0 {
                *p = any;
            }
        }
        let h = sdf.distance_x8(Vec3x8::from_lanes(&points)).to_array();
        for (i, slot) in marches.iter_mut().enumerate() {
            if live & (1 << i) != 0 {
                if let Some(m) = slot {
                    m.feed(h[i]);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::hard_shadow_layout;
    use crate::scenes::BasicObjects;
    use crate::shadows::{hard_shadow, soft_shadow_with};

    fn queries(seed: u32) -> [Option<ShadowQuery>; LANES] {
        let mut s = seed;
        let mut rnd = || {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (s >> 8) as f32 / (1 << 24) as f32
        };
        std::array::from_fn(|i| {
            let origin = Vec3::new(rnd() * 8.0 - 4.0, rnd() * 0.3 + 0.002, rnd() * 4.0 - 2.0);
            let light = Vec3::new(-3.0, 6.0, -3.5);
            let (dir, distance) = if i % 3 == 0 {
                (Vec3::new(0.3, 0.8, -0.2).normalize(), f32::INFINITY)
            } else {
                ((light - origin).normalize(), (light - origin).length())
            };
            (i != 5).then_some(ShadowQuery {
                origin,
                dir,
                distance,
            })
        })
    }

    #[test]
    fn packet_shadows_equal_the_scalar_ones() {
        let settings = MarchSettings {
            max_distance: 60.0,
            ..MarchSettings::default()
        };
        let layout = BasicObjects.layout().unwrap();
        let rules = SoftShadowSettings::default();
        let mut blocked = 0;
        for seed in 0..300 {
            let q = queries(seed);
            let hard = hard_shadows_x8(&BasicObjects, None, &q, &settings);
            let fast = hard_shadows_x8(&BasicObjects, Some(&layout), &q, &settings);
            for method in [Penumbra::Classic, Penumbra::Improved] {
                let soft = soft_shadows_x8(&BasicObjects, &q, 8.0, 64, method, &rules);
                for i in 0..LANES {
                    let Some(q) = q[i] else {
                        assert!(soft[i].is_none() && hard[i].is_none());
                        continue;
                    };
                    let want = soft_shadow_with(
                        &BasicObjects,
                        q.origin,
                        q.dir,
                        q.distance,
                        8.0,
                        64,
                        method,
                        &rules,
                    );
                    assert_eq!(soft[i], Some(want), "soft {method:?} lane {i}");
                }
            }
            for i in 0..LANES {
                let Some(q) = q[i] else { continue };
                let reach = if q.distance.is_finite() {
                    q.distance
                } else {
                    60.0
                };
                let s = MarchSettings {
                    max_distance: reach,
                    ..settings
                };
                let want = hard_shadow(&BasicObjects, q.origin, q.dir, q.distance, &s);
                assert_eq!(hard[i], Some(want), "hard lane {i}");
                let want =
                    hard_shadow_layout(&BasicObjects, &layout, q.origin, q.dir, q.distance, &s);
                assert_eq!(fast[i], Some(want), "layout lane {i}");
                // Marching less changes the cost, not the answer.
                assert_eq!(
                    fast[i].unwrap().visibility,
                    hard[i].unwrap().visibility,
                    "lane {i}"
                );
                blocked += usize::from(want.visibility == 0.0);
            }
        }
        assert!(blocked > 50, "the test rays meet occluders too: {blocked}");
    }
}
