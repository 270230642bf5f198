//! The sphere-tracing march against closed-form intersections: thousands of deterministic
//! random rays per shape (sphere, box, plane), with step factor 1.0 and the default 0.95.
//!
//! ## What is compared
//! For each ray our own f64 solution (from the same f32 origin and direction the march uses)
//! decides the expected outcome; `analytic::{ray_box, ray_plane}` are cross-checked against it
//! (`ray_sphere` has a known accuracy bug, see `library_ray_sphere_is_accurate`):
//! * origin inside the solid (deeper than [`DEPTH`]): `Inside`, `t = 0`, one step;
//! * `dmin`, the smallest signed distance from the ray (t in `[0, max_distance]`) to the
//!   surface, below `-BAND`: `Hit`; above `BAND`: `Miss`;
//! * for a `Hit`, with `n` the surface normal at the analytic hit `t_a` and `dist` the
//!   f32 rounding budget ([`f32_tol`]) at the coordinates involved,
//!   `-(dist + ulp) <= t_a - t_march <= (epsilon + dist) / |n·d|`.
//!
//! ## Why the upper bound is `epsilon / |n·d|`
//! The march stops at the first `t` where the distance is below epsilon. The shapes are convex,
//! so the solid lies behind the tangent plane at the hit point; the distance from the stopping
//! point to that plane, `(t_a - t) |n·d|`, is at most its distance to the solid, `< epsilon`.
//! With an exact SDF and step factor <= 1 the march never passes the surface, up to one
//! rounding (`dist` of SDF error plus half an ulp of `t`, along the ray).
//!
//! ## The tangent band
//! A ray whose closest approach to the surface lies in `[0, epsilon)` is genuinely ambiguous:
//! the march reports a hit only if one of its sample points happens to land within epsilon of
//! the surface. A ray that dips into the solid (`dmin < 0`) always ends as a hit (given
//! steps), one that stays farther than epsilon (`dmin >= epsilon`) can never. So the
//! ambiguous band is `dmin` in `[0, epsilon)`; it is widened by one epsilon on each side
//! (`BAND = 2 epsilon`) to cover f32 rounding (at most ~6e-5 at these coordinates, 15x
//! smaller) with a wide margin.
//! For the plane (`dmin = -inf` for every ray that descends) the ambiguity is instead at the
//! far end: a ray whose hit `t_a` lies in `(max_distance, max_distance + epsilon / |n·d|]` may
//! be reported as a hit (within epsilon) or a miss, so that interval, widened the same way to
//! `2 epsilon / |n·d|` and by rounding, is the band. Rays in a band are still checked for honesty: a reported hit must be within epsilon
//! of the surface.
//!
//! ## Step budget
//! `max_steps = 20_000`. On a plane the distance shrinks by the factor `1 - sf |n·d|` per
//! step, so a hit at `t_a <= max_distance` from height `h0 >= 0.1` needs at most
//! `ln(h0 / eps) / (sf |n·d|) <= max_distance ln(h0 / eps) / (sf h0) ~ 4_900` steps; grazing
//! sphere and box hits just outside the band need a few hundred. So no expected hit may end
//! as `StepLimit`, and none does.

mod common;

use common::*;
use glam::{DVec3, Vec3};
use sdf_core::analytic::{ray_box, ray_plane, ray_sphere};
use sdf_core::primitives::{sd_box, sd_plane_normal, sd_sphere};
use sdf_core::{march, MarchResult, MarchSettings, Outcome, Ray};

const EPS: f32 = 1e-3;
const BAND: f64 = 2.0 * EPS as f64;
/// Inside origins are at least this deep, so `Inside` (first distance <= -epsilon) is certain.
const DEPTH: f64 = 0.01;
const MAX_DISTANCE: f32 = 100.0;
const RAYS: usize = 10_000;

fn settings(step_factor: f32) -> MarchSettings {
    MarchSettings {
        epsilon: EPS,
        relative_epsilon: 0.0,
        max_steps: 20_000,
        max_distance: MAX_DISTANCE,
        step_factor,
        relaxation: 1.0,
    }
}

#[derive(Clone, Copy, Debug)]
enum Shape {
    Sphere { c: Vec3, r: f32 },
    Box { c: Vec3, b: Vec3 },
    Plane { n: Vec3, o: f32 },
}

/// The analytic answer for one ray, in f64.
struct Analytic {
    /// Smallest signed distance along the ray for t in `[0, max_distance]`.
    dmin: f64,
    /// First intersection `t >= 0` (`None`: no intersection) and `|n·d|` there.
    hit: Option<(f64, f64)>,
}

