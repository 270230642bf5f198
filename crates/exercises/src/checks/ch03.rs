//! Checks of ch03-1 (Lambert) and ch03-2 (Blinn-Phong).

use glam::{DVec3, Vec3};

use super::{camera_dir, ray_sphere, unit_vectors};
use crate::check::{num, vec3, Report, Samples};
use crate::picture::Picture;
use crate::Variant;

type Diffuse = fn(Vec3, Vec3, Vec3, Vec3) -> Vec3;
type Specular = fn(Vec3, Vec3, Vec3, f32) -> f32;

fn diffuse_impl(v: Variant) -> Diffuse {
    match v {
        Variant::Starter => crate::ch03::lambert::diffuse,
        Variant::Solution => crate::solutions::ch03::diffuse,
    }
}

fn specular_impl(v: Variant) -> Specular {
    match v {
        Variant::Starter => crate::ch03::blinn_phong::blinn_phong,
        Variant::Solution => crate::solutions::ch03::blinn_phong,
    }
}

/// Lambert in f64.
fn diffuse_reference(n: DVec3, l: DVec3, surface: DVec3, light: DVec3) -> DVec3 {
    n.dot(l).clamp(0.0, 1.0) * surface * light
}

/// Blinn-Phong in f64; 0 away from the light and where `l + v` vanishes.
fn specular_reference(n: DVec3, v: DVec3, l: DVec3, shininess: f64) -> f64 {
    let s = l + v;
    if n.dot(l) <= 0.0 || s.length() < 1e-6 {
        return 0.0;
    }
    n.dot(s / s.length()).max(0.0).powf(shininess)
}

const EYE: Vec3 = Vec3::new(0.0, 0.0, -3.2);
const LIGHT_DIR: Vec3 = Vec3::new(-0.5, 0.6, -0.62);

/// A unit sphere at the origin, shaded per pixel by `shade(n, v, l)` (in closed form: no march).
fn sphere_picture(shade: impl Fn(Vec3, Vec3, Vec3) -> Vec3) -> Picture {
    let (w, h) = (64, 64);
    let l = LIGHT_DIR.normalize();
    Picture::render(w, h, |x, y| {
        let d = camera_dir(EYE, Vec3::ZERO, x, y, w, h);
        match ray_sphere(EYE, d, Vec3::ZERO, 1.0) {
            Some(t) => {
                let n = (EYE + t * d).normalize();
                shade(n, -d, l)
            }
            None => Vec3::splat(0.05),
        }
    })
}

const SURFACE: Vec3 = Vec3::new(0.85, 0.35, 0.2);
const LIGHT: Vec3 = Vec3::new(1.0, 0.95, 0.9);

/// ch03-1: the sphere lit by your diffuse term, and by the f64 reference.
#[must_use]
pub fn lambert_pictures(v: Variant) -> (Picture, Picture) {
    let f = diffuse_impl(v);
    (
        sphere_picture(|n, _, l| f(n, l, SURFACE, LIGHT)),
        sphere_picture(|n, _, l| {
            diffuse_reference(
                n.as_dvec3(),
                l.as_dvec3(),
                SURFACE.as_dvec3(),
                LIGHT.as_dvec3(),
            )
            .as_vec3()
        }),
    )
}

/// ch03-1: 200 normal/light pairs (half of them facing away), then the sphere.
#[must_use]
pub fn lambert_check(v: Variant) -> Report {
    let f = diffuse_impl(v);
    let mut s = Samples::new(1e-5);
    let ns = unit_vectors(20);
    let ls = unit_vectors(10);
    for (i, n) in ns.iter().enumerate() {
        for (j, l) in ls.iter().enumerate() {
            let surface = DVec3::new(0.2 + 0.04 * i as f64, 0.5, 0.9 - 0.05 * j as f64);
            let light = DVec3::new(1.0, 0.8, 0.6) * (0.5 + 0.1 * j as f64);
            let got = f(n.as_vec3(), l.as_vec3(), surface.as_vec3(), light.as_vec3());
            s.vector(
                || {
                    format!(
                        "diffuse(n={}, l={}, surface={}, light={}) [n·l = {}]",
                        vec3(*n),
                        vec3(*l),
                        vec3(surface),
                        vec3(light),
                        num(n.dot(*l))
                    )
                },
                got,
                diffuse_reference(
                    *n,
                    *l,
                    surface.as_vec3().as_dvec3(),
                    light.as_vec3().as_dvec3(),
                ),
            );
        }
    }
    let (yours, reference) = lambert_pictures(v);
    Report::all(vec![
        s.finish(
            "diffuse",
            "max(n·l, 0) * surface * light (component-wise); facing away from the light is \
             black, not negative",
        ),
        yours.compare(&reference, 0.01, "the lit sphere"),
    ])
}

/// ch03-2: the sphere's highlight (shininess 50) from your term, and from the f64 reference.
#[must_use]
pub fn blinn_phong_pictures(v: Variant) -> (Picture, Picture) {
    let f = specular_impl(v);
    let base = |n: Vec3, l: Vec3| Vec3::new(0.1, 0.15, 0.3) * (0.2 + n.dot(l).max(0.0));
    (
        sphere_picture(|n, v, l| base(n, l) + Vec3::splat(f(n, v, l, 50.0))),
        sphere_picture(|n, v, l| {
            base(n, l)
                + Vec3::splat(
                    specular_reference(n.as_dvec3(), v.as_dvec3(), l.as_dvec3(), 50.0) as f32,
                )
        }),
    )
}

/// ch03-2: 1,200 normal/viewer/light triples for four exponents, then the sphere.
#[must_use]
pub fn blinn_phong_check(v: Variant) -> Report {
    let f = specular_impl(v);
    let mut s = Samples::new(2e-4);
    let ls = unit_vectors(6);
    let vs = unit_vectors(5);
    for l in &ls {
        for vv in &vs {
            // Normals near the half vector (where the highlight is) and anywhere else.
            let hv = (*l + *vv).normalize_or_zero();
            let mut normals: Vec<DVec3> = unit_vectors(6);
            if hv != DVec3::ZERO {
                for t in [0.0, 0.05, 0.15, 0.3] {
                    normals.push((hv + t * DVec3::new(0.3, -0.5, 0.8).cross(hv)).normalize());
                }
            }
            for n in normals {
                for shininess in [1.0f32, 8.0, 50.0, 200.0] {
                    let got = f(n.as_vec3(), vv.as_vec3(), l.as_vec3(), shininess);
                    let expected = specular_reference(
                        n.as_vec3().as_dvec3(),
                        vv.as_vec3().as_dvec3(),
                        l.as_vec3().as_dvec3(),
                        shininess.into(),
                    );
                    s.scalar(
                        || {
                            format!(
                                "blinn_phong(n={}, v={}, l={}, shininess={}) [n·l = {}]",
                                vec3(n),
                                vec3(*vv),
                                vec3(*l),
                                num(shininess.into()),
                                num(n.dot(*l))
                            )
                        },
                        got,
                        expected,
                    );
                }
            }
        }
    }
    let (yours, reference) = blinn_phong_pictures(v);
    Report::all(vec![
        s.finish(
            "blinn_phong",
            "h = normalize(l + v); max(n·h, 0)^shininess, and 0 where n·l <= 0",
        ),
        yours.compare(&reference, 0.01, "the highlight"),
    ])
}
