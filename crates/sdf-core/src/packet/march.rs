//! The sphere-tracing loop over eight rays at once.

use wide::{CmpEq, CmpGt, CmpLe, CmpLt};

use super::primitives::sd_plane_x8;
use super::vec::{Vec3x8, F8, LANES};
use crate::march::{finite, settle, MarchResult, MarchSettings, Outcome};
use crate::sdf::Sdf;

/// What [`march_x8`] found for each lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MarchX8 {
    /// Lane `i`'s result (lanes outside the `active` mask: a zero-step miss).
    pub results: [MarchResult; LANES],
    /// Evaluations of the scene's `distance_x8` (each serves up to eight rays).
    pub packet_evals: u32,
}

/// All-ones bits in the lanes whose bit is set in `mask`.
#[inline]
fn lane_mask(mask: u32) -> F8 {
    let on = f32::from_bits(u32::MAX);
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        if mask & (1 << i) != 0 {
            on
        } else {
            0.0
        }
    }))
}

/// Sphere-trace eight rays `origin + t·dir` (lane `i` is ray `i`; only lanes whose bit is
/// set in `active` are marched). Per lane this is [`crate::march::march_along`] with the same
/// operations in the same order (the stopping rule is the same function), so each lane's
/// result equals the scalar march of that ray bit for bit. Relaxed settings
/// (`relaxation > 1`) are not handled here: callers march those ray by ray.
#[must_use]
pub fn march_x8<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3x8,
    dir: Vec3x8,
    active: u32,
    settings: &MarchSettings,
) -> MarchX8 {
    let end = F8::splat(settings.max_distance);
    march_x8_between(sdf, origin, dir, F8::ZERO, end, active, settings)
}

/// [`march_x8`] over the part `start ..= end` of each ray (per lane): the march starts at
/// `start` and a step past `end` is a miss. With `start = 0` and `end = max_distance` this is
/// [`march_x8`]. The first step's "inside" test happens at `start`.
#[must_use]
pub fn march_x8_between<S: Sdf + ?Sized>(
    sdf: &S,
    origin: Vec3x8,
    dir: Vec3x8,
    start: F8,
    end: F8,
    active: u32,
    settings: &MarchSettings,
) -> MarchX8 {
    let idle = MarchResult {
        outcome: Outcome::Miss,
        t: 0.0,
        steps: 0,
        evals: 0,
        distance: f32::MAX,
    };
    let mut results = [idle; LANES];
    let mut live = active & ((1 << LANES) - 1);
    let eps = F8::splat(settings.epsilon);
    let rel = F8::splat(settings.relative_epsilon);
    let factor = F8::splat(settings.step_factor);
    let max_distance = end;
    let ends = end.to_array();
    let big = F8::splat(f32::MAX);
    let mut t = start;
    let mut last = big;
    // `live` as a blend mask, rebuilt only on the steps where a lane stops.
    let mut live_mask = lane_mask(live);
    let mut packet_evals = 0;
    let mut split = SplitFloor::new(dir);
    for step in 1..=settings.max_steps {
        if live == 0 {
            break;
        }
        let p = origin + dir * t;
        let d = match S::SPLIT_FLOOR {
            None => sdf.distance_x8(p),
            Some(h) => split.distance(sdf, p, h, live_mask),
        };
        packet_evals += 1;
        let threshold = eps.fast_max(rel * t);
        let next = t + d * factor;
        // Lanes that may stop at this step; `settle` decides exactly, lane by lane. A NaN
        // distance is `!(d == d)`: `wide`'s `cmp_ne` is the ordered comparison under AVX, false
        // for NaN (such a lane stopped anyway, through `!(next <= max_distance)`).
        let mut stop = !d.cmp_eq(d) | d.cmp_lt(threshold) | !next.cmp_le(max_distance);
        stop |= next.cmp_eq(t);
        if step == 1 {
            stop |= d.cmp_le(-threshold);
        }
        let stopping = stop.move_mask() as u32 & live;
        let finite_d = d.fast_max(-big).fast_min(big);
        if stopping != 0 {
            let (ta, da, la) = (t.to_array(), d.to_array(), last.to_array());
            for (i, slot) in results.iter_mut().enumerate() {
                if stopping & (1 << i) == 0 {
                    continue;
                }
                let r = if da[i].is_nan() {
                    Err(MarchResult::stopped(Outcome::Invalid, ta[i], step, la[i]))
                } else {
                    let lane = MarchSettings {
                        max_distance: ends[i],
                        ..*settings
                    };
                    settle(&lane, step, ta[i], da[i], finite(da[i]))
                };
                if let Err(r) = r {
                    *slot = r;
                    live &= !(1 << i);
                }
            }
            live_mask = lane_mask(live);
        }
        last = finite_d;
        let moved = live_mask.blend(next, t);
        if S::SPLIT_FLOOR.is_some() {
            split.advance(moved - t);
        }
        t = moved;
    }
    if live != 0 {
        let (ta, la) = (t.to_array(), last.to_array());
        for (i, slot) in results.iter_mut().enumerate() {
            if live & (1 << i) != 0 {
                *slot = MarchResult::stopped(Outcome::StepLimit, ta[i], settings.max_steps, la[i]);
            }
        }
    }
    MarchX8 {
        results,
        packet_evals,
    }
}

