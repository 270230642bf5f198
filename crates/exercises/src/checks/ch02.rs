//! Checks of ch02-1 (the torus) and ch02-2 (the central-difference normal).

use glam::{DVec2, DVec3, Vec3};
use sdf_core::normals::{normal, NormalMethod};
use sdf_core::primitives::{sd_box, sd_sphere};
use sdf_core::{march, MarchSettings, Ray};

use super::{camera_dir, sky};
use crate::check::{num, vec3, Report, Samples};
use crate::picture::Picture;
use crate::Variant;

type Torus = fn(Vec3, f32, f32) -> f32;
type Normal = fn(fn(Vec3) -> f32, Vec3, f32) -> Vec3;

fn torus_impl(v: Variant) -> Torus {
    match v {
        Variant::Starter => crate::ch02::torus::sd_torus,
        Variant::Solution => crate::solutions::ch02::sd_torus,
    }
}

/// The torus the exact way round: the distance to the nearest point of the tube's centre
/// circle, minus the tube radius (f64).
fn torus_reference(p: DVec3, major: f64, minor: f64) -> f64 {
    let radial = DVec2::new(p.x, p.z);
    let c = if radial.length() > 0.0 {
        radial.normalize() * major
    } else {
        DVec2::new(major, 0.0)
    };
    (p - DVec3::new(c.x, 0.0, c.y)).length() - minor
}

const LIGHT: Vec3 = Vec3::new(-0.4, 0.8, -0.45);

/// A lit render of `sdf` from above and in front, marched with sdf_core's loop.
fn render(sdf: impl Fn(Vec3) -> f32 + Sync) -> Picture {
    let (w, h) = (80, 60);
    let eye = Vec3::new(0.0, 1.8, -2.6);
    let settings = MarchSettings::default();
    let l = LIGHT.normalize();
    Picture::render(w, h, |x, y| {
        let d = camera_dir(eye, Vec3::ZERO, x, y, w, h);
        let ray = Ray::new(eye, d).expect("unit direction");
        let r = march(&sdf, &ray, &settings);
        if !r.is_hit() {
            return sky(d);
        }
        let p = ray.at(r.t);
        let n = normal(&sdf, p, NormalMethod::Central, 1e-3, -d);
        Vec3::new(0.9, 0.55, 0.25) * (0.15 + 0.85 * n.dot(l).max(0.0))
    })
}

/// ch02-1: your torus rendered, and sdf_core's.
#[must_use]
pub fn torus_pictures(v: Variant) -> (Picture, Picture) {
    let f = torus_impl(v);
    (
        render(move |p| f(p, 1.0, 0.35)),
        render(|p| sdf_core::primitives::sd_torus(p, 1.0, 0.35)),
    )
}

/// ch02-1: 729 points for two tori, then the render.
#[must_use]
pub fn torus_check(v: Variant) -> Report {
    let f = torus_impl(v);
    let mut s = Samples::new(1e-4);
    for i in 0..9 {
        for j in 0..9 {
            for k in 0..9 {
                let p = Vec3::new(
                    -2.0 + 0.5 * i as f32,
                    -1.0 + 0.25 * j as f32,
                    -2.0 + 0.5 * k as f32,
                ) + Vec3::new(0.1, 0.05, 0.0);
                for (major, minor) in [(1.0f32, 0.25f32), (1.5, 0.5)] {
                    let expected = torus_reference(p.as_dvec3(), major.into(), minor.into());
                    s.scalar(
                        || {
                            format!(
                                "sd_torus({}, R={}, r={})",
                                vec3(p.as_dvec3()),
                                num(major.into()),
                                num(minor.into())
                            )
                        },
                        f(p, major, minor),
                        expected,
                    );
                }
            }
        }
    }
    let (yours, reference) = torus_pictures(v);
    Report::all(vec![
        s.finish("sd_torus", "length(vec2(length(p.xz) - R, p.y)) - r"),
        yours.compare(&reference, 0.02, "the torus render"),
    ])
}

fn normal_impl(v: Variant) -> Normal {
    match v {
        Variant::Starter => crate::ch02::normal::normal_central::<fn(Vec3) -> f32>,
        Variant::Solution => crate::solutions::ch02::normal_central::<fn(Vec3) -> f32>,
    }
}

fn unit_sphere(p: Vec3) -> f32 {
    p.length() - 1.0
}

const BOX_HALF: Vec3 = Vec3::new(1.0, 0.5, 0.75);

fn a_box(p: Vec3) -> f32 {
    sd_box(p, BOX_HALF)
}

