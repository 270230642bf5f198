//! Ambient occlusion by sampling the distance field along the normal (part 2,
//! "Kontaktschatten/Ambient Occlusion").
//!
//! At a surface point `p` with normal `n`, an open surface has `d(p + h n) = h` for small
//! `h`: nothing is nearer than the surface itself. In a crease or under an object, some other
//! surface is nearer, `d(p + h n) < h`, and the shortfall `h - d` says how much of the
//! hemisphere is closed. Inigo Quilez's estimate sums the shortfalls at `N` heights
//! `h_i = step · (i + 1)`, halving the weight of each farther sample:
//!
//! ```text
//! ao = clamp(1 - strength · Σ_{i=0}^{N-1} (h_i - d(p + h_i n)) / 2^i, 0, 1)
//! ```
//!
//! `ao = 1` is fully open, `0` fully occluded. It costs `N` SDF evaluations per shaded point
//! and no rays: the field already knows how far the neighbours are. The estimate only sees
//! geometry within `N · step` of `p`, so it gives contact shadows, not sky visibility. It is
//! applied to the ambient term only (the direct light has its shadow rays).

use glam::Vec3;
use wide::{CmpGt, CmpLt};

use crate::counters::Counters;
use crate::march::{march, Outcome};
use crate::normals::{normal, DEFAULT_NORMAL_STEP};
use crate::packet::{Vec3x8, F8, LANES};
use crate::scene::Scene;
use crate::sdf::Sdf;
use crate::shading::{gamma_encode, PixelShader};

/// The settings of ambient occlusion (see the module docs for the formula).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AmbientOcclusion {
    /// Samples along the normal `N` (1 to [`MAX_AO_SAMPLES`]); each is one SDF evaluation.
    pub samples: u32,
    /// Distance between samples: sample `i` is at `step · (i + 1)` above the surface.
    pub step: f32,
    /// Strength `k` of the occlusion (0: none).
    pub strength: f32,
}

/// The largest sample count accepted.
pub const MAX_AO_SAMPLES: u32 = 64;

impl Default for AmbientOcclusion {
    /// Five samples 0.06 apart (reach 0.3), strength 3: a modest contact shadow.
    fn default() -> Self {
        AmbientOcclusion {
            samples: 5,
            step: 0.06,
            strength: 3.0,
        }
    }
}

impl AmbientOcclusion {
    /// Check every field; the error names the field and the accepted range.
    pub fn validate(&self) -> Result<(), String> {
        if self.samples == 0 || self.samples > MAX_AO_SAMPLES {
            return Err(format!(
                "ambient occlusion samples must be in 1..={MAX_AO_SAMPLES}, got {}",
                self.samples
            ));
        }
        if !(self.step > 0.0 && self.step.is_finite()) {
            return Err(format!(
                "ambient occlusion step must be a positive finite number, got {}",
                self.step
            ));
        }
        if !(self.strength >= 0.0 && self.strength.is_finite()) {
            return Err(format!(
                "ambient occlusion strength must be finite and non-negative, got {}",
                self.strength
            ));
        }
        Ok(())
    }

    /// The farthest sample's height above the surface, `step · samples`.
    #[must_use]
    pub fn reach(&self) -> f32 {
        self.step * self.samples as f32
    }

    /// Count one estimate in `c`: one point, [`Self::samples`] evaluations.
    #[inline]
    pub fn record(&self, c: &mut Counters) {
        c.ao_points += 1;
        c.ao_evals += u64::from(self.samples);
        c.sdf_evals += u64::from(self.samples);
    }
}

/// The unclamped occlusion sum `Σ (h_i - d(p + h_i n)) / 2^i` at `p` (unit normal `n`).
#[inline]
#[must_use]
pub fn occlusion_sum<S: Sdf + ?Sized>(sdf: &S, p: Vec3, n: Vec3, ao: &AmbientOcclusion) -> f32 {
    let mut sum = 0.0;
    let mut weight = 1.0;
    for i in 0..ao.samples {
        let h = ao.step * (i + 1) as f32;
        let d = sdf.distance(p + n * h);
        // A NaN distance adds nothing (the estimate stays finite).
        let shortfall = h - d;
        if shortfall.is_finite() {
            sum += shortfall * weight;
        }
        weight *= 0.5;
    }
    sum
}

/// Ambient occlusion at `p` (unit normal `n`): 1 open, 0 closed; always in `[0, 1]`.
#[inline]
#[must_use]
pub fn ambient_occlusion<S: Sdf + ?Sized>(sdf: &S, p: Vec3, n: Vec3, ao: &AmbientOcclusion) -> f32 {
    let v = 1.0 - ao.strength * occlusion_sum(sdf, p, n, ao);
    if v.is_nan() {
        1.0
    } else {
        v.clamp(0.0, 1.0)
    }
}

