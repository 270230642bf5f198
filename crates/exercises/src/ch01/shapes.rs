//! # Exercise ch01-1: the circle and the rectangle
//!
//! Slide ③ "Grundlagen in 2D" (the basics in 2D): a signed distance function (SDF) gives, for
//! every point, the distance to the nearest surface, negative inside. Write the two shapes
//! chapter 1 draws, both **exact**, centred at the origin:
//!
//! ```text
//! sd_circle(p, r)  = length(p) - r
//! sd_box_2d(p, b)  = length(max(q, 0)) + min(max(q.x, q.y), 0)    with q = abs(p) - b
//! ```
//!
//! `b` holds the half extents (half the width, half the height). Outside a corner the nearest
//! point is the corner itself (`length(max(q, 0))`); inside, the nearest side
//! (`max(q.x, q.y)`, negative).
//!
//! Check: `cargo run --release -p exercises -- check ch01-1` (add `--png field.png` to see
//! your field next to `field-reference.png`), or `cargo test --release -p exercises ch01_shapes`.
//! Reference solution: `crates/exercises/src/solutions/ch01.rs`.

use glam::Vec2;

/// Signed distance from `p` to the circle of radius `r` around the origin. **Exact.**
#[must_use]
pub fn sd_circle(p: Vec2, r: f32) -> f32 {
    // Placeholder: the distance to the centre, not to the rim. Use `r`.
    let _ = r;
    p.length()
}

/// Signed distance from `p` to the axis-aligned rectangle with half extents `b`. **Exact.**
#[must_use]
pub fn sd_box_2d(p: Vec2, b: Vec2) -> f32 {
    // Placeholder: right inside and beside the sides, but too small outside the corners.
    let q = p.abs() - b;
    q.max_element()
}
