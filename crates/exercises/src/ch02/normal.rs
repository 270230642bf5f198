//! # Exercise ch02-2: the normal by central differences
//!
//! Slide ⑤: to light a hit point you need the surface normal, the direction in which the
//! distance grows fastest: the normalised gradient of the SDF. Estimate each partial derivative
//! with a central difference, one step `h` to either side:
//!
//! ```text
//! g.x = (sdf(p + (h,0,0)) - sdf(p - (h,0,0))) / (2h)      and the same for y and z
//! normal = g / length(g)
//! ```
//!
//! Six evaluations; the error shrinks with `h²` (the talk's forward difference
//! `(sdf(p + h e) - sdf(p)) / h` with four evaluations only with `h`). The check uses a sphere,
//! a box and a torus against their exact normals, and a quadratic field with a large `h`, for
//! which the central difference is exact and the forward difference is not.
//!
//! Check: `cargo run --release -p exercises -- check ch02-2` (`--png normals.png` shows your
//! normals as colours), or `cargo test --release -p exercises ch02_normal`.
//! Reference solution: `crates/exercises/src/solutions/ch02.rs`.

use glam::Vec3;

/// The unit normal of `sdf` at `p` from central differences with step `h`.
#[must_use]
pub fn normal_central<F: Fn(Vec3) -> f32>(sdf: F, p: Vec3, h: f32) -> Vec3 {
    // Placeholder: "up" everywhere. Estimate the gradient and normalise it.
    let _ = (&sdf, p, h);
    Vec3::Y
}
