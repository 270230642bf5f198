//! The clouds' lattice values tabulated per cell ([`Lattice`]): where the eight lanes of a
//! packet lie in one or two cells, their corners are a load and a blend instead of eight
//! hashes per lane.
//!
//! A cell's block holds `procedural::hash3` of its eight corners, computed by the same
//! function, so a look-up is the hash bit for bit whatever the table covers: a cell outside
//! it (or a table for another volume) is hashed as before. Only how much it saves depends on
//! the table's range, so a table left from the frame before is still exact.

use glam::Vec3;
use wide::u32x8;

use crate::packet::{F8, LANES};
use crate::procedural::hash3;
use crate::volume::{DensityField, Volume};

/// Octaves tabulated: those a [`super::CornerCache`] keeps.
pub(super) const TABULATED: usize = 4;

/// Most cells tabulated for one octave (a larger range is hashed as before).
const MOST_CELLS: usize = 1 << 20;

/// The corner values of a range of cells of one octave.
#[derive(Clone, Debug, Default)]
pub(super) struct OctaveTable {
    /// The first cell of the range.
    origin: [i32; 3],
    /// Cells along each axis (0: an empty table).
    dims: [u32; 3],
    /// Per cell, `hash3` of its corners in the order `value_noise3` blends them.
    cells: Vec<[f32; 8]>,
}

impl OctaveTable {
    /// The block of the cell `(x, y, z)`, or `None` outside the range.
    #[inline(always)]
    fn block(&self, x: u32, y: u32, z: u32) -> Option<&[f32; 8]> {
        let d = |v: u32, o: i32| (v as i32).wrapping_sub(o) as u32;
        let (dx, dy, dz) = (
            d(x, self.origin[0]),
            d(y, self.origin[1]),
            d(z, self.origin[2]),
        );
        let [nx, ny, nz] = self.dims;
        if dx < nx && dy < ny && dz < nz {
            self.cells.get(((dz * ny + dy) * nx + dx) as usize)
        } else {
            None
        }
    }

    /// The corners of every lane's cell (`x`, `y`, `z`) in `value_noise3`'s order, where all
    /// lanes lie in at most two cells of the range; `None` otherwise.
    #[inline(always)]
    pub(super) fn corners(&self, x: u32x8, y: u32x8, z: u32x8) -> Option<[F8; 8]> {
        let lane = |i: usize| {
            (
                x.as_array_ref()[i],
                y.as_array_ref()[i],
                z.as_array_ref()[i],
            )
        };
        let same = |(a, b, c): (u32, u32, u32)| {
            x.cmp_eq(u32x8::splat(a)) & y.cmp_eq(u32x8::splat(b)) & z.cmp_eq(u32x8::splat(c))
        };
        let first = lane(0);
        let in_first = same(first);
        let a = self.block(first.0, first.1, first.2)?;
        let mut k = [F8::ZERO; 8];
        let others = !bytemuck::cast::<u32x8, F8>(in_first).move_mask() as u32 & 0xff;
        if others == 0 {
            for (k, &v) in k.iter_mut().zip(a) {
                *k = F8::splat(v);
            }
            return Some(k);
        }
        let second = lane(others.trailing_zeros() as usize % LANES);
        let in_second: F8 = bytemuck::cast(same(second));
        if (bytemuck::cast::<u32x8, F8>(in_first) | in_second).move_mask() != 0xff {
            return None;
        }
        let b = self.block(second.0, second.1, second.2)?;
        for ((k, &va), &vb) in k.iter_mut().zip(a).zip(b) {
            *k = in_second.blend(F8::splat(vb), F8::splat(va));
        }
        Some(k)
    }

    /// Tabulate the cells `origin .. origin + dims` (nothing if that is the range held).
    fn fill(&mut self, origin: [i32; 3], dims: [u32; 3]) {
        if (origin, dims) == (self.origin, self.dims) {
            return;
        }
        let n = dims
            .iter()
            .try_fold(1_usize, |n, &d| n.checked_mul(d as usize))
            .unwrap_or(usize::MAX);
        self.cells.clear();
        if n == 0 || n > MOST_CELLS {
            self.dims = [0; 3];
            return;
        }
        if self.cells.capacity() < n {
            // The wind moves the range by at most a cell along each axis: room for that
            // once, so the refills of later frames allocate nothing.
            let room = dims.iter().map(|&d| d as usize + 1).product::<usize>();
            self.cells.reserve(room);
        }
        for z in 0..dims[2] as i32 {
            for y in 0..dims[1] as i32 {
                for x in 0..dims[0] as i32 {
                    let [cx, cy, cz] = [origin[0] + x, origin[1] + y, origin[2] + z];
                    let h = |i: i32, j: i32, l: i32| hash3(cx + i, cy + j, cz + l);
                    self.cells.push([
                        h(0, 0, 0),
                        h(1, 0, 0),
                        h(0, 1, 0),
                        h(1, 1, 0),
                        h(0, 0, 1),
                        h(1, 0, 1),
                        h(0, 1, 1),
                        h(1, 1, 1),
                    ]);
                }
            }
        }
        (self.origin, self.dims) = (origin, dims);
    }
}

