//! Checks of ch01-1 (circle and rectangle) and ch01-2 (the 2D march).

use glam::{DVec2, Vec2, Vec3};
use sdf_core::primitives2d;

use crate::check::{num, vec2, Report, Samples};
use crate::common::{March2d, March2dSettings, Stop};
use crate::picture::{field_colour, Picture};
use crate::Variant;

type Circle = fn(Vec2, f32) -> f32;
type Box2 = fn(Vec2, Vec2) -> f32;
type March = fn(fn(Vec2) -> f32, Vec2, Vec2, &March2dSettings) -> March2d;

fn shapes(v: Variant) -> (Circle, Box2) {
    match v {
        Variant::Starter => (
            crate::ch01::shapes::sd_circle,
            crate::ch01::shapes::sd_box_2d,
        ),
        Variant::Solution => (
            crate::solutions::ch01::sd_circle,
            crate::solutions::ch01::sd_box_2d,
        ),
    }
}

/// Distance from `p` to the segment `a`–`b`, in f64.
fn segment(p: DVec2, a: DVec2, b: DVec2) -> f64 {
    let ab = b - a;
    let h = ((p - a).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
    (p - a - ab * h).length()
}

/// The rectangle's exact signed distance the long way: the nearest of its four edges,
/// negative inside.
fn box_reference(p: DVec2, b: DVec2) -> f64 {
    let c = [
        DVec2::new(-b.x, -b.y),
        DVec2::new(b.x, -b.y),
        DVec2::new(b.x, b.y),
        DVec2::new(-b.x, b.y),
    ];
    let d = (0..4)
        .map(|i| segment(p, c[i], c[(i + 1) % 4]))
        .fold(f64::INFINITY, f64::min);
    if p.x.abs() < b.x && p.y.abs() < b.y {
        -d
    } else {
        d
    }
}

fn grid() -> impl Iterator<Item = Vec2> {
    (0..=16).flat_map(|i| {
        (0..=16).map(move |j| Vec2::new(-2.0 + 0.25 * i as f32, -2.0 + 0.25 * j as f32))
    })
}

/// The two shapes side by side: a circle at (-1.2, 0) and a rectangle at (1.2, 0).
fn field(circle: Circle, rect: Box2) -> Picture {
    let (w, h) = (96, 64);
    Picture::render(w, h, |x, y| {
        let p = Vec2::new(
            (x as f32 + 0.5) / w as f32 * 6.0 - 3.0,
            2.0 - (y as f32 + 0.5) / h as f32 * 4.0,
        );
        let d = circle(p - Vec2::new(-1.2, 0.0), 0.8)
            .min(rect(p - Vec2::new(1.2, 0.0), Vec2::new(0.8, 0.6)));
        field_colour(d)
    })
}

/// ch01-1: your field and the reference field (sdf_core's shapes).
#[must_use]
pub fn shapes_pictures(v: Variant) -> (Picture, Picture) {
    let (circle, rect) = shapes(v);
    (
        field(circle, rect),
        field(primitives2d::sd_circle, primitives2d::sd_box_2d),
    )
}

/// ch01-1: both shapes at 289 points each for two sizes, then the picture.
#[must_use]
pub fn shapes_check(v: Variant) -> Report {
    let (circle, rect) = shapes(v);
    let mut c = Samples::new(1e-4);
    let mut b = Samples::new(1e-4);
    for p in grid() {
        for r in [0.5f32, 1.3] {
            let expected = p.as_dvec2().length() - f64::from(r);
            c.scalar(
                || format!("sd_circle({}, r={})", vec2(p.x, p.y), num(r.into())),
                circle(p, r),
                expected,
            );
        }
        for half in [Vec2::new(1.0, 0.5), Vec2::new(0.3, 1.2)] {
            let expected = box_reference(p.as_dvec2(), half.as_dvec2());
            b.scalar(
                || format!("sd_box_2d({}, b={})", vec2(p.x, p.y), vec2(half.x, half.y)),
                rect(p, half),
                expected,
            );
        }
    }
    let (yours, reference) = shapes_pictures(v);
    Report::all(vec![
        c.finish("sd_circle", "length(p) - r"),
        b.finish(
            "sd_box_2d",
            "q = abs(p) - b; length(max(q, 0)) + min(max(q.x, q.y), 0): outside a corner the \
             nearest point is the corner",
        ),
        yours.compare(&reference, 0.02, "the field picture"),
    ])
}

fn march_impl(v: Variant) -> March {
    match v {
        Variant::Starter => crate::ch01::march::march_2d::<fn(Vec2) -> f32>,
        Variant::Solution => crate::solutions::ch01::march_2d::<fn(Vec2) -> f32>,
    }
}

const CIRCLES: [(Vec2, f32); 2] = [(Vec2::new(-1.5, 1.0), 0.7), (Vec2::new(1.5, 1.5), 0.5)];
const BOX_CENTRE: Vec2 = Vec2::new(0.5, -1.0);
const BOX_HALF: Vec2 = Vec2::new(1.0, 0.4);

/// The march's scene: two circles and a box (sdf_core's shapes).
fn scene(p: Vec2) -> f32 {
    let mut d = primitives2d::sd_box_2d(p - BOX_CENTRE, BOX_HALF);
    for (c, r) in CIRCLES {
        d = d.min(primitives2d::sd_circle(p - c, r));
    }
    d
}

/// The exact first intersection of the ray with the scene, in f64, and what it hits.
fn exact_hit(o: DVec2, d: DVec2) -> Option<(f64, &'static str)> {
    let mut best: Option<(f64, &'static str)> = None;
    let mut keep = |t: f64, what: &'static str| {
        if t >= 0.0 && best.map_or(true, |(b, _)| t < b) {
            best = Some((t, what));
        }
    };
    for (i, (c, r)) in CIRCLES.iter().enumerate() {
        let oc = o - c.as_dvec2();
        let b = oc.dot(d);
        let disc = b * b - (oc.length_squared() - f64::from(*r).powi(2));
        if disc >= 0.0 {
            keep(
                -b - disc.sqrt(),
                if i == 0 {
                    "the left circle"
                } else {
                    "the right circle"
                },
            );
        }
    }
    // Slabs of the box.
    let (lo, hi) = (
        (BOX_CENTRE - BOX_HALF).as_dvec2(),
        (BOX_CENTRE + BOX_HALF).as_dvec2(),
    );
    let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
    for (oa, da, l, h) in [(o.x, d.x, lo.x, hi.x), (o.y, d.y, lo.y, hi.y)] {
        if da.abs() < 1e-12 {
            if oa < l || oa > h {
                t0 = f64::INFINITY;
            }
        } else {
            let (a, b) = ((l - oa) / da, (h - oa) / da);
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    if t0 <= t1 {
        keep(t0, "the box");
    }
    best
}

/// The lamp of the march picture: every pixel is marched toward from here.
const LAMP: Vec2 = Vec2::new(-2.6, -1.9);

/// The scene as seen from [`LAMP`]: a pixel is lit when the march toward it reaches it before
/// it hits something (`visible(dir, distance)`), dark otherwise; the lamp is a white dot.
fn lamp_picture(visible: impl Fn(Vec2, f32) -> bool) -> Picture {
    let (w, h) = (96, 64);
    Picture::render(w, h, |x, y| {
        let p = Vec2::new(
            (x as f32 + 0.5) / w as f32 * 6.0 - 3.0,
            2.0 - (y as f32 + 0.5) / h as f32 * 4.0,
        );
        let to = p - LAMP;
        if to.length() < 0.08 {
            return Vec3::ONE;
        }
        let c = field_colour(scene(p));
        if visible(to.normalize(), to.length()) {
            c
        } else {
            c * 0.3
        }
    })
}

/// ch01-2: the scene lit from a lamp with your march, and with the exact intersections. For
/// looking only (`--png`): pixels at the very edge of a shadow may differ by epsilon.
#[must_use]
pub fn march_pictures(v: Variant) -> (Picture, Picture) {
    let march = march_impl(v);
    let settings = March2dSettings {
        epsilon: 1e-3,
        max_steps: 200,
        max_distance: 10.0,
    };
    (
        lamp_picture(|dir, dist| {
            let r = march(scene, LAMP, dir, &settings);
            !(r.stop == Stop::Hit && r.t < dist)
        }),
        lamp_picture(|dir, dist| {
            exact_hit(LAMP.as_dvec2(), dir.as_dvec2()).map_or(true, |(t, _)| t >= f64::from(dist))
        }),
    )
}

/// ch01-2: 36 rays from around the scene (aimed at the shapes or away from them) against the
/// exact intersections, and a ray creeping along the box's top that must run out of steps.
#[must_use]
pub fn march_check(v: Variant) -> Report {
    let march = march_impl(v);
    let settings = March2dSettings {
        epsilon: 1e-3,
        max_steps: 200,
        max_distance: 10.0,
    };
    let mut s = Samples::new(0.0);
    let targets = [CIRCLES[0].0, CIRCLES[1].0, BOX_CENTRE];
    for i in 0..12 {
        let a = i as f32 / 12.0 * std::f32::consts::TAU;
        let o = Vec2::new(a.cos(), a.sin()) * 5.0;
        for (j, target) in targets.iter().enumerate() {
            // Aim at a shape, or 0.2 rad off it; every third ray aims away from the scene.
            let mut dir = (*target - o).normalize();
            if (i + j) % 3 == 0 {
                dir = -o.normalize();
                dir = Vec2::new(-dir.y, dir.x);
            } else if (i + j) % 3 == 1 {
                dir = sdf_core::primitives2d::rotate_2d(dir, 0.2);
            }
            let got = march(scene, o, dir, &settings);
            let call = format!(
                "march_2d(origin {}, dir {})",
                vec2(o.x, o.y),
                vec2(dir.x, dir.y)
            );
            let exact = exact_hit(o.as_dvec2(), dir.as_dvec2());
            match exact {
                Some((t, what)) if t < 10.0 => {
                    // On the surface (within 2 epsilon) and not past the first hit; a ray
                    // that grazes a circle may stop a little before the exact t.
                    let gap = t - f64::from(got.t);
                    let on_surface = scene(o + got.t * dir).abs() < 2.0 * settings.epsilon;
                    let ok = got.stop == Stop::Hit && on_surface && (-1e-3..0.05).contains(&gap);
                    s.truth(ok, || {
                        format!(
                            "{call} stopped with {:?} at t = {} after {} steps, expected Hit at \
                             t = {} ({what}), on the surface within 2 epsilon",
                            got.stop,
                            num(got.t.into()),
                            got.steps,
                            num(t)
                        )
                    });
                }
                _ => {
                    let ok = got.stop == Stop::Miss && got.t > settings.max_distance;
                    s.truth(ok, || {
                        format!(
                            "{call} stopped with {:?} at t = {} after {} steps, expected Miss \
                             with t past max_distance 10 (nothing lies along this ray)",
                            got.stop,
                            num(got.t.into()),
                            got.steps
                        )
                    });
                }
            }
            let steps_ok = got.steps >= 1 && got.steps <= settings.max_steps;
            s.truth(steps_ok, || {
                format!(
                    "{call} reported {} steps: count every SDF evaluation (at least 1, at most \
                     max_steps {})",
                    got.steps, settings.max_steps
                )
            });
        }
    }
    // Along the box's top, 0.01 above it: every step is about 0.01 long.
    let creep = March2dSettings {
        max_steps: 4,
        ..settings
    };
    let o = Vec2::new(-3.0, BOX_CENTRE.y + BOX_HALF.y + 0.01);
    let got = march(scene, o, Vec2::X, &creep);
    s.truth(got.stop == Stop::StepLimit && got.steps == 4, || {
        format!(
            "march_2d(origin {}, dir (1, 0), max_steps 4) along the top of the box stopped with \
             {:?} after {} steps, expected StepLimit after 4 (the ray creeps 0.01 above the box \
             and can neither hit nor leave)",
            vec2(o.x, o.y),
            got.stop,
            got.steps
        )
    });
    Report::all(vec![s.finish(
        "march_2d",
        "t = 0; repeat max_steps times: d = sdf(origin + t*dir); d < epsilon -> Hit; t += d; \
         t > max_distance -> Miss; then StepLimit",
    )])
}
