//! Hard shadows answered in lanes ([`hard_visibility_lanes_x8`]): the visibility of eight
//! queries as one vector and their evaluations as one sum, which is all the span's direct
//! light reads of them. [`super::hard_shadows_lanes_x8`] stays the definition (an
//! `Option<ShadowRay>` per lane, [`HardVisibility::of`] turns it into this); here the lanes
//! that need no march, and the floor lanes of a layout march, are never written out per
//! lane ([`march_layout_blocked_x8`]).

use super::super::march::march_x8_between;
use super::super::vec::{F8, LANES};
use super::{start_lanes_x8, ShadowLanes, StartLanes};
use crate::accel::{march2_layout_blocked_x8, march_layout_blocked_x8, Blocked, Layout, RayLanes};
use crate::counters::Counters;
use crate::march::MarchSettings;
use crate::sdf::Sdf;
use crate::shadows::ShadowRay;

/// The hard shadow answers of eight queries in lanes.
#[derive(Clone, Copy, Debug)]
pub struct HardVisibility {
    /// The lanes answered (the queries asked).
    pub answered: u32,
    /// Each lane's visibility: 0 where the ray met something, 1 elsewhere (and in lanes not
    /// answered).
    pub visibility: F8,
    /// The answered rays' evaluations together.
    pub evals: u64,
}

impl HardVisibility {
    /// No lane answered.
    const NONE: HardVisibility = HardVisibility {
        answered: 0,
        visibility: F8::ONE,
        evals: 0,
    };

    /// The answers `rays` of [`super::hard_shadows_lanes_x8`] in lanes (the definition):
    /// the `Some` lanes, their visibilities (1 elsewhere) and summed evaluations.
    #[must_use]
    pub fn of(rays: &[Option<ShadowRay>; LANES]) -> HardVisibility {
        let mut answered = 0;
        let mut evals = 0;
        let mut vis = [1.0_f32; LANES];
        for (i, r) in rays.iter().enumerate() {
            if let Some(r) = r {
                answered |= 1 << i;
                evals += u64::from(r.evals);
                vis[i] = r.visibility;
            }
        }
        HardVisibility {
            answered,
            visibility: F8::from(vis),
            evals,
        }
    }

    /// Count the answered rays as [`ShadowRay::record`] of each does.
    #[inline]
    pub fn record(&self, c: &mut Counters) {
        c.shadow_rays += u64::from(self.answered.count_ones());
        c.sdf_evals += self.evals;
        c.shadow_evals += self.evals;
    }

    /// The answers of the queries `start` set up, the marched lanes `blocked` or not.
    #[inline]
    fn from_start(start: &StartLanes, blocked: Blocked) -> HardVisibility {
        let vis = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
            if blocked.lanes & (1 << i) != 0 {
                0.0
            } else {
                1.0
            }
        }));
        HardVisibility {
            answered: start.asked,
            visibility: vis,
            evals: blocked.evals,
        }
    }
}

/// [`super::hard_shadows_lanes_x8`] of `queries` in lanes: [`HardVisibility::of`] its
/// answers, bit for bit, with the same march.
#[must_use]
pub fn hard_visibility_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: Option<&Layout>,
    queries: &ShadowLanes,
    settings: &MarchSettings,
) -> HardVisibility {
    match start_lanes_x8(queries, settings.max_distance) {
        Some(start) => answer(sdf, layout, &start, settings),
        None => HardVisibility::NONE,
    }
}

/// The answers of the queries `start` set up, their live lanes marched alone.
#[inline]
fn answer<S: Sdf + ?Sized>(
    sdf: &S,
    layout: Option<&Layout>,
    start: &StartLanes,
    settings: &MarchSettings,
) -> HardVisibility {
    let Some((live, o, d, reach)) = start.rays else {
        return HardVisibility::from_start(start, Blocked::default());
    };
    let blocked = match layout {
        Some(l) => {
            let (lanes, space) = (RayLanes { o, d, reach }, sdf.empty_space());
            march_layout_blocked_x8(sdf, l, space.as_ref(), &lanes, live, settings)
        }
        None => {
            let marched = march_x8_between(sdf, o, d, F8::ZERO, reach, live, settings);
            Blocked::of(&marched.results, live)
        }
    };
    HardVisibility::from_start(start, blocked)
}

