//! Two packets of shadow rays through a layout at once: [`march2_layout_lanes_x8`].

use wide::CmpLt;

use super::empty::{march2_x8_skipping, EmptySpace};
use super::{march_layout_lanes_x8, set_analytic, Layout, RayLanes};
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::packet::{Segments, F8, LANES};
use crate::sdf::Sdf;

/// [`march_layout_lanes_x8`] of two packets (`lanes` with their `active` lanes) into `out`,
/// each lane bit for bit as its packet's own call writes it. Through a floorless layout
/// without parts and with the scene's empty `space` (the mirror room's), the two packets'
/// pieces are marched at once ([`super::empty::march2_x8_skipping`]: the two dependent chains
/// overlap in the core); otherwise one packet after the other.
#[inline]
pub fn march2_layout_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    space: Option<&EmptySpace>,
    lanes: [(&RayLanes, u32); 2],
    settings: &MarchSettings,
    out: &mut [[MarchResult; LANES]; 2],
) {
    let Some(space) = space.filter(|_| layout.floor.is_none() && sdf.layout_parts().is_empty())
    else {
        for ((l, active), o) in lanes.into_iter().zip(out.iter_mut()) {
            march_layout_lanes_x8(sdf, layout, space, l, active, settings, o);
        }
        return;
    };
    // `march_layout_lanes_x8` without a floor or parts: the box's part of each ray up to its
    // reach, skipping the empty space; a ray that leaves (or never enters) the box meets
    // nothing (the floor at infinity).
    let segments = lanes.map(|(l, active)| {
        let limit = F8::splat(f32::INFINITY).fast_min(l.reach);
        let (t0, t1, through) = layout.bounds.ray_interval_x8(l.o, l.d);
        let active = active & ((1 << LANES) - 1);
        Segments {
            origin: l.o,
            dir: l.d,
            start: t0,
            end: t1.fast_min(limit),
            active: active & through & t0.cmp_lt(limit).move_mask() as u32,
        }
    });
    let marched = march2_x8_skipping(sdf, space, [&segments[0], &segments[1]], settings);
    for (k, o) in out.iter_mut().enumerate() {
        let (l, active) = lanes[k];
        let (s, inside) = (&segments[k], &marched[k].results);
        let reach = l.reach.to_array();
        *o = [MarchResult::stopped(Outcome::Miss, settings.max_distance, 0, f32::MAX); LANES];
        for i in (0..LANES).filter(|i| active & (1 << i) != 0) {
            if s.active & (1 << i) == 0 {
                set_analytic(&mut o[i], f32::INFINITY, 0, reach[i]);
            } else if inside[i].outcome == Outcome::Miss {
                set_analytic(&mut o[i], f32::INFINITY, inside[i].steps, reach[i]);
            } else {
                o[i] = inside[i];
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::accel::empty::march_x8_skipping;
    use crate::accel::{sample_points, Aabb};
    use crate::packet::Vec3x8;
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
                march2_layout_lanes_x8(
                    &room,
                    layout,
                    sp,
                    [(&la, a.active), (&lb, b.active)],
                    &settings,
                    &mut got,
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
