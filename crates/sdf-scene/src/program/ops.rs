//! The instructions, the primitives they evaluate, and how two samples combine.

use glam::{Mat3, Vec2, Vec3};
use sdf_core::operators::{
    op_smooth_intersect_with, op_smooth_subtract_with, op_smooth_union_with, SmoothKind,
};
use sdf_core::primitives::{
    sd_box, sd_capped_cylinder, sd_capsule, sd_cone, sd_cylinder, sd_ellipsoid, sd_hex_prism,
    sd_octahedron, sd_plane, sd_plane_normal, sd_round_box, sd_sphere, sd_torus,
};
use sdf_core::{MaterialId, Sample};

/// A primitive shape with its centre folded in (`c`: evaluate at `p - c`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Prim {
    /// `sd_plane(p, h)`.
    Plane { h: f32 },
    /// `sd_plane_normal(p, n, offset)`.
    PlaneNormal { n: Vec3, offset: f32 },
    /// `sd_sphere(p - c, r)`.
    Sphere { c: Vec3, r: f32 },
    /// `sd_box(p - c, b)`.
    Box { c: Vec3, b: Vec3 },
    /// `sd_round_box(p - c, b, r)`.
    RoundBox { c: Vec3, b: Vec3, r: f32 },
    /// `sd_torus(p - c, major, minor)`.
    Torus { c: Vec3, major: f32, minor: f32 },
    /// `sd_capsule(p, a, b, r)`.
    Capsule { a: Vec3, b: Vec3, r: f32 },
    /// `sd_cylinder(p - c, r)`.
    Cylinder { c: Vec3, r: f32 },
    /// `sd_capped_cylinder(p - c, r, h)`.
    CappedCylinder { c: Vec3, r: f32, h: f32 },
    /// `sd_cone(p - c, r, h)`.
    Cone { c: Vec3, r: f32, h: f32 },
    /// `sd_ellipsoid(p - c, r)`.
    Ellipsoid { c: Vec3, r: Vec3 },
    /// `sd_octahedron(p - c, s)`.
    Octahedron { c: Vec3, s: f32 },
    /// `sd_hex_prism(p - c, h)`.
    HexPrism { c: Vec3, h: Vec2 },
}

impl Prim {
    /// Distance from `p` (the evaluator inlines the same calls per instruction).
    #[inline(always)]
    #[must_use]
    pub fn distance(&self, p: Vec3) -> f32 {
        match *self {
            Prim::Plane { h } => sd_plane(p, h),
            Prim::PlaneNormal { n, offset } => sd_plane_normal(p, n, offset),
            Prim::Sphere { c, r } => sd_sphere(p - c, r),
            Prim::Box { c, b } => sd_box(p - c, b),
            Prim::RoundBox { c, b, r } => sd_round_box(p - c, b, r),
            Prim::Torus { c, major, minor } => sd_torus(p - c, major, minor),
            Prim::Capsule { a, b, r } => sd_capsule(p, a, b, r),
            Prim::Cylinder { c, r } => sd_cylinder(p - c, r),
            Prim::CappedCylinder { c, r, h } => sd_capped_cylinder(p - c, r, h),
            Prim::Cone { c, r, h } => sd_cone(p - c, r, h),
            Prim::Ellipsoid { c, r } => sd_ellipsoid(p - c, r),
            Prim::Octahedron { c, s } => sd_octahedron(p - c, s),
            Prim::HexPrism { c, h } => sd_hex_prism(p - c, h),
        }
    }
}

/// How two samples combine (the material is the sharp operator's choice either way).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Combine {
    /// `min(a, b)`.
    Union,
    /// `max(a, b)`.
    Intersect,
    /// `max(a, -b)`.
    Subtract,
    /// Smooth union of reach `k`.
    SmoothUnion(SmoothKind, f32),
    /// Smooth intersection of reach `k`.
    SmoothIntersect(SmoothKind, f32),
    /// Smooth subtraction of reach `k`.
    SmoothSubtract(SmoothKind, f32),
}

impl Combine {
    /// Combine `a` (below) with `b` (top).
    #[inline(always)]
    #[must_use]
    pub fn apply(self, a: Sample, b: Sample) -> Sample {
        match self {
            Combine::Union => a.union(b),
            Combine::Intersect => {
                if a.distance >= b.distance {
                    a
                } else {
                    b
                }
            }
            Combine::Subtract => {
                if a.distance >= -b.distance {
                    a
                } else {
                    Sample::new(-b.distance, b.material)
                }
            }
            Combine::SmoothUnion(kind, k) => Sample::new(
                op_smooth_union_with(kind, a.distance, b.distance, k),
                a.union(b).material,
            ),
            Combine::SmoothIntersect(kind, k) => Sample::new(
                op_smooth_intersect_with(kind, a.distance, b.distance, k),
                if a.distance >= b.distance {
                    a.material
                } else {
                    b.material
                },
            ),
            Combine::SmoothSubtract(kind, k) => Sample::new(
                op_smooth_subtract_with(kind, a.distance, b.distance, k),
                if a.distance >= -b.distance {
                    a.material
                } else {
                    b.material
                },
            ),
        }
    }
}

