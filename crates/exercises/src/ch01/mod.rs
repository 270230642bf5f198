//! Chapter 1 (slide ③ "Grundlagen in 2D"): exercises ch01-1 and ch01-2.

pub mod march;
pub mod shapes;
