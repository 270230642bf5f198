//! Marching less: an analytic floor and a bounding box around everything else.
//!
//! Grazing rays over a floor plane are what a sphere tracer spends its steps on: near the
//! horizon the plane's distance shrinks by only `1 - rd.y` per step, so a 128-step loop gives
//! up there (the horizon's `step_limit` pixels). When a scene is *a floor plane plus objects
//! inside a box* ([`Layout`]), a ray needs no march at all outside the box: the floor is hit
//! where `ro.y + t·rd.y = floor`, and inside the box the ordinary march runs over the part of
//! the ray within it ([`crate::packet::march_x8_between`]).
//!
//! The plain march of the whole scene stays the definition: the layout must be a true bound
//! (every non-floor surface inside the box, the floor below it; the tests of each scene check
//! this by sampling), and the rendered image is tested against the plain loop with a budget
//! large enough to converge everywhere. The result differs from the textbook loop only where
//! that loop gives up (horizon pixels it shows as sky) and by the epsilon at which a march
//! stops short of a surface.
//!
//! Split by concern: the box and its slab tests (`aabb.rs`), the parts' intervals and the
//! floor claims (`parts.rs`), the empty space shadow rays skip (`empty.rs`), two packets at
//! once (`pair.rs`), shadow rays' answers in lanes (`blocked.rs`) and the sampling checks of
//! every claim (`checks.rs`); the layout marches are here.

use glam::Vec3;
use wide::{CmpGe, CmpLt};

use crate::march::{march, march_along, MarchResult, MarchSettings, Outcome};
use crate::packet::{march_x8_between, MarchX8, Segments, Vec3x8, F8, LANES};
use crate::ray::Ray;
use crate::sdf::Sdf;
use crate::shadows::{shadow_ray, ShadowRay};

mod aabb;
mod blocked;
mod checks;
mod empty;
mod pair;
mod parts;
pub use aabb::Aabb;
pub use blocked::{march2_layout_blocked_x8, march_layout_blocked_x8, Blocked};
pub(crate) use checks::first_violation;
pub use checks::{floor_alone_violation, layout_violation, parts_violation, sample_points};
pub use empty::{empty_space_violation, march_x8_skipping, Ball, EmptySpace};
pub use pair::march2_layout_lanes_x8;
use parts::parts_interval_within_x8;
pub use parts::{
    floor_alone_in_layout_x8, floor_nearer_than_parts_x8, inverse_dir_x8, parts_distance_x8,
    parts_interval, parts_interval_x8, FloorPlane,
};

static TEXTBOOK: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Switch every fast path off (packets, layouts) or back on, process-wide: with `true` the
/// renderers march ray by ray through the whole scene, the textbook way. For measuring what
/// the fast paths pay (`sdf bench` prints the speedup) and for comparing images.
pub fn set_textbook(on: bool) {
    TEXTBOOK.store(on, std::sync::atomic::Ordering::Relaxed);
}

/// Whether [`set_textbook`] switched the fast paths off.
#[inline]
#[must_use]
pub fn textbook() -> bool {
    TEXTBOOK.load(std::sync::atomic::Ordering::Relaxed)
}

/// How a scene can be marched less: an optional floor plane `y = floor` (solid below) and a
/// box that holds every other surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Height of the floor plane, if the scene has one (the plane `y = floor` is part of the
    /// scene's SDF as `p.y - floor`).
    pub floor: Option<f32>,
    /// Every surface except the floor lies inside this box.
    pub bounds: Aabb,
}

/// A result found without marching: the floor at `t`, or nothing before `max_distance`.
#[inline]
fn analytic(t_floor: f32, steps: u32, settings: &MarchSettings) -> MarchResult {
    let mut r = MarchResult::stopped(Outcome::Miss, 0.0, 0, 0.0);
    set_analytic(&mut r, t_floor, steps, settings.max_distance);
    r
}

