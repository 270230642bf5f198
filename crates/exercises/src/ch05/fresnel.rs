//! # Exercise ch05-2: Fresnel-Schlick
//!
//! A real mirror, glass or water reflects more at grazing angles than when you look straight
//! at it (look at a lake near your feet, then at the far shore). Schlick's approximation of the
//! Fresnel equations:
//!
//! ```text
//! F(cos θ) = F0 + (1 - F0) (1 - cos θ)^5          cos θ = n·v, clamped to [0, 1]
//! ```
//!
//! `F0` is the reflectance looking straight on (0.04 for glass and plastic, 0.02 for water,
//! high for metals); at grazing angles (`cos θ = 0`) every surface reflects everything. The
//! check renders chapter 5's mirror sphere with the reflection weighted by your `F`.
//!
//! Check: `cargo run --release -p exercises -- check ch05-2` (`--png fresnel.png`), or
//! `cargo test --release -p exercises ch05_fresnel`.
//! Reference solution: `crates/exercises/src/solutions/ch05.rs`.

/// Schlick's Fresnel reflectance for the cosine `cos_theta` (clamped to `[0, 1]`) and the
/// straight-on reflectance `f0`.
#[must_use]
pub fn fresnel_schlick(cos_theta: f32, f0: f32) -> f32 {
    // Placeholder: the same reflectance at every angle.
    let _ = cos_theta;
    f0
}
