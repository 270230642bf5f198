//! The layout's parts and floor: where rays meet the parts' boxes (slab tests, one ray or
//! eight in lanes), how far points are from them, and where the floor alone is the scene.

use glam::Vec3;
use wide::{CmpEq, CmpGt, CmpLe, CmpLt};

use super::{Aabb, Layout};
use crate::packet::{sd_plane_x8, Vec3x8, F8};
use crate::primitives::sd_plane;
use crate::sdf::Sdf;

/// The part of the ray `ro + t·rd` from where it enters the first of `parts` to where it
/// leaves the last ([`Aabb::ray_interval`] of each, combined), or `None` when it meets none.
#[must_use]
pub fn parts_interval(parts: &[Aabb], ro: Vec3, rd: Vec3) -> Option<(f32, f32)> {
    parts
        .iter()
        .filter_map(|b| b.ray_interval(ro, rd))
        .reduce(|(a0, a1), (b0, b1)| (a0.min(b0), a1.max(b1)))
}

/// The distance from each lane's point to the nearest of `parts` (0 inside one): every
/// surface inside the boxes is at least this far from it.
#[inline]
#[must_use]
pub fn parts_distance_x8(parts: &[Aabb], p: Vec3x8) -> F8 {
    let mut d = F8::splat(f32::INFINITY);
    for b in parts {
        let c = (b.min + b.max) * 0.5;
        let h = (b.max - b.min) * 0.5;
        let q = (p - c).abs() - h;
        d = d.fast_min(q.max_scalar(0.0).length());
    }
    d
}

/// The lanes where the floor `y = floor` is nearer than every box of `parts` everywhere
/// within `radius` of `p` (with a margin for rounding): the floor's distance is at most
/// `p.y - floor + radius` there and every surface inside the boxes at least the boxes'
/// distance minus `radius`, so a scene `min(floor, objects)` whose objects lie in the boxes
/// (and are bounds, not under-estimates, of their distance) is the floor's bit for bit. The
/// [`Sdf::floor_alone_x8`] of such scenes.
#[inline]
#[must_use]
pub fn floor_nearer_than_parts_x8(parts: &[Aabb], floor: f32, p: Vec3x8, radius: f32) -> u32 {
    let floor = sd_plane_x8(p, floor) + F8::splat(radius + 1e-3);
    let objects = parts_distance_x8(parts, p) - F8::splat(radius);
    objects.cmp_gt(floor).move_mask() as u32
}

/// [`floor_nearer_than_parts_x8`] with a layout's floor and box (no lane without a floor):
/// the [`Sdf::floor_alone_x8`] of a scene `min(floor, objects)` whose objects are exact
/// and lie in its layout's box.
#[inline]
#[must_use]
pub fn floor_alone_in_layout_x8(layout: Option<Layout>, p: Vec3x8, radius: f32) -> u32 {
    match layout {
        Some(Layout {
            floor: Some(h),
            bounds,
        }) => floor_nearer_than_parts_x8(&[bounds], h, p, radius),
        _ => 0,
    }
}

/// The layout's floor alone, `y = floor`, as a scene: the normals of floor points that
/// [`Sdf::floor_alone_x8`] vouches for are taken from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FloorPlane(pub f32);

impl Sdf for FloorPlane {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        sd_plane(p, self.0)
    }

    const SIMD: bool = true;

    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        sd_plane_x8(p, self.0)
    }
}

/// `1 / d` per component, an exact 0 replaced by `1e-30` first: the slab test's reciprocal
/// direction, finite in every lane.
#[inline]
#[must_use]
pub fn inverse_dir_x8(d: Vec3x8) -> Vec3x8 {
    let tiny = F8::splat(1e-30);
    let inv = |d: F8| F8::ONE / d.cmp_eq(F8::ZERO).blend(tiny, d);
    Vec3x8 {
        x: inv(d.x),
        y: inv(d.y),
        z: inv(d.z),
    }
}

/// [`parts_interval`] for eight rays, with [`Aabb::ray_interval_x8`] per box: `(t0, t1, mask
/// of the lanes that meet some box)`.
#[inline]
#[must_use]
pub fn parts_interval_x8(parts: &[Aabb], o: Vec3x8, d: Vec3x8) -> (F8, F8, u32) {
    parts_interval_inv_x8(parts, o, inverse_dir_x8(d))
}

/// [`parts_interval_x8`] where only the lanes of `active` that enter some part before
/// `limit` matter (the layout march's use), with the box around all of `parts` tested first:
/// where every such lane is finite (origin, direction and reciprocal) and misses that box or
/// enters it at or after `limit`, no lane enters a part before `limit` either, and the parts
/// are not tested (`(inf, -inf, 0)` then).
#[inline]
#[must_use]
pub fn parts_interval_within_x8(
    parts: &[Aabb],
    o: Vec3x8,
    d: Vec3x8,
    limit: F8,
    active: u32,
) -> (F8, F8, u32) {
    match parts.split_first() {
        Some((first, rest)) => {
            let bounds = rest.iter().fold(*first, |b, p| b.union(*p));
            parts_interval_culled_x8(parts, &bounds, o, d, limit, active)
        }
        None => parts_interval_x8(parts, o, d),
    }
}

/// [`parts_interval_within_x8`] with `bounds`, a box that holds every part. Bounds and parts
/// are slab tests of the same reciprocal, and a box holding another gives each axis an
/// interval holding the other's (correctly rounded subtraction and multiplication are
/// monotone, and finite lanes have no NaN), so the larger box's `t0` is at most each part's
/// and it is met wherever a part is: the decision is the parts' own, bit for bit.
#[inline]
pub(super) fn parts_interval_culled_x8(
    parts: &[Aabb],
    bounds: &Aabb,
    o: Vec3x8,
    d: Vec3x8,
    limit: F8,
    active: u32,
) -> (F8, F8, u32) {
    let inv = inverse_dir_x8(d);
    let (b0, _, hit) = bounds.ray_interval_inv_x8(o, inv);
    let enters = hit & b0.cmp_lt(limit).move_mask() as u32;
    if enters & active == 0 {
        // A sum of finite values is finite or overflows (then not skipped); an infinite or NaN
        // term makes it infinite or NaN (`|s| < ∞` is false for both).
        let s = o.x + o.y + o.z + d.x + d.y + d.z + inv.x + inv.y + inv.z;
        let finite = s.abs().cmp_lt(F8::splat(f32::INFINITY)).move_mask() as u32;
        if finite & active == active {
            return (F8::splat(f32::INFINITY), F8::splat(-f32::INFINITY), 0);
        }
    }
    parts_interval_inv_x8(parts, o, inv)
}

/// [`parts_interval_x8`] from the reciprocal directions ([`inverse_dir_x8`]).
#[inline]
#[must_use]
fn parts_interval_inv_x8(parts: &[Aabb], o: Vec3x8, inv: Vec3x8) -> (F8, F8, u32) {
    let (mut lo, mut hi, mut any) = (F8::splat(f32::INFINITY), F8::splat(-f32::INFINITY), 0);
    for part in parts {
        let (t0, t1, hit) = part.ray_interval_inv_x8(o, inv);
        if hit == 0 {
            continue;
        }
        let m = t0.cmp_le(t1);
        lo = m.blend(lo.fast_min(t0), lo);
        hi = m.blend(hi.fast_max(t1), hi);
        any |= hit;
    }
    (lo, hi, any)
}
