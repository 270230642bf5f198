//! # Exercise ch04-1: the hard shadow
//!
//! Slide ⑦ "Mehr Schatten als Licht" (more shadow than light):
//!
//! ```text
//! distanceToLight  = length(L - P)
//! distanceToObject = raymarch(P, normalize(L - P))
//! isShadowed       = distanceToObject < distanceToLight
//! ```
//!
//! Write the march toward the light. `origin` is already lifted a little off the surface (so
//! the march does not hit the surface it starts on), `to_light` is unit length,
//! `light_distance` the distance to the light. March as in chapter 2 with
//! `epsilon = SHADOW_EPSILON` and at most `HARD_SHADOW_STEPS` evaluations:
//!
//! ```text
//! t = 0
//! repeat HARD_SHADOW_STEPS times:
//!     d = sdf(origin + t · to_light)
//!     if d < SHADOW_EPSILON: return 0.0        (an object before the light: shadowed)
//!     t = t + d
//!     if t >= light_distance: return 1.0       (reached the light: lit)
//! return 1.0                                   (out of steps: no occluder found)
//! ```
//!
//! The check lights a floor with two spheres on it from a point light and compares every floor
//! point with the exact answer: whether the segment to the light passes through a sphere.
//!
//! Check: `cargo run --release -p exercises -- check ch04-1` (`--png shadow.png` shows the
//! floor from above), or `cargo test --release -p exercises ch04_hard_shadow`.
//! Reference solution: `crates/exercises/src/solutions/ch04.rs`.

use glam::Vec3;

#[allow(unused_imports)] // the constants the march above uses
use crate::common::{HARD_SHADOW_STEPS, SHADOW_EPSILON};

/// Visibility of the light from `origin`: 0 (shadowed) or 1 (lit).
#[must_use]
pub fn hard_shadow<F: Fn(Vec3) -> f32>(
    sdf: F,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
) -> f32 {
    // Placeholder: everything is lit.
    let _ = (&sdf, origin, to_light, light_distance);
    1.0
}
