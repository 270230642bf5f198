//! The compiled scene: a flat instruction list run by one tight `match` loop.
//!
//! A shape tree from a file is compiled once ([`crate::build`]) into [`Op`]s in postfix
//! order: leaves push a [`Sample`] (distance and material), operators pop two and push one,
//! point transforms save the point on a small point stack and restore it after their subtree.
//! Both stacks are fixed-size arrays on the machine stack ([`STACK`] entries, checked at
//! compile time), so an evaluation allocates nothing and dispatches once per instruction —
//! this is the one interpreter in the workspace; it is not `dyn` per primitive. A primitive's
//! centre is folded into its instruction, and a primitive followed by a union becomes one
//! instruction that unions into the top of the stack.
//!
//! Animation time enters only through [`Program::set_time`], which rewrites the phases of the
//! time-dependent instructions, so the hot loop never sees `t`.

use glam::{Mat3, Vec2, Vec3};
use sdf_core::operators::{
    op_repeat, op_repeat_limited, op_smooth_intersect_with, op_smooth_subtract_with,
    op_smooth_union_with, SmoothKind,
};
use sdf_core::primitives::{
    sd_box, sd_capped_cylinder, sd_capsule, sd_cone, sd_cylinder, sd_ellipsoid, sd_hex_prism,
    sd_octahedron, sd_plane, sd_plane_normal, sd_round_box, sd_sphere, sd_torus,
};
use sdf_core::{MaterialId, Sample, Sdf};

/// Capacity of each evaluation stack; the compiler rejects trees that would need more.
pub const STACK: usize = 32;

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
        /// Phase per axis (speed × time, set by [`Program::set_time`]).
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
    fn pushes(&self) -> Option<bool> {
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

/// A time-dependent instruction and how its parameter follows the time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Animation {
    /// `ops[i]` is `Translate(amplitude · sin(speed · t))`.
    Oscillate {
        /// Instruction index.
        op: usize,
        /// Amplitude per axis.
        amplitude: Vec3,
        /// Angular speed.
        speed: f32,
    },
    /// `ops[i]` is a `Wobble` with `phase = speed · t`.
    Wobble {
        /// Instruction index.
        op: usize,
        /// Phase speed per axis.
        speed: Vec3,
    },
}

/// A compiled shape tree; implements [`Sdf`] with materials.
#[derive(Clone, Debug, PartialEq)]
pub struct Program {
    /// The instructions in evaluation order.
    pub ops: Vec<Op>,
    /// The time-dependent instructions.
    pub animations: Vec<Animation>,
    /// Animation time last set.
    pub time: f32,
    /// Entries each evaluation stack needs, rounded up to 4, 8 or [`STACK`]: the evaluator
    /// zeroes only that many.
    pub stack: usize,
}

impl Program {
    /// Set the animation time: rewrites the time-dependent instructions' parameters.
    pub fn set_time(&mut self, t: f32) {
        self.time = t;
        for a in &self.animations {
            match *a {
                Animation::Oscillate {
                    op,
                    amplitude,
                    speed,
                } => self.ops[op] = Op::Translate(amplitude * (speed * t).sin()),
                Animation::Wobble { op, speed } => {
                    if let Op::Wobble { phase, .. } = &mut self.ops[op] {
                        *phase = Vec3::new(speed.x * t, speed.y * t, speed.z * t);
                    }
                }
            }
        }
    }

    /// The most stack entries an evaluation uses (values, points); the compiler keeps both
    /// within [`STACK`].
    #[must_use]
    pub fn stack_depth(&self) -> (usize, usize) {
        let (mut v, mut pts, mut vmax, mut pmax) = (0usize, 0usize, 0usize, 0usize);
        for op in &self.ops {
            match op {
                Op::Combine(_) => v = v.saturating_sub(1),
                Op::Translate(_)
                | Op::Rotate(_)
                | Op::Scale(_)
                | Op::Repeat(_)
                | Op::RepeatLimited(..) => pts += 1,
                Op::PopPoint => pts = pts.saturating_sub(1),
                Op::PopUnion => {
                    pts = pts.saturating_sub(1);
                    v = v.saturating_sub(1);
                }
                // The bound's value is popped on the path that evaluates the subtree.
                Op::Bound { .. } => v = v.saturating_sub(1),
                other => {
                    if other.pushes() == Some(true) {
                        v += 1;
                    }
                }
            }
            vmax = vmax.max(v);
            pmax = pmax.max(pts);
        }
        (vmax, pmax)
    }

    /// Evaluate at `p`: distance and material.
    #[inline]
    #[must_use]
    pub fn eval(&self, p: Vec3) -> Sample {
        match self.stack {
            4 => self.run::<4, Sample>(p),
            8 => self.run::<8, Sample>(p),
            _ => self.run::<STACK, Sample>(p),
        }
    }

