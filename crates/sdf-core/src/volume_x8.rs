//! The fast path of [`crate::volume`]: eight camera rays through the medium in lockstep, the
//! density noise in SIMD lanes, and the light marches of the dense samples batched eight at
//! a time.
//!
//! The plain definition is [`Volume::integrate`]; this module repeats its operations in the
//! same order, so every lane's transmittance, radiance and step counts equal the plain march
//! of that ray bit for bit (`tests/tests/volume_packets.rs`):
//!
//! - [`value_noise3_x8`] is `procedural::value_noise3` lane-wise: the floor (by truncation and
//!   a correction without SSE4.1), exact for `|x| < 2²³` (a packet with a larger or non-finite
//!   coordinate takes the scalar function lane by lane), the hash's wrapping products, the
//!   quintic fade and the trilinear blend in the same order. The camera and light marches take
//!   a cell's corners from a [`Lattice`] table where the chapter keeps one and the lanes lie
//!   in one or two cells of it (`volume_x8/lattice.rs`).
//! - [`Volume::integrate_x8`] steps each lane by its own rule (adaptive jumps, the end of its
//!   segment, its transmittance) and evaluates the eight midpoints' density in one packet.
//! - The light march of a dense sample does not change the transmittance, only the light
//!   it adds: `L += w · albedo · (ambient + sun · T_sun · phase)` with `w = T (1 − ΔT)` known
//!   at the sample. So the dense samples are queued with their `w`, and their light-march
//!   samples are evaluated eight at a time (full packets whatever the lanes do); each lane's
//!   sums are then taken in the plain order (`volume_x8/light.rs`; the exit from the box in
//!   lanes too).
//! - The noise (`volume_x8/noise.rs`) stops before its last octaves where a bound on them
//!   (each value noise lies in `[-1, 1]`) settles every lane: a camera sample surely empty
//!   that takes the plain step, a light sample surely empty or surely at `raw >= 1`. A
//!   stand-in value that acts the same is the result there, so the march is still the plain
//!   one bit for bit.
//!
//! Under [`crate::accel::textbook`] the volume shader does not come here.

mod expf;
mod lattice;
mod light;
mod noise;

use glam::Vec3;
use wide::{CmpGt, CmpLe, CmpLt};

pub use expf::exp_x8;
pub use lattice::Lattice;
use light::LightQueue;
pub use noise::{fbm3_x8, value_noise3_x8, CornerCache};
use noise::{fbm3_x8_with, BOUND_SLACK};

use crate::counters::Counters;
use crate::packet::{Vec3x8, F8, LANES};
use crate::ray::Ray;
use crate::volume::{henyey_greenstein, ray_box, DensityField, Volume, VolumeSample};

/// The lanes whose bit is set in `bits`, as a mask.
#[inline]
fn lane_mask(bits: u32) -> F8 {
    F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
        if bits & (1 << i) != 0 {
            f32::from_bits(u32::MAX)
        } else {
            0.0
        }
    }))
}

/// `f(i)` for each lane `i` whose bit is set in `bits`, lowest first.
#[inline(always)]
fn for_bits(mut bits: u32, mut f: impl FnMut(usize)) {
    while bits != 0 {
        f(bits.trailing_zeros() as usize);
        bits &= bits - 1;
    }
}

impl Volume {
    /// [`Volume::raw_octaves`] of eight points, equal to it lane by lane bit for bit.
    #[inline]
    #[must_use]
    pub fn raw_octaves_x8(&self, p: Vec3x8, max_octaves: u32) -> F8 {
        self.raw_octaves_x8_with(p, max_octaves, None, None, |_, _, _| None)
    }

    /// [`Volume::raw_octaves_x8`] with the noise's corners kept in `cache` between calls
    /// (the camera rays' march, whose lanes stay in a cell for several steps).
    #[inline]
    #[must_use]
    pub fn raw_cached_x8(&self, p: Vec3x8, cache: &mut CornerCache) -> F8 {
        self.raw_octaves_x8_with(p, u32::MAX, Some(cache), None, |_, _, _| None)
    }