/// The clouds' lattice values per octave over a volume's box, kept by its owner (a chapter)
/// from frame to frame and filled again only when the box's cells move (the wind).
#[derive(Clone, Debug, Default)]
pub struct Lattice {
    pub(super) octaves: [OctaveTable; TABULATED],
}

impl Lattice {
    /// Tabulate the cells that `volume`'s box covers at each octave of its clouds, a cell of
    /// margin on every side (the buffers are reused: no allocation once they are large
    /// enough). A slab needs no table.
    pub fn fill(&mut self, volume: &Volume) {
        let DensityField::Clouds {
            frequency,
            octaves,
            offset,
            ..
        } = volume.field
        else {
            return;
        };
        // The fbm's coordinates of the box's corners, octave by octave as `fbm3` moves them.
        let (mut lo, mut hi) = (
            volume.min * frequency + offset,
            volume.max * frequency + offset,
        );
        for (o, table) in self.octaves.iter_mut().enumerate() {
            let finite =
                lo.is_finite() && hi.is_finite() && lo.abs().max(hi.abs()).max_element() < 1e9;
            if o >= octaves as usize || !finite {
                table.fill([0; 3], [0; 3]);
                continue;
            }
            let first = lo.floor() - Vec3::ONE;
            let dims = (hi.floor() - first + Vec3::splat(2.0)).max(Vec3::ZERO);
            table.fill(
                [first.x as i32, first.y as i32, first.z as i32],
                [dims.x as u32, dims.y as u32, dims.z as u32],
            );
            lo = lo * 2.0 + super::noise::OCTAVE_SHIFT;
            hi = hi * 2.0 + super::noise::OCTAVE_SHIFT;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{sample_points, Aabb};
    use crate::packet::Vec3x8;
    use crate::scenes::CloudsScene;
    use crate::volume_x8::noise::{cell, corners_x8};

    fn cells(p: Vec3x8) -> (u32x8, u32x8, u32x8) {
        (cell(p.x).0, cell(p.y).0, cell(p.z).0)
    }

    #[test]
    fn a_table_look_up_is_the_hash_and_falls_back_outside_and_past_two_cells() {
        let volume = CloudsScene::volume(7.0);
        let mut lattice = Lattice::default();
        lattice.fill(&volume);
        let DensityField::Clouds {
            frequency, offset, ..
        } = volume.field
        else {
            unreachable!()
        };
        let (mut one, mut two, mut none) = (0, 0, 0);
        let mut in_box = sample_points(Aabb::new(volume.min, volume.max), 0x9e37_79b9);
        let mut near = sample_points(Aabb::new(Vec3::ZERO, Vec3::ONE), 12_345);
        for k in 0..4000 {
            // A point in the box (or beyond it), and seven near it: one, two or more cells,
            // at each octave's scale.
            let base = in_box() + Vec3::splat(if k % 10 == 0 { 30.0 } else { 0.0 });
            let spread = [0.0, 0.3, 3.0][k % 3];
            let pts: [Vec3; LANES] = std::array::from_fn(|_| base + near() * spread);
            let mut q = Vec3x8::from_lanes(&pts) * F8::splat(frequency) + offset;
            for table in &lattice.octaves[..3] {
                let (x, y, z) = cells(q);
                let hashed = corners_x8(x, y, z);
                match table.corners(x, y, z) {
                    Some(got) => {
                        for (g, h) in got.iter().zip(hashed) {
                            assert_eq!(
                                g.to_array().map(f32::to_bits),
                                h.to_array().map(f32::to_bits)
                            );
                        }
                        let first = x.cmp_eq(u32x8::splat(x.as_array_ref()[0]))
                            & y.cmp_eq(u32x8::splat(y.as_array_ref()[0]))
                            & z.cmp_eq(u32x8::splat(z.as_array_ref()[0]));
                        if first.all() {
                            one += 1;
                        } else {
                            two += 1;
                        }
                    }
                    None => none += 1,
                }
                q = q * F8::splat(2.0) + super::super::noise::OCTAVE_SHIFT;
            }
        }
        // Every case is met: one cell, two cells, and the fall-back (far, or three cells).
        assert!(one > 1000 && two > 500 && none > 500, "{one} {two} {none}");
        // The box's points are all covered at every octave it has.
        for k in 0..1000 {
            let f = k as f32 / 1000.0;
            let p = volume.min
                + (volume.max - volume.min) * Vec3::new(f, (f * 7.0).fract(), (f * 13.0).fract());
            let mut q = Vec3x8::splat(p) * F8::splat(frequency) + offset;
            for table in &lattice.octaves[..3] {
                let (x, y, z) = cells(q);
                assert!(table.corners(x, y, z).is_some(), "{p} not tabulated");
                q = q * F8::splat(2.0) + super::super::noise::OCTAVE_SHIFT;
            }
            assert!(lattice.octaves[3]
                .corners(cells(q).0, cells(q).1, cells(q).2)
                .is_none());
        }
    }
}
