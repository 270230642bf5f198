//! Checks of ch07-1 (fbm octaves) and ch07-2 (the terrain normal).

use glam::{DVec3, Vec2, Vec3};
use sdf_core::noise::Fbm;
use sdf_core::terrain::height_normal;

use crate::check::{num, vec2, Report, Samples};
use crate::picture::Picture;
use crate::Variant;

type FbmFn = fn(Vec2, u32) -> f32;
type NormalFn = fn(fn(f32, f32) -> f32, f32, f32, f32) -> Vec3;

fn fbm_impl(v: Variant) -> FbmFn {
    match v {
        Variant::Starter => crate::ch07::fbm::fbm,
        Variant::Solution => crate::solutions::ch07::fbm,
    }
}

fn normal_impl(v: Variant) -> NormalFn {
    match v {
        Variant::Starter => crate::ch07::terrain_normal::terrain_normal::<fn(f32, f32) -> f32>,
        Variant::Solution => crate::solutions::ch07::terrain_normal::<fn(f32, f32) -> f32>,
    }
}

/// sdf_core's fbm with `octaves` octaves (lacunarity 2, gain 0.5, iq's rotation).
fn core_fbm(octaves: u32) -> Fbm {
    Fbm {
        octaves,
        ..Fbm::default()
    }
}

fn height_map(h: impl Fn(Vec2) -> f32) -> Picture {
    Picture::render(64, 64, |x, y| {
        let p = Vec2::new(x as f32, y as f32) * (6.0 / 64.0);
        let v = 0.5 + 0.3 * h(p);
        Vec3::new(v * 0.8, v, v * 0.7)
    })
}

/// ch07-1: the height map with five octaves of your fbm, and of sdf_core's.
#[must_use]
pub fn fbm_pictures(v: Variant) -> (Picture, Picture) {
    let f = fbm_impl(v);
    let core = core_fbm(5);
    (height_map(|p| f(p, 5)), height_map(|p| core.height(p)))
}

/// ch07-1: 100 points for 1 to 5 octaves against sdf_core's `Fbm::height`, then the map.
#[must_use]
pub fn fbm_check(v: Variant) -> Report {
    let f = fbm_impl(v);
    let mut s = Samples::new(1e-5);
    for octaves in 1..=5 {
        let core = core_fbm(octaves);
        for i in 0..10 {
            for j in 0..10 {
                let p = Vec2::new(-3.1 + 0.67 * i as f32, -2.9 + 0.59 * j as f32);
                s.scalar(
                    || format!("fbm({}, octaves={octaves})", vec2(p.x, p.y)),
                    f(p, octaves),
                    core.height(p).into(),
                );
            }
        }
    }
    let (yours, reference) = fbm_pictures(v);
    Report::all(vec![
        s.finish(
            "fbm",
            "h = 0; a = 1; q = p; repeat octaves times: h += a * value_noise_value(q); a *= 0.5; \
             q = 2 * (OCTAVE_ROTATION * q)",
        ),
        yours.compare(&reference, 0.01, "the height map"),
    ])
}

/// A landscape of sines whose normal is known in closed form.
fn sines(x: f32, z: f32) -> f32 {
    0.6 * (1.3 * x).sin() * (0.7 * z).cos() + 0.2 * (2.1 * z + 0.4).sin()
}

fn sines_normal(x: f64, z: f64) -> DVec3 {
    let dx = 0.6 * 1.3 * (1.3 * x).cos() * (0.7 * z).cos();
    let dz = -0.6 * 0.7 * (1.3 * x).sin() * (0.7 * z).sin() + 0.2 * 2.1 * (2.1 * z + 0.4).cos();
    DVec3::new(-dx, 1.0, -dz).normalize()
}

/// The terrain of the check: four octaves of sdf_core's fbm.
fn fbm4(x: f32, z: f32) -> f32 {
    core_fbm(4).height(Vec2::new(x, z))
}

fn fbm4_normal(x: f32, z: f32) -> Vec3 {
    height_normal(core_fbm(4).sample(Vec2::new(x, z)).gradient)
}

const SUN: Vec3 = Vec3::new(-0.7, 0.6, 0.4);

/// The picture's terrain: the check's fbm, flattened to a quarter of its height so the
/// relief reads at 0.1 units per pixel.
fn gentle(x: f32, z: f32) -> f32 {
    0.25 * fbm4(x, z)
}

fn gentle_normal(x: f32, z: f32) -> Vec3 {
    height_normal(0.25 * core_fbm(4).sample(Vec2::new(x, z)).gradient)
}

fn relief(n: impl Fn(f32, f32) -> Vec3) -> Picture {
    let l = SUN.normalize();
    Picture::render(64, 64, |x, y| {
        let (px, pz) = (x as f32 * 0.1, y as f32 * 0.1);
        Vec3::new(0.85, 0.8, 0.7) * (0.1 + 0.9 * n(px, pz).dot(l).max(0.0))
    })
}

/// ch07-2: the fbm terrain (flattened) lit with your normals, and with its analytic normals.
#[must_use]
pub fn normal_pictures(v: Variant) -> (Picture, Picture) {
    let f = normal_impl(v);
    (relief(|x, z| f(gentle, x, z, 1e-3)), relief(gentle_normal))
}

/// ch07-2: 100 points of the sine landscape (step 0.01) and 100 of the fbm terrain (step
/// 0.001) against their exact normals, then the relief.
#[must_use]
pub fn normal_check(v: Variant) -> Report {
    let f = normal_impl(v);
    let mut s = Samples::new(3e-3);
    for i in 0..10 {
        for j in 0..10 {
            let (x, z) = (-2.3 + 0.51 * i as f32, -2.1 + 0.47 * j as f32);
            s.vector(
                || format!("terrain_normal(0.6 sin(1.3x) cos(0.7z) + 0.2 sin(2.1z + 0.4), x={}, z={}, e=0.01)", num(x.into()), num(z.into())),
                f(sines, x, z, 0.01),
                sines_normal(x.into(), z.into()),
            );
            s.vector(
                || {
                    format!(
                        "terrain_normal(fbm 4 octaves, x={}, z={}, e=0.001)",
                        num(x.into()),
                        num(z.into())
                    )
                },
                f(fbm4, x, z, 1e-3),
                fbm4_normal(x, z).as_dvec3(),
            );
        }
    }
    let (yours, reference) = normal_pictures(v);
    Report::all(vec![
        s.finish(
            "terrain_normal",
            "dh/dx = (h(x+e, z) - h(x-e, z)) / 2e, the same for z; normalize(-dh/dx, 1, -dh/dz)",
        ),
        yours.compare(&reference, 0.02, "the relief"),
    ])
}
