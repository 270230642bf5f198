//! The axis-aligned box the layouts are made of, and its slab test for one ray and for eight.

use glam::Vec3;
use wide::CmpLe;

use super::inverse_dir_x8;
use crate::packet::{Vec3x8, F8};

/// An axis-aligned box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Smallest corner.
    pub min: Vec3,
    /// Largest corner.
    pub max: Vec3,
}

impl Aabb {
    /// The box from `min` to `max`.
    #[must_use]
    pub const fn new(min: Vec3, max: Vec3) -> Aabb {
        Aabb { min, max }
    }

    /// The box `centre ± (half + margin)`.
    #[must_use]
    pub const fn around(centre: Vec3, half: Vec3, margin: f32) -> Aabb {
        let (c, h, m) = (centre, half, margin);
        Aabb::new(
            Vec3::new(c.x - h.x - m, c.y - h.y - m, c.z - h.z - m),
            Vec3::new(c.x + h.x + m, c.y + h.y + m, c.z + h.z + m),
        )
    }

    /// The box grown by `margin` on every side.
    #[must_use]
    pub fn grown(self, margin: f32) -> Aabb {
        Aabb::new(
            self.min - Vec3::splat(margin),
            self.max + Vec3::splat(margin),
        )
    }

    /// The smallest box holding both.
    #[must_use]
    pub fn union(self, o: Aabb) -> Aabb {
        Aabb::new(self.min.min(o.min), self.max.max(o.max))
    }

    /// Whether `p` is inside (or on) the box.
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// The part `t0 ..= t1` (with `t0 >= 0`) of the ray `ro + t·rd` inside the box, or `None`
    /// when the ray misses it. The slab test; a direction component of 0 is handled (the ray
    /// is then inside that slab for all `t` or for none).
    #[must_use]
    pub fn ray_interval(&self, ro: Vec3, rd: Vec3) -> Option<(f32, f32)> {
        let mut t0 = 0.0_f32;
        let mut t1 = f32::INFINITY;
        for a in 0..3 {
            let (o, d, lo, hi) = (ro[a], rd[a], self.min[a], self.max[a]);
            if d == 0.0 {
                if o < lo || o > hi {
                    return None;
                }
                continue;
            }
            let (mut near, mut far) = ((lo - o) / d, (hi - o) / d);
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            t0 = t0.max(near);
            t1 = t1.min(far);
            if !(t0 <= t1) {
                return None;
            }
        }
        Some((t0, t1))
    }
}

impl Aabb {
    /// [`Aabb::ray_interval`] for eight rays: `(t0, t1, hit mask)`. A direction component of
    /// exactly 0 is replaced by `1e-30`, which gives the same answer except for a ray that
    /// lies exactly in a face's plane.
    #[inline]
    #[must_use]
    pub fn ray_interval_x8(&self, o: Vec3x8, d: Vec3x8) -> (F8, F8, u32) {
        self.ray_interval_inv_x8(o, inverse_dir_x8(d))
    }

    /// [`Aabb::ray_interval_x8`] from the reciprocal directions ([`inverse_dir_x8`]), which
    /// several boxes can share: multiplications instead of divisions (within an ulp or two).
    #[inline]
    #[must_use]
    pub fn ray_interval_inv_x8(&self, o: Vec3x8, inv: Vec3x8) -> (F8, F8, u32) {
        let axis = |o: F8, inv: F8, lo: f32, hi: f32| {
            let a = (F8::splat(lo) - o) * inv;
            let b = (F8::splat(hi) - o) * inv;
            (a.fast_min(b), a.fast_max(b))
        };
        let (nx, fx) = axis(o.x, inv.x, self.min.x, self.max.x);
        let (ny, fy) = axis(o.y, inv.y, self.min.y, self.max.y);
        let (nz, fz) = axis(o.z, inv.z, self.min.z, self.max.z);
        let t0 = nx.fast_max(ny).fast_max(nz).fast_max(F8::ZERO);
        let t1 = fx.fast_min(fy).fast_min(fz);
        (t0, t1, t0.cmp_le(t1).move_mask() as u32)
    }
}
