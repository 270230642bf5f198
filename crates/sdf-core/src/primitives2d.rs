//! 2D distance functions for chapter 1 (slide ③ "Grundlagen in 2D").
//!
//! Centred at the origin, y up; **exact** unless said otherwise. Combine them with the
//! operators in [`crate::operators`], which work on plain `f32` distances in any dimension.

use glam::Vec2;

/// Circle of radius `r`: `length(p) - r`. **Exact.**
#[inline]
#[must_use]
pub fn sd_circle(p: Vec2, r: f32) -> f32 {
    p.length() - r
}

/// Axis-aligned rectangle with half extents `b`: with `q = |p| - b`,
/// `length(max(q, 0)) + min(max(q.x, q.y), 0)`. **Exact.**
#[inline]
#[must_use]
pub fn sd_box_2d(p: Vec2, b: Vec2) -> f32 {
    let q = p.abs() - b;
    q.max(Vec2::ZERO).length() + q.max_element().min(0.0)
}

/// Rectangle with half extents `b` and corners rounded by `r` (`0 <= r <= min(b)`):
/// `sd_box_2d(p, b - r) - r`. **Exact.**
#[inline]
#[must_use]
pub fn sd_round_box_2d(p: Vec2, b: Vec2, r: f32) -> f32 {
    sd_box_2d(p, b - Vec2::splat(r)) - r
}

/// Distance to the line segment `a`–`b` (unsigned, zero on the segment): with
/// `h = clamp(dot(p-a, b-a) / dot(b-a, b-a), 0, 1)`, `length(p - a - (b-a) h)`. **Exact.**
/// Subtract a thickness to get a stroke (`sd_segment(p, a, b) - w`).
#[inline]
#[must_use]
pub fn sd_segment(p: Vec2, a: Vec2, b: Vec2) -> f32 {
    let pa = p - a;
    let ba = b - a;
    let len2 = ba.length_squared();
    let h = if len2 > 0.0 {
        (pa.dot(ba) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (pa - ba * h).length()
}

/// Rotate a 2D point by `angle` radians (counter-clockwise); use `rotate_2d(p, -a)` to rotate
/// a shape by `a`. Rotation keeps distances: it never changes exact/bound.
#[inline]
#[must_use]
pub fn rotate_2d(p: Vec2, angle: f32) -> Vec2 {
    let (s, c) = angle.sin_cos();
    Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
}
