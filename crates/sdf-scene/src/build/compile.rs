//! The shape-tree compiler: nodes to instructions, materials resolved by name.

use std::collections::HashMap;

use glam::{Mat3, Vec2, Vec3};
use sdf_core::operators::SmoothKind;
use sdf_core::MaterialId;

use super::check::{
    err, finite, in_range, join, non_negative, point, positive, sizes, unit_dir, v3, R,
};
use super::{MAX_COORD, MAX_DEPTH, MAX_NODES, MAX_REPEAT};
use crate::format::{Node, SmoothDef, SmoothKindDef, V3};
use crate::program::{Animation, Combine, Op, Prim};

fn smooth_kind(k: SmoothKindDef) -> SmoothKind {
    match k {
        SmoothKindDef::Quadratic => SmoothKind::Quadratic,
        SmoothKindDef::Cubic => SmoothKind::Cubic,
        SmoothKindDef::Exponential => SmoothKind::Exponential,
        SmoothKindDef::Root => SmoothKind::Root,
        SmoothKindDef::Round => SmoothKind::Round,
        SmoothKindDef::Chamfer => SmoothKind::Chamfer,
    }
}

/// The shape-tree compiler.
pub(super) struct Compiler<'a> {
    /// Material ids by name.
    pub(super) names: &'a HashMap<String, MaterialId>,
    /// The instructions so far.
    pub(super) ops: Vec<Op>,
    /// The time-dependent instructions so far.
    pub(super) animations: Vec<Animation>,
    /// Nodes compiled so far.
    pub(super) nodes: usize,
    /// A bounded subtree ends here: the leaf before it must not be merged with what follows.
    pub(super) no_merge_at: usize,
}

