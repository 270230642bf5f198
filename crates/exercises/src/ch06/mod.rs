//! Chapter 6 (slide ⑧ "Boolsche Operationen"): exercises ch06-1 and ch06-2.

pub mod smooth_union;
pub mod subtract;
