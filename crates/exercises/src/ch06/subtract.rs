//! # Exercise ch06-2: subtraction, and its argument order
//!
//! Slide ⑧ "Boolsche Operationen": `opSubtract: A − B = max(−A, B)`. A distance is negative
//! inside, so `max(x, y)` is negative where both are: an intersection. To cut `remove` out of
//! `keep`, intersect `keep` with the *outside* of `remove`, whose distance is `-remove`:
//!
//! ```text
//! subtract(keep, remove) = max(keep, -remove)
//! ```
//!
//! The body below is the slide's formula, read with `A = keep`, `B = remove`. Find out with
//! the check (and `--png cut.png`) what it cuts from what, then fix the order. The result is a
//! **bound**, like every `max`.
//!
//! Check: `cargo run --release -p exercises -- check ch06-2` (`--png cut.png` draws a box with
//! a circle cut out), or `cargo test --release -p exercises ch06_subtract`.
//! Reference solution: `crates/exercises/src/solutions/ch06.rs`.

/// The shape `keep` with the shape `remove` cut out: `max(keep, -remove)`. **Bound.**
#[must_use]
pub fn subtract(keep: f32, remove: f32) -> f32 {
    // The slide's order, max(-A, B).
    (-keep).max(remove)
}
