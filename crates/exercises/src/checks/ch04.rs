//! Checks of ch04-1 (hard shadow) and ch04-2 (soft shadow), on a floor with two spheres lit
//! by a point light, seen from above.

use glam::Vec3;
use sdf_core::primitives::sd_sphere;
use sdf_core::shadows::{soft_shadow_with, Penumbra, SoftShadowSettings};

use crate::check::{num, vec3, Report, Samples};
use crate::common::{SOFT_SHADOW_MIN_STEP, SOFT_SHADOW_STEPS, SOFT_SHADOW_T_MIN};
use crate::picture::Picture;
use crate::Variant;

type Hard = fn(fn(Vec3) -> f32, Vec3, Vec3, f32) -> f32;
type Soft = fn(fn(Vec3) -> f32, Vec3, Vec3, f32, f32) -> f32;

const SPHERES: [(Vec3, f32); 2] = [
    (Vec3::new(0.0, 0.65, 0.0), 0.5),
    (Vec3::new(-0.9, 0.3, 0.7), 0.3),
];
const LIGHT: Vec3 = Vec3::new(2.0, 3.0, 1.2);
/// The floor points start this far above the floor (the shadow ray's offset).
const LIFT: f32 = 0.002;
const SIZE: u32 = 64;

fn scene(p: Vec3) -> f32 {
    let mut d = p.y;
    for (c, r) in SPHERES {
        d = d.min(sd_sphere(p - c, r));
    }
    d
}

/// The floor point under pixel `(x, y)`: x from -2.5 to 2.5 left to right, z from 2.5 to -2.5
/// top to bottom.
fn floor_point(x: u32, y: u32) -> Vec3 {
    let f = |i: u32| (i as f32 + 0.5) / SIZE as f32 * 5.0 - 2.5;
    Vec3::new(f(x), LIFT, -f(y))
}

fn to_light(o: Vec3) -> (Vec3, f32) {
    let d = LIGHT - o;
    (d.normalize(), d.length())
}

/// How far the segment from `o` to the light clears the spheres (negative: it passes through
/// one), exactly, in f64; with the sphere it comes nearest to.
fn clearance(o: Vec3) -> (f64, usize) {
    let (o, l) = (o.as_dvec3(), LIGHT.as_dvec3());
    let mut best = (f64::INFINITY, 0);
    for (i, (c, r)) in SPHERES.iter().enumerate() {
        let c = c.as_dvec3();
        let ab = l - o;
        let h = ((c - o).dot(ab) / ab.length_squared()).clamp(0.0, 1.0);
        let gap = (o + ab * h - c).length() - f64::from(*r);
        if gap < best.0 {
            best = (gap, i);
        }
    }
    best
}

fn hard_impl(v: Variant) -> Hard {
    match v {
        Variant::Starter => crate::ch04::hard_shadow::hard_shadow::<fn(Vec3) -> f32>,
        Variant::Solution => crate::solutions::ch04::hard_shadow::<fn(Vec3) -> f32>,
    }
}

fn soft_impl(v: Variant) -> Soft {
    match v {
        Variant::Starter => crate::ch04::soft_shadow::soft_shadow::<fn(Vec3) -> f32>,
        Variant::Solution => crate::solutions::ch04::soft_shadow::<fn(Vec3) -> f32>,
    }
}

fn floor(visibility: impl Fn(Vec3) -> f32) -> Picture {
    Picture::render(SIZE, SIZE, |x, y| {
        let o = floor_point(x, y);
        let checker = if ((o.x * 2.0).floor() + (o.z * 2.0).floor()) as i32 % 2 == 0 {
            0.9
        } else {
            0.75
        };
        Vec3::splat(checker * (0.25 + 0.75 * visibility(o)))
    })
}

/// ch04-1: the floor with your hard shadow, and with the exact one.
#[must_use]
pub fn hard_pictures(v: Variant) -> (Picture, Picture) {
    let f = hard_impl(v);
    (
        floor(|o| {
            let (d, dist) = to_light(o);
            f(scene, o, d, dist)
        }),
        floor(|o| if clearance(o).0 < 0.0 { 0.0 } else { 1.0 }),
    )
}

