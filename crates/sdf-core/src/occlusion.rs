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

use crate::counters::Counters;
use crate::march::{march, Outcome};
use crate::normals::{normal, DEFAULT_NORMAL_STEP};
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
    c.ao_points += 1;
    c.ao_evals += u64::from(ao.samples);
    c.sdf_evals += u64::from(ao.samples);
    ambient_occlusion(sdf, p, n, ao)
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
