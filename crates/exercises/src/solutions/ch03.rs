//! Solutions of ch03-1 (Lambert) and ch03-2 (Blinn-Phong).

use glam::Vec3;

/// ch03-1: `max(n·l, 0) * surface * light`.
#[must_use]
pub fn diffuse(n: Vec3, l: Vec3, surface: Vec3, light: Vec3) -> Vec3 {
    n.dot(l).max(0.0) * surface * light
}

/// ch03-2: `max(n·h, 0)^shininess`, `h = normalize(l + v)`, 0 where `n·l <= 0`.
#[must_use]
pub fn blinn_phong(n: Vec3, v: Vec3, l: Vec3, shininess: f32) -> f32 {
    if n.dot(l) <= 0.0 {
        return 0.0;
    }
    let s = l + v;
    if s.length_squared() < 1e-12 {
        return 0.0;
    }
    let h = s.normalize();
    n.dot(h).max(0.0).powf(shininess)
}
