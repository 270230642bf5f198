//! What a shadow ray needs of a layout march, in lanes: only *whether* something is in the
//! way, and the evaluations it cost ([`march_layout_blocked_x8`], [`march2_layout_blocked_x8`]).
//! The layout march ([`super::march_layout_lanes_x8`]) stays the definition: it writes a
//! [`MarchResult`] per lane (reset first, then each floor lane's analytic answer), which a
//! shadow packet then reads back lane by lane; most shadow packets march no lane at all
//! (they miss every part), so that per-lane traffic was most of their cost. Here the floor
//! lanes are decided as one comparison, and only the marched lanes' results are read.

use super::empty::{march2_x8_skipping, march_x8_skipping, EmptySpace};
use super::{layout_split_x8, march_below, march_segments, Layout, LayoutSplit, RayLanes};
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::packet::{march2_x8_between, MarchX8, LANES};
use crate::sdf::Sdf;
use wide::CmpLe;

/// A layout march's answer for shadow rays: the lanes that are blocked (the march's outcome
/// is `Hit` or `Inside`) and the sum of the marched lanes' evaluations (`evals`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Blocked {
    /// Bit `i`: lane `i` met something (`Hit` or `Inside`).
    pub lanes: u32,
    /// The evaluations of every active lane together.
    pub evals: u64,
}

impl Blocked {
    /// [`Blocked`] of the lanes `active` of a layout march's `results` (the definition).
    #[must_use]
    pub fn of(results: &[MarchResult; LANES], active: u32) -> Blocked {
        let mut b = Blocked::default();
        for (i, r) in results.iter().enumerate() {
            if active & (1 << i) != 0 {
                b.lanes |= u32::from(matches!(r.outcome, Outcome::Hit | Outcome::Inside)) << i;
                b.evals += u64::from(r.evals);
            }
        }
        b
    }
}

/// [`Blocked::of`] the results of [`super::march_layout_lanes_x8`] with the same arguments,
/// bit for bit, without writing a result per lane: the floor lanes answered in lanes (a hit
/// where the floor is met within the lane's reach, no evaluation), the marched lanes from
/// their march as [`super::LayoutPieces::finish`] closes it.
#[inline]
#[must_use]
pub fn march_layout_blocked_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    space: Option<&EmptySpace>,
    lanes: &RayLanes,
    active: u32,
    settings: &MarchSettings,
) -> Blocked {
    let split = layout_split_x8(sdf, layout, lanes, active);
    let mut b = floor_and_below(sdf, &split, lanes, settings);
    let s = &split.segments;
    if s.active != 0 {
        let inside = match space {
            Some(space) => march_x8_skipping(
                sdf, space, s.origin, s.dir, s.start, s.end, s.active, settings,
            ),
            None => march_segments(sdf, s, settings),
        };
        add_marched(&mut b, &split, lanes, &inside);
    }
    b
}

/// [`march_layout_blocked_x8`] of two packets at once: both packets' pieces marched together
/// where both have some, as [`super::march2_layout_lanes_x8`] marches them; each answer is its
/// packet's own call's, bit for bit.
#[inline]
#[must_use]
pub fn march2_layout_blocked_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    space: Option<&EmptySpace>,
    lanes: [(&RayLanes, u32); 2],
    settings: &MarchSettings,
) -> [Blocked; 2] {
    let [(la, aa), (lb, ab)] = lanes;
    let (a, b) = (
        layout_split_x8(sdf, layout, la, aa),
        layout_split_x8(sdf, layout, lb, ab),
    );
    let mut out = [
        floor_and_below(sdf, &a, la, settings),
        floor_and_below(sdf, &b, lb, settings),
    ];
    let alone = |s: &LayoutSplit| {
        let s = &s.segments;
        match space {
            Some(space) => march_x8_skipping(
                sdf, space, s.origin, s.dir, s.start, s.end, s.active, settings,
            ),
            None => march_segments(sdf, s, settings),
        }
    };
    let [oa, ob] = &mut out;
    match (a.segments.active != 0, b.segments.active != 0) {
        (true, true) => {
            let (sa, sb) = (&a.segments, &b.segments);
            let [ia, ib]: [MarchX8; 2] = match space {
                Some(space) => march2_x8_skipping(sdf, space, [sa, sb], settings),
                None => march2_x8_between(sdf, sa, sb, settings),
            };
            add_marched(oa, &a, la, &ia);
            add_marched(ob, &b, lb, &ib);
        }
        (true, false) => add_marched(oa, &a, la, &alone(&a)),
        (false, true) => add_marched(ob, &b, lb, &alone(&b)),
        (false, false) => {}
    }
    out
}

/// The lanes answered without the box: the floor lanes (blocked where the floor is met
/// within the reach: `set_analytic`'s hit, no evaluation) and the rays from below the floor,
/// marched the plain way.
#[inline]
fn floor_and_below<S: Sdf + ?Sized>(
    sdf: &S,
    split: &LayoutSplit,
    lanes: &RayLanes,
    settings: &MarchSettings,
) -> Blocked {
    let floor_hit = split.t_floor.cmp_le(lanes.reach).move_mask() as u32;
    let analytic = split.active & !split.segments.active & !split.below;
    let mut b = Blocked {
        lanes: analytic & floor_hit,
        evals: 0,
    };
    let mut below = split.below;
    while below != 0 {
        let i = below.trailing_zeros() as usize;
        below &= below - 1;
        let r = march_below(sdf, lanes, i, settings);
        b.lanes |= u32::from(matches!(r.outcome, Outcome::Hit | Outcome::Inside)) << i;
        b.evals += u64::from(r.evals);
    }
    b
}

