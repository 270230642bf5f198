//! 3D distance functions (slide ⑤ "Beispiele für Objekte" and Inigo Quilez's catalogue).
//!
//! Every shape is centred at the origin with y up; move or rotate it by transforming the point
//! before the call (`sd_sphere(p - centre, r)`). Each doc comment gives the formula and says
//! whether the result is **exact** (the Euclidean distance to the surface, inside and outside)
//! or a **bound** (never larger than the true distance, so sphere tracing cannot overshoot, but
//! it may take more steps). All functions are total: degenerate sizes (zero radius, zero
//! extent) give a finite result, never NaN.

use glam::{Vec2, Vec3, Vec3Swizzles};

/// Horizontal plane `y = height` with normal +y: `p.y - height`. **Exact.**
#[inline]
#[must_use]
pub fn sd_plane(p: Vec3, height: f32) -> f32 {
    p.y - height
}

/// Plane through the points `x` with `dot(x, n) + offset = 0`; `n` must be unit length:
/// `dot(p, n) + offset`. **Exact** (for unit `n`).
#[inline]
#[must_use]
pub fn sd_plane_normal(p: Vec3, n: Vec3, offset: f32) -> f32 {
    p.dot(n) + offset
}

/// Sphere of radius `r`: `length(p) - r`. **Exact.**
#[inline]
#[must_use]
pub fn sd_sphere(p: Vec3, r: f32) -> f32 {
    p.length() - r
}

/// Infinite cylinder of radius `r` around the y axis: `length(p.xz) - r`. **Exact.**
#[inline]
#[must_use]
pub fn sd_cylinder(p: Vec3, r: f32) -> f32 {
    p.xz().length() - r
}

/// Box with half extents `b`: with `q = |p| - b`,
/// `length(max(q, 0)) + min(max(q.x, q.y, q.z), 0)`. **Exact** (signed: negative inside).
///
/// The slide writes only the outside part, `length(max(|p| - b, 0))`, which is zero everywhere
/// inside; the `min(max(..), 0)` term makes it signed.
#[inline]
#[must_use]
pub fn sd_box(p: Vec3, b: Vec3) -> f32 {
    let q = p.abs() - b;
    q.max(Vec3::ZERO).length() + q.max_element().min(0.0)
}

/// Box with half extents `b` whose edges are rounded by radius `r` (`0 <= r <= min(b)`):
/// `sd_box(p, b - r) - r`. **Exact.** The outer size stays `b`.
#[inline]
#[must_use]
pub fn sd_round_box(p: Vec3, b: Vec3, r: f32) -> f32 {
    sd_box(p, b - Vec3::splat(r)) - r
}

/// Torus in the xz plane with major radius `major` (centre to tube centre) and tube radius
/// `minor`: `length(vec2(length(p.xz) - major, p.y)) - minor`. **Exact.**
#[inline]
#[must_use]
pub fn sd_torus(p: Vec3, major: f32, minor: f32) -> f32 {
    Vec2::new(p.xz().length() - major, p.y).length() - minor
}

