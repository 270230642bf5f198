//! Chapter 5 (slide ⑧ "Spieglein, Spieglein an der Wand"): exercises ch05-1 and ch05-2.

pub mod fresnel;
pub mod reflect;
