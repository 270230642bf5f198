//! Solutions of ch07-1 (fbm octaves) and ch07-2 (the terrain normal).

use glam::{Vec2, Vec3};
use sdf_core::noise::{value_noise_value, OCTAVE_ROTATION};

/// ch07-1: `Σ 0.5^i · value_noise((2R)^i p)` over `octaves` octaves.
#[must_use]
pub fn fbm(p: Vec2, octaves: u32) -> f32 {
    let mut h = 0.0;
    let mut a = 1.0;
    let mut q = p;
    for _ in 0..octaves {
        h += a * value_noise_value(q);
        a *= 0.5;
        q = 2.0 * (OCTAVE_ROTATION * q);
    }
    h
}

/// ch07-2: `normalize(-∂h/∂x, 1, -∂h/∂z)` with central differences of step `e`.
#[must_use]
pub fn terrain_normal<H: Fn(f32, f32) -> f32>(height: H, x: f32, z: f32, e: f32) -> Vec3 {
    let dhdx = (height(x + e, z) - height(x - e, z)) / (2.0 * e);
    let dhdz = (height(x, z + e) - height(x, z - e)) / (2.0 * e);
    Vec3::new(-dhdx, 1.0, -dhdz).normalize()
}