/// [`ambient_occlusion`], with its work added to `c` (`ao_points`, `ao_evals`, `sdf_evals`).
#[inline]
pub fn ambient_occlusion_counted<S: Sdf + ?Sized>(
    sdf: &S,
    p: Vec3,
    n: Vec3,
    ao: &AmbientOcclusion,
    c: &mut Counters,
) -> f32 {
    ao.record(c);
    ambient_occlusion(sdf, p, n, ao)
}

/// [`ambient_occlusion`] at eight points at once (unit normals `n`): each sample height is
/// one [`Sdf::distance_x8`] for the eight points, and every lane repeats the scalar
/// arithmetic in the same order (the shortfall skipped where it is not finite, the NaN and
/// clamp rules), so lane `i` equals `ambient_occlusion(sdf, p[i], n[i], ao)` bit for bit
/// when `distance_x8` equals `distance`. Not counted (see [`AmbientOcclusion::record`]).
#[inline]
#[must_use]
pub fn ambient_occlusion_x8<S: Sdf + ?Sized>(
    sdf: &S,
    p: Vec3x8,
    n: Vec3x8,
    ao: &AmbientOcclusion,
) -> F8 {
    let mut sum = F8::ZERO;
    let mut weight = 1.0_f32;
    for i in 0..ao.samples {
        let h = F8::splat(ao.step * (i + 1) as f32);
        let d = sdf.distance_x8(p + n * h);
        let shortfall = h - d;
        sum = shortfall
            .is_finite()
            .blend(sum + shortfall * F8::splat(weight), sum);
        weight *= 0.5;
    }
    let v = F8::ONE - F8::splat(ao.strength) * sum;
    // `f32::clamp(0, 1)`, then NaN to 1.
    let v = v.cmp_lt(F8::ZERO).blend(F8::ZERO, v);
    let v = v.cmp_gt(F8::ONE).blend(F8::ONE, v);
    v.is_nan().blend(F8::ONE, v)
}

/// The packet path's occlusion of a span's surface points: [`ambient_occlusion_x8`] at the
/// lanes in `lit` (bit `i`), 1 elsewhere. The render path multiplies the ambient term by it
/// and counts each lit lane with [`AmbientOcclusion::record`], as the plain path does.
#[inline]
#[must_use]
pub fn span_occlusion<S: Sdf + ?Sized>(
    sdf: &S,
    points: &[Vec3; LANES],
    normals: &[Vec3; LANES],
    lit: u32,
    ao: &AmbientOcclusion,
) -> [f32; LANES] {
    if lit == 0 {
        return [1.0; LANES];
    }
    let v = ambient_occlusion_x8(
        sdf,
        Vec3x8::from_lanes(points),
        Vec3x8::from_lanes(normals),
        ao,
    )
    .to_array();
    std::array::from_fn(|i| if lit & (1 << i) != 0 { v[i] } else { 1.0 })
}

/// The occlusion alone, as a grey image: white where open, black where closed, white sky.
/// Marches the primary ray with the scene's settings and estimates `ao` at each hit.
#[derive(Clone, Debug)]
pub struct AoView<'a, S> {
    /// The scene.
    pub scene: &'a Scene<S>,
    /// The occlusion settings shown.
    pub ao: AmbientOcclusion,
}