/// The march's knowledge of a [`Sdf::SPLIT_FLOOR`] scene's objects: per lane a lower bound
/// on what `objects_x8` gives at the current point. The objects are 1-Lipschitz, so a step of
/// `Δt` along a direction of length `|dir|` lowers their distance by at most `Δt·|dir|`; the
/// bound is lowered by that with a margin for the rounding of the points and of the field
/// (a few ulps of values below 10⁴, against `1e-3` per step and `0.1 %` of the step).
/// While the bound exceeds the plane's distance in every live lane, `min(plane, objects)` is
/// the plane's distance bit for bit and the objects need not be evaluated.
struct SplitFloor {
    /// A lower bound on the objects' distance at the current point, per lane.
    objects: F8,
    /// `|dir|` per lane, with the margin factor.
    reach: F8,
}

impl SplitFloor {
    /// No bound yet (the first step evaluates the objects).
    #[inline]
    fn new(dir: Vec3x8) -> SplitFloor {
        SplitFloor {
            objects: F8::splat(-f32::MAX),
            reach: dir.length() * F8::splat(1.001),
        }
    }

    /// The scene's distance at `p`: the plane alone where the bound allows it in every lane
    /// of `live` (a blend mask), else the plane and the objects (which renew the bound).
    #[inline]
    fn distance<S: Sdf + ?Sized>(&mut self, sdf: &S, p: Vec3x8, h: f32, live: F8) -> F8 {
        let plane = sd_plane_x8(p, h);
        let certain = self.objects.cmp_gt(plane) | !live;
        if certain.all() {
            return plane;
        }
        let objects = sdf.objects_x8(p);
        self.objects = objects;
        plane.fast_min(objects)
    }

