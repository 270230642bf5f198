//! The sampling checks that hold a scene's layout, parts and floor claims to its field: each
//! samples points and returns the first that breaks the claim (for the scenes' tests).

use glam::Vec3;

use super::{Aabb, Layout};
use crate::packet::{Vec3x8, LANES};
use crate::primitives::sd_plane;
use crate::sdf::Sdf;

/// A repeatable stream of points spread over `region` (xorshift from `seed`), for the
/// sampling tests: the same seed gives the same points.
pub fn sample_points(region: Aabb, seed: u32) -> impl FnMut() -> Vec3 {
    let mut seed = seed;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 17;
        seed ^= seed << 5;
        seed as f32 / u32::MAX as f32
    };
    move || region.min + (region.max - region.min) * Vec3::new(rnd(), rnd(), rnd())
}

/// The first of `n` points drawn from `point` where the scene's distance times `lipschitz`
/// is below `allowed(p)` (by more than 1e-5): `(p, distance · lipschitz, allowed)`. Points
/// where `allowed` is `None` are not checked. The loop of the sampling checks here and in `empty`.
pub(crate) fn first_violation<S: Sdf + ?Sized>(
    sdf: &S,
    n: u32,
    lipschitz: f32,
    mut point: impl FnMut() -> Vec3,
    mut allowed: impl FnMut(Vec3) -> Option<f32>,
) -> Option<(Vec3, f32, f32)> {
    for _ in 0..n {
        let p = point();
        let Some(allowed) = allowed(p) else { continue };
        let d = sdf.distance(p) * lipschitz;
        if d < allowed - 1e-5 {
            return Some((p, d, allowed));
        }
    }
    None
}

/// Look for a point that breaks `layout` as a bound of `sdf`: sample `n` points of the box
/// `region` (outside the layout's box and above its floor) and return the first where the
/// scene's distance times `lipschitz` (the factor a scene divides its field by, 1 for an
/// exact field) is smaller than both the floor's and the box's distance, i.e. where some
/// surface could lie outside the box. `None` when every sample is consistent. For tests.
#[must_use]
pub fn layout_violation<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    region: Aabb,
    n: u32,
    lipschitz: f32,
) -> Option<(Vec3, f32, f32)> {
    let b = layout.bounds;
    let point = sample_points(region, 0x9e37_79b9);
    first_violation(sdf, n, lipschitz, point, |p| {
        if b.contains(p) {
            return None;
        }
        let to_box = (b.min - p).max(p - b.max).max(Vec3::ZERO).length();
        let to_floor = layout.floor.map_or(f32::INFINITY, |h| p.y - h);
        (to_floor >= 0.0).then(|| to_box.min(to_floor))
    })
}

/// Look for a point that breaks [`Sdf::floor_alone_x8`]: sample `n` packets of points of
/// `region` and, for every lane the scene claims at `radius`, points within `radius` of it
/// where the scene's distance is not the floor's `p.y - floor` bit for bit or its material
/// not the claimed one. Returns the first such point (or `None`) and how many lanes were
/// claimed, so a test can also check that the claim is used. For tests.
#[must_use]
pub fn floor_alone_violation<S: Sdf + ?Sized>(
    sdf: &S,
    floor: f32,
    region: Aabb,
    n: u32,
    radius: f32,
) -> (Option<Vec3>, u32) {
    let mut point = sample_points(region, 0x2545_f491);
    let mut claimed = 0;
    for _ in 0..n {
        let p: [Vec3; LANES] = std::array::from_fn(|_| point());
        let (alone, id) = sdf.floor_alone_x8(Vec3x8::from_lanes(&p), radius);
        for (i, &p) in p.iter().enumerate() {
            if alone & (1 << i) == 0 {
                continue;
            }
            claimed += 1;
            for k in 0..8 {
                let a = k as f32 * 0.8;
                let o = Vec3::new(a.cos(), (a * 1.7).sin(), a.sin()).normalize() * radius * 0.99;
                let s = sdf.sample(p + o);
                if s.distance.to_bits() != sd_plane(p + o, floor).to_bits() || s.material != id {
                    return (Some(p + o), claimed);
                }
            }
        }
    }
    (None, claimed)
}

/// [`layout_violation`] for [`Sdf::layout_parts`]: sample `n` points of `region` above the
/// floor and outside every box of `parts`, and return the first where the scene's distance
/// (times `lipschitz`) is smaller than both the floor's and the nearest box's distance, i.e.
/// where some surface could lie outside the boxes. For tests.
#[must_use]
pub fn parts_violation<S: Sdf + ?Sized>(
    sdf: &S,
    floor: Option<f32>,
    parts: &[Aabb],
    region: Aabb,
    n: u32,
    lipschitz: f32,
) -> Option<(Vec3, f32, f32)> {
    let point = sample_points(region, 0x2545_f491);
    first_violation(sdf, n, lipschitz, point, |p| {
        if parts.iter().any(|b| b.contains(p)) {
            return None;
        }
        let to_parts = parts
            .iter()
            .map(|b| (b.min - p).max(p - b.max).max(Vec3::ZERO).length())
            .fold(f32::INFINITY, f32::min);
        let to_floor = floor.map_or(f32::INFINITY, |h| p.y - h);
        (to_floor >= 0.0).then(|| to_parts.min(to_floor))
    })
}
