//! Reference solutions, one file per chapter. Look here after trying; the checks compare
//! these (and your code) with independent references (closed forms, f64, `sdf_core`), never
//! with the solutions themselves.

pub mod ch01;
pub mod ch02;
pub mod ch03;
pub mod ch04;
pub mod ch05;
pub mod ch06;
pub mod ch07;
