//! # Exercise ch01-2: the march loop in 2D
//!
//! Slide ③ "Grundlagen in 2D" and the talk's `raymarch()` (slide ⑤): from `origin`, step along
//! the unit direction `dir` by the distance the SDF reports. Nothing is nearer than that
//! distance, so the step cannot pass through a surface.
//!
//! ```text
//! t = 0
//! repeat max_steps times:
//!     d = sdf(origin + t · dir)                 (one step = one evaluation)
//!     if d < epsilon:   return Hit at t
//!     t = t + d
//!     if t > max_distance: return Miss at t
//! return StepLimit at t
//! ```
//!
//! Return [`March2d`] with `steps` = the number of SDF evaluations made. The check marches rays
//! at two circles and a box and compares `t` with the exact ray-circle and ray-box
//! intersections; a ray that grazes a circle with only 4 steps must report `StepLimit`.
//!
//! Check: `cargo run --release -p exercises -- check ch01-2` (`--png lamp.png` draws the
//! scene lit from a lamp by your march), or `cargo test --release -p exercises ch01_march`.
//! Reference solution: `crates/exercises/src/solutions/ch01.rs`.

use glam::Vec2;

use crate::common::{March2d, March2dSettings, Stop};

/// March the ray `origin + t · dir` (`dir` unit length) through `sdf`; say why it stopped.
#[must_use]
pub fn march_2d<F: Fn(Vec2) -> f32>(
    sdf: F,
    origin: Vec2,
    dir: Vec2,
    settings: &March2dSettings,
) -> March2d {
    // Placeholder: gives up at once. Write the loop above.
    let _ = (&sdf, origin, dir, settings);
    March2d {
        stop: Stop::Miss,
        t: 0.0,
        steps: 0,
    }
}