/// [`analytic`] written field by field into `r` (a whole-struct store here stalled on
/// store forwarding: a tenth of the frame).
#[inline]
fn set_analytic(r: &mut MarchResult, t_floor: f32, steps: u32, max_distance: f32) {
    let hit = t_floor <= max_distance;
    r.outcome = if hit { Outcome::Hit } else { Outcome::Miss };
    r.t = if hit { t_floor } else { max_distance };
    r.steps = steps;
    r.evals = steps;
    r.distance = if hit { 0.0 } else { f32::MAX };
}

/// The plain march of one lane (its origin is below the floor): rare, kept out of line.
#[cold]
#[inline(never)]
fn march_plain<S: Sdf + ?Sized>(sdf: &S, ray: &Ray, settings: &MarchSettings) -> MarchResult {
    march(sdf, ray, settings)
}

/// March eight rays through `layout`: the floor analytically, the box by sphere tracing
/// (the scene's `distance_x8`). Only lanes in `active` are marched. Relaxed settings are
/// marched ray by ray with [`march`] (the relaxed loop has no packet form).
#[must_use]
pub fn march_layout_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    rays: &[Ray; LANES],
    active: u32,
    settings: &MarchSettings,
) -> [MarchResult; LANES] {
    let (o, d) = ray_lanes(rays);
    let reach = F8::splat(settings.max_distance);
    let mut out = [MarchResult::stopped(Outcome::Miss, settings.max_distance, 0, f32::MAX); LANES];
    march_layout_lanes_x8(
        sdf,
        layout,
        None,
        &RayLanes { o, d, reach },
        active,
        settings,
        &mut out,
    );
    out
}

/// [`march_layout_x8`] for shadow rays: a maximum distance per lane (`reach[i]` replaces
/// `settings.max_distance` for ray `i`, as rays toward point lights need), and the scene's
/// [`Sdf::empty_space`] skipped ([`march_x8_skipping`]). A shadow ray's answer is only
/// *whether* something is in the way: nothing is in the empty space, so skipping it leaves
/// the outcome as it was (the `t` of a hit moves within the epsilon, and a shadow ray does not
/// use it). Rays whose hit point is shaded are not skipped: their `t` feeds the normal and
/// the next rays, and a scene of mirrors turns that epsilon into visible changes.
#[must_use]
pub fn march_layout_until_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    rays: &[Ray; LANES],
    active: u32,
    settings: &MarchSettings,
    reach: &[f32; LANES],
) -> [MarchResult; LANES] {
    let (o, d) = ray_lanes(rays);
    let lanes = RayLanes {
        o,
        d,
        reach: F8::from(*reach),
    };
    let mut out = [MarchResult::stopped(Outcome::Miss, settings.max_distance, 0, f32::MAX); LANES];
    let space = sdf.empty_space();
    march_layout_lanes_x8(
        sdf,
        layout,
        space.as_ref(),
        &lanes,
        active,
        settings,
        &mut out,
    );
    out
}

/// Eight rays' origins and directions in SIMD lanes.
#[inline]
fn ray_lanes(rays: &[Ray; LANES]) -> (Vec3x8, Vec3x8) {
    let o = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].origin));
    let d = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].dir));
    (o, d)
}

/// Eight rays in SIMD lanes and how far each may go: what [`march_layout_lanes_x8`] marches.
#[derive(Clone, Copy, Debug)]
pub struct RayLanes {
    /// The origins.
    pub o: Vec3x8,
    /// The unit directions.
    pub d: Vec3x8,
    /// The maximum distance per lane (it replaces `settings.max_distance` for that ray).
    pub reach: F8,
}

/// [`march_layout_x8`] of rays given in SIMD lanes, into `out` (every lane is written, so the
/// caller reads its lanes where the march wrote them instead of copying a returned array),
/// skipping `space` when given: the scene's [`Sdf::empty_space`] for shadow rays only (see
/// [`march_layout_until_x8`]), `None` for rays whose hit point is shaded.
#[inline]
pub fn march_layout_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    space: Option<&EmptySpace>,
    lanes: &RayLanes,
    active: u32,
    settings: &MarchSettings,
    out: &mut [MarchResult; LANES],
) {
    let pieces = layout_pieces_x8(sdf, layout, lanes, active, settings, out);
    let s = &pieces.segments;
    if s.active != 0 {
        let inside = match space {
            Some(space) => march_x8_skipping(
                sdf, space, s.origin, s.dir, s.start, s.end, s.active, settings,
            ),
            None => march_segments(sdf, s, settings),
        };
        pieces.finish(&inside, out);
    }
}

