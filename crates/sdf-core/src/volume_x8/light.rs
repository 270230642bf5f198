//! The light marches of [`crate::volume_x8`]'s dense samples, eight at a time: the queue of
//! dense samples with their weights `T (1 − ΔT)`, the marches toward the sun in SIMD lanes
//! (the exit from the box lane-wise, each lane's optical depth summed in the plain order),
//! and each sample's light added to its lane in the order it was queued.

use glam::Vec3;
use wide::{CmpGe, CmpGt, CmpLe, CmpLt};

use super::noise::CornerCache;
use super::{lane_mask, Lattice};
use crate::counters::Counters;
use crate::packet::{Vec3x8, F8, LANES};
use crate::volume::{Volume, VolumeSample, LIGHT_OCTAVES};

/// `ray_box(ray, min, max).map_or(0.0, |t| t.y)` of the eight rays from `origin` along `dir`,
/// lane by lane bit for bit: the same products, and glam's `min`/`max` rule (`a < b ? a : b`,
/// so a NaN product from a zero direction component picks the other operand) as blends.
#[inline(always)]
fn ray_box_exit_x8(origin: Vec3x8, dir: Vec3, min: Vec3, max: Vec3) -> F8 {
    let inv = dir.recip();
    let slab = |o: F8, lo: f32, hi: f32, inv: f32| {
        let a = (F8::splat(lo) - o) * F8::splat(inv);
        let b = (F8::splat(hi) - o) * F8::splat(inv);
        (a.cmp_lt(b).blend(a, b), a.cmp_gt(b).blend(a, b))
    };
    let (nx, fx) = slab(origin.x, min.x, max.x, inv.x);
    let (ny, fy) = slab(origin.y, min.y, max.y, inv.y);
    let (nz, fz) = slab(origin.z, min.z, max.z, inv.z);
    let (lt, gt) = (
        |a: F8, b: F8| a.cmp_lt(b).blend(a, b),
        |a: F8, b: F8| a.cmp_gt(b).blend(a, b),
    );
    // `max_element` then `f32::max(0)` (NaN gives 0), and `min_element`.
    let t0 = gt(nx, gt(ny, nz));
    let t0 = t0.cmp_gt(F8::ZERO).blend(t0, F8::ZERO);
    let t1 = lt(fx, lt(fy, fz));
    let hit = t0.cmp_le(t1) & t1.abs().cmp_lt(F8::splat(f32::INFINITY));
    hit.blend(t1, F8::ZERO)
}

/// A dense sample waiting for its light march: its lane, midpoint and weight `T (1 − ΔT)`.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Dense {
    lane: usize,
    p: Vec3,
    w: f32,
}

/// Most dense samples queued before their light is worked out.
const QUEUE: usize = 64;

/// Light-march steps whose noise corners are kept between groups (step `j` of one group of
/// eight dense samples lies next to step `j` of the group before).
const LIGHT_CACHED: usize = 4;

/// Queued dense samples of a packet, the corner caches of their light marches, and the
/// lattice table the march takes corners from.
pub(super) struct LightQueue<'a> {
    dense: [Dense; QUEUE],
    n: usize,
    corners: [CornerCache; LIGHT_CACHED],
    lattice: Option<&'a Lattice>,
}

impl<'a> LightQueue<'a> {
    /// An empty queue whose marches take corners from `lattice`.
    pub(super) fn new(lattice: Option<&'a Lattice>) -> LightQueue<'a> {
        LightQueue {
            dense: [Dense::default(); QUEUE],
            n: 0,
            corners: [CornerCache::default(); LIGHT_CACHED],
            lattice,
        }
    }
}

impl Volume {
    /// Queue the dense sample of lane `lane` at `p` (weight `w`); a full queue is worked
    /// out first.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn queue_dense(
        &self,
        q: &mut LightQueue<'_>,
        lane: usize,
        p: Vec3,
        w: f32,
        sun: Option<(Vec3, Vec3)>,
        phase: &[f32; LANES],
        out: &mut [VolumeSample; LANES],
        c: &mut Counters,
    ) {
        if q.n == QUEUE {
            self.flush(q, sun, phase, out, c);
        }
        q.dense[q.n] = Dense { lane, p, w };
        q.n += 1;
    }

    /// Work out the light of every queued dense sample, eight samples' light marches in
    /// lockstep (`sun_transmittance`'s loop lane-wise, each lane's optical depth summed in
    /// its own order), and add it to its lane, in the order the samples were queued.
    pub(super) fn flush(
        &self,
        q: &mut LightQueue<'_>,
        sun: Option<(Vec3, Vec3)>,
        phase: &[f32; LANES],
        out: &mut [VolumeSample; LANES],
        c: &mut Counters,
    ) {
        let n = std::mem::take(&mut q.n);
        let Some((l, radiance)) = sun else {
            return;
        };
        for group in (0..n).step_by(LANES) {
            let g = LANES.min(n - group);
            let dense: [Dense; LANES] = std::array::from_fn(|k| q.dense[group + k.min(g - 1)]);
            let mut depth = [0.0_f32; LANES];
            if self.light_march {
                depth = self.light_depths_x8(&dense, g, l, &mut q.corners, q.lattice, c);
            }
            // `exp(−σ · depth)` in lanes (the C library's `expf` bit for bit).
            let ts = if self.light_march {
                super::exp_x8(F8::splat(-self.sigma) * F8::from(depth)).to_array()
            } else {
                [1.0; LANES]
            };
            for ((d, &ts), _) in dense.iter().zip(&ts).zip(0..g) {
                let mut light = self.ambient;
                light += radiance * (ts * phase[d.lane]);
                out[d.lane].radiance += d.w * self.albedo * light;
            }
        }
    }

