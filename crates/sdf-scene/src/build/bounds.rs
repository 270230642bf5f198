//! Boxes around shape trees, so a file's scene can march less as the chapters' scenes do
//! ([`sdf_core::accel`]): the floor plane analytically, a box around everything else.
//!
//! [`aabb`] is conservative: every surface point of the node lies inside the box it returns,
//! or it returns `None` (unbounded: planes, infinite cylinders and repetitions, complements).
//! Smooth unions are grown by their blend width `k` (every smooth minimum of the catalogue
//! lies within `k` of the sharp one); intersections and subtractions only remove, so their
//! operands bound them; rotations are bounded both ways round, so the box holds whichever
//! sense the operator turns in.

use glam::{Mat3, Vec3};
use sdf_core::accel::{Aabb, Layout};

use crate::format::{Node, V3};

fn v(t: V3) -> Vec3 {
    Vec3::new(t.0, t.1, t.2)
}

fn at(c: &Option<V3>, half: Vec3) -> Option<Aabb> {
    let c = c.map(v).unwrap_or(Vec3::ZERO);
    let half = half.abs();
    half.is_finite().then(|| Aabb::new(c - half, c + half))
}

fn corners(b: &Aabb) -> [Vec3; 8] {
    std::array::from_fn(|i| {
        Vec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        )
    })
}

fn rotated(b: Aabb, m: Mat3) -> Aabb {
    let mut out: Option<Aabb> = None;
    for m in [m, m.transpose()] {
        for c in corners(&b) {
            let p = m * c;
            let one = Aabb::new(p, p);
            out = Some(out.map_or(one, |o| o.union(one)));
        }
    }
    out.unwrap_or(b)
}

fn union_all(shapes: &[Node]) -> Option<Aabb> {
    let mut out: Option<Aabb> = None;
    for s in shapes {
        let b = aabb(s)?;
        out = Some(out.map_or(b, |o| o.union(b)));
    }
    out
}

/// A box holding every surface point of `node`, or `None` when it is unbounded.
#[must_use]
pub fn aabb(node: &Node) -> Option<Aabb> {
    let b = match node {
        Node::Plane { .. } | Node::Cylinder { .. } | Node::Invert { .. } => return None,
        Node::Sphere { radius, at: c, .. } => at(c, Vec3::splat(*radius))?,
        Node::Box { half, at: c, .. } | Node::RoundBox { half, at: c, .. } => at(c, v(*half))?,
        Node::Torus {
            major,
            minor,
            at: c,
            ..
        } => at(c, Vec3::new(major + minor, *minor, major + minor))?,
        Node::Capsule { a, b, radius, .. } => {
            let (a, b) = (v(*a), v(*b));
            Aabb::new(a.min(b), a.max(b)).grown(radius.abs())
        }
        Node::CappedCylinder {
            radius,
            half_height,
            at: c,
            ..
        } => at(c, Vec3::new(*radius, *half_height, *radius))?,
        Node::Cone {
            radius,
            height,
            at: c,
            ..
        } => {
            let c = c.map(v).unwrap_or(Vec3::ZERO);
            let (r, h) = (radius.abs(), height.abs());
            Aabb::new(c - Vec3::new(r, h, r), c + Vec3::new(r, 0.0, r))
        }
        Node::Ellipsoid { radii, at: c, .. } => at(c, v(*radii))?,
        Node::Octahedron { size, at: c, .. } => at(c, Vec3::splat(*size))?,
        Node::HexPrism {
            apothem,
            half_length,
            at: c,
            ..
        } => {
            let r = apothem.abs() * 2.0 / 3f32.sqrt();
            at(c, Vec3::new(r, r, *half_length))?
        }
        Node::Union { shapes, smooth, .. } => {
            let b = union_all(shapes)?;
            b.grown(smooth.as_ref().map_or(0.0, |s| s.k.abs()))
        }
        Node::Intersect { shapes, .. } => {
            // Each operand bounds the intersection; the first bounded one will do.
            shapes.iter().find_map(aabb)?
        }
        Node::Subtract { keep, .. } => aabb(keep)?,
        Node::Round { radius, shape } => aabb(shape)?.grown(radius.max(0.0)),
        Node::Translate { by, shape } => {
            let b = aabb(shape)?;
            Aabb::new(b.min + v(*by), b.max + v(*by))
        }
        Node::Rotate {
            axis,
            degrees,
            shape,
        } => {
            let axis = v(*axis).try_normalize()?;
            rotated(
                aabb(shape)?,
                Mat3::from_axis_angle(axis, degrees.to_radians()),
            )
        }
        Node::RotateEuler { degrees, shape } => {
            let a = v(*degrees);
            let m = Mat3::from_rotation_z(a.z.to_radians())
                * Mat3::from_rotation_y(a.y.to_radians())
                * Mat3::from_rotation_x(a.x.to_radians());
            rotated(aabb(shape)?, m)
        }
        Node::Scale { factor, shape } => {
            let b = aabb(shape)?;
            let (p, q) = (b.min * *factor, b.max * *factor);
            Aabb::new(p.min(q), p.max(q))
        }
        Node::ScaleXyz { factors, shape } => {
            let b = aabb(shape)?;
            let (p, q) = (b.min * v(*factors), b.max * v(*factors));
            Aabb::new(p.min(q), p.max(q))
        }
        Node::Repeat {
            period,
            count,
            shape,
        } => {
            let b = aabb(shape)?;
            let period = v(*period).abs();
            let n = match count {
                Some((x, y, z)) => Vec3::new(*x as f32, *y as f32, *z as f32),
                // Infinite repetition is unbounded along every repeated axis.
                None if period == Vec3::ZERO => Vec3::ZERO,
                None => return None,
            };
            // The copies sit at cells -n..=n; a shape wider than its cell is cut at the cell
            // border, which only removes.
            let reach = period * n;
            Aabb::new(b.min - reach, b.max + reach)
        }
        Node::Bounded { bound, shape, .. } => aabb(shape).or_else(|| aabb(bound))?,
        Node::Wobble {
            amplitude, shape, ..
        } => aabb(shape)?.grown(amplitude.abs()),
        Node::Oscillate {
            amplitude, shape, ..
        } => {
            let b = aabb(shape)?;
            let a = v(*amplitude).abs();
            Aabb::new(b.min - a, b.max + a)
        }
    };
    (b.min.is_finite() && b.max.is_finite()).then_some(b)
}

/// The layout of a scene's top-level shapes (united): one horizontal plane (`normal` unset
/// or `(0, 1, 0)`) as the floor, and a box around all the others; `None` when another shape
/// is unbounded or there is more than one plane.
#[must_use]
pub fn layout(shapes: &[Node]) -> Option<Layout> {
    let mut floor = None;
    let mut bounds: Option<Aabb> = None;
    for s in shapes {
        match s {
            Node::Plane { height, normal, .. }
                if floor.is_none() && normal.map_or(true, |n| n == (0.0, 1.0, 0.0)) =>
            {
                floor = Some(*height);
            }
            other => {
                let b = aabb(other)?;
                bounds = Some(bounds.map_or(b, |o| o.union(b)));
            }
        }
    }
    Some(Layout {
        floor,
        bounds: bounds?.grown(0.01),
    })
}
