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

//!
//! `ops.rs` has the instructions and primitives, `value.rs` how values combine.

mod ops;
mod value;

use glam::Vec3;
use sdf_core::operators::{op_repeat, op_repeat_limited};
use sdf_core::primitives::{
    sd_box, sd_capped_cylinder, sd_capsule, sd_cone, sd_cylinder, sd_ellipsoid, sd_hex_prism,
    sd_octahedron, sd_plane, sd_plane_normal, sd_round_box, sd_sphere, sd_torus,
};
use sdf_core::{Sample, Sdf};

pub use ops::{Combine, Op, Prim};
use value::Value;

/// Capacity of each evaluation stack; the compiler rejects trees that would need more.
pub const STACK: usize = 32;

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
    /// The floor and the box around the other top-level shapes, when the file's shapes allow
    /// one (`build::bounds`): renderers then march less, as with the chapters' scenes.
    pub layout: Option<sdf_core::accel::Layout>,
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
                    // The mirror room's wobble, the same polynomial sines bit for bit.
                    let w = sdf_core::scenes::MirrorRoom::wobble(p, amp, freq, phase);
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

impl Sdf for Program {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.eval_distance(p)
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        self.eval(p)
    }

    #[inline]
    fn layout(&self) -> Option<sdf_core::accel::Layout> {
        self.layout
    }
}
