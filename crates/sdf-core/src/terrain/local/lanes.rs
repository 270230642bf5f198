//! [`LocalBounds::refine`] of eight points in the lanes of a `wide::f32x8`, for the packet
//! march: the tile arithmetic lane-wise, each lane equal to the scalar form bit for bit.

use wide::{f32x8, CmpGe, CmpGt, CmpLt};

use super::{LocalBounds, TileCell};
use crate::terrain::packet::lane_mask;

impl LocalBounds {
    /// [`LocalBounds::locate`] and [`LocalBounds::refine_in`] of eight points in lanes (`d`,
    /// `height`: each lane's bound and `h(p)` where `full`, bit `i` for lane `i`), lane `i`
    /// equal to the scalar forms of point `i`: the tile arithmetic in lanes, only the tiles'
    /// loads one by one. Lanes outside `active`, or outside the grid, keep `d` and have no
    /// cell. Also each lane's own tile's height bound (what the walk reads first; infinite
    /// without a cell).
    #[inline]
    #[must_use]
    pub(crate) fn refine_x8(
        &self,
        (x, y, z): (f32x8, f32x8, f32x8),
        d: f32x8,
        full: u8,
        height: f32x8,
        active: u8,
    ) -> (f32x8, [Option<TileCell>; 8], f32x8) {
        let fx = (x - f32x8::splat(self.x0)) * f32x8::splat(self.inv_tile);
        let fz = (z - f32x8::splat(self.z0)) * f32x8::splat(self.inv_tile);
        let (nx, nz) = (self.nx as f32, self.nz as f32);
        // Also false for NaN.
        let inside = fx.cmp_ge(f32x8::ZERO)
            & fz.cmp_ge(f32x8::ZERO)
            & fx.cmp_lt(f32x8::splat(nx))
            & fz.cmp_lt(f32x8::splat(nz));
        let inside = inside.move_mask() as u8 & active;
        let mut cells = [None; 8];
        if inside == 0 {
            return (d, cells, f32x8::splat(f32::INFINITY));
        }
        // The truncations of the scalar `as usize` (the lanes are non-negative), clamped.
        let ixf = fx
            .fast_trunc_int()
            .round_float()
            .fast_min(f32x8::splat(nx - 1.0));
        let izf = fz
            .fast_trunc_int()
            .round_float()
            .fast_min(f32x8::splat(nz - 1.0));
        let (rx, rz) = (fx - ixf, fz - izf);
        let one = f32x8::ONE;
        let edge = (one
            + rx.fast_min(one - rx)
                .fast_min(rz)
                .fast_min(one - rz)
                .fast_max(f32x8::ZERO))
            * f32x8::splat(self.tile);
        let (ixs, izs, edges) = (ixf.to_array(), izf.to_array(), edge.to_array());
        let (mut tops, mut inv, mut own) = ([f32::INFINITY; 8], [0.0_f32; 8], [f32::INFINITY; 8]);
        for i in 0..8 {
            if inside & (1 << i) != 0 {
                let cell = TileCell {
                    ix: ixs[i] as usize,
                    iz: izs[i] as usize,
                    edge: edges[i],
                };
                let at = cell.iz * self.nx + cell.ix;
                let tile = self.tiles[at];
                (tops[i], inv[i], own[i]) = (tile.top, tile.inv_slope, self.tops[at]);
                cells[i] = Some(cell);
            }
        }
        let top = f32x8::from(tops);
        // Where the lanes compare true nothing is NaN, so the fast min and max are the
        // scalar ones.
        let over_top = y.cmp_gt(top);
        let mut best = over_top.blend(d.fast_max((y - top).fast_min(edge)), d);
        // Lanes with a full height (for the slope bound).
        let over_ground = y.cmp_gt(height) & lane_mask(full & inside);
        best = over_ground.blend(
            best.fast_max(((y - height) * f32x8::from(inv)).fast_min(edge)),
            best,
        );
        // A NaN bound stays NaN; lanes without a cell keep theirs.
        let best = (d.is_nan() | !lane_mask(inside)).blend(d, best);
        (best, cells, f32x8::from(own))
    }
}

