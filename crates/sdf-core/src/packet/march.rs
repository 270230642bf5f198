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
    let segments = Segments {
        origin,
        dir,
        start,
        end,
        active,
    };
    let mut m = MarchLanes::new(&segments, settings);
    while m.going() {
        m.step(sdf);
    }
    m.finish()
}

/// Eight rays and the parts of them to march: what [`march2_x8_between`] takes per packet
/// (the arguments of one [`march_x8_between`] call).
#[derive(Clone, Copy, Debug)]
pub struct Segments {
    /// The origins.
    pub origin: Vec3x8,
    /// The directions.
    pub dir: Vec3x8,
    /// Where each lane's march starts.
    pub start: F8,
    /// Where each lane's march ends (a step past it is a miss).
    pub end: F8,
    /// The lanes to march.
    pub active: u32,
}

/// [`march_x8_between`] of two packets at once, each lane's result bit for bit that of the
/// packet's own call: both loops advance in turn, one step of each per round, so the two
/// dependent chains (each step's point waits for the last step's distance) overlap in the
/// CPU. A packet that has finished is not evaluated again; the other goes on alone.
#[must_use]
pub fn march2_x8_between<S: Sdf + ?Sized>(
    sdf: &S,
    a: &Segments,
    b: &Segments,
    settings: &MarchSettings,
) -> [MarchX8; 2] {
    let mut ma = MarchLanes::new(a, settings);
    let mut mb = MarchLanes::new(b, settings);
    while ma.going() && mb.going() {
        ma.step(sdf);
        mb.step(sdf);
    }
    while ma.going() {
        ma.step(sdf);
    }
    while mb.going() {
        mb.step(sdf);
    }
    [ma.finish(), mb.finish()]
}

/// The state of [`march_x8_between`]'s loop between two steps, so that two marches can take
/// their steps in turn ([`march2_x8_between`]).
struct MarchLanes {
    /// The rays.
    origin: Vec3x8,
    dir: Vec3x8,
    /// The settings, with each lane's end in `ends`.
    settings: MarchSettings,
    ends: [f32; LANES],
    /// The lanes' end as a vector (`max_distance` of the stopping rule).
    max_distance: F8,
    /// The stopped lanes' results.
    results: [MarchResult; LANES],
    /// The lanes still marching, as bits and as a blend mask (rebuilt only on the steps where
    /// a lane stops).
    live: u32,
    live_mask: F8,
    /// Where each lane stands and the last distance found there.
    t: F8,
    last: F8,
    /// The next step's number (from 1; wide enough to pass `u32::MAX`).
    step: u64,
    packet_evals: u32,
    split: SplitFloor,
}

impl MarchLanes {
    /// Before the first step of marching `segments`.
    #[inline(always)]
    fn new(segments: &Segments, settings: &MarchSettings) -> MarchLanes {
        let Segments {
            origin,
            dir,
            start,
            end,
            active,
        } = *segments;
        let idle = MarchResult {
            outcome: Outcome::Miss,
            t: 0.0,
            steps: 0,
            evals: 0,
            distance: f32::MAX,
        };
        let live = active & ((1 << LANES) - 1);
        MarchLanes {
            origin,
            dir,
            settings: *settings,
            ends: end.to_array(),
            max_distance: end,
            results: [idle; LANES],
            live,
            live_mask: lane_mask(live),
            t: start,
            last: F8::splat(f32::MAX),
            step: 1,
            packet_evals: 0,
            split: SplitFloor::new(dir),
        }
    }

    /// Whether a lane is still marching within the step budget.
    #[inline(always)]
    fn going(&self) -> bool {
        self.live != 0 && self.step <= u64::from(self.settings.max_steps)
    }

