//! Chapter 2 (slides ④ "Schritt nach 3D", ⑤ "Kernalgorithmus & Objektdefinitionen"):
//! exercises ch02-1 and ch02-2.

pub mod normal;
pub mod torus;
