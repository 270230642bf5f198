//! # Exercise ch03-1: Lambert's diffuse term
//!
//! Slide ⑥ "Beleuchtungsmodelle" (lighting models), "Phong Shading Model":
//!
//! ```text
//! Color_diffuse = N·L * Color_Surface * Intensity_Light
//! ```
//!
//! `n` is the unit surface normal, `l` the unit direction from the surface point *to* the
//! light. A surface facing away from the light (`n·l < 0`) gets no light, not negative light:
//! clamp `n·l` to `[0, 1]` first (`max(n·l, 0)`). Multiply component-wise by the surface colour
//! and the light's colour × intensity.
//!
//! Check: `cargo run --release -p exercises -- check ch03-1` (`--png lambert.png` renders a
//! sphere with your shading), or `cargo test --release -p exercises ch03_lambert`.
//! Reference solution: `crates/exercises/src/solutions/ch03.rs`.

use glam::Vec3;

/// Lambert's diffuse colour: `max(n·l, 0) * surface * light`.
#[must_use]
pub fn diffuse(n: Vec3, l: Vec3, surface: Vec3, light: Vec3) -> Vec3 {
    // Placeholder: the surface colour, unlit ("flat" shading). Add N·L and the light.
    let _ = (n, l, light);
    surface
}