/// Capsule: the segment `a`–`b` thickened by radius `r`. With `h = clamp(dot(p-a, b-a) /
/// dot(b-a, b-a), 0, 1)`: `length(p - a - (b-a) h) - r`. **Exact.** `a == b` is a sphere.
#[inline]
#[must_use]
pub fn sd_capsule(p: Vec3, a: Vec3, b: Vec3, r: f32) -> f32 {
    let pa = p - a;
    let ba = b - a;
    let len2 = ba.length_squared();
    let h = if len2 > 0.0 {
        (pa.dot(ba) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (pa - ba * h).length() - r
}

/// Cylinder around the y axis with radius `r` and half height `h` (flat caps at `y = ±h`):
/// with `d = |(length(p.xz), p.y)| - (r, h)`, `min(max(d.x, d.y), 0) + length(max(d, 0))`.
/// **Exact.**
#[inline]
#[must_use]
pub fn sd_capped_cylinder(p: Vec3, r: f32, h: f32) -> f32 {
    let d = Vec2::new(p.xz().length(), p.y).abs() - Vec2::new(r, h);
    d.max_element().min(0.0) + d.max(Vec2::ZERO).length()
}

/// Cone with its tip at the origin pointing up (+y) and a base disc of radius `r` at `y = -h`.
/// **Exact.** Works in the 2D half-plane `w = (length(p.xz), p.y)` against the slanted edge
/// `q = (r, -h)` and the base, then signs by which side of both the point lies.
#[must_use]
pub fn sd_cone(p: Vec3, r: f32, h: f32) -> f32 {
    let q = Vec2::new(r, -h);
    let w = Vec2::new(p.xz().length(), p.y);
    let qq = q.length_squared();
    let a = if qq > 0.0 {
        w - q * (w.dot(q) / qq).clamp(0.0, 1.0)
    } else {
        w
    };
    let bx = if q.x != 0.0 {
        (w.x / q.x).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let b = w - q * Vec2::new(bx, 1.0);
    let k = if q.y < 0.0 { -1.0 } else { 1.0 };
    let d = a.length_squared().min(b.length_squared());
    let s = (k * (w.x * q.y - w.y * q.x)).max(k * (w.y - q.y));
    d.sqrt() * if s < 0.0 { -1.0 } else { 1.0 }
}

/// Ellipsoid with semi-axes `r`: with `k0 = length(p / r)`, `k1 = length(p / r²)`,
/// `k0 (k0 - 1) / k1`. **Bound** (exact only for a sphere): never more than the true distance,
/// so plain sphere tracing is safe. It is *not* 1-Lipschitz: near flat ellipsoids its
/// gradient reaches several times 1 (measured 12 outside r = (0.23, 1.77, 1.73), 3.9 inside
/// r = (2, 0.2, 2)), so do not over-relax (step factor > 1) on it. The centre, where `k1 = 0`
/// and the limit depends on the direction, returns `-min(r)`, the true depth there.
#[inline]
#[must_use]
pub fn sd_ellipsoid(p: Vec3, r: Vec3) -> f32 {
    let k0 = (p / r).length();
    let k1 = (p / (r * r)).length();
    if k1 > 0.0 && k1.is_finite() {
        k0 * (k0 - 1.0) / k1
    } else {
        -r.min_element()
    }
}

/// Regular octahedron `|x| + |y| + |z| = s`. **Exact** (iq's version that finds the nearest
/// face, edge or vertex; the cheap `(|x|+|y|+|z| - s) / sqrt(3)` is only a bound).
#[must_use]
pub fn sd_octahedron(p: Vec3, s: f32) -> f32 {
    let p = p.abs();
    let m = p.x + p.y + p.z - s;
    let q = if 3.0 * p.x < m {
        p
    } else if 3.0 * p.y < m {
        p.yzx()
    } else if 3.0 * p.z < m {
        p.zxy()
    } else {
        return m * 0.577_350_27;
    };
    let k = (0.5 * (q.z - q.y + s)).clamp(0.0, s.max(0.0));
    Vec3::new(q.x, q.y - s + k, q.z - k).length()
}

/// Hexagonal prism along the z axis: hexagon with inradius (apothem) `h.x` in the xy plane,
/// half length `h.y` along z. **Exact.** Folds `p` into one sixth of the hexagon, then measures
/// to the edge and the caps.
#[must_use]
pub fn sd_hex_prism(p: Vec3, h: Vec2) -> f32 {
    const K: Vec3 = Vec3::new(-0.866_025_4, 0.5, 0.577_350_27);
    let mut p = p.abs();
    let kxy = K.xy();
    let fold = 2.0 * kxy.dot(p.xy()).min(0.0);
    p.x -= fold * kxy.x;
    p.y -= fold * kxy.y;
    let edge = Vec2::new(p.x - p.x.clamp(-K.z * h.x, K.z * h.x), p.y - h.x);
    let side = if p.y - h.x < 0.0 { -1.0 } else { 1.0 };
    let d = Vec2::new(edge.length() * side, p.z - h.y);
    d.max_element().min(0.0) + d.max(Vec2::ZERO).length()
}
