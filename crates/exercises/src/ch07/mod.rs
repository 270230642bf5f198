//! Chapter 7 (slide ⑨ "Von der Ebene zur Landschaft"): exercises ch07-1 and ch07-2.

pub mod fbm;
pub mod terrain_normal;