    /// The lanes moved by `dt` along their rays.
    #[inline]
    fn advance(&mut self, dt: F8) {
        let drop = dt.abs() * self.reach + F8::splat(1e-3);
        // (A NaN bound compares false: the next step evaluates the objects.)
        self.objects -= drop;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::march::march;
    use crate::primitives::{sd_box, sd_plane, sd_sphere};
    use crate::ray::Ray;
    use glam::Vec3;
    use proptest::prelude::*;

    /// A scene with a real SIMD evaluation, for the equality tests.
    struct Scene;
    impl Sdf for Scene {
        fn distance(&self, p: Vec3) -> f32 {
            let s = sd_sphere(p - Vec3::new(0.0, 1.0, 3.0), 1.0);
            let b = sd_box(p - Vec3::new(2.0, 0.5, 2.0), Vec3::splat(0.5));
            sd_plane(p, 0.0).min(s.min(b))
        }
        const SIMD: bool = true;
        fn distance_x8(&self, p: Vec3x8) -> F8 {
            let s = super::super::sd_sphere_x8(p - Vec3::new(0.0, 1.0, 3.0), 1.0);
            let b = super::super::sd_box_x8(p - Vec3::new(2.0, 0.5, 2.0), Vec3::splat(0.5));
            super::super::sd_plane_x8(p, 0.0).fast_min(s.fast_min(b))
        }
    }

    /// [`Scene`] with its floor split off, counting the objects' evaluations.
    #[derive(Default)]
    struct Split(std::sync::atomic::AtomicU32);
    impl Sdf for Split {
        fn distance(&self, p: Vec3) -> f32 {
            Scene.distance(p)
        }
        const SIMD: bool = true;
        fn distance_x8(&self, p: Vec3x8) -> F8 {
            Scene.distance_x8(p)
        }
        const SPLIT_FLOOR: Option<f32> = Some(0.0);
        fn objects_x8(&self, p: Vec3x8) -> F8 {
            self.0.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            let s = super::super::sd_sphere_x8(p - Vec3::new(0.0, 1.0, 3.0), 1.0);
            s.fast_min(super::super::sd_box_x8(
                p - Vec3::new(2.0, 0.5, 2.0),
                Vec3::splat(0.5),
            ))
        }
    }

    #[test]
    fn a_split_floor_skips_the_objects_far_from_them() {
        // Grazing rays over the floor, away from the sphere and the box.
        let origin = Vec3::new(-6.0, 0.6, -2.0);
        let dirs: [Vec3; 8] =
            std::array::from_fn(|i| Vec3::new(-0.1 * i as f32, -0.12, 1.0).normalize());
        let settings = MarchSettings::default();
        let split = Split::default();
        let o = Vec3x8::splat(origin);
        let packet = march_x8(&split, o, Vec3x8::from_lanes(&dirs), 0xff, &settings);
        let whole = march_x8(&Scene, o, Vec3x8::from_lanes(&dirs), 0xff, &settings);
        assert_eq!(packet, whole);
        let objects = split.0.load(std::sync::atomic::Ordering::Relaxed);
        assert!(packet.results.iter().all(|r| r.outcome == Outcome::Hit));
        assert!(
            objects * 4 < packet.packet_evals,
            "{objects} of {}",
            packet.packet_evals
        );
    }

    proptest! {
        #[test]
        fn every_lane_equals_the_scalar_march(
            dirs in prop::array::uniform8((-1.0f32..1.0, -1.0f32..0.3, 0.2f32..1.0)),
            ox in -1.0f32..1.0,
            steps in 1u32..200,
            active in 0u32..256,
            rel in prop::sample::select(vec![0.0f32, 1e-3]),
        ) {
            let origin = Vec3::new(ox, 1.5, -2.0);
            let rays: [Ray; 8] = std::array::from_fn(|i| {
                let (x, y, z) = dirs[i];
                Ray::new(origin, Vec3::new(x, y, z)).unwrap()
            });
            let settings = MarchSettings {
                max_steps: steps,
                relative_epsilon: rel,
                max_distance: 40.0,
                ..MarchSettings::default()
            };
            let dirs = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].dir));
            let o = Vec3x8::splat(origin);
            let packet = march_x8(&Scene, o, dirs, active, &settings);
            // The split floor marches the same, bit for bit.
            prop_assert_eq!(march_x8(&Split::default(), o, dirs, active, &settings), packet);
            for (i, ray) in rays.iter().enumerate() {
                if active & (1 << i) == 0 {
                    prop_assert_eq!(packet.results[i].steps, 0);
                    continue;
                }
                let want = march(&Scene, ray, &settings);
                let got = packet.results[i];
                prop_assert_eq!(got.outcome, want.outcome, "lane {}", i);
                prop_assert_eq!(got.t.to_bits(), want.t.to_bits(), "lane {}", i);
                prop_assert_eq!(got.steps, want.steps, "lane {}", i);
                prop_assert_eq!(got.distance.to_bits(), want.distance.to_bits(), "lane {}", i);
            }
        }
    }

    #[test]
    fn nan_and_inside_lanes_report_like_the_scalar_loop() {
        let nan_below = |p: Vec3| if p.y < 0.5 { f32::NAN } else { p.y - 0.25 };
        let settings = MarchSettings::default();
        let dir = Vec3x8::splat(Vec3::new(0.0, -1.0, 0.0));
        let origin = Vec3x8::from_lanes(&std::array::from_fn(|i| {
            Vec3::new(i as f32, if i % 2 == 0 { 2.0 } else { 0.1 }, 0.0)
        }));
        let packet = march_x8(&nan_below, origin, dir, 0xff, &settings);
        for (i, o) in origin.to_lanes().iter().enumerate() {
            let want = march(&nan_below, &Ray::new(*o, Vec3::NEG_Y).unwrap(), &settings);
            assert_eq!(packet.results[i], want, "lane {i}");
        }
        assert!(packet.results.iter().any(|r| r.outcome == Outcome::Invalid));
    }
}