/// The part of [`march_layout_lanes_x8`] before the march inside the box: the inactive lanes
/// of `out` reset, the floor lanes answered analytically and the rays that start below the
/// floor marched the plain way; what is left to march is returned (its lanes of `out` are
/// written by [`LayoutPieces::finish`], which must follow where any lane is left).
#[inline]
fn layout_pieces_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    lanes: &RayLanes,
    active: u32,
    settings: &MarchSettings,
    out: &mut [MarchResult; LANES],
) -> LayoutPieces {
    let split = layout_split_x8(sdf, layout, lanes, active);
    let reach = &lanes.reach.to_array();
    let floors = split.t_floor.to_array();
    // Each lane written once: the marched lanes by `LayoutPieces::finish` (it writes every
    // one of them), the others here (not reset first and then answered).
    let marched = split.segments.active;
    let idle = MarchResult::stopped(Outcome::Miss, settings.max_distance, 0, f32::MAX);
    for (i, r) in out.iter_mut().enumerate() {
        let bit = 1 << i;
        if marched & bit != 0 {
            continue;
        }
        if split.active & bit == 0 {
            *r = idle;
        } else if split.below & bit != 0 {
            *r = march_below(sdf, lanes, i, settings);
        } else {
            set_analytic(r, floors[i], 0, reach[i]);
        }
    }
    LayoutPieces {
        segments: split.segments,
        floors,
        reach: *reach,
    }
}

/// The plain march of lane `i` of `lanes` (its origin is below the floor), with the lane's
/// reach as its maximum distance.
#[inline]
fn march_below<S: Sdf + ?Sized>(
    sdf: &S,
    lanes: &RayLanes,
    i: usize,
    settings: &MarchSettings,
) -> MarchResult {
    let ray = Ray {
        origin: lanes.o.to_lanes()[i],
        dir: lanes.d.to_lanes()[i],
    };
    let lane = MarchSettings {
        max_distance: lanes.reach.to_array()[i],
        ..*settings
    };
    march_plain(sdf, &ray, &lane)
}

/// A layout march's decisions in lanes ([`layout_split_x8`]): which lanes march inside the
/// box (and over which pieces), which start below the floor, and where each meets the floor.
struct LayoutSplit {
    /// The pieces inside the box (or the parts' bounds) to march; `active`: the lanes marched.
    segments: Segments,
    /// Where each ray meets the floor (`+inf` where it does not).
    t_floor: F8,
    /// The lanes of `active` that start below the floor (marched the plain way).
    below: u32,
    /// The lanes asked for; those neither marched nor below are answered by the floor alone.
    active: u32,
}

/// The decisions of [`layout_pieces_x8`], all in lanes and nothing written: the floor's `t`,
/// the rays that start below it, the parts' slab tests (culled by their bounds) and the
/// pieces left to march.
#[inline]
fn layout_split_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    lanes: &RayLanes,
    active: u32,
) -> LayoutSplit {
    let RayLanes {
        o,
        d,
        reach: reach_x8,
    } = *lanes;
    let inf = F8::splat(f32::INFINITY);
    // Where each ray meets the floor; rays that start below it march the plain way.
    let (t_floor, below) = match layout.floor {
        Some(h) => {
            let above = o.y - F8::splat(h);
            let down = d.y.cmp_lt(F8::ZERO);
            let below = !above.cmp_ge(F8::ZERO);
            (down.blend(above / -d.y, inf), below.move_mask() as u32)
        }
        None => (inf, 0),
    };
    let limit = t_floor.fast_min(reach_x8);
    let active = active & ((1 << LANES) - 1);
    let (t0, t1, through) = match sdf.layout_parts() {
        [] => layout.bounds.ray_interval_x8(o, d),
        parts => parts_interval_within_x8(parts, o, d, limit, active),
    };
    let enters = through & t0.cmp_lt(limit).move_mask() as u32;
    let marched = active & enters & !below;
    LayoutSplit {
        segments: Segments {
            origin: o,
            dir: d,
            start: t0,
            end: t1.fast_min(limit),
            active: marched,
        },
        t_floor,
        below: below & active & !marched,
        active,
    }
}

