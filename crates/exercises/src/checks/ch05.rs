//! Checks of ch05-1 (reflect) and ch05-2 (Fresnel-Schlick), with a mirror sphere over a
//! patterned floor traced in closed form.

use glam::Vec3;
use sdf_core::lighting::fresnel_schlick as core_fresnel;

use super::{camera_dir, ray_sphere, sky, unit_vectors};
use crate::check::{num, vec3, Report, Samples};
use crate::picture::Picture;
use crate::Variant;

type Reflect = fn(Vec3, Vec3) -> Vec3;
type Fresnel = fn(f32, f32) -> f32;

fn reflect_impl(v: Variant) -> Reflect {
    match v {
        Variant::Starter => crate::ch05::reflect::reflect,
        Variant::Solution => crate::solutions::ch05::reflect,
    }
}

fn fresnel_impl(v: Variant) -> Fresnel {
    match v {
        Variant::Starter => crate::ch05::fresnel::fresnel_schlick,
        Variant::Solution => crate::solutions::ch05::fresnel_schlick,
    }
}

/// glam's own `reflect`, in f64.
fn reflect_reference(d: Vec3, n: Vec3) -> Vec3 {
    d.as_dvec3().reflect(n.as_dvec3()).as_vec3()
}

const CENTRE: Vec3 = Vec3::new(0.0, 1.0, 0.0);
const EYE: Vec3 = Vec3::new(0.0, 1.6, -4.0);

/// What a ray from `o` along `d` sees without the sphere: the floor's smooth pattern fading
/// into the sky with distance (continuous everywhere, so rounding cannot flip a pixel), or the
/// sky.
fn world(o: Vec3, d: Vec3) -> Vec3 {
    if d.y < 0.0 {
        let t = -o.y / d.y;
        let p = o + t * d;
        let pattern = 0.5 + 0.4 * (2.5 * p.x).sin() * (2.5 * p.z).sin();
        let floor = Vec3::new(pattern, 0.8 * pattern, 0.35);
        floor.lerp(sky(d), 1.0 - (-0.004 * t * t).exp())
    } else {
        sky(d)
    }
}

/// The sphere seen through `shade(p, d, n)` (`p` the hit point, `d` the camera ray, `n` the
/// normal there); around it the world.
fn mirror_picture(shade: impl Fn(Vec3, Vec3, Vec3) -> Vec3) -> Picture {
    let (w, h) = (80, 60);
    Picture::render(w, h, |x, y| {
        let d = camera_dir(EYE, Vec3::new(0.0, 0.8, 0.0), x, y, w, h);
        match ray_sphere(EYE, d, CENTRE, 1.0) {
            Some(t) => {
                let p = EYE + t * d;
                shade(p, d, (p - CENTRE).normalize())
            }
            None => world(EYE, d),
        }
    })
}

fn mirror_with(reflect: impl Fn(Vec3, Vec3) -> Vec3) -> Picture {
    mirror_picture(|p, d, n| world(p + n * 1e-3, reflect(d, n)) * 0.9)
}

/// ch05-1: the mirror sphere with your `reflect`, and with glam's (f64).
#[must_use]
pub fn reflect_pictures(v: Variant) -> (Picture, Picture) {
    let f = reflect_impl(v);
    (mirror_with(f), mirror_with(reflect_reference))
}

/// ch05-1: 400 direction/normal pairs, then the mirror sphere.
#[must_use]
pub fn reflect_check(v: Variant) -> Report {
    let f = reflect_impl(v);
    let mut s = Samples::new(1e-5);
    for d in unit_vectors(20) {
        for n in unit_vectors(20) {
            let (d, n) = (d.as_vec3(), n.as_vec3());
            s.vector(
                || {
                    format!(
                        "reflect(d={}, n={})",
                        vec3(d.as_dvec3()),
                        vec3(n.as_dvec3())
                    )
                },
                f(d, n),
                d.as_dvec3().reflect(n.as_dvec3()),
            );
        }
    }
    let (yours, reference) = reflect_pictures(v);
    Report::all(vec![
        s.finish(
            "reflect",
            "d - 2 (d·n) n: flip the part of d along n, keep the part along the surface",
        ),
        yours.compare(&reference, 0.02, "the mirror sphere"),
    ])
}

const BASE: Vec3 = Vec3::new(0.05, 0.1, 0.25);

fn fresnel_with(fresnel: impl Fn(f32, f32) -> f32) -> Picture {
    mirror_picture(|p, d, n| {
        let f = fresnel((-d).dot(n), 0.04);
        BASE.lerp(world(p + n * 1e-3, reflect_reference(d, n)), f)
    })
}

/// ch05-2: the sphere as glass-like dielectric (`F0 = 0.04`) with your Fresnel term, and with
/// sdf_core's.
#[must_use]
pub fn fresnel_pictures(v: Variant) -> (Picture, Picture) {
    let f = fresnel_impl(v);
    (
        fresnel_with(f),
        fresnel_with(|c, f0| core_fresnel(c, Vec3::splat(f0)).x),
    )
}

/// ch05-2: 55 cosines (some outside `[0, 1]`) for five `F0`, then the sphere.
#[must_use]
pub fn fresnel_check(v: Variant) -> Report {
    let f = fresnel_impl(v);
    let mut s = Samples::new(1e-5);
    for i in 0..=10 {
        let c = -0.25 + 0.15 * i as f32;
        for f0 in [0.0f32, 0.02, 0.04, 0.5, 0.95] {
            let expected = f64::from(core_fresnel(c, Vec3::splat(f0)).x);
            s.scalar(
                || {
                    format!(
                        "fresnel_schlick(cos_theta={}, f0={})",
                        num(c.into()),
                        num(f0.into())
                    )
                },
                f(c, f0),
                expected,
            );
        }
    }
    let (yours, reference) = fresnel_pictures(v);
    Report::all(vec![
        s.finish(
            "fresnel_schlick",
            "F0 + (1 - F0) * (1 - cos_theta)^5 with cos_theta clamped to [0, 1]",
        ),
        yours.compare(&reference, 0.01, "the dielectric sphere"),
    ])
}