/// ch04-1: every floor pixel whose segment to the light clears both spheres by more than 0.01,
/// or passes more than 0.01 inside one, against the exact answer.
#[must_use]
pub fn hard_check(v: Variant) -> Report {
    let f = hard_impl(v);
    let mut s = Samples::new(0.0);
    for y in 0..SIZE {
        for x in 0..SIZE {
            let o = floor_point(x, y);
            let (gap, sphere) = clearance(o);
            if gap.abs() < 0.01 {
                continue; // the edge of the shadow: epsilon decides
            }
            let (d, dist) = to_light(o);
            let got = f(scene, o, d, dist);
            let expected = if gap < 0.0 { 0.0 } else { 1.0 };
            s.truth(got == expected, || {
                let why = if gap < 0.0 {
                    format!("shadowed: the segment to the light passes {} inside sphere {}", num(-gap), sphere + 1)
                } else {
                    format!("lit: the segment to the light clears sphere {} by {}", sphere + 1, num(gap))
                };
                format!(
                    "hard_shadow(origin {}, to_light {}, light_distance {}) at pixel ({x}, {y}) = {}, expected {} ({why})",
                    vec3(o.as_dvec3()),
                    vec3(d.as_dvec3()),
                    num(dist.into()),
                    num(got.into()),
                    num(expected.into())
                )
            });
        }
    }
    Report::all(vec![s.finish(
        "hard_shadow",
        "t = 0; repeat: d = sdf(origin + t*to_light); d < SHADOW_EPSILON -> 0 (shadowed); \
         t += d; t >= light_distance -> 1 (lit); out of steps -> 1",
    )])
}

/// sdf_core's classic soft shadow with the step rules of the exercise (no smoothstep).
fn soft_reference(o: Vec3, k: f32) -> f32 {
    let (d, dist) = to_light(o);
    let rules = SoftShadowSettings {
        t_min: SOFT_SHADOW_T_MIN,
        min_step: SOFT_SHADOW_MIN_STEP,
        max_step: f32::INFINITY,
        smooth: false,
    };
    soft_shadow_with(
        &scene,
        o,
        d,
        dist,
        k,
        SOFT_SHADOW_STEPS,
        Penumbra::Classic,
        &rules,
    )
    .visibility
}

fn soft_pictures_k(v: Variant, k: f32) -> (Picture, Picture) {
    let f = soft_impl(v);
    (
        floor(|o| {
            let (d, dist) = to_light(o);
            f(scene, o, d, dist, k)
        }),
        floor(|o| soft_reference(o, k)),
    )
}

/// ch04-2: the floor with your soft shadow (`k = 8`), and with sdf_core's.
#[must_use]
pub fn soft_pictures(v: Variant) -> (Picture, Picture) {
    soft_pictures_k(v, 8.0)
}

/// ch04-2: every floor point for `k = 8` and `k = 32` against sdf_core's classic soft shadow.
#[must_use]
pub fn soft_check(v: Variant) -> Report {
    let f = soft_impl(v);
    let mut parts = Vec::new();
    for k in [8.0f32, 32.0] {
        let mut s = Samples::new(0.01);
        for y in 0..SIZE {
            for x in 0..SIZE {
                let o = floor_point(x, y);
                let (d, dist) = to_light(o);
                s.scalar(
                    || format!("soft_shadow(origin {}, to_light {}, light_distance {}, k={}) at pixel ({x}, {y})", vec3(o.as_dvec3()), vec3(d.as_dvec3()), num(dist.into()), num(k.into())),
                    f(scene, o, d, dist, k),
                    f64::from(soft_reference(o, k)),
                );
            }
        }
        parts.push(s.finish(
            &format!("soft_shadow k={k}"),
            "res = 1; t = 0.01; while t < light_distance (64 samples): h = sdf(o + t*dir); \
             h < 0 -> 0; res = min(res, k*h/t); res < 0.001 -> 0; t += max(h, 0.005); \
             then clamp(res, 0, 1)",
        ));
    }
    Report::all(parts)
}
