//! # Exercise ch07-1: more octaves of fbm
//!
//! Slide ⑨ "Von der Ebene zur Landschaft" (from the plane to the landscape), "How to raise
//! mountains": one octave of value noise gives soft hills. Fractal Brownian motion (fbm) adds
//! octaves, each at twice the frequency and half the amplitude of the one before, rotated so
//! the lattices do not line up:
//!
//! ```text
//! h = 0; a = 1; q = p
//! repeat octaves times:
//!     h = h + a · value_noise_value(q)
//!     a = a · 0.5
//!     q = 2 · (OCTAVE_ROTATION * q)          (OCTAVE_ROTATION: iq's [[0.8, -0.6], [0.6, 0.8]])
//! return h
//! ```
//!
//! `value_noise_value` and `OCTAVE_ROTATION` are in `sdf_core::noise`. The body below has the
//! first octave; add the others (the check asks for 1 to 5).
//!
//! Check: `cargo run --release -p exercises -- check ch07-1` (`--png heights.png` draws the
//! height map), or `cargo test --release -p exercises ch07_fbm_octaves`.
//! Reference solution: `crates/exercises/src/solutions/ch07.rs`.

use glam::Vec2;
#[allow(unused_imports)] // the rotation between octaves, for the loop above
use sdf_core::noise::{value_noise_value, OCTAVE_ROTATION};

/// Fbm of value noise at `p` with `octaves` octaves (lacunarity 2, gain 0.5, iq's rotation).
#[must_use]
pub fn fbm(p: Vec2, octaves: u32) -> f32 {
    // Placeholder: always one octave.
    let _ = octaves;
    value_noise_value(p)
}