    /// The clouds' field of eight points with the noise's octaves summed only as far as
    /// needed: before each octave past the first, `settle(lo, hi)` gets bounds of every
    /// lane's `raw` (`lo <= raw <= hi`, from the octaves so far and the most the others can
    /// add); where it returns a stand-in, the rest is not evaluated and the stand-in is the
    /// result. With a `settle` that returns `None` it is `raw_octaves_x8`, bit for bit.
    #[inline(always)]
    fn raw_octaves_x8_with(
        &self,
        p: Vec3x8,
        max_octaves: u32,
        cache: Option<&mut CornerCache>,
        lattice: Option<&Lattice>,
        mut settle: impl FnMut(F8, F8, f32) -> Option<F8>,
    ) -> F8 {
        match self.field {
            DensityField::Slab { .. } => {
                let lanes = p.to_lanes();
                F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                    self.raw_octaves(lanes[i], max_octaves)
                }))
            }
            DensityField::Clouds {
                frequency,
                octaves,
                coverage,
                falloff,
                offset,
            } => {
                let h = ((p.y - F8::splat(self.min.y)) / F8::splat(self.max.y - self.min.y))
                    .fast_max(F8::ZERO)
                    .fast_min(F8::ONE);
                let shape = F8::splat(4.0) * h * (F8::ONE - h);
                let q = p * F8::splat(frequency) + offset;
                let height = F8::splat(falloff) * (F8::ONE - shape);
                let base = F8::splat(coverage) - height;
                let bounds = |partial: F8, rest: f32| {
                    let reach = F8::splat(rest + BOUND_SLACK);
                    settle(partial + base - reach, partial + base + reach, rest)
                };
                match fbm3_x8_with(q, octaves.min(max_octaves), cache, lattice, bounds) {
                    Ok(fbm) => fbm + F8::splat(coverage) - height,
                    Err(stand_in) => stand_in,
                }
            }
        }
    }

    /// [`Volume::integrate`] of up to eight rays at once (lanes whose bit is set in
    /// `active`), each up to its own `t_max`: equal to the plain march of each ray bit for
    /// bit, with the same counts.
    #[must_use]
    pub fn integrate_x8(
        &self,
        rays: &[Ray; LANES],
        t_max: &[f32; LANES],
        active: u32,
        sun: Option<(Vec3, Vec3)>,
        c: &mut Counters,
    ) -> [VolumeSample; LANES] {
        self.integrate_lattice_x8(rays, t_max, active, sun, None, c)
    }

    /// [`Volume::integrate_x8`] with the noise's corners taken from `lattice` where it holds
    /// them (the same values: the same result bit for bit, whatever the table covers).
    #[must_use]
    pub fn integrate_lattice_x8(
        &self,
        rays: &[Ray; LANES],
        t_max: &[f32; LANES],
        active: u32,
        sun: Option<(Vec3, Vec3)>,
        lattice: Option<&Lattice>,
        c: &mut Counters,
    ) -> [VolumeSample; LANES] {
        let mut out = [VolumeSample {
            transmittance: 1.0,
            radiance: Vec3::ZERO,
            steps: 0,
        }; LANES];
        let mut t = [0.0_f32; LANES];
        let mut end = [0.0_f32; LANES];
        let mut phase = [0.0_f32; LANES];
        let mut live = 0u32;
        for i in (0..LANES).filter(|i| active & (1 << i) != 0) {
            let Some(span) = ray_box(&rays[i], self.min, self.max) else {
                continue;
            };
            (t[i], end[i]) = (span.x, span.y.min(t_max[i]));
            phase[i] = sun.map_or(0.0, |(l, _)| {
                henyey_greenstein(rays[i].dir.dot(l), self.phase_g)
            });
            if t[i] < end[i] && self.max_steps > 0 {
                live |= 1 << i;
            }
        }
        let inv_l = 1.0 / self.lipschitz();
        let mut queue = LightQueue::new(lattice);
        // The lanes' rays, positions and step counts in SIMD lanes; each line below is the
        // plain loop's arithmetic lane-wise (`Ray::at`, `step.min(end − t)`, the jump).
        // Lanes that are not marching follow a live one (same ray, same steps), so the
        // eight points stay together and share noise cells.
        let follow = live.trailing_zeros() as usize % LANES;
        let lane = |i: usize| if live & (1 << i) != 0 { i } else { follow };
        let mut o = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[lane(i)].origin));
        let mut d = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[lane(i)].dir));
        let mut tv = F8::from(std::array::from_fn::<f32, LANES, _>(|i| t[lane(i)]));
        let mut endv = F8::from(std::array::from_fn::<f32, LANES, _>(|i| end[lane(i)]));
        let (step, half, inv) = (F8::splat(self.step), F8::splat(0.5), F8::splat(inv_l));
        let most = F8::splat(self.max_steps as f32); // exact: at most 100 000
        let mut steps = F8::ZERO;
        let mut livem = lane_mask(live);
        // Each lane's transmittance `T` (written to `out` at the end).
        let mut trans = F8::ONE;
        let mut corners = CornerCache::default();
        // The widest interval of `raw` that can still settle a sample as a plain empty step.
        let reach = 0.5 * self.step / inv_l;
        while live != 0 {
            let dt = step.fast_min(endv - tv);
            let pm = o + d * (tv + half * dt);
            // A packet whose live lanes are all empty and take the plain step there (`dt`,
            // not a jump: `raw` above −dt·L/2) needs no more octaves; −0 acts the same.
            let raw = self.raw_octaves_x8_with(
                pm,
                u32::MAX,
                Some(&mut corners),
                lattice,
                |lo, hi, rest| {
                    if 2.0 * rest >= reach {
                        return None; // the octaves left could still decide between dense and a jump
                    }
                    let empty = hi.cmp_lt(F8::ZERO);
                    let plain = if self.adaptive {
                        empty & (half * dt - lo * inv).cmp_le(dt)
                    } else {
                        empty
                    };
                    (plain | !livem).all().then_some(F8::splat(-0.0))
                },
            );
            steps += livem & F8::ONE;
            let dense = raw.cmp_gt(F8::ZERO) & livem;
            let bits = dense.move_mask() as u32;
            let mut spent = 0u32;
            if bits != 0 {
                // `−σ ρ Δt` lane-wise in the plain order, its `exp` in lanes (the C library's
                // `expf` bit for bit, `volume_x8/expf.rs`), the weight `T (1 − ΔT)` and the
                // new `T` lane-wise.
                let arg = F8::splat(-self.sigma) * self.density_of_x8(raw) * dt;
                let dtr = dense.blend(exp_x8(dense.blend(arg, F8::ZERO)), F8::ONE);
                let w = (trans * (F8::ONE - dtr)).to_array();
                if sun.is_some() {
                    for_bits(bits, |i| {
                        let p = Vec3::new(
                            pm.x.as_array_ref()[i],
                            pm.y.as_array_ref()[i],
                            pm.z.as_array_ref()[i],
                        );
                        self.queue_dense(&mut queue, i, p, w[i], sun, &phase, &mut out, c);
                    });
                } else {
                    for_bits(bits, |i| {
                        out[i].radiance += w[i] * self.albedo * self.ambient
                    });
                }
                trans = dense.blend(trans * dtr, trans);
                let low = trans.cmp_lt(F8::splat(self.min_transmittance)) & dense;
                spent = low.move_mask() as u32;
            }
            // Dense: the fixed step; empty: the jump past the empty ball (adaptive). `max`,
            // not `fast_max`: a NaN `raw` (a NaN ray) takes `dt`, as `f32::max` does.
            let empty_step = if self.adaptive {
                dt.max(half * dt - raw * inv)
            } else {
                dt
            };
            // Every lane steps by its own sample (a follower as the lane it follows).
            tv = raw.cmp_gt(F8::ZERO).blend(tv + dt, tv + empty_step);
            livem = livem & tv.cmp_lt(endv) & steps.cmp_lt(most);
            if spent != 0 {
                livem &= !lane_mask(spent);
            }
            let was = live;
            live = livem.move_mask() as u32;
            if live != was && live != 0 {
                // Lanes that stopped follow a live lane from here.
                let f = live.trailing_zeros() as usize;
                let dead = !livem;
                let pick = |v: F8| dead.blend(F8::splat(v.as_array_ref()[f]), v);
                o = Vec3x8 {
                    x: pick(o.x),
                    y: pick(o.y),
                    z: pick(o.z),
                };
                d = Vec3x8 {
                    x: pick(d.x),
                    y: pick(d.y),
                    z: pick(d.z),
                };
                tv = pick(tv);
                endv = pick(endv);
            }
        }
        let (steps, trans) = (steps.to_array(), trans.to_array());
        for ((o, s), t) in out.iter_mut().zip(steps).zip(trans) {
            (o.steps, o.transmittance) = (s as u32, t);
        }
        self.flush(&mut queue, sun, &phase, &mut out, c);
        for o in &out {
            c.volume_steps += u64::from(o.steps);
        }
        out
    }

    /// [`Volume::density_of`] lane-wise, bit for bit.
    #[inline]
    fn density_of_x8(&self, raw: F8) -> F8 {
        let rho = match self.field {
            DensityField::Slab { .. } => F8::splat(self.density),
            DensityField::Clouds { .. } => F8::splat(self.density) * raw.fast_min(F8::ONE),
        };
        raw.cmp_gt(F8::ZERO).blend(rho, F8::ZERO)
    }
}