    /// One step of every live lane (call only while [`Self::going`]).
    #[inline(always)]
    fn step<S: Sdf + ?Sized>(&mut self, sdf: &S) {
        let settings = &self.settings;
        // (At most `max_steps`, a `u32`, while going.)
        let step = self.step as u32;
        let eps = F8::splat(settings.epsilon);
        let rel = F8::splat(settings.relative_epsilon);
        let factor = F8::splat(settings.step_factor);
        let big = F8::splat(f32::MAX);
        let t = self.t;
        let p = self.origin + self.dir * t;
        let d = match S::SPLIT_FLOOR {
            None => sdf.distance_x8(p),
            Some(h) => self.split.distance(sdf, p, h, self.live_mask),
        };
        self.packet_evals += 1;
        let threshold = eps.fast_max(rel * t);
        let next = t + d * factor;
        // Lanes that may stop at this step; `settle` decides exactly, lane by lane. A NaN
        // distance is `!(d == d)`: `wide`'s `cmp_ne` is the ordered comparison under AVX, false
        // for NaN (such a lane stopped anyway, through `!(next <= max_distance)`).
        let mut stop = !d.cmp_eq(d) | d.cmp_lt(threshold) | !next.cmp_le(self.max_distance);
        stop |= next.cmp_eq(t);
        if step == 1 {
            stop |= d.cmp_le(-threshold);
        }
        let stopping = stop.move_mask() as u32 & self.live;
        let finite_d = d.fast_max(-big).fast_min(big);
        if stopping != 0 {
            let (ta, da, la) = (t.to_array(), d.to_array(), self.last.to_array());
            for (i, slot) in self.results.iter_mut().enumerate() {
                if stopping & (1 << i) == 0 {
                    continue;
                }
                let r = if da[i].is_nan() {
                    Err(MarchResult::stopped(Outcome::Invalid, ta[i], step, la[i]))
                } else {
                    let lane = MarchSettings {
                        max_distance: self.ends[i],
                        ..*settings
                    };
                    settle(&lane, step, ta[i], da[i], finite(da[i]))
                };
                if let Err(r) = r {
                    *slot = r;
                    self.live &= !(1 << i);
                }
            }
            self.live_mask = lane_mask(self.live);
        }
        self.last = finite_d;
        let moved = self.live_mask.blend(next, t);
        if S::SPLIT_FLOOR.is_some() {
            self.split.advance(moved - t);
        }
        self.t = moved;
        self.step += 1;
    }

