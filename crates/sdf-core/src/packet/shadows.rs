//! Shadow rays of eight pixels at once: the same answers as [`crate::shadows`], ray by ray.
//! The queries in lanes, their shared set-up and the hard shadows live here; the soft
//! shadows' march in [`soft`].

use glam::Vec3;

use super::march::march_x8_between;
use super::vec::{Vec3x8, F8, LANES};
use crate::accel::{march_layout_lanes_x8, Layout, RayLanes};
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::sdf::Sdf;
use wide::{CmpEq, CmpGt, CmpLt};

use crate::shadows::{ShadowRay, SHADOW_OFFSET_FACTOR};

mod lanes;
mod soft;
pub use lanes::{hard_visibility2_lanes_x8, hard_visibility_lanes_x8, HardVisibility};
pub use soft::{soft_shadows_lanes_x8, soft_shadows_x8};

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

/// Up to eight [`ShadowQuery`]s in SIMD lanes: the lanes of `asked` are queries, the others
/// are not asked (their values are not read).
#[derive(Clone, Copy, Debug)]
pub struct ShadowLanes {
    /// The lanes that are queries.
    pub asked: u32,
    /// Where the rays start, per lane.
    pub origin: Vec3x8,
    /// The directions toward the light, per lane.
    pub dir: Vec3x8,
    /// The distances to the light, per lane.
    pub distance: F8,
}

impl ShadowLanes {
    /// The queries in lanes.
    #[must_use]
    pub fn of(queries: &[Option<ShadowQuery>; LANES]) -> ShadowLanes {
        let q = queries.map(|q| {
            q.unwrap_or(ShadowQuery {
                origin: Vec3::ZERO,
                dir: Vec3::Y,
                distance: 0.0,
            })
        });
        let asked = (0..LANES)
            .filter(|&i| queries[i].is_some())
            .fold(0, |m, i| m | 1 << i);
        ShadowLanes {
            asked,
            origin: Vec3x8::from_lanes(&q.map(|q| q.origin)),
            dir: Vec3x8::from_lanes(&q.map(|q| q.dir)),
            distance: F8::from(q.map(|q| q.distance)),
        }
    }

    /// The shadow rays of the surface points `p` with normals `n` in the lanes of `asked`:
    /// from [`crate::shadows::shadow_origin`] lane-wise (`p + n · (2ε)`, `p` where that is not finite), along
    /// `dir`, `distance` away.
    #[must_use]
    pub fn from_surfaces(
        asked: u32,
        p: Vec3x8,
        n: Vec3x8,
        epsilon: f32,
        dir: Vec3x8,
        distance: F8,
    ) -> ShadowLanes {
        let o = p + n * F8::splat(SHADOW_OFFSET_FACTOR * epsilon.max(0.0));
        let finite = finite_x8(o.x) & finite_x8(o.y) & finite_x8(o.z);
        let origin = Vec3x8 {
            x: finite.blend(o.x, p.x),
            y: finite.blend(o.y, p.y),
            z: finite.blend(o.z, p.z),
        };
        ShadowLanes {
            asked,
            origin,
            dir,
            distance,
        }
    }
}

/// `|x| < ∞`: false for infinities and NaN.
#[inline]
fn finite_x8(v: F8) -> F8 {
    v.abs().cmp_lt(F8::splat(f32::INFINITY))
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
    hard_shadows_lanes_x8(sdf, layout, &ShadowLanes::of(queries), settings)
}

