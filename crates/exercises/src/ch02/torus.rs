//! # Exercise ch02-1: the torus
//!
//! Slide ⑤ "Beispiele für Objekte" (examples of objects) lists plane, sphere, cylinder and box.
//! Add a torus: a ring in the xz plane, `major` from the centre to the middle of the tube, the
//! tube of radius `minor`. Seen in the plane through the y axis and `p`, it is a circle of radius
//! `minor` around the point at distance `major` from the axis:
//!
//! ```text
//! sd_torus(p, R, r) = length(vec2(length(p.xz) - R, p.y)) - r       (exact)
//! ```
//!
//! `length(p.xz)` is `sqrt(p.x² + p.z²)`, the distance from the y axis.
//!
//! Check: `cargo run --release -p exercises -- check ch02-1` (with `--png torus.png` it renders
//! your torus next to `torus-reference.png`), or `cargo test --release -p exercises ch02_torus`.
//! Reference solution: `crates/exercises/src/solutions/ch02.rs`.

use glam::Vec3;

/// Signed distance from `p` to the torus in the xz plane. **Exact.**
#[must_use]
pub fn sd_torus(p: Vec3, major: f32, minor: f32) -> f32 {
    // Placeholder: a sphere of radius `major`. Make it a ring with a tube of radius `minor`.
    let _ = minor;
    p.length() - major
}
