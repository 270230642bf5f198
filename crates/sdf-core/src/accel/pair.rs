//! Two packets through a layout at once ([`march2_layout_lanes_x8`]): a packet march is one
//! dependent chain (each step's point waits for the last step's distance), so two
//! independent packets stepped in turn keep the core busy where one leaves it waiting.
//! Chapter 11 pairs its lens rays (through a layout with a floor and parts), chapter 5 its
//! shadow rays (through the mirror room's empty space).

use super::empty::{march2_x8_skipping, march_x8_skipping, EmptySpace};
use super::{layout_pieces_x8, march_segments, Layout, RayLanes};
use crate::march::{MarchResult, MarchSettings};
use crate::packet::{march2_x8_between, MarchX8, Segments, LANES};
use crate::sdf::Sdf;

/// [`super::march_layout_lanes_x8`] of two packets (`lanes`, each with its active lanes) at
/// once, each into its `out`: both packets' pieces inside the box march together where both
/// have some (one step of each in turn, [`march2_x8_between`], or piece by piece through the
/// empty `space`, [`march2_x8_skipping`], so the two dependent chains overlap), alone
/// otherwise. Every lane's result is bit for bit that of its packet's own call.
#[inline]
pub fn march2_layout_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    space: Option<&EmptySpace>,
    lanes: [(&RayLanes, u32); 2],
    settings: &MarchSettings,
    out: [&mut [MarchResult; LANES]; 2],
) {
    let [oa, ob] = out;
    let [(la, aa), (lb, ab)] = lanes;
    let a = layout_pieces_x8(sdf, layout, la, aa, settings, oa);
    let b = layout_pieces_x8(sdf, layout, lb, ab, settings, ob);
    let alone = |s: &Segments| match space {
        Some(space) => march_x8_skipping(
            sdf, space, s.origin, s.dir, s.start, s.end, s.active, settings,
        ),
        None => march_segments(sdf, s, settings),
    };
    match (a.segments.active != 0, b.segments.active != 0) {
        (true, true) => {
            let [ia, ib]: [MarchX8; 2] = match space {
                Some(space) => march2_x8_skipping(sdf, space, [&a.segments, &b.segments], settings),
                None => march2_x8_between(sdf, &a.segments, &b.segments, settings),
            };
            a.finish(&ia, oa);
            b.finish(&ib, ob);
        }
        (true, false) => a.finish(&alone(&a.segments), oa),
        (false, true) => b.finish(&alone(&b.segments), ob),
        (false, false) => {}
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::accel::{march_layout_lanes_x8, sample_points, Aabb};
    use crate::march::Outcome;
    use crate::packet::{Vec3x8, F8};
    use crate::scenes::MirrorRoom;

    /// Results compared bit for bit (`PartialEq` compares `t` as a float).
    fn bits(r: &MarchResult) -> (Outcome, u32, u32, u32, u32) {
        (
            r.outcome,
            r.t.to_bits(),
            r.steps,
            r.evals,
            r.distance.to_bits(),
        )
    }

    /// A packet of rays around the mirror room: from inside and outside its walls, toward
    /// random points, near the sphere's core, some lanes NaN or infinite, with random
    /// segments (some empty, some endless) and lanes.
    fn packet(point: &mut impl FnMut() -> Vec3, core: Vec3, k: u32) -> (Segments, F8) {
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let o: [Vec3; LANES] = std::array::from_fn(|i| match (k as usize * 5 + i * 3) % 23 {
            0 => Vec3::new(nan, 0.0, 0.0),
            1 => Vec3::new(0.0, inf, 1.0),
            _ => point(),
        });
        let d: [Vec3; LANES] = std::array::from_fn(|i| match (k as usize * 3 + i * 7) % 19 {
            0 => Vec3::new(0.0, nan, 1.0),
            1 => Vec3::ZERO,
            2..=4 => (core + Vec3::splat(0.3 * i as f32 - 1.0) - o[i]).normalize_or(Vec3::Y),
            _ => (point() - o[i]).normalize_or(Vec3::X),
        });
        let ends = [60.0, 3.0, 0.5, inf, nan, 0.0, 12.0, -1.0];
        let end = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
            ends[(k as usize + i * i) % ends.len()]
        }));
        let start = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
            [0.0, 0.01, 2.0][(k as usize + i) % 3]
        }));
        let active = match k % 7 {
            0 => 0,
            1 => 0xff,
            _ => k.wrapping_mul(0x9e37_79b9) >> 24,
        };
        let segments = Segments {
            origin: Vec3x8::from_lanes(&o),
            dir: Vec3x8::from_lanes(&d),
            start,
            end,
            active,
        };
        (segments, end)
    }

    #[test]
    fn two_packets_skip_as_each_alone() {
        let mut seen = [0u32; 5];
        let mut blocked = 0;
        for time in [0.0, 2.7] {
            let room = MirrorRoom { time };
            let space = room.empty_middle();
            let core = space.core.unwrap().centre;
            let base = MirrorRoom::scene(time, 2).march;
            let mut point = sample_points(
                Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF).grown(1.0),
                0x7f4a_7c15,
            );
            for k in 0..600u32 {
                let budget = [1, 2, 3, 5, 8, 20, 45, 200, 4096][(k % 9) as usize];
                let settings = MarchSettings {
                    max_steps: budget,
                    ..base
                };
                let (a, _) = packet(&mut point, core, k);
                let (b, _) = packet(&mut point, core, k * 13 + 5);
                let got = march2_x8_skipping(&room, &space, [&a, &b], &settings);
                for (s, g) in [a, b].iter().zip(&got) {
                    let want = march_x8_skipping(
                        &room, &space, s.origin, s.dir, s.start, s.end, s.active, &settings,
                    );
                    for i in 0..LANES {
                        assert_eq!(bits(&g.results[i]), bits(&want.results[i]), "lane {i}, {k}");
                        if s.active & (1 << i) != 0 {
                            seen[want.results[i].outcome as usize] += 1;
                            let r = &want.results[i];
                            blocked += u32::from(r.outcome == Outcome::Hit && r.steps == 0);
                        }
                    }
                }
            }
        }
        // Hits (some through the core), misses and rays out of steps were all compared.
        let [hit, miss, limit] =
            [Outcome::Hit, Outcome::Miss, Outcome::StepLimit].map(|o| seen[o as usize]);
        assert!(
            hit > 500 && miss > 500 && limit > 200 && blocked > 50,
            "{seen:?} {blocked}"
        );
    }

    #[test]
    fn two_packets_through_a_layout_march_as_each_alone() {
        let room = MirrorRoom { time: 1.0 };
        let space = room.empty_middle();
        let settings = MirrorRoom::scene(1.0, 2).march;
        let mut point = sample_points(
            Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF).grown(1.0),
            0x3c6e_f372,
        );
        let layouts = [
            room.layout().unwrap(),
            Layout {
                floor: None,
                bounds: Aabb::new(-MirrorRoom::HALF * 0.8, MirrorRoom::HALF * 0.8),
            },
            // A floor: one packet after the other.
            Layout {
                floor: Some(-3.0),
                bounds: Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF),
            },
        ];
        let mut marched = 0;
        for (n, layout) in layouts.iter().enumerate() {
            for k in 0..300u32 {
                let (a, ra) = packet(&mut point, space.ball.centre, k);
                let (b, rb) = packet(&mut point, space.ball.centre, k * 7 + 1);
                let la = RayLanes {
                    o: a.origin,
                    d: a.dir,
                    reach: ra.fast_max(F8::splat(0.1)),
                };
                let lb = RayLanes {
                    o: b.origin,
                    d: b.dir,
                    reach: rb,
                };
                let spaces = [Some(&space), None];
                let sp = spaces[(k % 2) as usize];
                let mut got = [[MarchResult::stopped(Outcome::Invalid, 0.0, 0, 0.0); LANES]; 2];
                let [ga, gb] = &mut got;
                march2_layout_lanes_x8(
                    &room,
                    layout,
                    sp,
                    [(&la, a.active), (&lb, b.active)],
                    &settings,
                    [ga, gb],
                );
                for (j, (l, active)) in [(la, a.active), (lb, b.active)].iter().enumerate() {
                    let mut want = [MarchResult::stopped(Outcome::Inside, 1.0, 1, 1.0); LANES];
                    march_layout_lanes_x8(&room, layout, sp, l, *active, &settings, &mut want);
                    for i in 0..LANES {
                        assert_eq!(
                            bits(&got[j][i]),
                            bits(&want[i]),
                            "layout {n}, lane {i}, {k}"
                        );
                        marched += u32::from(want[i].steps > 0);
                    }
                }
            }
        }
        assert!(marched > 2000, "{marched}");
    }
}
