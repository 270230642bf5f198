//! The walk over the tiles ([`LocalBounds::clear_ahead`]): the maximum mipmap of Tevs et al.
//! 2008 with one level. The ray crosses the tiles in order (a 2-D DDA) while it stays above
//! each tile's height bound, so the segment crossed has no ground.

use glam::Vec3;

use crate::ray::Ray;

use super::{LocalBounds, TileCell, SKIP_TILES};

impl LocalBounds {
    /// How far the ray runs from `t` (through at most [`SKIP_TILES`] tiles) above the height
    /// bound of every tile it crosses: a segment with no ground (0 where `t` is below its
    /// tile's bound or outside the grid; infinite when the segment reaches `t_max` or the ray
    /// climbs above the highest ground). Each tile boundary is computed from the ray's origin,
    /// not accumulated.
    #[must_use]
    pub fn clear_ahead(&self, ray: &TileRay, t: f32, t_max: f32) -> f32 {
        let (x, z) = (ray.origin.x + ray.dir.x * t, ray.origin.z + ray.dir.z * t);
        self.clear_ahead_in(self.locate(x, z), ray, t, t_max)
    }

    /// [`LocalBounds::clear_ahead`] with the tile under the ray at `t` already located.
    #[inline]
    #[must_use]
    pub fn clear_ahead_in(&self, cell: Option<TileCell>, ray: &TileRay, t: f32, t_max: f32) -> f32 {
        if ray.dir.y >= 0.0 && ray.origin.y + ray.dir.y * t > self.top {
            // Above all the ground and not coming down.
            return f32::INFINITY;
        }
        match cell {
            Some(c) => self.walk(ray, t, t_max, c.ix, c.iz),
            None => 0.0,
        }
    }

    /// [`LocalBounds::clear_ahead`]'s walk from the tile `(ix, iz)` under the ray at `t`.
    ///
    /// A tight loop: the tile indices and the next edges' indices are small integers kept as
    /// floats (exact), each step picks the nearer edge without a branch, and no boundary is
    /// NaN (an axis the ray does not move in has its edges at infinity, [`TileRay::new`]),
    /// so the plain comparisons are the NaN-safe minimum.
    #[inline]
    fn walk(&self, ray: &TileRay, t: f32, t_max: f32, ix: usize, iz: usize) -> f32 {
        let (oy, dy) = (ray.origin.y, ray.dir.y);
        let nx = self.nx as isize;
        let (mut ix, mut iz) = (ix as isize, iz as isize);
        // The far edges' tile indices, as floats.
        let mut ex = ix as f32 + ray.ahead_x;
        let mut ez = iz as f32 + ray.ahead_z;
        let edge_x = |e: f32| (self.x0 + e * self.tile - ray.origin.x) * ray.inv_x + ray.far_x;
        let edge_z = |e: f32| (self.z0 + e * self.tile - ray.origin.z) * ray.inv_z + ray.far_z;
        let (mut tx, mut tz) = (edge_x(ex), edge_z(ez));
        let mut tc = t;
        for _ in 0..SKIP_TILES {
            // In the grid: checked on entry and after every move.
            let top = self.tops[(iz * nx + ix) as usize];
            let y = oy + dy * tc;
            if !(y > top) {
                // At or below the tile's bound.
                break;
            }
            let along_x = tx < tz;
            let mut exit = if along_x { tx } else { tz };
            if !(exit < t_max) {
                exit = t_max;
            }
            if dy < 0.0 && oy + dy * exit <= top {
                // Down to the tile's bound inside the tile.
                let down = tc + (y - top) / -dy;
                tc = if down > tc { down } else { tc };
                tc = if exit < tc { exit } else { tc };
                break;
            }
            if exit >= t_max {
                // Clear to the far limit: no ground before it.
                return f32::INFINITY;
            }
            if exit > tc {
                tc = exit;
            }
            if along_x {
                ix += ray.step_x;
                ex += ray.step_x as f32;
                tx = edge_x(ex);
            } else {
                iz += ray.step_z;
                ez += ray.step_z as f32;
                tz = edge_z(ez);
            }
            if ix < 0 || iz < 0 || ix >= nx || iz >= self.nz as isize {
                break;
            }
        }
        (tc - t).max(0.0)
    }
}

/// A ray set up for [`LocalBounds::clear_ahead`]: its inverse direction in x and z and which
/// way it crosses the tiles.
#[derive(Clone, Copy, Debug)]
pub struct TileRay {
    origin: Vec3,
    dir: Vec3,
    inv_x: f32,
    inv_z: f32,
    /// Infinite where the ray does not move in x (its edges are never reached), else 0.
    far_x: f32,
    far_z: f32,
    step_x: isize,
    step_z: isize,
    ahead_x: f32,
    ahead_z: f32,
}

impl TileRay {
    /// Set up `ray`. An axis whose direction has no finite inverse (zero or subnormal: it moves
    /// less than 1e-30 over any `t` the march reaches, inside the margin the tile bounds
    /// carry) never reaches a tile edge.
    #[must_use]
    pub fn new(ray: &Ray) -> TileRay {
        // (inverse, bias): the bias makes the edge infinite and the inverse keeps it non-NaN.
        let inv = |d: f32| {
            let i = 1.0 / d;
            if i.is_finite() {
                (i, 0.0)
            } else {
                (0.0, f32::INFINITY)
            }
        };
        let ((inv_x, far_x), (inv_z, far_z)) = (inv(ray.dir.x), inv(ray.dir.z));
        TileRay {
            origin: ray.origin,
            dir: ray.dir,
            inv_x,
            inv_z,
            far_x,
            far_z,
            step_x: if ray.dir.x > 0.0 { 1 } else { -1 },
            step_z: if ray.dir.z > 0.0 { 1 } else { -1 },
            ahead_x: f32::from(u8::from(ray.dir.x > 0.0)),
            ahead_z: f32::from(u8::from(ray.dir.z > 0.0)),
        }
    }
}
