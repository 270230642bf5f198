//! Solutions of ch05-1 (reflect) and ch05-2 (Fresnel-Schlick).

use glam::Vec3;

/// ch05-1: `d - 2 (d·n) n`.
#[must_use]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    d - 2.0 * d.dot(n) * n
}

/// ch05-2: `F0 + (1 - F0) (1 - cos θ)^5`, `cos θ` clamped to `[0, 1]`.
#[must_use]
pub fn fresnel_schlick(cos_theta: f32, f0: f32) -> f32 {
    let m = 1.0 - cos_theta.clamp(0.0, 1.0);
    f0 + (1.0 - f0) * m.powi(5)
}