/// [`hard_shadows_x8`] of queries in lanes: lanes not asked stay `None`.
#[must_use]
pub fn hard_shadows_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: Option<&Layout>,
    queries: &ShadowLanes,
    settings: &MarchSettings,
) -> [Option<ShadowRay>; LANES] {
    let mut out = [None; LANES];
    // `shadow_ray` of every lane at once, lanes without a march repeating the first live one.
    let Some((live, o, d, reach)) = starts_x8(queries, settings.max_distance, &mut out) else {
        return out;
    };
    let results = match layout {
        Some(l) => {
            let mut out = [MarchResult::stopped(Outcome::Miss, 0.0, 0, f32::MAX); LANES];
            let (lanes, space) = (RayLanes { o, d, reach }, sdf.empty_space());
            march_layout_lanes_x8(sdf, l, space.as_ref(), &lanes, live, settings, &mut out);
            out
        }
        None => march_x8_between(sdf, o, d, F8::ZERO, reach, live, settings).results,
    };
    hard_answers(live, &results, &mut out);
    out
}

/// The hard shadow answers of the lanes `live` from their marches `results`, into `out`.
#[inline]
fn hard_answers(live: u32, results: &[MarchResult; LANES], out: &mut [Option<ShadowRay>; LANES]) {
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
}

/// `crate::shadows::shadow_ray` of up to eight queries in SIMD lanes, with one `fallback`
/// reach for directional lights, each lane's bit for bit (the same finiteness tests, glam's
/// length and division): the live lanes, their origins, unit directions and reaches, lanes
/// without a march repeating the first live one; the answers of the lanes that need no march
/// go to `out`. `None` when no lane marches.
fn starts_x8(
    queries: &ShadowLanes,
    fallback: f32,
    out: &mut [Option<ShadowRay>; LANES],
) -> Option<(u32, Vec3x8, Vec3x8, F8)> {
    let s = start_lanes_x8(queries, fallback)?;
    for (i, slot) in out.iter_mut().enumerate() {
        if s.asked & (1 << i) != 0 && s.marches & (1 << i) == 0 {
            *slot = Some(if s.valid & (1 << i) == 0 {
                ShadowRay {
                    outcome: Outcome::Invalid,
                    ..ShadowRay::LIT
                }
            } else {
                ShadowRay::LIT
            });
        }
    }
    s.rays
}

/// [`starts_x8`] in lanes: which queries are asked, valid and marched, and the marched rays
/// (`None` where no lane marches). A lane asked but not marched is answered `LIT` (with an
/// `Invalid` outcome where it is not valid): visibility 1, no evaluation.
struct StartLanes {
    asked: u32,
    valid: u32,
    marches: u32,
    rays: Option<(u32, Vec3x8, Vec3x8, F8)>,
}

/// [`StartLanes`] of `queries`; `None` when no lane is asked.
#[inline]
fn start_lanes_x8(queries: &ShadowLanes, fallback: f32) -> Option<StartLanes> {
    let asked = queries.asked & ((1 << LANES) - 1);
    if asked == 0 {
        return None;
    }
    let (o, dir, distance) = (queries.origin, queries.dir, queries.distance);
    let zero = F8::ZERO;
    let finite = finite_x8;
    let len = dir.length();
    let valid = finite(o.x)
        & finite(o.y)
        & finite(o.z)
        & finite(dir.x)
        & finite(dir.y)
        & finite(dir.z)
        & len.cmp_gt(F8::splat(1e-20))
        & finite(len);
    // (Not `cmp_ne`: with AVX it is the ordered comparison, false for NaN.)
    let given = distance.cmp_eq(distance) & !distance.cmp_eq(F8::splat(f32::INFINITY));
    let reach = given.blend(distance, F8::splat(fallback));
    let marches = valid & reach.cmp_gt(zero);
    let (valid, marches) = (valid.move_mask() as u32, marches.move_mask() as u32);
    let live = asked & marches;
    let rays = (live != 0).then(|| {
        let d = Vec3x8 {
            x: dir.x / len,
            y: dir.y / len,
            z: dir.z / len,
        };
        let (mut o, mut d, mut reach) = (o, d, reach);
        follow_live(live, &mut o, &mut d, &mut reach);
        (live, o, d, reach)
    });
    Some(StartLanes {
        asked,
        valid,
        marches,
        rays,
    })
}

