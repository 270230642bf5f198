//! # Exercise ch06-1: the smooth union (polynomial)
//!
//! Slide ⑧ "Boolsche Operationen": `opUnion(A, B) = min(A, B)` leaves a sharp crease where the
//! shapes meet. iq's polynomial smooth minimum blends the two distances where they are within
//! `k` of each other, which rounds the seam into a fillet:
//!
//! ```text
//! h = max(k - |a - b|, 0) / k
//! smooth_union(a, b, k) = min(a, b) - h² · k / 4
//! ```
//!
//! Where `|a - b| >= k`, `h = 0` and it is the plain `min`. `k <= 0` (or NaN) must give the
//! sharp `min(a, b)`, never NaN (the formula divides by `k`). The result is a **bound**.
//!
//! Check: `cargo run --release -p exercises -- check ch06-1` (`--png blend.png` draws two
//! circles blended), or `cargo test --release -p exercises ch06_smooth_union`.
//! Reference solution: `crates/exercises/src/solutions/ch06.rs`.

/// iq's polynomial smooth union of the distances `a` and `b` over the width `k`. **Bound.**
#[must_use]
pub fn smooth_union(a: f32, b: f32, k: f32) -> f32 {
    // Placeholder: the sharp union. Blend where |a - b| < k.
    let _ = k;
    a.min(b)
}