    /// The optical depths of the light marches of the first `g` of `dense` toward `l`:
    /// `sun_transmittance`'s loop with the eight marches in SIMD lanes (each lane's step,
    /// midpoint and sum are the plain one's operations in the plain order, so every depth is
    /// the plain one bit for bit), step `j`'s noise corners kept in `corners[j]`.
    fn light_depths_x8(
        &self,
        dense: &[Dense; LANES],
        g: usize,
        l: Vec3,
        corners: &mut [CornerCache; LIGHT_CACHED],
        lattice: Option<&Lattice>,
        c: &mut Counters,
    ) -> [f32; LANES] {
        let origin = Vec3x8::from_lanes(&std::array::from_fn(|k| dense[k].p));
        let exit = ray_box_exit_x8(origin, l, self.min, self.max);
        let (dir, step, half) = (Vec3x8::splat(l), F8::splat(self.light_step), F8::splat(0.5));
        let lanes = lane_mask((1u32 << g) - 1);
        let mut t = F8::ZERO;
        let mut depth = F8::ZERO;
        for j in 0..self.light_steps as usize {
            let marching = t.cmp_lt(exit) & lanes;
            let bits = marching.move_mask() as u32;
            if bits == 0 {
                break;
            }
            let dl = step.fast_min(exit - t);
            let at = origin + dir * (t + half * dl);
            // Lanes that are done take a marching lane's point (their value is not used; the
            // eight points stay together and share noise cells).
            let f = bits.trailing_zeros() as usize;
            let pick = |v: F8| marching.blend(v, F8::splat(v.as_array_ref()[f]));
            let p = Vec3x8 {
                x: pick(at.x),
                y: pick(at.y),
                z: pick(at.z),
            };
            // Where every marching lane is surely empty (density 0) or surely at `raw >= 1`
            // (density `density`), the octaves left cannot change the sum: 0 and 1 act the same.
            let raw = self.raw_octaves_x8_with(
                p,
                LIGHT_OCTAVES,
                corners.get_mut(j),
                lattice,
                |lo, hi, _| {
                    let (empty, full) = (hi.cmp_le(F8::ZERO), lo.cmp_ge(F8::ONE));
                    (empty | full | !marching)
                        .all()
                        .then(|| full.blend(F8::ONE, F8::ZERO))
                },
            );
            depth = marching.blend(depth + self.density_of_x8(raw) * dl, depth);
            t = marching.blend(t + dl, t);
            c.volume_light_steps += u64::from(bits.count_ones());
        }
        depth.to_array()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ray::Ray;
    use crate::volume::ray_box;

    #[test]
    fn the_lane_exits_are_ray_box_bit_for_bit_on_faces_edges_and_axis_directions() {
        let (min, max) = (Vec3::new(-6.0, 1.0, -6.0), Vec3::new(6.0, 3.5, 6.0));
        // Points inside, on faces, edges and corners, outside; directions along the axes
        // (a zero component: infinite slabs, and NaN products on a face), with −0, diagonal.
        let coords = [-7.0, -6.0, -0.0, 0.0, 1.0, 2.25, 3.5, 6.0, 1e-30];
        let dirs = [
            Vec3::X,
            -Vec3::Y,
            Vec3::new(0.0, -0.0, 1.0),
            Vec3::new(-0.0, 1.0, 0.0),
            Vec3::new(0.3, 0.8, -0.52).normalize(),
            Vec3::new(1e-30, 1.0, 0.0),
        ];
        let (mut hits, mut misses, mut nan, mut k) = (0, 0, 0, 0_usize);
        for dir in dirs {
            for _ in 0..200 {
                let p: [Vec3; LANES] = std::array::from_fn(|i| {
                    let c = |s: usize| coords[(k * 7 + i * s) % coords.len()];
                    Vec3::new(c(1), c(3), c(5))
                });
                k += 1;
                let got = ray_box_exit_x8(Vec3x8::from_lanes(&p), dir, min, max).to_array();
                for (g, &origin) in got.iter().zip(&p) {
                    let want = ray_box(&Ray { origin, dir }, min, max).map_or(0.0, |t| t.y);
                    assert_eq!(g.to_bits(), want.to_bits(), "{origin} {dir}: {g} vs {want}");
                    // A face along a zero direction component: `0 · ∞`, a NaN slab bound.
                    let on_face = |a: usize| origin[a] == min[a] || origin[a] == max[a];
                    nan += usize::from((0..3).any(|a| dir[a] == 0.0 && on_face(a)));
                    if want > 0.0 {
                        hits += 1;
                    } else {
                        misses += 1;
                    }
                }
            }
        }
        assert!(
            hits > 1000 && misses > 1000 && nan > 500,
            "{hits} {misses} {nan}"
        );
    }
}
