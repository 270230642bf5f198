//! # Exercise ch05-1: reflect the ray
//!
//! Slide ⑧ "Spieglein, Spieglein an der Wand" (mirror, mirror on the wall):
//! `R = normalize(reflect(V, N)); result = raymarch(P, R)`. Write `reflect`: a ray travelling
//! in direction `d` bounces off a surface with unit normal `n`. The part of `d` along `n` flips,
//! the part along the surface stays:
//!
//! ```text
//! reflect(d, n) = d - 2 (d·n) n
//! ```
//!
//! `d` points *toward* the surface (the camera ray's direction), the result away from it. The
//! check renders a mirror sphere over a checkered floor, traced in closed form, with your
//! `reflect`.
//!
//! Check: `cargo run --release -p exercises -- check ch05-1` (`--png mirror.png`), or
//! `cargo test --release -p exercises ch05_reflect`.
//! Reference solution: `crates/exercises/src/solutions/ch05.rs`.

use glam::Vec3;

/// The direction `d` mirrored about the unit normal `n`: `d - 2 (d·n) n`.
#[must_use]
pub fn reflect(d: Vec3, n: Vec3) -> Vec3 {
    // Placeholder: the ray goes straight through, as if there were no mirror.
    let _ = n;
    d
}