/// Point the lanes outside `live` (not zero) at the first live lane's ray and position, so
/// that from here on they evaluate where it does (steps depend on the distance alone, so they
/// stay with it). A stopped lane left where it was, e.g. inside the occluder it hit, would
/// keep the scene from skipping that occluder ([`Sdf::distance_x8`]) for the live lanes.
fn follow_live(live: u32, o: &mut Vec3x8, d: &mut Vec3x8, t: &mut F8) {
    if live & ((1 << LANES) - 1) == (1 << LANES) - 1 {
        // Every lane live: each keeps its own ray (the blends below would pick it anyway).
        return;
    }
    let j = live.trailing_zeros() as usize;
    let keep = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        f32::from_bits(if live & (1 << i) != 0 { u32::MAX } else { 0 })
    }));
    let pick = |v: F8| keep.blend(v, F8::splat(v.to_array()[j.min(LANES - 1)]));
    *o = Vec3x8 {
        x: pick(o.x),
        y: pick(o.y),
        z: pick(o.z),
    };
    *d = Vec3x8 {
        x: pick(d.x),
        y: pick(d.y),
        z: pick(d.z),
    };
    *t = pick(*t);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::hard_shadow_layout;
    use crate::scenes::{BasicObjects, CameraEffectsScene};
    use crate::shadows::{hard_shadow, soft_shadow_with, Penumbra, SoftShadowSettings};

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

    /// The plain soft shadow of `q` with the tests' `k = 8`, 64 steps and default rules.
    fn scalar_soft<S: Sdf>(sdf: &S, q: &ShadowQuery, method: Penumbra) -> ShadowRay {
        let rules = SoftShadowSettings::default();
        soft_shadow_with(sdf, q.origin, q.dir, q.distance, 8.0, 64, method, &rules)
    }

    /// Rays that need no march (not finite, no direction, the light at the origin) next to
    /// ones that do, unnormalised directions and NaN or infinite distances among them.
    fn odd_queries(seed: usize) -> [Option<ShadowQuery>; LANES] {
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let origins = [
            Vec3::new(0.3, 0.01, 0.2),
            Vec3::new(nan, 0.5, 0.0),
            Vec3::new(1.0, inf, 0.0),
            Vec3::new(-2.0, 0.2, 1.0),
        ];
        let dirs = [
            Vec3::new(0.2, 3.0, -0.4),
            Vec3::ZERO,
            Vec3::new(0.0, nan, 1.0),
            Vec3::new(1e-25, 0.0, 0.0),
            Vec3::new(-0.5, 0.8, 0.1),
        ];
        let distances = [5.0, 0.0, -1.0, nan, inf, f32::NEG_INFINITY, 1e-3];
        std::array::from_fn(|i| {
            let j = seed * 7 + i * 3;
            (j % 5 != 4).then_some(ShadowQuery {
                origin: origins[j % origins.len()],
                dir: dirs[(j / 2) % dirs.len()],
                distance: distances[(j / 3) % distances.len()],
            })
        })
    }

    #[test]
    fn hard_shadows_of_odd_queries_equal_the_scalar_ones() {
        // Through no layout, a layout's box (basic objects) and layout parts with a split floor
        // (chapter 11's balls), from the floor up to the balls and from odd queries.
        fn check<S: Sdf>(sdf: &S, seed: usize) -> (usize, usize) {
            let settings = MarchSettings {
                max_distance: 30.0,
                ..MarchSettings::default()
            };
            let layout = sdf.layout().unwrap();
            let q = if seed % 2 == 0 {
                odd_queries(seed)
            } else {
                queries(seed as u32)
            };
            let (plain, fast) = (
                hard_shadows_x8(sdf, None, &q, &settings),
                hard_shadows_x8(sdf, Some(&layout), &q, &settings),
            );
            let (mut marched, mut blocked) = (0, 0);
            for i in 0..LANES {
                let want = q[i].map(|q| hard_shadow(sdf, q.origin, q.dir, q.distance, &settings));
                assert_eq!(plain[i], want, "{:?}", q[i]);
                let want = q[i].map(|q| {
                    hard_shadow_layout(sdf, &layout, q.origin, q.dir, q.distance, &settings)
                });
                assert_eq!(fast[i], want, "{:?}", q[i]);
                marched += usize::from(plain[i].is_some_and(|w| w.steps > 0));
                blocked += usize::from(fast[i].is_some_and(|w| w.visibility == 0.0));
            }
            (marched, blocked)
        }
        let (mut marched, mut blocked) = (0, 0);
        for seed in 0..400usize {
            for (m, b) in [check(&BasicObjects, seed), check(&CameraEffectsScene, seed)] {
                marched += m;
                blocked += b;
            }
        }
        assert!(marched > 1000 && blocked > 100, "{marched} {blocked}");
    }

    #[test]
    fn shadow_lanes_from_surfaces_start_where_shadow_origin_does() {
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let odd = [0.0, -0.0, 1.0, -2.5, 1e-39, 3e38, -3e38, nan, inf, -inf];
        let mut fell_back = 0;
        for k in 0..4000usize {
            let pick = |j: usize| odd[(k * 7 + j * 3 + j * j) % odd.len()];
            let p: [Vec3; LANES] =
                std::array::from_fn(|i| Vec3::new(pick(i), 0.25 * i as f32, pick(i + 5)));
            let n: [Vec3; LANES] = std::array::from_fn(|i| {
                Vec3::new(pick(i + 1), pick(i + 2), 0.5).normalize_or(Vec3::Y)
            });
            let eps = [1e-3, 0.0, -1.0, nan, inf, 3e38][k % 6];
            let (p8, n8) = (Vec3x8::from_lanes(&p), Vec3x8::from_lanes(&n));
            let lanes = ShadowLanes::from_surfaces(0xff, p8, n8, eps, n8, F8::ONE);
            let got = lanes.origin.to_lanes();
            for i in 0..LANES {
                let want = crate::shadows::shadow_origin(p[i], n[i], eps);
                let bits = |v: Vec3| v.to_array().map(f32::to_bits);
                assert_eq!(bits(got[i]), bits(want), "{} {} {eps}", p[i], n[i]);
                fell_back += usize::from(want == p[i] && eps > 0.0);
            }
        }
        assert!(fell_back > 100, "{fell_back}");
    }

    #[test]
    fn soft_shadows_of_odd_queries_equal_the_scalar_ones() {
        let rules = SoftShadowSettings::default();
        let mut marched = 0;
        for seed in 0..200usize {
            let q = odd_queries(seed);
            let soft = soft_shadows_x8(&BasicObjects, &q, 8.0, 64, Penumbra::Improved, &rules);
            for i in 0..LANES {
                let want = q[i].map(|q| scalar_soft(&BasicObjects, &q, Penumbra::Improved));
                assert_eq!(soft[i], want, "{:?}", q[i]);
                marched += usize::from(want.is_some_and(|w| w.steps > 0));
            }
        }
        assert!(marched > 100, "{marched}");
        // A field that is NaN above y = 0.3: those rays stop as `Invalid`, as the scalar
        // march's do.
        struct NanAbove;
        impl Sdf for NanAbove {
            fn distance(&self, p: Vec3) -> f32 {
                if p.y > 0.3 {
                    f32::NAN
                } else {
                    0.05 + p.x.abs() * 0.01
                }
            }
        }
        let q = queries(3);
        let soft = soft_shadows_x8(&NanAbove, &q, 8.0, 64, Penumbra::Improved, &rules);
        let mut invalid = 0;
        for i in 0..LANES {
            let want = q[i].map(|q| scalar_soft(&NanAbove, &q, Penumbra::Improved));
            assert_eq!(soft[i], want, "lane {i}");
            invalid += usize::from(want.is_some_and(|w| w.outcome == Outcome::Invalid));
        }
        assert!(invalid > 3, "{invalid}");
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
                    let want = scalar_soft(&BasicObjects, &q, method);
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