fn a_torus(p: Vec3) -> f32 {
    sdf_core::primitives::sd_torus(p, 1.0, 0.3)
}

/// Not a distance, but its gradient `(2x, 4y, z)` is known, and a central difference of a
/// quadratic is exact for any step.
fn quadratic(p: Vec3) -> f32 {
    p.x * p.x + 2.0 * p.y * p.y + 0.5 * p.z * p.z - 1.0
}

/// The scene of the normals picture: a sphere, a box and a torus.
fn normals_scene(p: Vec3) -> f32 {
    let s = sd_sphere(p - Vec3::new(-1.1, 0.0, 0.0), 0.6);
    let b = sd_box(p - Vec3::new(1.1, 0.0, 0.0), Vec3::new(0.45, 0.45, 0.45));
    let t = sdf_core::primitives::sd_torus(p - Vec3::new(0.0, -0.2, 0.8), 0.6, 0.2);
    s.min(b).min(t)
}

fn normals_picture(n: impl Fn(Vec3) -> Vec3) -> Picture {
    let (w, h) = (80, 48);
    let eye = Vec3::new(0.0, 1.5, -3.2);
    let settings = MarchSettings::default();
    Picture::render(w, h, |x, y| {
        let d = camera_dir(eye, Vec3::new(0.0, 0.0, 0.2), x, y, w, h);
        let ray = Ray::new(eye, d).expect("unit direction");
        let r = march(&normals_scene, &ray, &settings);
        if r.is_hit() {
            n(ray.at(r.t)) * 0.5 + Vec3::splat(0.5)
        } else {
            Vec3::ZERO
        }
    })
}

/// ch02-2: your normals as colours, and sdf_core's central-difference normals.
#[must_use]
pub fn normal_pictures(v: Variant) -> (Picture, Picture) {
    let f = normal_impl(v);
    (
        normals_picture(|p| f(normals_scene, p, 1e-3)),
        normals_picture(|p| normal(&normals_scene, p, NormalMethod::Central, 1e-3, Vec3::Y)),
    )
}

/// ch02-2: exact normals of a sphere, a box (face centres) and a torus, a quadratic with a
/// large step, then the picture.
#[must_use]
pub fn normal_check(v: Variant) -> Report {
    let f = normal_impl(v);
    let mut s = Samples::new(2e-3);
    for u in super::unit_vectors(40) {
        let p = (u * 1.2).as_vec3();
        s.vector(
            || {
                format!(
                    "normal_central(sphere r=1, p={}, h=0.001)",
                    vec3(p.as_dvec3())
                )
            },
            f(unit_sphere, p, 1e-3),
            u,
        );
        // The torus: from the nearest point of the tube's centre circle to p.
        let q = (u * DVec3::new(1.0, 0.2, 1.0)).as_vec3();
        let c = DVec2::new(f64::from(q.x), f64::from(q.z));
        if c.length() > 0.1 {
            let c = c.normalize();
            let exact = (q.as_dvec3() - DVec3::new(c.x, 0.0, c.y)).normalize();
            s.vector(
                || {
                    format!(
                        "normal_central(torus R=1 r=0.3, p={}, h=0.001)",
                        vec3(q.as_dvec3())
                    )
                },
                f(a_torus, q, 1e-3),
                exact,
            );
        }
    }
    for axis in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::X, -Vec3::Y, -Vec3::Z] {
        let p = axis * (BOX_HALF + Vec3::splat(0.1)) + (Vec3::ONE - axis.abs()) * 0.1 * BOX_HALF;
        s.vector(
            || {
                format!(
                    "normal_central(box b=(1, 0.5, 0.75), p={}, h=0.001)",
                    vec3(p.as_dvec3())
                )
            },
            f(a_box, p, 1e-3),
            axis.as_dvec3(),
        );
    }
    for u in super::unit_vectors(12) {
        let p = (u * 0.8).as_vec3();
        let exact = DVec3::new(2.0 * p.x as f64, 4.0 * p.y as f64, p.z as f64).normalize();
        s.vector(
            || {
                format!(
                    "normal_central(x² + 2y² + z²/2 - 1, p={}, h=0.25)",
                    vec3(p.as_dvec3())
                )
            },
            f(quadratic, p, 0.25),
            exact,
        );
    }
    let (yours, reference) = normal_pictures(v);
    Report::all(vec![
        s.finish(
            "normal_central",
            "g.x = (sdf(p + (h,0,0)) - sdf(p - (h,0,0))) / (2h), the same for y and z, then \
             g / length(g); a forward difference is off by about h on the quadratic",
        ),
        yours.compare(&reference, 0.02, "the normals picture"),
    ])
}