    /// Evaluate at `p`: the distance alone (no material bookkeeping; the same distance as
    /// [`Self::eval`]).
    #[inline]
    #[must_use]
    pub fn eval_distance(&self, p: Vec3) -> f32 {
        match self.stack {
            4 => self.run::<4, f32>(p),
            8 => self.run::<8, f32>(p),
            _ => self.run::<STACK, f32>(p),
        }
    }

    /// The interpreter with stacks of `N` entries (a power of two, at least the program's
    /// depth). The top of the value stack lives in `acc`; `values` holds the entries below it.
    #[inline(always)]
    fn run<const N: usize, V: Value>(&self, p0: Vec3) -> V {
        let mut values = [V::EMPTY; N];
        let mut points = [Vec3::ZERO; N];
        let (mut vs, mut ps) = (0usize, 0usize);
        let mut acc = V::EMPTY;
        let mut p = p0;
        let ops = &self.ops[..];
        let mut pc = 0;
        while let Some(op) = ops.get(pc) {
            pc += 1;
            let (d, m, u) = match *op {
                Op::Plane { h, m, u } => (sd_plane(p, h), m, u),
                Op::PlaneNormal { n, offset, m, u } => (sd_plane_normal(p, n, offset), m, u),
                Op::Sphere { c, r, m, u } => (sd_sphere(p - c, r), m, u),
                Op::Box { c, b, m, u } => (sd_box(p - c, b), m, u),
                Op::RoundBox { c, b, r, m, u } => (sd_round_box(p - c, b, r), m, u),
                Op::Torus {
                    c,
                    major,
                    minor,
                    m,
                    u,
                } => (sd_torus(p - c, major, minor), m, u),
                Op::Capsule { a, b, r, m, u } => (sd_capsule(p, a, b, r), m, u),
                Op::Cylinder { c, r, m, u } => (sd_cylinder(p - c, r), m, u),
                Op::CappedCylinder { c, r, h, m, u } => (sd_capped_cylinder(p - c, r, h), m, u),
                Op::Cone { c, r, h, m, u } => (sd_cone(p - c, r, h), m, u),
                Op::Ellipsoid { c, r, m, u } => (sd_ellipsoid(p - c, r), m, u),
                Op::Octahedron { c, s, m, u } => (sd_octahedron(p - c, s), m, u),
                Op::HexPrism { c, h, m, u } => (sd_hex_prism(p - c, h), m, u),
                Op::Combine(c) => {
                    vs = vs.wrapping_sub(1);
                    acc = V::combine(c, values[vs & (N - 1)], acc);
                    continue;
                }
                Op::Negate => {
                    acc.set(-acc.d());
                    continue;
                }
                Op::Offset(r) => {
                    acc.set(acc.d() - r);
                    continue;
                }
                Op::MulDist(s) => {
                    acc.set(acc.d() * s);
                    continue;
                }
                Op::Translate(v) => {
                    points[ps & (N - 1)] = p;
                    ps += 1;
                    p -= v;
                    continue;
                }
                Op::Rotate(r) => {
                    points[ps & (N - 1)] = p;
                    ps += 1;
                    p = r * p;
                    continue;
                }
                Op::Scale(inv) => {
                    points[ps & (N - 1)] = p;
                    ps += 1;
                    p *= inv;
                    continue;
                }
                Op::Repeat(period) => {
                    points[ps & (N - 1)] = p;
                    ps += 1;
                    p = op_repeat(p, period);
                    continue;
                }
                Op::RepeatLimited(period, limit) => {
                    points[ps & (N - 1)] = p;
                    ps += 1;
                    p = op_repeat_limited(p, period, limit);
                    continue;
                }
                Op::PopPoint => {
                    ps = ps.wrapping_sub(1);
                    p = points[ps & (N - 1)];
                    continue;
                }
                Op::PopUnion => {
                    ps = ps.wrapping_sub(1);
                    p = points[ps & (N - 1)];
                    vs = vs.wrapping_sub(1);
                    acc = values[vs & (N - 1)].union(acc);
                    continue;
                }
                Op::Wobble {
                    amp,
                    freq,
                    phase,
                    lipschitz,
                } => {
                    let w = amp
                        * (freq * p.x + phase.x).sin()
                        * (freq * p.y + phase.y).sin()
                        * (freq * p.z + phase.z).sin();
                    acc.set((acc.d() + w) / lipschitz);
                    continue;
                }
                Op::Bound { margin, skip } => {
                    if acc.d() > margin {
                        pc = skip as usize;
                    } else {
                        vs = vs.wrapping_sub(1);
                        acc = values[vs & (N - 1)];
                    }
                    continue;
                }
            };
            let s = V::new(d, m);
            if u {
                acc = acc.union(s);
            } else {
                values[vs & (N - 1)] = acc;
                vs += 1;
                acc = s;
            }
        }
        acc
    }
}

/// What the value stack holds: a [`Sample`] (distance and material) or a bare distance.
/// Both follow the same choices, so they give the same distance.
trait Value: Copy {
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

impl Sdf for Program {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.eval_distance(p)
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        self.eval(p)
    }
}