/// [`hard_visibility_lanes_x8`] of two packets of queries through `layout`, their marches at
/// once where both march ([`march2_layout_blocked_x8`]), each answer bit for bit its packet's
/// own call's.
#[must_use]
pub fn hard_visibility2_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    queries: [&ShadowLanes; 2],
    settings: &MarchSettings,
) -> [HardVisibility; 2] {
    let starts = queries.map(|q| start_lanes_x8(q, settings.max_distance));
    let alone = |s: &Option<StartLanes>| match s {
        Some(s) => answer(sdf, Some(layout), s, settings),
        None => HardVisibility::NONE,
    };
    let [Some(sa), Some(sb)] = &starts else {
        return [alone(&starts[0]), alone(&starts[1])];
    };
    let (Some((la, oa, da, ra)), Some((lb, ob, db, rb))) = (sa.rays, sb.rays) else {
        // At most one packet marches: as its own call marches it.
        return [alone(&starts[0]), alone(&starts[1])];
    };
    let lanes = [
        RayLanes {
            o: oa,
            d: da,
            reach: ra,
        },
        RayLanes {
            o: ob,
            d: db,
            reach: rb,
        },
    ];
    let space = sdf.empty_space();
    let pair = [(&lanes[0], la), (&lanes[1], lb)];
    let [ba, bb] = march2_layout_blocked_x8(sdf, layout, space.as_ref(), pair, settings);
    [
        HardVisibility::from_start(sa, ba),
        HardVisibility::from_start(sb, bb),
    ]
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::super::hard_shadows_lanes_x8;
    use super::*;
    use crate::accel::{sample_points, Aabb};
    use crate::packet::Vec3x8;
    use crate::scenes::{BasicObjects, CameraEffectsScene, MirrorRoom};

    /// Shadow queries from points around `region` (some below the floor, some not finite)
    /// toward a point light or along a directional one, odd directions and distances among
    /// them, some lanes not asked.
    fn queries(point: &mut impl FnMut() -> Vec3, k: usize) -> ShadowLanes {
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let light = Vec3::new(-2.0, 5.0, -3.0);
        let o: [Vec3; LANES] = std::array::from_fn(|i| match (k * 5 + i * 3) % 31 {
            0 => Vec3::new(nan, 0.5, 0.0),
            1 => Vec3::new(1.0, inf, 0.0),
            2 => Vec3::new(0.3, -0.4, 0.2),
            _ => point(),
        });
        let dir: [Vec3; LANES] = std::array::from_fn(|i| match (k * 3 + i * 7) % 19 {
            0 => Vec3::ZERO,
            1 => Vec3::new(0.0, nan, 1.0),
            2 => Vec3::new(0.2, 3.0, -0.4),
            3 => Vec3::new(1e-25, 0.0, 0.0),
            4..=8 => Vec3::new(-0.5, 0.9, -0.6).normalize(),
            _ => (light - o[i]).normalize_or(Vec3::Y),
        });
        let distances = [inf, 5.0, 0.0, -1.0, nan, 1e-3, 40.0];
        let distance: [f32; LANES] = std::array::from_fn(|i| match (k + i * i) % 9 {
            0..=2 => (light - o[i]).length(),
            j => distances[j % distances.len()],
        });
        ShadowLanes {
            asked: [0xff, 0, 0x5a, 0x81, 0xf7][k % 5],
            origin: Vec3x8::from_lanes(&o),
            dir: Vec3x8::from_lanes(&dir),
            distance: F8::from(distance),
        }
    }

    /// The same answered lanes, visibilities (bit for bit) and evaluations.
    fn same(a: &HardVisibility, b: &HardVisibility) -> bool {
        let bits = |v: &HardVisibility| v.visibility.to_array().map(f32::to_bits);
        a.answered == b.answered && bits(a) == bits(b) && a.evals == b.evals
    }

    /// Lanes answered in shadow, and evaluations, over the queries checked.
    fn check<S: Sdf>(sdf: &S, region: Aabb, seed: u32) -> (u32, u64) {
        let layout = sdf.layout().unwrap();
        let mut point = sample_points(region, seed);
        let (mut dark, mut evals) = (0, 0);
        for k in 0..500usize {
            let settings = MarchSettings {
                max_steps: [1, 3, 20, 128, 4096][k % 5],
                max_distance: 30.0,
                ..MarchSettings::default()
            };
            let q = [queries(&mut point, k), queries(&mut point, k * 7 + 2)];
            for l in [None, Some(&layout)] {
                for q in &q {
                    let want = HardVisibility::of(&hard_shadows_lanes_x8(sdf, l, q, &settings));
                    let got = hard_visibility_lanes_x8(sdf, l, q, &settings);
                    assert!(same(&got, &want), "{k}: {got:?} vs {want:?}");
                    let shaded = want.visibility.to_array().map(|v| u32::from(v == 0.0));
                    dark += shaded.iter().sum::<u32>();
                    evals += want.evals;
                }
            }
            let pair = hard_visibility2_lanes_x8(sdf, &layout, [&q[0], &q[1]], &settings);
            for (got, q) in pair.iter().zip(&q) {
                let want = hard_visibility_lanes_x8(sdf, Some(&layout), q, &settings);
                assert!(same(got, &want), "pair {k}: {got:?} vs {want:?}");
            }
        }
        (dark, evals)
    }

    #[test]
    fn hard_visibility_in_lanes_is_each_lanes_hard_shadow() {
        let low = Aabb::new(Vec3::new(-3.0, -0.1, -2.5), Vec3::new(4.0, 1.2, 9.0));
        let around = Aabb::new(Vec3::new(-4.0, -0.1, -4.0), Vec3::new(4.0, 2.0, 4.0));
        let room = Aabb::new(-MirrorRoom::HALF, MirrorRoom::HALF);
        let checks = [
            check(&CameraEffectsScene, low, 0x2545_f491),
            check(&BasicObjects, around, 0x9e37_79b9),
            check(&MirrorRoom { time: 1.0 }, room, 0x7f4a_7c15),
        ];
        for (n, (dark, evals)) in checks.into_iter().enumerate() {
            assert!(dark > 300 && evals > 3000, "scene {n}: {dark} {evals}");
        }
    }
}