impl Shape {
    fn sdf(&self, p: Vec3) -> f32 {
        match *self {
            Shape::Sphere { c, r } => sd_sphere(p - c, r),
            Shape::Box { c, b } => sd_box(p - c, b),
            Shape::Plane { n, o } => sd_plane_normal(p, n, o),
        }
    }

    fn reference(&self, p: DVec3) -> f64 {
        match *self {
            Shape::Sphere { c, r } => ref_sphere(p - c.as_dvec3(), f64::from(r)),
            Shape::Box { c, b } => ref_box(p - c.as_dvec3(), b.as_dvec3()),
            Shape::Plane { n, o } => p.dot(n.as_dvec3()) + f64::from(o),
        }
    }

    fn size(&self) -> f64 {
        match *self {
            Shape::Sphere { c, r } => f64::from(c.abs().max_element() + r),
            Shape::Box { c, b } => f64::from((c.abs() + b).max_element()),
            Shape::Plane { o, .. } => f64::from(o.abs()),
        }
    }

    /// The library's closed-form intersection.
    fn library(&self, ray: &Ray) -> Option<f32> {
        match *self {
            Shape::Sphere { c, r } => ray_sphere(ray, c, r),
            Shape::Box { c, b } => ray_box(ray, c, b),
            Shape::Plane { n, o } => ray_plane(ray, n, o),
        }
    }

    /// Our own f64 intersection, parametrised exactly like `ray.at(t)` (with the f32 `dir`,
    /// whose length is 1 only up to rounding).
    fn analytic(&self, ray: &Ray) -> Analytic {
        let o = ray.origin.as_dvec3();
        let d = ray.dir.as_dvec3();
        let m = f64::from(MAX_DISTANCE);
        match *self {
            Shape::Sphere { c, r } => {
                let (oc, r) = (o - c.as_dvec3(), f64::from(r));
                let a = d.dot(d);
                let b = oc.dot(d);
                let t_close = (-b / a).clamp(0.0, m);
                let dmin = (oc + d * t_close).length() - r;
                let disc = b * b - a * (oc.dot(oc) - r * r);
                let hit = if disc < 0.0 {
                    None
                } else {
                    let t0 = (-b - disc.sqrt()) / a;
                    (t0 >= 0.0).then(|| {
                        let n = (oc + d * t0) / r;
                        (t0, n.dot(d).abs())
                    })
                };
                Analytic { dmin, hit }
            }
            Shape::Box { c, b } => {
                let oc = o - c.as_dvec3();
                let h = b.as_dvec3();
                let (mut t_near, mut t_far, mut axis) = (f64::NEG_INFINITY, f64::INFINITY, 0);
                for i in 0..3 {
                    let t1 = (-h[i] - oc[i]) / d[i];
                    let t2 = (h[i] - oc[i]) / d[i];
                    if t1.min(t2) > t_near {
                        t_near = t1.min(t2);
                        axis = i;
                    }
                    t_far = t_far.min(t1.max(t2));
                }
                let hit = (t_near <= t_far && t_near >= 0.0).then(|| (t_near, d[axis].abs()));
                // The signed distance to a convex solid is convex along a line: golden-section
                // search finds its minimum over [0, m].
                let f = |t: f64| ref_box(oc + d * t, h);
                let g = 0.5 * (5f64.sqrt() - 1.0);
                let (mut lo, mut hi) = (0.0, m);
                for _ in 0..120 {
                    let x1 = hi - g * (hi - lo);
                    let x2 = lo + g * (hi - lo);
                    if f(x1) < f(x2) {
                        hi = x2;
                    } else {
                        lo = x1;
                    }
                }
                let dmin = f(0.5 * (lo + hi)).min(f(0.0)).min(f(m));
                Analytic { dmin, hit }
            }
            Shape::Plane { n, o: off } => {
                let n = n.as_dvec3();
                let h0 = o.dot(n) + f64::from(off);
                let nd = d.dot(n);
                let t = -h0 / nd;
                let hit = (t >= 0.0).then(|| (t, nd.abs()));
                let dmin = if nd < 0.0 { f64::NEG_INFINITY } else { h0 };
                Analytic { dmin, hit }
            }
        }
    }
}

#[derive(Default, Debug)]
struct Tally {
    hits: usize,
    misses: usize,
    inside: usize,
    band: usize,
    max_steps_seen: u32,
    worst_t_ratio: f64,
}

