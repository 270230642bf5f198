//! Checks of ch06-1 (smooth union) and ch06-2 (subtraction), drawn as 2D fields.

use glam::Vec2;
use sdf_core::operators::{op_smooth_union, op_subtract};
use sdf_core::primitives2d::{sd_box_2d, sd_circle};

use crate::check::{num, Report, Samples};
use crate::picture::{field_colour, Picture};
use crate::Variant;

type Blend = fn(f32, f32, f32) -> f32;
type Cut = fn(f32, f32) -> f32;

fn blend_impl(v: Variant) -> Blend {
    match v {
        Variant::Starter => crate::ch06::smooth_union::smooth_union,
        Variant::Solution => crate::solutions::ch06::smooth_union,
    }
}

fn cut_impl(v: Variant) -> Cut {
    match v {
        Variant::Starter => crate::ch06::subtract::subtract,
        Variant::Solution => crate::solutions::ch06::subtract,
    }
}

fn field(d: impl Fn(Vec2) -> f32) -> Picture {
    let (w, h) = (96, 64);
    Picture::render(w, h, |x, y| {
        let p = Vec2::new(
            (x as f32 + 0.5) / w as f32 * 4.5 - 2.25,
            1.5 - (y as f32 + 0.5) / h as f32 * 3.0,
        );
        field_colour(d(p))
    })
}

fn two_circles(p: Vec2) -> (f32, f32) {
    (
        sd_circle(p - Vec2::new(-0.6, -0.1), 0.7),
        sd_circle(p - Vec2::new(0.65, 0.25), 0.5),
    )
}

/// ch06-1: two circles blended by your smooth union (`k = 0.5`), and by sdf_core's.
#[must_use]
pub fn blend_pictures(v: Variant) -> (Picture, Picture) {
    let f = blend_impl(v);
    (
        field(|p| {
            let (a, b) = two_circles(p);
            f(a, b, 0.5)
        }),
        field(|p| {
            let (a, b) = two_circles(p);
            op_smooth_union(a, b, 0.5)
        }),
    )
}

/// ch06-1: a grid of distance pairs for six `k` (including 0, negative and NaN), then the field.
#[must_use]
pub fn blend_check(v: Variant) -> Report {
    let f = blend_impl(v);
    let mut s = Samples::new(1e-5);
    for i in 0..=20 {
        for j in 0..=20 {
            let (a, b) = (-1.0 + 0.1 * i as f32, -1.0 + 0.1 * j as f32);
            for k in [0.1f32, 0.5, 1.0, 0.0, -1.0, f32::NAN] {
                s.scalar(
                    || {
                        format!(
                            "smooth_union(a={}, b={}, k={})",
                            num(a.into()),
                            num(b.into()),
                            num(k.into())
                        )
                    },
                    f(a, b, k),
                    op_smooth_union(a, b, k).into(),
                );
            }
        }
    }
    let (yours, reference) = blend_pictures(v);
    Report::all(vec![
        s.finish(
            "smooth_union",
            "h = max(k - |a - b|, 0) / k; min(a, b) - h*h*k/4; and min(a, b) when k <= 0 or NaN",
        ),
        yours.compare(&reference, 0.02, "the blended circles"),
    ])
}

/// A box with a circle bitten out of its upper right corner.
fn box_and_circle(p: Vec2) -> (f32, f32) {
    (
        sd_box_2d(p, Vec2::new(1.2, 0.8)),
        sd_circle(p - Vec2::new(0.9, 0.55), 0.6),
    )
}

/// ch06-2: the box minus the circle with your `subtract`, and with sdf_core's `op_subtract`.
#[must_use]
pub fn cut_pictures(v: Variant) -> (Picture, Picture) {
    let f = cut_impl(v);
    (
        field(|p| {
            let (keep, remove) = box_and_circle(p);
            f(keep, remove)
        }),
        field(|p| {
            let (keep, remove) = box_and_circle(p);
            op_subtract(keep, remove)
        }),
    )
}

/// ch06-2: points of the picture inside the box only, the circle only, both and neither, then
/// the field.
#[must_use]
pub fn cut_check(v: Variant) -> Report {
    let f = cut_impl(v);
    let mut s = Samples::new(1e-6);
    for p in [
        Vec2::new(-0.8, -0.4),
        Vec2::new(1.0, 0.6),
        Vec2::new(1.4, 1.0),
        Vec2::new(-2.0, 1.2),
        Vec2::new(0.0, 0.0),
        Vec2::new(1.3, 0.2),
    ] {
        let (keep, remove) = box_and_circle(p);
        let place = match (keep < 0.0, remove < 0.0) {
            (true, false) => "inside the box only: part of the result",
            (true, true) => "inside both: cut away",
            (false, true) => "inside the circle only: not part of the result",
            (false, false) => "outside both",
        };
        s.scalar(
            || {
                format!(
                    "subtract(keep={}, remove={}) [the point ({}, {}) is {place}]",
                    num(keep.into()),
                    num(remove.into()),
                    num(p.x.into()),
                    num(p.y.into())
                )
            },
            f(keep, remove),
            op_subtract(keep, remove).into(),
        );
    }
    let (yours, reference) = cut_pictures(v);
    Report::all(vec![
        s.finish(
            "subtract",
            "max(keep, -remove): keep the points inside `keep` and outside `remove`; the slide's \
             max(-A, B) removes A from B",
        ),
        yours.compare(&reference, 0.02, "the box minus the circle"),
    ])
}
