//! Chapter 3 (slide ⑥ "Beleuchtungsmodelle"): exercises ch03-1 and ch03-2.

pub mod blinn_phong;
pub mod lambert;