fn check_ray(shape: &Shape, ray: &Ray, s: &MarchSettings, tally: &mut Tally) {
    let sdf = |p: Vec3| shape.sdf(p);
    let res: MarchResult = march(&sdf, ray, s);
    let ctx = || {
        format!(
            "{shape:?}, ray {ray:?}, step factor {}: {res:?}",
            s.step_factor
        )
    };
    // Always: finite fields, consistent step counts.
    assert!(res.t.is_finite() && res.distance.is_finite(), "{}", ctx());
    assert!(res.steps >= 1 && res.steps <= s.max_steps && res.evals == res.steps);
    tally.max_steps_seen = tally.max_steps_seen.max(res.steps);

    let a = shape.analytic(ray);
    let o = ray.origin.as_dvec3();
    let t_hit = a.hit.map_or(0.0, |h| h.0);
    let scale = o.abs().max_element() + t_hit.min(f64::from(MAX_DISTANCE)) + shape.size();
    let dist = f32_tol(scale);
    let ulp_t = f64::from(f32::EPSILON) * (t_hit + 1.0);

    // Honesty, whatever was expected: a hit is within epsilon of the surface.
    if res.outcome == Outcome::Hit {
        let d = shape.reference(ray.at(res.t).as_dvec3());
        assert!(
            d < f64::from(EPS) + dist && d >= -dist,
            "hit {d} away from the surface: {}",
            ctx()
        );
        assert!(res.distance < EPS, "{}", ctx());
    }

    let d0 = shape.reference(o);
    if d0 < -DEPTH {
        assert_eq!(res.outcome, Outcome::Inside, "{}", ctx());
        assert_eq!((res.t, res.steps), (0.0, 1), "{}", ctx());
        assert!(res.distance <= -EPS, "{}", ctx());
        tally.inside += 1;
        return;
    }
    assert!(
        d0 > 0.05,
        "test set-up: origins are outside by 0.05 or inside"
    );

    // Expected outcome, or None in the ambiguous band.
    let expect_hit = match (shape, a.hit) {
        (Shape::Plane { .. }, None) => Some(false),
        (Shape::Plane { .. }, Some((t, nd))) => {
            let m = f64::from(MAX_DISTANCE);
            let tol_t = (dist + ulp_t) / nd;
            if t <= m - tol_t {
                Some(true)
            } else if t > m + 2.0 * f64::from(EPS) / nd + tol_t {
                Some(false)
            } else {
                None
            }
        }
        _ if a.dmin < -BAND => Some(true),
        _ if a.dmin > BAND => Some(false),
        _ => None,
    };
    match expect_hit {
        None => tally.band += 1,
        Some(false) => {
            assert_eq!(res.outcome, Outcome::Miss, "expected a miss: {}", ctx());
            assert!(res.t > MAX_DISTANCE, "{}", ctx());
            // The library agrees (or finds a hit beyond max_distance for the plane).
            if let Some(t) = shape.library(ray) {
                assert!(
                    matches!(shape, Shape::Plane { .. }) && t > MAX_DISTANCE,
                    "library finds a hit at {t}: {}",
                    ctx()
                );
            }
            tally.misses += 1;
        }
        Some(true) => {
            let (t_a, nd) = a.hit.expect("a ray that dips into the solid intersects it");
            assert_eq!(
                res.outcome,
                Outcome::Hit,
                "expected a hit at {t_a}: {}",
                ctx()
            );
            let t_m = f64::from(res.t);
            let behind = t_a - t_m;
            let upper = (f64::from(EPS) + dist) / nd;
            assert!(
                behind >= -(dist + ulp_t) && behind <= upper + ulp_t,
                "t_analytic - t_march = {behind}, allowed [-{}, {upper}] (|n.d| = {nd}): {}",
                dist + ulp_t,
                ctx()
            );
            tally.worst_t_ratio = tally.worst_t_ratio.max(behind / upper);
            // The library's closed form agrees with ours: up to a few ulps of t, plus its f32
            // pre-rounding (`origin - centre`, `dir . n`) amplified by 1 / |n.d|. The sphere is
            // left out: `ray_sphere` has a larger error, see `library_ray_sphere_is_accurate`.
            let lib = shape.library(ray).expect("library misses an expected hit");
            if !matches!(shape, Shape::Sphere { .. }) {
                assert!(
                    (f64::from(lib) - t_a).abs() <= 4.0 * ulp_t + dist / nd,
                    "library t {lib} vs {t_a}: {}",
                    ctx()
                );
            }
            tally.hits += 1;
        }
    }
}