/// The marched lanes' answers from their march `inside`: a miss inside is the floor (a hit
/// within the reach) or nothing, with the march's steps as its evaluations
/// (`LayoutPieces::finish` through `set_analytic`); any other outcome is the march's own.
#[inline]
fn add_marched(b: &mut Blocked, split: &LayoutSplit, lanes: &RayLanes, inside: &MarchX8) {
    let floor_hit = split.t_floor.cmp_le(lanes.reach).move_mask() as u32;
    let mut marched = split.segments.active;
    while marched != 0 {
        let i = marched.trailing_zeros() as usize;
        marched &= marched - 1;
        let r = &inside.results[i];
        let (hit, evals) = match r.outcome {
            Outcome::Miss => (floor_hit & (1 << i) != 0, r.steps),
            Outcome::Hit | Outcome::Inside => (true, r.evals),
            Outcome::StepLimit | Outcome::Invalid => (false, r.evals),
        };
        b.lanes |= u32::from(hit) << i;
        b.evals += u64::from(evals);
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::accel::{march_layout_lanes_x8, sample_points, Aabb};
    use crate::packet::{Vec3x8, F8};
    use crate::scenes::{BasicObjects, CameraEffectsScene, MirrorRoom};

    /// A packet of rays around `region`: from above and below the floor, toward random points
    /// and straight down or up, some lanes NaN, infinite or zero, with odd reaches.
    fn packet(point: &mut impl FnMut() -> Vec3, k: u32) -> (RayLanes, u32) {
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let o: [Vec3; LANES] = std::array::from_fn(|i| match (k as usize * 5 + i * 3) % 29 {
            0 => Vec3::new(nan, 0.5, 0.0),
            1 => Vec3::new(0.0, inf, 1.0),
            2 => Vec3::new(0.3, -0.5, 0.2),
            3 => Vec3::new(0.3, 0.0, 0.2),
            _ => point(),
        });
        let d: [Vec3; LANES] = std::array::from_fn(|i| match (k as usize * 3 + i * 7) % 23 {
            0 => Vec3::new(0.0, nan, 1.0),
            1 => Vec3::ZERO,
            2 => Vec3::NEG_Y,
            3 => Vec3::Y,
            4 => Vec3::new(1.0, 0.0, 0.0),
            _ => (point() - o[i]).normalize_or(Vec3::X),
        });
        let reaches = [40.0, 3.0, 0.5, inf, nan, 0.0, 12.0, -1.0, 1e-3];
        let reach = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
            reaches[(k as usize + i * i) % reaches.len()]
        }));
        let active = match k % 5 {
            0 => 0,
            1 => 0xff,
            _ => k.wrapping_mul(0x9e37_79b9) >> 24,
        };
        let lanes = RayLanes {
            o: Vec3x8::from_lanes(&o),
            d: Vec3x8::from_lanes(&d),
            reach,
        };
        (lanes, active)
    }

    /// Every lane's answer of `blocked` and its pair form equals [`Blocked::of`] the layout
    /// march's results: the number of lanes blocked and marched.
    fn check<S: Sdf>(sdf: &S, region: Aabb, seed: u32) -> (u32, u32) {
        let layout = sdf.layout().unwrap();
        let space = sdf.empty_space();
        let mut point = sample_points(region, seed);
        let (mut blocked, mut marched) = (0, 0);
        for k in 0..400u32 {
            let settings = MarchSettings {
                max_steps: [1, 2, 5, 20, 128, 4096][(k % 6) as usize],
                max_distance: 30.0,
                ..MarchSettings::default()
            };
            let pair = [packet(&mut point, k), packet(&mut point, k * 11 + 3)];
            let space = [space.as_ref(), None][(k / 2 % 2) as usize];
            let want = pair.map(|(l, a)| {
                let mut out = [MarchResult::stopped(Outcome::Invalid, 1.0, 1, 1.0); LANES];
                march_layout_lanes_x8(sdf, &layout, space, &l, a, &settings, &mut out);
                marched += out.iter().filter(|r| r.steps > 0).count() as u32;
                Blocked::of(&out, a)
            });
            for (j, (l, a)) in pair.iter().enumerate() {
                let got = march_layout_blocked_x8(sdf, &layout, space, l, *a, &settings);
                assert_eq!(got, want[j], "packet {j} of {k}");
                blocked += want[j].lanes.count_ones();
            }
            let both = [(&pair[0].0, pair[0].1), (&pair[1].0, pair[1].1)];
            let got = march2_layout_blocked_x8(sdf, &layout, space, both, &settings);
            assert_eq!(got, want, "pair {k}");
        }
        (blocked, marched)
    }

    #[test]
    fn blocked_lanes_are_the_layout_marchs_answers() {
        // Chapter 11 (a floor, parts, the split floor), basic objects (a floor and a box),
        // the mirror room (no floor, its empty space skipped or not).
        let low = Aabb::new(Vec3::new(-3.0, -0.3, -2.5), Vec3::new(4.0, 1.5, 9.0));
        let around = Aabb::new(Vec3::new(-4.0, -0.5, -4.0), Vec3::new(4.0, 3.0, 4.0));
        let room = Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF);
        let checks = [
            check(&CameraEffectsScene, low, 0x2545_f491),
            check(&BasicObjects, around, 0x9e37_79b9),
            check(&MirrorRoom { time: 1.0 }, room, 0x7f4a_7c15),
        ];
        for (n, (blocked, marched)) in checks.into_iter().enumerate() {
            assert!(
                blocked > 300 && marched > 300,
                "scene {n}: {blocked} {marched}"
            );
        }
    }
}