/// What is left of a layout march once the floor lanes and the rays from below are answered
/// ([`layout_pieces_x8`]): the pieces of the rays inside the box (or the parts' bounds) to
/// march, and each lane's floor `t` and reach for a march that leaves without a hit.
struct LayoutPieces {
    segments: Segments,
    floors: [f32; LANES],
    reach: [f32; LANES],
}

impl LayoutPieces {
    /// The marched lanes' results into `out`: a miss inside is the floor, or nothing.
    #[inline]
    fn finish(&self, inside: &MarchX8, out: &mut [MarchResult; LANES]) {
        let marched = self.segments.active;
        for (i, r) in inside.results.iter().enumerate() {
            if marched & (1 << i) == 0 {
                continue;
            }
            match r.outcome {
                // Left the box (or reached the floor's t) without a hit: the floor, or nothing.
                Outcome::Miss => set_analytic(&mut out[i], self.floors[i], r.steps, self.reach[i]),
                _ => out[i] = *r,
            }
        }
    }
}

/// [`march_x8_between`] of `s`.
#[inline]
fn march_segments<S: Sdf + ?Sized>(sdf: &S, s: &Segments, settings: &MarchSettings) -> MarchX8 {
    march_x8_between(sdf, s.origin, s.dir, s.start, s.end, s.active, settings)
}

/// [`march_layout_x8`] for one ray (one lane of a packet: the same latency as a scalar march).
#[must_use]
pub fn march_layout<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    ray: &Ray,
    settings: &MarchSettings,
) -> MarchResult {
    if S::SIMD {
        let rays = [*ray; LANES];
        return march_layout_x8(sdf, layout, &rays, 1, settings)[0];
    }
    // Without a packet form: the same decisions, one ray, the scalar loop inside the box
    // (through the scene's empty space too: skipping it is the packet march's).
    let above = layout.floor.map_or(0.0, |h| ray.origin.y - h);
    if !(above >= 0.0) {
        return march(sdf, ray, settings);
    }
    let t_floor = match layout.floor {
        Some(_) if ray.dir.y < 0.0 => above / -ray.dir.y,
        _ => f32::INFINITY,
    };
    let limit = t_floor.min(settings.max_distance);
    let interval = match sdf.layout_parts() {
        [] => layout.bounds.ray_interval(ray.origin, ray.dir),
        parts => parts_interval(parts, ray.origin, ray.dir),
    };
    match interval {
        Some((t0, t1)) if t0 < limit => {
            let inside = MarchSettings {
                max_distance: t1.min(limit) - t0,
                ..*settings
            };
            let mut r = march_along(|t| sdf.distance(ray.at(t0 + t)), &inside, |_, _| {});
            r.t += t0;
            match r.outcome {
                Outcome::Miss => analytic(t_floor, r.steps, settings),
                _ => r,
            }
        }
        _ => analytic(t_floor, 0, settings),
    }
}

/// [`crate::shadows::hard_shadow`] through `layout`: the floor and the box instead of the
/// whole ray (a shadow ray that misses the box costs no evaluation at all), and the scene's
/// empty space skipped as [`march_layout_until_x8`] skips it (the same answer as a lane of
/// [`crate::packet::hard_shadows_x8`]).
#[must_use]
pub fn hard_shadow_layout<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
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
    let r = if S::SIMD {
        march_layout_until_x8(sdf, layout, &[ray; LANES], 1, &settings, &[reach; LANES])[0]
    } else {
        march_layout(sdf, layout, &ray, &settings)
    };
    ShadowRay {
        visibility: match r.outcome {
            Outcome::Hit | Outcome::Inside => 0.0,
            Outcome::Miss | Outcome::StepLimit | Outcome::Invalid => 1.0,
        },
        evals: r.evals,
        steps: r.steps,
        outcome: r.outcome,
    }
}