/// Random rays at a sphere or box: 10% start inside, 15% are built to pass within +-0.01 of
/// the surface (grazing, on both sides of the band), the rest start outside and aim at a
/// random point near the solid (60%) or in a uniform direction.
fn rays_for_solid(rng: &mut Rng, shape: &Shape, n: usize) -> Vec<Ray> {
    let (c, half) = match *shape {
        Shape::Sphere { c, r } => (c, Vec3::splat(r)),
        Shape::Box { c, b } => (c, b),
        Shape::Plane { .. } => unreachable!(),
    };
    let mut rays = Vec::with_capacity(n);
    while rays.len() < n {
        let k = rays.len() % 20;
        let ray = if k < 2 {
            let o = c + rng.in_box(half);
            if shape.reference(o.as_dvec3()) > -DEPTH {
                continue;
            }
            Ray::new(o, rng.unit_vec3())
        } else if k < 5 {
            // A point just off (or just inside) the surface, and a direction perpendicular to
            // the outward normal there: the ray grazes the surface at that point.
            let (q, nrm) = match *shape {
                Shape::Sphere { c, r } => {
                    let w = rng.unit_vec3();
                    (c + w * r, w)
                }
                Shape::Box { c, b } => {
                    let axis = (rng.next_u64() % 3) as usize;
                    let sign = if rng.unit() < 0.5 { -1.0 } else { 1.0 };
                    let mut nrm = Vec3::ZERO;
                    nrm[axis] = sign;
                    let mut q = rng.in_box(b);
                    q[axis] = sign * b[axis];
                    (c + q, nrm)
                }
                Shape::Plane { .. } => unreachable!(),
            };
            let q = q + nrm * rng.range_f32(-0.01, 0.01);
            let t = (rng.unit_vec3() - nrm * rng.unit_vec3().dot(nrm)).normalize_or_zero();
            if t == Vec3::ZERO {
                continue;
            }
            Ray::new(q - t * rng.range_f32(2.0, 8.0), t)
        } else {
            let o = rng.in_box(Vec3::splat(8.0));
            let dir = if k < 17 {
                c + rng.in_box(half * 1.2) - o
            } else {
                rng.unit_vec3()
            };
            Ray::new(o, dir)
        };
        let Some(ray) = ray else { continue };
        let d0 = shape.reference(ray.origin.as_dvec3());
        if !(-DEPTH..=0.05).contains(&d0) {
            rays.push(ray);
        }
    }
    rays
}

fn run_solid(name: &str, seed: u64, mut make: impl FnMut(&mut Rng) -> Shape) {
    for sf in [1.0, 0.95] {
        let s = settings(sf);
        let mut rng = Rng::new(seed);
        let mut tally = Tally::default();
        for _ in 0..RAYS / 100 {
            let shape = make(&mut rng);
            for ray in rays_for_solid(&mut rng, &shape, 100) {
                check_ray(&shape, &ray, &s, &mut tally);
            }
        }
        eprintln!("{name} sf {sf}: {tally:?}");
        // Every class is well represented, and the band is thin.
        assert!(tally.hits >= RAYS / 5, "{name}: {tally:?}");
        assert!(tally.misses >= RAYS / 10, "{name}: {tally:?}");
        assert!(tally.inside >= RAYS / 20, "{name}: {tally:?}");
        assert!(tally.band <= RAYS / 20, "{name}: {tally:?}");
    }
}

#[test]
fn march_matches_ray_sphere() {
    run_solid("sphere", 201, |rng| Shape::Sphere {
        c: rng.in_box(Vec3::splat(3.0)),
        r: rng.range_f32(0.2, 2.0),
    });
}

#[test]
fn march_matches_ray_box() {
    run_solid("box", 202, |rng| Shape::Box {
        c: rng.in_box(Vec3::splat(3.0)),
        b: Vec3::new(
            rng.range_f32(0.2, 2.0),
            rng.range_f32(0.2, 2.0),
            rng.range_f32(0.2, 2.0),
        ),
    });
}