impl Compiler<'_> {
    fn material(&self, path: &str, name: &Option<String>, inherited: MaterialId) -> R<MaterialId> {
        match name {
            None => Ok(inherited),
            Some(n) => self.names.get(n).copied().map_or_else(
                || {
                    let mut known: Vec<&str> = self.names.keys().map(String::as_str).collect();
                    known.sort_unstable();
                    err(
                        &join(path, "material"),
                        format!(
                            "no material named `{n}` (defined: {})",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                },
                Ok,
            ),
        }
    }

    /// Emit `c`, fused into the instruction before it where that is the same computation.
    pub(super) fn combine(&mut self, c: Combine) {
        if c == Combine::Union && self.ops.len() != self.no_merge_at {
            if let Some(op) = self.ops.last().and_then(|op| op.into_union()) {
                *self.ops.last_mut().expect("just read") = op;
                return;
            }
            if self.ops.last() == Some(&Op::PopPoint) {
                *self.ops.last_mut().expect("just read") = Op::PopUnion;
                return;
            }
        }
        self.ops.push(Op::Combine(c));
    }

    fn smooth(&self, path: &str, s: &Option<SmoothDef>) -> R<Option<(SmoothKind, f32)>> {
        match s {
            None => Ok(None),
            Some(s) => {
                let k = non_negative(&join(&join(path, "smooth"), "k"), s.k)?;
                Ok(Some((smooth_kind(s.kind), k)))
            }
        }
    }

    /// A primitive node (with the extra centre `offset` of an enclosing translate, used only
    /// when the primitive has no `at` of its own); `None` for other nodes.
    fn prim(
        &self,
        n: &Node,
        path: &str,
        offset: Option<Vec3>,
    ) -> R<Option<(Prim, Option<String>)>> {
        let f = |field: &str| join(path, field);
        let centre = |at: &Option<V3>| -> R<Vec3> {
            match (at, offset) {
                (Some(a), _) => point(&f("at"), *a),
                (None, Some(o)) => Ok(o),
                (None, None) => Ok(Vec3::ZERO),
            }
        };
        let fusable = |at: &Option<V3>| offset.is_none() || at.is_none();
        let p = match n {
            Node::Plane {
                height,
                normal,
                material,
            } if offset.is_none() => {
                let h = finite(&f("height"), *height)?;
                let prim = match normal {
                    None => Prim::Plane { h },
                    Some(nv) => Prim::PlaneNormal {
                        n: unit_dir(&f("normal"), *nv)?,
                        offset: -h,
                    },
                };
                (prim, material.clone())
            }
            Node::Sphere {
                radius,
                at,
                material,
            } if fusable(at) => (
                Prim::Sphere {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::Box { half, at, material } if fusable(at) => (
                Prim::Box {
                    c: centre(at)?,
                    b: sizes(&f("half"), *half)?,
                },
                material.clone(),
            ),
            Node::RoundBox {
                half,
                radius,
                at,
                material,
            } if fusable(at) => {
                let b = sizes(&f("half"), *half)?;
                let r = non_negative(&f("radius"), *radius)?;
                if r > b.min_element() {
                    return err(
                        &f("radius"),
                        format!(
                            "must be at most the smallest half extent {}, got {r}",
                            b.min_element()
                        ),
                    );
                }
                (
                    Prim::RoundBox {
                        c: centre(at)?,
                        b,
                        r,
                    },
                    material.clone(),
                )
            }
            Node::Torus {
                major,
                minor,
                at,
                material,
            } if fusable(at) => (
                Prim::Torus {
                    c: centre(at)?,
                    major: positive(&f("major"), *major)?,
                    minor: positive(&f("minor"), *minor)?,
                },
                material.clone(),
            ),
            Node::Capsule {
                a,
                b,
                radius,
                material,
            } if offset.is_none() => (
                Prim::Capsule {
                    a: point(&f("a"), *a)?,
                    b: point(&f("b"), *b)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::Cylinder {
                radius,
                at,
                material,
            } if fusable(at) => (
                Prim::Cylinder {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::CappedCylinder {
                radius,
                half_height,
                at,
                material,
            } if fusable(at) => (
                Prim::CappedCylinder {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                    h: positive(&f("half_height"), *half_height)?,
                },
                material.clone(),
            ),
            Node::Cone {
                radius,
                height,
                at,
                material,
            } if fusable(at) => (
                Prim::Cone {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                    h: positive(&f("height"), *height)?,
                },
                material.clone(),
            ),
            Node::Ellipsoid {
                radii,
                at,
                material,
            } if fusable(at) => (
                Prim::Ellipsoid {
                    c: centre(at)?,
                    r: sizes(&f("radii"), *radii)?,
                },
                material.clone(),
            ),
            Node::Octahedron { size, at, material } if fusable(at) => (
                Prim::Octahedron {
                    c: centre(at)?,
                    s: positive(&f("size"), *size)?,
                },
                material.clone(),
            ),
            Node::HexPrism {
                apothem,
                half_length,
                at,
                material,
            } if fusable(at) => (
                Prim::HexPrism {
                    c: centre(at)?,
                    h: Vec2::new(
                        positive(&f("apothem"), *apothem)?,
                        positive(&f("half_length"), *half_length)?,
                    ),
                },
                material.clone(),
            ),
            _ => return Ok(None),
        };
        Ok(Some(p))
    }

    fn leaf(
        &mut self,
        n: &Node,
        path: &str,
        inherited: MaterialId,
        offset: Option<Vec3>,
    ) -> R<bool> {
        match self.prim(n, path, offset)? {
            Some((prim, material)) => {
                let m = self.material(path, &material, inherited)?;
                self.ops.push(prim.op(m, false));
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Compile `n` at `path`, `depth` levels deep, with the material `inherited` from above.
    pub(super) fn node(
        &mut self,
        n: &Node,
        path: &str,
        inherited: MaterialId,
        depth: usize,
    ) -> R<()> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return err(
                path,
                format!("the shape tree has more than {MAX_NODES} nodes"),
            );
        }
        if depth > MAX_DEPTH {
            return err(
                path,
                format!("the shape tree is nested deeper than {MAX_DEPTH} levels"),
            );
        }
        if self.leaf(n, path, inherited, None)? {
            return Ok(());
        }
        let f = |field: &str| join(path, field);
        let d = depth + 1;
        match n {
            Node::Union {
                shapes,
                smooth,
                material,
            }
            | Node::Intersect {
                shapes,
                smooth,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                let union = matches!(n, Node::Union { .. });
                if shapes.is_empty() {
                    return err(&f("shapes"), "needs at least one shape");
                }
                let c = match (self.smooth(path, smooth)?, union) {
                    (None, true) => Combine::Union,
                    (None, false) => Combine::Intersect,
                    (Some((kind, k)), true) => Combine::SmoothUnion(kind, k),
                    (Some((kind, k)), false) => Combine::SmoothIntersect(kind, k),
                };
                for (i, s) in shapes.iter().enumerate() {
                    self.node(s, &format!("{}[{i}]", f("shapes")), m, d)?;
                    if i > 0 {
                        self.combine(c);
                    }
                }
            }
            Node::Subtract {
                keep,
                remove,
                smooth,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                self.node(keep, &f("keep"), m, d)?;
                self.node(remove, &f("remove"), m, d)?;
                self.combine(match self.smooth(path, smooth)? {
                    None => Combine::Subtract,
                    Some((kind, k)) => Combine::SmoothSubtract(kind, k),
                });
            }
            Node::Invert { shape, material } => {
                let m = self.material(path, material, inherited)?;
                self.node(shape, &f("shape"), m, d)?;
                self.ops.push(Op::Negate);
            }
            Node::Round { radius, shape } => {
                let r = non_negative(&f("radius"), *radius)?;
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::Offset(r));
            }
            Node::Translate { by, shape } => {
                let by = point(&f("by"), *by)?;
                // A primitive right under a translate takes the offset as its centre.
                self.nodes += 1;
                if !self.leaf(shape, &f("shape"), inherited, Some(by))? {
                    self.nodes -= 1;
                    self.ops.push(Op::Translate(by));
                    self.node(shape, &f("shape"), inherited, d)?;
                    self.ops.push(Op::PopPoint);
                }
            }
            Node::Rotate {
                axis,
                degrees,
                shape,
            } => {
                let axis = unit_dir(&f("axis"), *axis)?;
                let deg = finite(&f("degrees"), *degrees)?;
                let m = Mat3::from_axis_angle(axis, deg.to_radians()).transpose();
                self.ops.push(Op::Rotate(m));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::RotateEuler { degrees, shape } => {
                let a = point(&f("degrees"), *degrees)?;
                let r = Mat3::from_rotation_z(a.z.to_radians())
                    * Mat3::from_rotation_y(a.y.to_radians())
                    * Mat3::from_rotation_x(a.x.to_radians());
                self.ops.push(Op::Rotate(r.transpose()));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::Scale { factor, shape } => {
                let s = in_range(&f("factor"), *factor, 1e-6, MAX_COORD)?;
                self.ops.push(Op::Scale(Vec3::splat(1.0 / s)));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::MulDist(s));
                self.ops.push(Op::PopPoint);
            }
            Node::ScaleXyz { factors, shape } => {
                for (i, c) in [factors.0, factors.1, factors.2].into_iter().enumerate() {
                    in_range(&format!("{}[{i}]", f("factors")), c, 1e-6, MAX_COORD)?;
                }
                let s = v3(*factors);
                self.ops.push(Op::Scale(Vec3::ONE / s));
                self.node(shape, &f("shape"), inherited, d)?;
                // p / s has gradient at most 1 / min(s): multiplying by min(s) keeps a bound.
                self.ops.push(Op::MulDist(s.min_element()));
                self.ops.push(Op::PopPoint);
            }
            Node::Repeat {
                period,
                count,
                shape,
            } => {
                let p = v3(*period);
                for (i, c) in [p.x, p.y, p.z].into_iter().enumerate() {
                    non_negative(&format!("{}[{i}]", f("period")), c)?;
                }
                if p.max_element() <= 0.0 {
                    return err(&f("period"), "at least one axis needs a period > 0");
                }
                match count {
                    None => self.ops.push(Op::Repeat(p)),
                    Some((x, y, z)) => {
                        for (i, c) in [*x, *y, *z].into_iter().enumerate() {
                            if c > MAX_REPEAT {
                                return err(
                                    &format!("{}[{i}]", f("count")),
                                    format!(
                                        "must be at most {MAX_REPEAT} copies per side, got {c}"
                                    ),
                                );
                            }
                        }
                        let limit = Vec3::new(*x as f32, *y as f32, *z as f32);
                        self.ops.push(Op::RepeatLimited(p, limit));
                    }
                }
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::Bounded {
                bound,
                margin,
                shape,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                let margin = non_negative(&f("margin"), *margin)?;
                self.node(bound, &f("bound"), m, d)?;
                let at = self.ops.len();
                self.ops.push(Op::Bound { margin, skip: 0 });
                self.node(shape, &f("shape"), m, d)?;
                let end = self.ops.len();
                self.ops[at] = Op::Bound {
                    margin,
                    skip: end as u32,
                };
                self.no_merge_at = end;
            }
            Node::Wobble {
                amplitude,
                frequency,
                speed,
                shape,
            } => {
                let amp = non_negative(&f("amplitude"), *amplitude)?;
                let freq = non_negative(&f("frequency"), *frequency)?;
                let speed = point(&f("speed"), *speed)?;
                self.node(shape, &f("shape"), inherited, d)?;
                let lipschitz = 1.0 + amp * freq * 3f32.sqrt();
                self.animations.push(Animation::Wobble {
                    op: self.ops.len(),
                    speed,
                });
                self.ops.push(Op::Wobble {
                    amp,
                    freq,
                    phase: Vec3::ZERO,
                    lipschitz,
                });
            }
            Node::Oscillate {
                amplitude,
                speed,
                shape,
            } => {
                let amplitude = point(&f("amplitude"), *amplitude)?;
                let speed = finite(&f("speed"), *speed)?;
                self.animations.push(Animation::Oscillate {
                    op: self.ops.len(),
                    amplitude,
                    speed,
                });
                self.ops.push(Op::Translate(Vec3::ZERO));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            // Primitives were compiled by `leaf` above.
            _ => unreachable!("every primitive is a leaf"),
        }
        Ok(())
    }
}
