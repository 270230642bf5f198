//! Chapter 4 (slide ⑦ "Licht & Schatten"): exercises ch04-1 and ch04-2.

pub mod hard_shadow;
pub mod soft_shadow;
