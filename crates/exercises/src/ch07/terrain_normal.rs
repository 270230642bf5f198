//! # Exercise ch07-2: the terrain normal from the height field
//!
//! A terrain is a height field `y = h(x, z)`. Its surface is where `f(x, y, z) = y - h(x, z)`
//! is zero, and the normal is the normalised gradient of `f`:
//!
//! ```text
//! ∇f = (-∂h/∂x, 1, -∂h/∂z)
//! ∂h/∂x ≈ (h(x + e, z) - h(x - e, z)) / (2e)      and the same for z
//! normal = normalize(-∂h/∂x, 1, -∂h/∂z)
//! ```
//!
//! Four height lookups instead of the six SDF evaluations of chapter 2's normal. The check
//! compares with the exact normals of a sine landscape and of sdf_core's fbm, whose
//! derivatives are known in closed form.
//!
//! Check: `cargo run --release -p exercises -- check ch07-2` (`--png relief.png` shades the
//! height map with your normals), or `cargo test --release -p exercises ch07_terrain_normal`.
//! Reference solution: `crates/exercises/src/solutions/ch07.rs`.

use glam::Vec3;

/// The unit normal of the height field `height(x, z)` at `(x, z)` from central differences
/// with step `e`.
#[must_use]
pub fn terrain_normal<H: Fn(f32, f32) -> f32>(height: H, x: f32, z: f32, e: f32) -> Vec3 {
    // Placeholder: flat ground.
    let _ = (&height, x, z, e);
    Vec3::Y
}
