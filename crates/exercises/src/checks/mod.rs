//! The checks, one file per chapter, and the small fixed scenes and cameras they render.

pub mod ch01;
pub mod ch02;
pub mod ch03;
pub mod ch04;
pub mod ch05;
pub mod ch06;
pub mod ch07;

use glam::{DVec3, Vec3};

/// `n` unit vectors spread evenly over the sphere (a Fibonacci spiral), the same every run.
#[must_use]
pub fn unit_vectors(n: usize) -> Vec<DVec3> {
    let golden = std::f64::consts::PI * (3.0 - 5f64.sqrt());
    (0..n)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / n as f64;
            let r = (1.0 - y * y).sqrt();
            let phi = golden * i as f64;
            DVec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect()
}

/// A pinhole camera at `eye` looking at `target` (y up, vertical field of view about 53°):
/// the unit direction through the centre of pixel `(x, y)` of a `width × height` image.
#[must_use]
pub fn camera_dir(eye: Vec3, target: Vec3, x: u32, y: u32, width: u32, height: u32) -> Vec3 {
    let forward = (target - eye).normalize();
    let right = Vec3::Y.cross(forward).normalize();
    let up = forward.cross(right);
    let aspect = width as f32 / height as f32;
    let u = ((x as f32 + 0.5) / width as f32 * 2.0 - 1.0) * aspect;
    let v = 1.0 - (y as f32 + 0.5) / height as f32 * 2.0;
    (forward + 0.5 * (u * right + v * up)).normalize()
}

/// The nearest `t > 0` where the ray `o + t d` (`d` unit) enters the sphere `(c, r)`.
#[must_use]
pub fn ray_sphere(o: Vec3, d: Vec3, c: Vec3, r: f32) -> Option<f32> {
    let oc = o - c;
    let b = oc.dot(d);
    let disc = b * b - (oc.length_squared() - r * r);
    if disc < 0.0 {
        return None;
    }
    let t = -b - disc.sqrt();
    (t > 0.0).then_some(t)
}

/// A sky gradient for missed rays: light blue at the horizon, deeper blue above.
#[must_use]
pub fn sky(d: Vec3) -> Vec3 {
    let up = d.y.clamp(-1.0, 1.0) * 0.5 + 0.5;
    Vec3::new(0.75, 0.85, 0.95).lerp(Vec3::new(0.3, 0.5, 0.85), up)
}