    /// The results: lanes still live used up the step budget.
    #[inline(always)]
    fn finish(self) -> MarchX8 {
        let mut results = self.results;
        if self.live != 0 {
            let (ta, la) = (self.t.to_array(), self.last.to_array());
            for (i, slot) in results.iter_mut().enumerate() {
                if self.live & (1 << i) != 0 {
                    let steps = self.settings.max_steps;
                    *slot = MarchResult::stopped(Outcome::StepLimit, ta[i], steps, la[i]);
                }
            }
        }
        MarchX8 {
            results,
            packet_evals: self.packet_evals,
        }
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

    /// A packet of rays from `origin` in `dirs`, marched over per-lane parts.
    fn segments(
        origin: Vec3,
        dirs: &[(f32, f32, f32); 8],
        near: f32,
        far: f32,
        active: u32,
    ) -> Segments {
        let d: [Vec3; 8] = std::array::from_fn(|i| {
            let (x, y, z) = dirs[i];
            Vec3::new(x, y, z).normalize_or(Vec3::Z)
        });
        Segments {
            origin: Vec3x8::splat(origin),
            dir: Vec3x8::from_lanes(&d),
            start: F8::from(std::array::from_fn::<f32, 8, _>(|i| near * (i % 3) as f32)),
            end: F8::from(std::array::from_fn::<f32, 8, _>(|i| far - (i % 2) as f32)),
            active,
        }
    }

    /// The two packets of [`march2_x8_between`], each against its own [`march_x8_between`].
    fn assert_pair_equals_each<S: Sdf>(
        sdf: &S,
        a: &Segments,
        b: &Segments,
        settings: &MarchSettings,
    ) {
        let [pa, pb] = march2_x8_between(sdf, a, b, settings);
        for (got, s) in [(pa, a), (pb, b)] {
            let want = march_x8_between(sdf, s.origin, s.dir, s.start, s.end, s.active, settings);
            // (`PartialEq` on the results compares `t` and `distance` as floats: compare bits.)
            assert_eq!(got.packet_evals, want.packet_evals);
            for (g, w) in got.results.iter().zip(&want.results) {
                assert_eq!((g.outcome, g.steps, g.evals), (w.outcome, w.steps, w.evals));
                assert_eq!(
                    (g.t.to_bits(), g.distance.to_bits()),
                    (w.t.to_bits(), w.distance.to_bits())
                );
            }
        }
    }

    proptest! {
        #[test]
        fn two_packets_at_once_march_as_each_alone(
            da in prop::array::uniform8((-1.0f32..1.0, -1.0f32..0.3, -0.2f32..1.0)),
            db in prop::array::uniform8((-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)),
            oa in -1.0f32..1.0,
            ob in -4.0f32..4.0,
            steps in prop::sample::select(vec![1u32, 2, 7, 30, 200]),
            active in (0u32..256, 0u32..256),
            near in 0.0f32..2.0,
            far in prop::sample::select(vec![3.0f32, 40.0, f32::INFINITY]),
        ) {
            let settings = MarchSettings {
                max_steps: steps,
                max_distance: 40.0,
                ..MarchSettings::default()
            };
            // One packet near the objects, one anywhere (often far shorter or longer).
            let a = segments(Vec3::new(oa, 1.5, -2.0), &da, near, far, active.0);
            let b = segments(Vec3::new(ob, 3.0, ob), &db, 0.0, 40.0, active.1);
            assert_pair_equals_each(&Scene, &a, &b, &settings);
            assert_pair_equals_each(&Scene, &b, &a, &settings);
            assert_pair_equals_each(&Split::default(), &a, &b, &settings);
        }
    }

    #[test]
    fn two_packets_at_once_keep_nan_inf_and_inside_lanes() {
        // NaN low down at x > 0, +inf above y = 5: lanes that go invalid, miss at once or
        // start inside, beside lanes that march long.
        let odd = |p: Vec3| {
            if p.y > 5.0 {
                f32::INFINITY
            } else if p.y < 0.2 && p.x > 0.0 {
                f32::NAN
            } else {
                (p.y - 0.25).min(p.x.abs() + 0.5 + 0.002 * p.z)
            }
        };
        let origin = Vec3x8::from_lanes(&std::array::from_fn(|i| {
            Vec3::new(0.3 * i as f32 - 1.0, [2.0, 0.1, 6.0, 0.6][i % 4], 0.0)
        }));
        let down = Segments {
            origin,
            dir: Vec3x8::splat(Vec3::new(0.0, -1.0, 0.0)),
            start: F8::ZERO,
            end: F8::splat(40.0),
            active: 0xff,
        };
        let along = Segments {
            dir: Vec3x8::from_lanes(&std::array::from_fn(|i| {
                Vec3::new(1.0, 0.01 * i as f32, 1.0).normalize()
            })),
            ..down
        };
        for steps in [1, 3, 50, 160, 4096] {
            let settings = MarchSettings {
                max_steps: steps,
                ..MarchSettings::default()
            };
            assert_pair_equals_each(&odd, &down, &along, &settings);
            assert_pair_equals_each(&odd, &along, &down, &settings);
            let none = Segments { active: 0, ..down };
            assert_pair_equals_each(&odd, &none, &along, &settings);
        }
        let settings = MarchSettings::default();
        let [d, _] = march2_x8_between(&odd, &down, &along, &settings);
        // The test sees every kind of stop.
        for kind in [Outcome::Invalid, Outcome::Inside, Outcome::Hit] {
            assert!(
                d.results.iter().any(|r| r.outcome == kind),
                "{kind:?}: {d:?}"
            );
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
