//! Solutions of ch02-1 (the torus) and ch02-2 (the central-difference normal).

use glam::{Vec2, Vec3};

/// ch02-1: `length(vec2(length(p.xz) - R, p.y)) - r`. **Exact.**
#[must_use]
pub fn sd_torus(p: Vec3, major: f32, minor: f32) -> f32 {
    let q = Vec2::new(Vec2::new(p.x, p.z).length() - major, p.y);
    q.length() - minor
}

/// ch02-2: the normalised central-difference gradient, six evaluations.
#[must_use]
pub fn normal_central<F: Fn(Vec3) -> f32>(sdf: F, p: Vec3, h: f32) -> Vec3 {
    let dx = Vec3::new(h, 0.0, 0.0);
    let dy = Vec3::new(0.0, h, 0.0);
    let dz = Vec3::new(0.0, 0.0, h);
    let g = Vec3::new(
        sdf(p + dx) - sdf(p - dx),
        sdf(p + dy) - sdf(p - dy),
        sdf(p + dz) - sdf(p - dz),
    ) / (2.0 * h);
    g.normalize_or(Vec3::Y)
}