#[test]
fn march_matches_ray_plane() {
    for sf in [1.0, 0.95] {
        let s = settings(sf);
        let mut rng = Rng::new(203);
        let mut tally = Tally::default();
        let mut grazing_far = 0;
        for _ in 0..RAYS / 100 {
            let n = rng.unit_vec3();
            let off = rng.range_f32(-2.0, 2.0);
            let shape = Shape::Plane { n, o: off };
            for k in 0..100 {
                // Origin at signed height h0 (10% below the plane), at a random place on it.
                let h0 = if k % 10 == 0 {
                    -rng.range_f32(0.02, 3.0)
                } else {
                    rng.range_f32(0.1, 5.0)
                };
                let foot = -n * off;
                let lateral = rng.unit_vec3();
                let lateral = (lateral - n * lateral.dot(n)) * rng.range_f32(0.0, 5.0);
                let o = foot + lateral + n * h0;
                let dir = if k % 10 < 4 && h0 > 0.0 {
                    // Grazing: |n.d| log-uniform between h0 / (2 max_distance) and 0.1, so
                    // the analytic hit straddles max_distance.
                    let nd = rng
                        .range(
                            (f64::from(h0) / (2.0 * f64::from(MAX_DISTANCE))).ln(),
                            0.1f64.ln(),
                        )
                        .exp() as f32;
                    let tan = rng.unit_vec3();
                    let tan = (tan - n * tan.dot(n)).normalize_or_zero();
                    if tan == Vec3::ZERO {
                        continue;
                    }
                    tan * (1.0 - nd * nd).sqrt() - n * nd
                } else {
                    rng.unit_vec3()
                };
                let Some(ray) = Ray::new(o, dir) else {
                    continue;
                };
                let d0 = shape.reference(ray.origin.as_dvec3());
                if d0.abs() < 0.05 && d0 > -DEPTH {
                    continue;
                }
                if let Some((t, _)) = shape.analytic(&ray).hit {
                    if t > 50.0 {
                        grazing_far += 1;
                    }
                }
                check_ray(&shape, &ray, &s, &mut tally);
            }
        }
        eprintln!("plane sf {sf}: {tally:?}, {grazing_far} hits beyond t = 50");
        assert!(
            tally.hits >= RAYS / 5 && tally.misses >= RAYS / 10,
            "{tally:?}"
        );
        assert!(
            tally.inside >= RAYS / 20 && tally.band <= RAYS / 20,
            "{tally:?}"
        );
        // The grazing rays really are grazing: many hits are far away.
        assert!(grazing_far >= RAYS / 20, "{grazing_far}");
    }
}

/// `analytic::ray_sphere` solves `t^2 + 2 b t + c = 0`, i.e. it assumes `|dir| = 1` exactly.
/// `Ray::new` normalises in f32, so `|dir|^2 = 1 + O(1e-7)`, and the missing leading
/// coefficient `a = dir . dir` shifts the root by about `(a - 1) |o - c|^2 / (2 r |n.d|)`:
/// far and grazing rays get errors above the march's epsilon, although the reference is
/// meant to be "more accurate than the march". Using `a` in the solve removes it.
/// (`ray_box` is immune: the slab parameters scale with the same `dir`.)
#[test]
fn library_ray_sphere_is_accurate() {
    let exact = |ray: &Ray| {
        let o = ray.origin.as_dvec3();
        let d = ray.dir.as_dvec3();
        let (a, b) = (d.dot(d), o.dot(d));
        let disc = b * b - a * (o.dot(o) - 1.0);
        (disc >= 0.0).then(|| (-b - disc.sqrt()) / a)
    };
    // One ray from `Ray::new`, 60 units out, hitting the unit sphere at |n.d| = 0.24.
    let ray = Ray::new(
        Vec3::new(38.13508, 40.93011, 21.689667),
        Vec3::new(-0.63989216, -0.6859713, -0.34638298),
    )
    .unwrap();
    let t = exact(&ray).unwrap();
    let lib = f64::from(ray_sphere(&ray, Vec3::ZERO, 1.0).unwrap());
    assert!(
        (lib - t).abs() < f64::from(EPS),
        "ray_sphere is off by {} (> epsilon): {lib} vs {t}",
        (lib - t).abs()
    );
    // In general: the f64 solve from these f32 inputs (centre at the origin, so no f32
    // pre-rounding) should be good to the final f32 rounding, a few ulps of t.
    let mut rng = Rng::new(204);
    for _ in 0..10_000 {
        let o = rng.unit_vec3() * rng.range_f32(5.0, 60.0);
        let Some(ray) = Ray::new(o, rng.unit_vec3() * 0.97 - o) else {
            continue;
        };
        let (Some(t), Some(lib)) = (exact(&ray), ray_sphere(&ray, Vec3::ZERO, 1.0)) else {
            continue;
        };
        let ulp = f64::from(f32::EPSILON) * t;
        assert!(
            (f64::from(lib) - t).abs() <= 4.0 * ulp,
            "{ray:?}: ray_sphere {lib}, exact {t}"
        );
    }
}
