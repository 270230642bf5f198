//! # Exercise ch04-2: the soft shadow, `min(k·h/t)`
//!
//! Slide ⑦ gives the hard shadow. iq's soft shadow gets a penumbra from the same march for
//! free: at every sample the ray clears the scene by `h` at distance `t`, so it misses every
//! occluder by the angle `h/t` (about). Keep the smallest, times `k`:
//!
//! ```text
//! res = 1; t = SOFT_SHADOW_T_MIN                    (0.01: the estimate divides by t)
//! repeat SOFT_SHADOW_STEPS times, while t < light_distance:
//!     h = sdf(origin + t · to_light)
//!     if h < 0: return 0.0                          (inside an occluder)
//!     res = min(res, k · h / t)
//!     if res < 0.001: return 0.0                    (as good as blocked)
//!     t = t + max(h, SOFT_SHADOW_MIN_STEP)          (0.005: never creep)
//! return clamp(res, 0, 1)
//! ```
//!
//! Larger `k` is harder (a light of about `1/k` radians seen from the point); the check uses
//! `k = 8` and `k = 32` on the floor of exercise ch04-1 against `sdf_core`'s classic soft
//! shadow with the same step rules.
//!
//! Check: `cargo run --release -p exercises -- check ch04-2` (`--png soft.png`), or
//! `cargo test --release -p exercises ch04_soft_shadow`.
//! Reference solution: `crates/exercises/src/solutions/ch04.rs`.

use glam::Vec3;

#[allow(unused_imports)] // the constants the march above uses
use crate::common::{SOFT_SHADOW_MIN_STEP, SOFT_SHADOW_STEPS, SOFT_SHADOW_T_MIN};

/// Soft visibility of the light from `origin` in `[0, 1]`: iq's `min(k·h/t)` march.
#[must_use]
pub fn soft_shadow<F: Fn(Vec3) -> f32>(
    sdf: F,
    origin: Vec3,
    to_light: Vec3,
    light_distance: f32,
    k: f32,
) -> f32 {
    // Placeholder: everything is lit.
    let _ = (&sdf, origin, to_light, light_distance, k);
    1.0
}
