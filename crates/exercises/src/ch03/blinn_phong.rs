//! # Exercise ch03-2: the Blinn-Phong highlight
//!
//! Slide ⑥, "Specular Highlights à la Blinn-Phong": `V` the direction to the viewer, `L` to
//! the light, `N` the surface normal (all unit length) and `H` the half vector between `V` and
//! `L`:
//!
//! ```text
//! H = normalize(L + V)
//! specular = max(N·H, 0)^shininess       and 0 where N·L <= 0 (the side away from the light)
//! ```
//!
//! "N·L and N·H have to be clamped to [0..1]." The highlight peaks (value 1) where `N = H`,
//! where `L` is the mirror image of `V` about `N`; a larger `shininess` makes it smaller and
//! sharper (the talk uses 50). If `L + V` is (almost) zero, return 0.
//!
//! Check: `cargo run --release -p exercises -- check ch03-2` (`--png highlight.png` renders a
//! sphere with your highlight), or `cargo test --release -p exercises ch03_blinn_phong`.
//! Reference solution: `crates/exercises/src/solutions/ch03.rs`.

use glam::Vec3;

/// The Blinn-Phong specular term `max(n·h, 0)^shininess` with `h = normalize(l + v)`; 0 where
/// `n·l <= 0`.
#[must_use]
pub fn blinn_phong(n: Vec3, v: Vec3, l: Vec3, shininess: f32) -> f32 {
    // Placeholder: no highlight at all.
    let _ = (n, v, l, shininess);
    0.0
}
