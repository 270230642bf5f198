//! The evaluator's two value types: a sample with its material, or a bare distance.

use sdf_core::operators::{
    op_smooth_intersect_with, op_smooth_subtract_with, op_smooth_union_with,
};
use sdf_core::{MaterialId, Sample};

use super::Combine;

/// What the value stack holds: a [`Sample`] (distance and material) or a bare distance.
/// Both follow the same choices, so they give the same distance.
pub(super) trait Value: Copy {
    const EMPTY: Self;
    fn new(d: f32, m: MaterialId) -> Self;
    fn d(&self) -> f32;
    fn set(&mut self, d: f32);
    fn union(self, other: Self) -> Self;
    fn combine(c: Combine, a: Self, b: Self) -> Self;
}

impl Value for Sample {
    const EMPTY: Sample = Sample::new(f32::INFINITY, 0);
    #[inline(always)]
    fn new(d: f32, m: MaterialId) -> Sample {
        Sample::new(d, m)
    }
    #[inline(always)]
    fn d(&self) -> f32 {
        self.distance
    }
    #[inline(always)]
    fn set(&mut self, d: f32) {
        self.distance = d;
    }
    #[inline(always)]
    fn union(self, other: Sample) -> Sample {
        Sample::union(self, other)
    }
    #[inline(always)]
    fn combine(c: Combine, a: Sample, b: Sample) -> Sample {
        c.apply(a, b)
    }
}

impl Value for f32 {
    const EMPTY: f32 = f32::INFINITY;
    #[inline(always)]
    fn new(d: f32, _m: MaterialId) -> f32 {
        d
    }
    #[inline(always)]
    fn d(&self) -> f32 {
        *self
    }
    #[inline(always)]
    fn set(&mut self, d: f32) {
        *self = d;
    }
    #[inline(always)]
    fn union(self, other: f32) -> f32 {
        if other < self {
            other
        } else {
            self
        }
    }
    #[inline(always)]
    fn combine(c: Combine, a: f32, b: f32) -> f32 {
        match c {
            Combine::Union => a.union(b),
            Combine::Intersect => {
                if a >= b {
                    a
                } else {
                    b
                }
            }
            Combine::Subtract => {
                if a >= -b {
                    a
                } else {
                    -b
                }
            }
            Combine::SmoothUnion(kind, k) => op_smooth_union_with(kind, a, b, k),
            Combine::SmoothIntersect(kind, k) => op_smooth_intersect_with(kind, a, b, k),
            Combine::SmoothSubtract(kind, k) => op_smooth_subtract_with(kind, a, b, k),
        }
    }
}
