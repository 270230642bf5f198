//! The shape tree: primitives, operators, transforms, with their fields.

use serde::Deserialize;

use super::V3;

/// Which smooth minimum a smooth operator uses (`sdf_core::operators::SmoothKind`).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum SmoothKindDef {
    /// iq's quadratic polynomial (default).
    #[default]
    Quadratic,
    /// iq's cubic polynomial.
    Cubic,
    /// iq's exponential.
    Exponential,
    /// iq's root.
    Root,
    /// hg_sdf's round fillet.
    Round,
    /// hg_sdf's chamfer.
    Chamfer,
}

/// A smooth blend: `(kind: Quadratic, k: 0.2)`.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct SmoothDef {
    /// The smooth minimum (default `Quadratic`).
    #[serde(default)]
    pub kind: SmoothKindDef,
    /// Reach of the blend (0 is sharp).
    pub k: f32,
}

/// One node of the shape tree: a primitive, an operator, or a transform of a subtree.
///
/// Primitives take `at` (their centre, default the origin) and `material` (a material name;
/// default: inherited from the nearest enclosing node that names one, else `default`).
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
#[allow(missing_docs)] // the fields are documented in docs/scene-format.md
pub enum Node {
    /// Plane `y = height` (or `dot(p, normal) + offset = 0` with `normal`). Exact.
    Plane {
        #[serde(default)]
        height: f32,
        #[serde(default)]
        normal: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Sphere. Exact.
    Sphere {
        radius: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Box with half extents `half`. Exact.
    Box {
        half: V3,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Box with half extents `half` and edges rounded by `radius`. Exact.
    RoundBox {
        half: V3,
        radius: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Torus in the xz plane. Exact.
    Torus {
        major: f32,
        minor: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Segment `a`–`b` thickened by `radius`. Exact.
    Capsule {
        a: V3,
        b: V3,
        radius: f32,
        #[serde(default)]
        material: Option<String>,
    },
    /// Infinite cylinder around the y axis. Exact.
    Cylinder {
        radius: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Cylinder around y with flat caps at `±half_height`. Exact.
    CappedCylinder {
        radius: f32,
        half_height: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Cone, tip at the centre pointing up, base of `radius` at `-height`. Exact.
    Cone {
        radius: f32,
        height: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Ellipsoid with semi-axes `radii`. Bound.
    Ellipsoid {
        radii: V3,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Octahedron `|x|+|y|+|z| = size`. Exact.
    Octahedron {
        size: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Hexagonal prism along z. Exact.
    HexPrism {
        apothem: f32,
        half_length: f32,
        #[serde(default)]
        at: Option<V3>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Union of `shapes` (folded left to right), sharp or smooth.
    Union {
        shapes: Vec<Node>,
        #[serde(default)]
        smooth: Option<SmoothDef>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Intersection of `shapes`, sharp or smooth.
    Intersect {
        shapes: Vec<Node>,
        #[serde(default)]
        smooth: Option<SmoothDef>,
        #[serde(default)]
        material: Option<String>,
    },
    /// `keep` with `remove` cut out, sharp or smooth.
    Subtract {
        keep: Box<Node>,
        remove: Box<Node>,
        #[serde(default)]
        smooth: Option<SmoothDef>,
        #[serde(default)]
        material: Option<String>,
    },
    /// The complement: inside and outside swapped (`-d`), e.g. a room's walls.
    Invert {
        shape: Box<Node>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Rounded: `d - radius` (grows the shape by `radius`).
    Round { radius: f32, shape: Box<Node> },
    /// Moved by `by`.
    Translate { by: V3, shape: Box<Node> },
    /// Turned by `degrees` about `axis`.
    Rotate {
        axis: V3,
        degrees: f32,
        shape: Box<Node>,
    },
    /// Turned by Euler angles in degrees: about x, then y, then z.
    RotateEuler { degrees: V3, shape: Box<Node> },
    /// Scaled uniformly by `factor` (distance multiplied back by `factor`: stays exact/bound).
    Scale { factor: f32, shape: Box<Node> },
    /// Scaled by `factors` per axis: a bound, the distance multiplied by the smallest factor.
    ScaleXyz { factors: V3, shape: Box<Node> },
    /// Domain repetition with `period` (0 on an axis: not repeated); `count` limits the copies
    /// to cells `-n..=n` per axis.
    Repeat {
        period: V3,
        #[serde(default)]
        count: Option<(u32, u32, u32)>,
        shape: Box<Node>,
    },
    /// `shape` evaluated only where `bound` (which must contain it) is nearer than `margin`;
    /// farther away `bound`'s distance stands in. A speed-up that keeps the distance a bound.
    Bounded {
        bound: Box<Node>,
        margin: f32,
        shape: Box<Node>,
        #[serde(default)]
        material: Option<String>,
    },
    /// Displaced by `amplitude · sin(f x + s.x t) sin(f y + s.y t) sin(f z + s.z t)` and
    /// divided by its Lipschitz bound `1 + amplitude · frequency · √3`.
    Wobble {
        amplitude: f32,
        frequency: f32,
        #[serde(default)]
        speed: V3,
        shape: Box<Node>,
    },
    /// Moved by `amplitude · sin(speed · t)` over animation time `t`.
    Oscillate {
        amplitude: V3,
        speed: f32,
        shape: Box<Node>,
    },
}