#[cfg(test)]
mod tests {
    use glam::Vec3;
    use wide::f32x8;

    use crate::noise::tests::lcg;
    use crate::scenes::TerrainScene;
    use crate::terrain::{HeightField, LocalBounds};

    /// Every lane is the scalar `locate` and `refine` of its point: inside and outside the
    /// grid and at its border, above and below the tiles, with and without the full height,
    /// NaN bounds and points, lanes outside `active` holding NaN.
    #[test]
    fn refine_in_lanes_is_the_scalar_refine() {
        let f = TerrainScene::fbm(7);
        let (x0, z0, tile, nx, nz) = TerrainScene::LOCAL_REGION;
        let g = LocalBounds::new(&f, x0, z0, tile, nx, nz).expect("a valid grid");
        let (w, d) = (nx as f32 * tile, nz as f32 * tile);
        let mut s = 3u64;
        let (mut raised, mut outside) = (0, 0);
        for round in 0..20_000 {
            let mut p = [Vec3::ZERO; 8];
            let mut bound = [0.0_f32; 8];
            let mut full = [false; 8];
            let mut height = [0.0_f32; 8];
            for i in 0..8 {
                // A little outside the grid on every side.
                let x = x0 - 4.0 + lcg(&mut s) * (w + 8.0);
                let z = z0 - 4.0 + lcg(&mut s) * (d + 8.0);
                let h = f.height(x, z);
                let y = h + (lcg(&mut s) - 0.2) * [0.05, 1.0, 6.0][round % 3];
                p[i] = Vec3::new(x, y, z);
                bound[i] = f.distance_bound(p[i]);
                full[i] = lcg(&mut s) < 0.5;
                height[i] = if full[i] { h } else { f32::NAN };
            }
            if round % 50 == 0 {
                bound[round / 50 % 8] = f32::NAN;
            }
            if round % 70 == 0 {
                p[round / 70 % 8] = Vec3::splat(f32::NAN);
            }
            let active = if round % 4 == 0 {
                (lcg(&mut s) * 255.0) as u8
            } else {
                0xff
            };
            for (i, q) in p.iter_mut().enumerate() {
                if active & (1 << i) == 0 {
                    *q = Vec3::splat(f32::NAN);
                }
            }
            let lanes = |f: fn(&Vec3) -> f32| f32x8::from(p.each_ref().map(f));
            let xyz = (lanes(|q| q.x), lanes(|q| q.y), lanes(|q| q.z));
            let mut full_bits = 0_u8;
            for (i, f) in full.iter().enumerate() {
                full_bits |= u8::from(*f) << i;
            }
            let (got, cells, own) = g.refine_x8(
                xyz,
                f32x8::from(bound),
                full_bits,
                f32x8::from(height),
                active,
            );
            let (got, own) = (got.to_array(), own.to_array());
            for i in 0..8 {
                if active & (1 << i) == 0 {
                    assert_eq!(cells[i], None);
                    continue;
                }
                let want = g.refine(p[i], bound[i], full[i].then_some(height[i]));
                assert_eq!(
                    got[i].to_bits(),
                    want.to_bits(),
                    "{}: {} vs {want}",
                    p[i],
                    got[i]
                );
                assert_eq!(cells[i], g.locate(p[i].x, p[i].z), "{}", p[i]);
                let own_top = cells[i].map_or(f32::INFINITY, |_| g.top_at(p[i].x, p[i].z));
                assert_eq!(own[i].to_bits(), own_top.to_bits(), "{}", p[i]);
                raised += usize::from(got[i] > bound[i]);
                outside += usize::from(cells[i].is_none());
            }
        }
        assert!(
            raised > 20_000 && outside > 1_000,
            "{raised} raised, {outside} outside"
        );
    }
}