#[cfg(test)]
mod tests {
    use super::parts::parts_interval_culled_x8;
    use super::*;

    /// A repeatable stream of numbers in `[-1, 1]` (xorshift from `seed`).
    fn signed_stream(mut seed: u32) -> impl FnMut() -> f32 {
        move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32 * 2.0 - 1.0
        }
    }

    #[test]
    fn packet_slab_test_matches_the_scalar_one() {
        let b = Aabb::new(Vec3::new(-1.0, 0.0, -2.0), Vec3::new(1.0, 1.0, 2.0));
        let mut rnd = signed_stream(11);
        for k in 0..2000 {
            let o: [Vec3; 8] =
                std::array::from_fn(|_| Vec3::new(rnd() * 3.0, rnd() * 3.0, rnd() * 3.0));
            let d: [Vec3; 8] = std::array::from_fn(|i| {
                // Some axis-parallel rays too (direction components of exactly 0).
                let v = Vec3::new(rnd(), rnd(), rnd());
                if (k + i) % 5 == 0 {
                    Vec3::new(v.x, 0.0, 0.0)
                } else {
                    v
                }
                .normalize_or(Vec3::X)
            });
            let (t0, t1, hit) = b.ray_interval_x8(Vec3x8::from_lanes(&o), Vec3x8::from_lanes(&d));
            let (t0, t1) = (t0.to_array(), t1.to_array());
            for i in 0..8 {
                match b.ray_interval(o[i], d[i]) {
                    Some((a, c)) => {
                        assert!(hit & (1 << i) != 0, "{} {}", o[i], d[i]);
                        assert!(
                            (t0[i] - a).abs() <= 1e-5 * a.abs().max(1.0),
                            "{} vs {a}",
                            t0[i]
                        );
                        assert!(
                            (t1[i] - c).abs() <= 1e-5 * c.abs().max(1.0),
                            "{} vs {c}",
                            t1[i]
                        );
                    }
                    None => assert!(hit & (1 << i) == 0, "{} {}", o[i], d[i]),
                }
            }
        }
    }

    /// Whether each active lane enters some part before `limit`, and where (bits), by
    /// `parts_interval_x8` and by `parts_interval_culled_x8` with `bounds`: the first lane
    /// where they differ.
    fn culled_mismatch(
        parts: &[Aabb],
        bounds: &Aabb,
        o: &[Vec3; LANES],
        d: &[Vec3; LANES],
        limit: F8,
        active: u32,
    ) -> Option<usize> {
        let (o, d) = (Vec3x8::from_lanes(o), Vec3x8::from_lanes(d));
        let (a0, a1, ah) = parts_interval_x8(parts, o, d);
        let (b0, b1, bh) = parts_interval_culled_x8(parts, bounds, o, d, limit, active);
        let enters = |t0: F8, hit: u32| hit & t0.cmp_lt(limit).move_mask() as u32;
        let (ea, eb) = (enters(a0, ah), enters(b0, bh));
        let bits = |v: F8| v.to_array().map(f32::to_bits);
        (0..LANES).find(|&i| {
            let entered = ea & (1 << i) != 0;
            active & (1 << i) != 0
                && (entered != (eb & (1 << i) != 0)
                    || entered && (bits(a0)[i] != bits(b0)[i] || bits(a1)[i] != bits(b1)[i]))
        })
    }

    #[test]
    fn parts_culled_by_their_bounds_enter_where_the_parts_do() {
        let parts = [
            Aabb::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(-0.2, 1.0, 0.0)),
            Aabb::new(Vec3::new(0.5, 0.0, 1.0), Vec3::new(1.5, 0.6, 2.5)),
            Aabb::new(Vec3::new(-0.3, 0.0, 3.0), Vec3::new(0.3, 0.3, 3.4)),
        ];
        let bounds = parts[1..].iter().fold(parts[0], |b, p| b.union(*p));
        let mut rnd = signed_stream(5);
        let (nan, inf) = (f32::NAN, f32::INFINITY);
        let odd = [nan, inf, -inf, 0.0, -0.0, 1e-39, -1e-39, 3e38];
        let (mut skipped, mut odd_lanes) = (0, 0);
        for k in 0..20_000u32 {
            let o: [Vec3; LANES] = std::array::from_fn(|_| {
                Vec3::new(rnd() * 4.0, rnd() * 2.0 + 1.0, rnd() * 5.0 - 1.0)
            });
            let d: [Vec3; LANES] =
                std::array::from_fn(|_| Vec3::new(rnd(), rnd(), rnd()).normalize_or(Vec3::Y));
            let (mut o, mut d) = (o, d);
            // A non-finite, zero, tiny or huge component in some packets' lanes, and
            // axis-parallel rays.
            if k % 3 == 0 {
                let i = (k / 3) as usize % LANES;
                let v = odd[(k / 24) as usize % odd.len()];
                match (k / 7) % 4 {
                    0 => o[i].x = v,
                    1 => d[i].y = v,
                    2 => d[i].z = v,
                    _ => d[i] = Vec3::new(0.0, v, 0.0),
                }
                odd_lanes += 1;
            }
            let limit = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                [40.0, 2.0, 0.5, nan, inf][(k as usize + i) % 5]
            }));
            let active = [0xff, 0x0f, 0x81, 0x01][k as usize % 4];
            let culled = parts_interval_within_x8(
                &parts,
                Vec3x8::from_lanes(&o),
                Vec3x8::from_lanes(&d),
                limit,
                active,
            );
            skipped += usize::from(culled.2 == 0);
            assert_eq!(
                culled_mismatch(&parts, &bounds, &o, &d, limit, active),
                None,
                "{o:?} {d:?} {limit:?} {active:#x}"
            );
        }
        assert!(skipped > 2000 && odd_lanes > 5000, "{skipped} {odd_lanes}");
        // Bounds that do not hold every part break it (so the test can fail).
        let short = Aabb::new(bounds.min, Vec3::new(bounds.max.x, bounds.max.y, 2.0));
        let broken = (0..2000).any(|_| {
            let o: [Vec3; LANES] = std::array::from_fn(|_| Vec3::new(rnd(), 2.0, 3.2));
            let d = [Vec3::new(0.0, -1.0, 0.0); LANES];
            culled_mismatch(&parts, &short, &o, &d, F8::splat(40.0), 0xff).is_some()
        });
        assert!(broken);
    }

    #[test]
    fn slab_test_matches_sampling() {
        let b = Aabb::new(Vec3::new(-1.0, 0.0, -2.0), Vec3::new(1.0, 1.0, 2.0));
        let cases = [
            (Vec3::new(0.0, 0.5, -5.0), Vec3::Z, Some((3.0, 7.0))),
            (Vec3::new(0.0, 0.5, 0.0), Vec3::X, Some((0.0, 1.0))),
            (Vec3::new(0.0, 2.0, -5.0), Vec3::Z, None),
            (Vec3::new(5.0, 0.5, 0.0), Vec3::X, None),
        ];
        for (o, d, want) in cases {
            assert_eq!(b.ray_interval(o, d), want, "{o} {d}");
        }
        // Random rays: a point is inside the box exactly when t is in the interval.
        let mut rnd = signed_stream(7);
        for _ in 0..2000 {
            let o = Vec3::new(rnd() * 3.0, rnd() * 3.0, rnd() * 3.0);
            let d = Vec3::new(rnd(), rnd(), rnd()).normalize_or(Vec3::X);
            let iv = b.ray_interval(o, d);
            for k in 0..60 {
                let t = k as f32 * 0.1 + 0.05;
                let inside = b.grown(-1e-4).contains(o + t * d);
                if inside {
                    let (t0, t1) = iv.expect("a ray through the box has an interval");
                    assert!(t >= t0 - 1e-4 && t <= t1 + 1e-4, "{o} {d} t={t} {iv:?}");
                }
            }
        }
    }
}