/// One instruction. A primitive pushes its sample, or with `u` unions it into the top.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)] // the primitives' fields are those of `Prim`; `m` material, `u` union
pub enum Op {
    Plane {
        h: f32,
        m: MaterialId,
        u: bool,
    },
    PlaneNormal {
        n: Vec3,
        offset: f32,
        m: MaterialId,
        u: bool,
    },
    Sphere {
        c: Vec3,
        r: f32,
        m: MaterialId,
        u: bool,
    },
    Box {
        c: Vec3,
        b: Vec3,
        m: MaterialId,
        u: bool,
    },
    RoundBox {
        c: Vec3,
        b: Vec3,
        r: f32,
        m: MaterialId,
        u: bool,
    },
    Torus {
        c: Vec3,
        major: f32,
        minor: f32,
        m: MaterialId,
        u: bool,
    },
    Capsule {
        a: Vec3,
        b: Vec3,
        r: f32,
        m: MaterialId,
        u: bool,
    },
    Cylinder {
        c: Vec3,
        r: f32,
        m: MaterialId,
        u: bool,
    },
    CappedCylinder {
        c: Vec3,
        r: f32,
        h: f32,
        m: MaterialId,
        u: bool,
    },
    Cone {
        c: Vec3,
        r: f32,
        h: f32,
        m: MaterialId,
        u: bool,
    },
    Ellipsoid {
        c: Vec3,
        r: Vec3,
        m: MaterialId,
        u: bool,
    },
    Octahedron {
        c: Vec3,
        s: f32,
        m: MaterialId,
        u: bool,
    },
    HexPrism {
        c: Vec3,
        h: Vec2,
        m: MaterialId,
        u: bool,
    },
    /// Pop the top, combine it into the new top.
    Combine(Combine),
    /// Negate the top distance (complement).
    Negate,
    /// Subtract a radius from the top distance (rounding).
    Offset(f32),
    /// Multiply the top distance (undoing a scale).
    MulDist(f32),
    /// Save the point, then move it by `-v`.
    Translate(Vec3),
    /// Save the point, then turn it by the inverse rotation.
    Rotate(Mat3),
    /// Save the point, then scale it by `1 / s` per axis.
    Scale(Vec3),
    /// Save the point, then fold it into the repetition cell.
    Repeat(Vec3),
    /// Save the point, then fold it into the limited repetition cell.
    RepeatLimited(Vec3, Vec3),
    /// Restore the saved point.
    PopPoint,
    /// Restore the saved point, then pop the top and union it into the new top.
    PopUnion,
    /// Add the wobble at the current point to the top distance and divide by its Lipschitz
    /// bound: `(d + amp · Π sin(freq · p_i + phase_i)) / lipschitz`.
    Wobble {
        /// Amplitude.
        amp: f32,
        /// Spatial frequency.
        freq: f32,
        /// Phase per axis (speed × time, set by [`super::Program::set_time`]).
        phase: Vec3,
        /// `1 + amp · freq · √3`.
        lipschitz: f32,
    },
    /// If the top distance (a bound) is beyond `margin`, jump to `skip` keeping it; else pop it.
    Bound {
        /// Margin.
        margin: f32,
        /// Index of the instruction after the bounded subtree.
        skip: u32,
    },
}

impl Prim {
    /// The instruction that pushes this primitive with material `m` (or unions it into the
    /// top, with `u`).
    #[must_use]
    pub fn op(self, m: MaterialId, u: bool) -> Op {
        match self {
            Prim::Plane { h } => Op::Plane { h, m, u },
            Prim::PlaneNormal { n, offset } => Op::PlaneNormal { n, offset, m, u },
            Prim::Sphere { c, r } => Op::Sphere { c, r, m, u },
            Prim::Box { c, b } => Op::Box { c, b, m, u },
            Prim::RoundBox { c, b, r } => Op::RoundBox { c, b, r, m, u },
            Prim::Torus { c, major, minor } => Op::Torus {
                c,
                major,
                minor,
                m,
                u,
            },
            Prim::Capsule { a, b, r } => Op::Capsule { a, b, r, m, u },
            Prim::Cylinder { c, r } => Op::Cylinder { c, r, m, u },
            Prim::CappedCylinder { c, r, h } => Op::CappedCylinder { c, r, h, m, u },
            Prim::Cone { c, r, h } => Op::Cone { c, r, h, m, u },
            Prim::Ellipsoid { c, r } => Op::Ellipsoid { c, r, m, u },
            Prim::Octahedron { c, s } => Op::Octahedron { c, s, m, u },
            Prim::HexPrism { c, h } => Op::HexPrism { c, h, m, u },
        }
    }
}

impl Op {
    /// For a primitive that pushes: the same primitive unioning into the top instead.
    #[must_use]
    pub fn into_union(self) -> Option<Op> {
        let mut op = self;
        match &mut op {
            Op::Plane { u, .. }
            | Op::PlaneNormal { u, .. }
            | Op::Sphere { u, .. }
            | Op::Box { u, .. }
            | Op::RoundBox { u, .. }
            | Op::Torus { u, .. }
            | Op::Capsule { u, .. }
            | Op::Cylinder { u, .. }
            | Op::CappedCylinder { u, .. }
            | Op::Cone { u, .. }
            | Op::Ellipsoid { u, .. }
            | Op::Octahedron { u, .. }
            | Op::HexPrism { u, .. }
                if !*u =>
            {
                *u = true;
                Some(op)
            }
            _ => None,
        }
    }

    /// Whether this is a primitive (pushing when `u` is false).
    #[must_use]
    pub(super) fn pushes(&self) -> Option<bool> {
        match *self {
            Op::Plane { u, .. }
            | Op::PlaneNormal { u, .. }
            | Op::Sphere { u, .. }
            | Op::Box { u, .. }
            | Op::RoundBox { u, .. }
            | Op::Torus { u, .. }
            | Op::Capsule { u, .. }
            | Op::Cylinder { u, .. }
            | Op::CappedCylinder { u, .. }
            | Op::Cone { u, .. }
            | Op::Ellipsoid { u, .. }
            | Op::Octahedron { u, .. }
            | Op::HexPrism { u, .. } => Some(!u),
            _ => None,
        }
    }
}