impl<S: Sdf> PixelShader for AoView<'_, S> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let scene = self.scene;
        let ray = scene.camera.ray_for_pixel(x, y, width, height);
        let r = march(&scene.sdf, &ray, &scene.march);
        c.primary(&r);
        match r.outcome {
            Outcome::Hit => {
                let p = ray.at(r.t);
                let n = normal(&scene.sdf, p, scene.normals, DEFAULT_NORMAL_STEP, -ray.dir);
                c.sdf_evals += u64::from(scene.normals.evals());
                let ao = ambient_occlusion_counted(&scene.sdf, p, n, &self.ao, c);
                gamma_encode(Vec3::splat(ao))
            }
            Outcome::Invalid => Vec3::new(1.0, 0.0, 1.0),
            Outcome::Inside => Vec3::ZERO,
            Outcome::Miss | Outcome::StepLimit => Vec3::ONE,
        }
    }

    fn max_steps(&self) -> u32 {
        self.scene.march.max_steps
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::primitives::{sd_box, sd_plane, sd_sphere};
    use crate::scenes::OcclusionScene;

    #[test]
    fn packet_occlusion_equals_the_plain_estimate_in_every_lane() {
        let scene = OcclusionScene;
        let mut seed = 7u32;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32
        };
        for samples in [1, 5, 9] {
            let ao = AmbientOcclusion {
                samples,
                ..OcclusionScene::AO
            };
            for _ in 0..500 {
                let p: [Vec3; LANES] = std::array::from_fn(|_| {
                    Vec3::new(6.0 * rnd() - 3.2, 2.0 * rnd() - 0.1, 5.5 * rnd() - 3.5)
                });
                let n: [Vec3; LANES] = std::array::from_fn(|_| {
                    Vec3::new(rnd() - 0.5, rnd() - 0.2, rnd() - 0.5).normalize_or(Vec3::Y)
                });
                let got = span_occlusion(&scene, &p, &n, 0b1011_1111, &ao);
                for i in 0..LANES {
                    let want = if i == 6 {
                        1.0
                    } else {
                        ambient_occlusion(&scene, p[i], n[i], &ao)
                    };
                    assert_eq!(got[i].to_bits(), want.to_bits(), "{} {}", p[i], n[i]);
                }
            }
        }
        // A field that is NaN somewhere: the lanes follow the scalar rules.
        let nan = |_: Vec3| f32::NAN;
        let v = ambient_occlusion_x8(
            &nan,
            Vec3x8::splat(Vec3::ZERO),
            Vec3x8::splat(Vec3::Y),
            &OcclusionScene::AO,
        );
        assert_eq!(v.to_array(), [1.0; LANES]);
    }

    fn floor_and_wall(p: Vec3) -> f32 {
        // The floor y = 0 and a wall x = 0 (solid for x < 0): a concave corner along z.
        sd_plane(p, 0.0).min(p.x)
    }

    #[test]
    fn open_floor_is_unoccluded_and_a_corner_is_darker() {
        let ao = AmbientOcclusion::default();
        let far = ambient_occlusion(&floor_and_wall, Vec3::new(5.0, 0.0, 0.0), Vec3::Y, &ao);
        assert!((far - 1.0).abs() < 1e-5, "{far}");
        let corner = ambient_occlusion(&floor_and_wall, Vec3::new(0.02, 0.0, 0.0), Vec3::Y, &ao);
        assert!(corner < 0.6, "{corner}");
        let near = ambient_occlusion(&floor_and_wall, Vec3::new(0.15, 0.0, 0.0), Vec3::Y, &ao);
        assert!(corner < near && near < far, "{corner} {near} {far}");
    }

    #[test]
    fn occlusion_is_monotone_in_strength_and_bounded() {
        let s = |p: Vec3| sd_plane(p, 0.0).min(sd_sphere(p - Vec3::new(0.0, 0.5, 0.0), 0.45));
        let p = Vec3::new(0.25, 0.0, 0.0);
        let mut last = 2.0;
        for k in [0.0, 0.5, 1.0, 2.0, 4.0, 8.0, 100.0] {
            let ao = AmbientOcclusion {
                strength: k,
                ..AmbientOcclusion::default()
            };
            let v = ambient_occlusion(&s, p, Vec3::Y, &ao);
            assert!(
                (0.0..=1.0).contains(&v) && v <= last,
                "k {k}: {v} after {last}"
            );
            last = v;
        }
        assert!(last < 0.01);
    }

    #[test]
    fn counted_version_counts_one_point_and_n_evals() {
        let ao = AmbientOcclusion {
            samples: 7,
            ..AmbientOcclusion::default()
        };
        let mut c = Counters::default();
        let b = |p: Vec3| sd_box(p, Vec3::ONE);
        let v = ambient_occlusion_counted(&b, Vec3::Y, Vec3::Y, &ao, &mut c);
        assert_eq!(v, ambient_occlusion(&b, Vec3::Y, Vec3::Y, &ao));
        assert_eq!((c.ao_points, c.ao_evals, c.sdf_evals), (1, 7, 7));
        let nan = |_: Vec3| f32::NAN;
        assert_eq!(ambient_occlusion(&nan, Vec3::ZERO, Vec3::Y, &ao), 1.0);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let bad = |ao: AmbientOcclusion| ao.validate().unwrap_err();
        let d = AmbientOcclusion::default();
        assert!(bad(AmbientOcclusion { samples: 0, ..d }).contains("samples"));
        assert!(bad(AmbientOcclusion { samples: 65, ..d }).contains("samples"));
        assert!(bad(AmbientOcclusion { step: 0.0, ..d }).contains("step"));
        assert!(bad(AmbientOcclusion {
            strength: f32::NAN,
            ..d
        })
        .contains("strength"));
        assert!(d.validate().is_ok());
    }
}
