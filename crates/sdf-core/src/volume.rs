//! Volumetric rendering of a density field: clouds (outlook "Teil 2": *volumetrische Effekte:
//! z.B. Wolken*).
//!
//! A cloud has no surface to hit; light is absorbed and scattered all along the ray. Along a
//! camera ray through a medium of density `ρ(p)` and extinction `σ` per unit density, the
//! light that gets through a segment of length `s` is (Beer-Lambert)
//!
//! ```text
//! T(s) = exp(−σ ∫₀ˢ ρ(ray(u)) du)
//! ```
//!
//! The march takes steps `Δt` (density at each step's midpoint, `ρᵢ`), and at each one adds
//! the light scattered toward the eye, weighted by what still gets through (energy-conserving
//! form: a very dense step shows its in-scattered light `Sᵢ`, no more):
//!
//! ```text
//! ΔTᵢ = exp(−σ ρᵢ Δt)
//! L  += T · Sᵢ · (1 − ΔTᵢ)          T *= ΔTᵢ
//! Sᵢ  = albedo · (sun · T_sun(pᵢ) · 4π·p_HG(cos θ) + ambient)
//! T_sun(pᵢ) = exp(−σ Σⱼ ρ(pᵢ + (j + ½) Δl · l) Δl)          the light march (self-shadowing,
//!                                                             on a 2-octave fbm: LIGHT_OCTAVES)
//! p_HG(cos θ) = (1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2})   Henyey-Greenstein phase
//! ```
//!
//! and the colour of a solid behind the cloud, or the sky, arrives as `T · colour`. The volume
//! lives in a box (the ray's segment inside it is found analytically, nothing is sampled
//! outside) and the march stops at the solid's hit distance.
//!
//! **Adaptive steps.** The density is zero where a field `raw(p)` is `<= 0` (clouds:
//! `ρ = density · clamp(raw, 0, 1)`, a slab: `density` inside), and `raw` has a known
//! Lipschitz bound `L` ([`Volume::lipschitz`]). Where a midpoint has
//! `raw <= 0`, the ball of radius `−raw / L` around it is empty, so the march jumps past it,
//! exactly as sphere tracing jumps by the distance. Inside the cloud it takes the fixed steps;
//! the result equals the fixed-step march up to where the steps fall, in far fewer steps.

use glam::{Vec2, Vec3};

use crate::accel::textbook;
use crate::counters::Counters;
use crate::march::Outcome;
use crate::normals::{normal, DEFAULT_NORMAL_STEP};
use crate::packet::LANES;
use crate::procedural::{fbm3, fbm3_lipschitz};
use crate::ray::Ray;
use crate::render::SceneShader;
use crate::scene::Scene;
use crate::sdf::Sdf;
use crate::shading::{span_rays, PixelShader};
use crate::volume_x8::Lattice;

/// Octaves of the clouds' fbm the light march samples: self-shadowing needs only the large
/// shapes, and the light march is most of the cost.
pub const LIGHT_OCTAVES: u32 = 2;

/// Where the medium is dense.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum DensityField {
    /// Constant density between the planes `y = bottom` and `y = top` (inside the box):
    /// `raw` is the signed distance to the slab's faces, positive inside (exact, `L = 1`).
    Slab {
        /// Lower face.
        bottom: f32,
        /// Upper face.
        top: f32,
    },
    /// Clouds: `raw = fbm3(frequency · p + offset) + coverage − falloff · (1 − 4h(1 − h))`,
    /// `h` the height in the box from 0 (bottom) to 1 (top), so clouds thin out at the top
    /// and bottom of the box and vanish at its faces when `falloff > 1 + coverage`.
    Clouds {
        /// Noise cells per world unit.
        frequency: f32,
        /// Octaves of the fbm.
        octaves: u32,
        /// Added to the noise: higher covers more of the sky.
        coverage: f32,
        /// How strongly the clouds thin toward the box's top and bottom.
        falloff: f32,
        /// Shift of the noise (wind: move it with time).
        offset: Vec3,
    },
}

/// A participating medium in a box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Volume {
    /// Lower corner of the bounding box.
    pub min: Vec3,
    /// Upper corner of the bounding box.
    pub max: Vec3,
    /// The shape of the density.
    pub field: DensityField,
    /// The scale of `ρ` (see [`Volume::density_of`]); 0 is an empty volume.
    pub density: f32,
    /// Extinction per unit density per unit length (`σ`).
    pub sigma: f32,
    /// Scattering colour (single-scattering albedo), in `[0, 1]`.
    pub albedo: Vec3,
    /// Step along camera rays inside the medium (fixed mode: everywhere in the box).
    pub step: f32,
    /// Jump through empty space by the field's bound (see the module docs).
    pub adaptive: bool,
    /// Most density samples per camera ray.
    pub max_steps: u32,
    /// March toward the sun at every sample (self-shadowing); off: the sun is unoccluded.
    pub light_march: bool,
    /// Samples per light march.
    pub light_steps: u32,
    /// Step of the light march.
    pub light_step: f32,
    /// Henyey-Greenstein anisotropy `g` in `(-1, 1)`: 0 isotropic, > 0 forward scattering.
    pub phase_g: f32,
    /// Light scattered from the sky in every direction (linear RGB).
    pub ambient: Vec3,
    /// Stop the march when the transmittance drops below this (0: never).
    pub min_transmittance: f32,
}

/// What a volume march found along one ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VolumeSample {
    /// Fraction of the light from behind that gets through, in `[0, 1]`.
    pub transmittance: f32,
    /// Light scattered toward the eye by the medium (linear RGB).
    pub radiance: Vec3,
    /// Density samples taken.
    pub steps: u32,
}

/// Henyey-Greenstein phase function times 4π (so isotropic scattering, `g = 0`, is 1).
#[inline]
#[must_use]
pub fn henyey_greenstein(cos_theta: f32, g: f32) -> f32 {
    let g2 = g * g;
    let denom = (1.0 + g2 - 2.0 * g * cos_theta).max(1e-6);
    (1.0 - g2) / (denom * denom.sqrt())
}

/// The parameter interval `[t0, t1]` (`t0 >= 0`) where `ray` is inside the box `min..max`,
/// or `None`.
#[inline]
#[must_use]
pub fn ray_box(ray: &Ray, min: Vec3, max: Vec3) -> Option<Vec2> {
    let inv = ray.dir.recip();
    let a = (min - ray.origin) * inv;
    let b = (max - ray.origin) * inv;
    let t0 = a.min(b).max_element().max(0.0);
    let t1 = a.max(b).min_element();
    (t0 <= t1 && t1.is_finite()).then(|| Vec2::new(t0, t1))
}

impl Volume {
    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.min.is_finite() && self.max.is_finite() && self.min.cmplt(self.max).all()) {
            return Err("volume: the box needs finite min < max on every axis".into());
        }
        for (name, v) in [("density", self.density), ("sigma", self.sigma)] {
            if !(v >= 0.0 && v.is_finite()) {
                return Err(format!("volume: {name} must be finite and >= 0, got {v}"));
            }
        }
        if !(self.step > 1e-4 && self.step.is_finite()) {
            return Err(format!("volume: step must be > 0.0001, got {}", self.step));
        }
        if !(self.light_step > 1e-4 && self.light_step.is_finite()) {
            return Err(format!(
                "volume: light step must be > 0.0001, got {}",
                self.light_step
            ));
        }
        if !(1..=100_000).contains(&self.max_steps) || self.light_steps > 1000 {
            return Err(format!(
                "volume: max steps must be in 1..=100000 and light steps at most 1000, got {} and {}",
                self.max_steps, self.light_steps
            ));
        }
        if !(self.phase_g > -1.0 && self.phase_g < 1.0) {
            return Err(format!(
                "volume: phase g must be in (-1, 1), got {}",
                self.phase_g
            ));
        }
        let colour = |c: Vec3| c.is_finite() && c.min_element() >= 0.0;
        if !(colour(self.albedo) && self.albedo.max_element() <= 1.0 && colour(self.ambient)) {
            return Err("volume: albedo must be in [0, 1] and ambient non-negative".into());
        }
        if !(0.0..1.0).contains(&self.min_transmittance) {
            return Err(format!(
                "volume: min transmittance must be in [0, 1), got {}",
                self.min_transmittance
            ));
        }
        match self.field {
            DensityField::Slab { bottom, top } if !(bottom < top) => {
                Err(format!("volume: slab needs bottom < top, got {bottom}, {top}"))
            }
            DensityField::Clouds {
                frequency,
                octaves,
                coverage,
                falloff,
                offset,
            } if !(frequency > 0.0
                && frequency.is_finite()
                && (1..=8).contains(&octaves)
                && coverage.is_finite()
                && falloff >= 0.0
                && falloff.is_finite()
                && offset.is_finite()) =>
            {
                Err("volume: clouds need frequency > 0, 1..=8 octaves, finite coverage, falloff >= 0".into())
            }
            _ => Ok(()),
        }
    }

    /// The field `raw(p)`: the density is zero where it is `<= 0` ([`Volume::density_of`]).
    #[inline]
    #[must_use]
    pub fn raw(&self, p: Vec3) -> f32 {
        self.raw_octaves(p, u32::MAX)
    }

    /// [`Volume::raw`] with the clouds' fbm cut to at most `max_octaves` octaves (the light
    /// march's coarser level of detail).
    #[inline]
    #[must_use]
    pub fn raw_octaves(&self, p: Vec3, max_octaves: u32) -> f32 {
        match self.field {
            DensityField::Slab { bottom, top } => (p.y - bottom).min(top - p.y),
            DensityField::Clouds {
                frequency,
                octaves,
                coverage,
                falloff,
                offset,
            } => {
                let h = ((p.y - self.min.y) / (self.max.y - self.min.y)).clamp(0.0, 1.0);
                let shape = 4.0 * h * (1.0 - h);
                fbm3(p * frequency + offset, octaves.min(max_octaves)) + coverage
                    - falloff * (1.0 - shape)
            }
        }
    }

    /// A Lipschitz bound of [`Volume::raw`]: `|raw(p) − raw(q)| <= L |p − q|`.
    #[must_use]
    pub fn lipschitz(&self) -> f32 {
        match self.field {
            DensityField::Slab { .. } => 1.0,
            DensityField::Clouds {
                frequency,
                octaves,
                falloff,
                ..
            } => fbm3_lipschitz(octaves) * frequency + falloff * 4.0 / (self.max.y - self.min.y),
        }
    }

    /// Density of a point whose field value is `raw`: `density` inside a slab, and
    /// `density · clamp(raw, 0, 1)` in clouds (soft edges); 0 where `raw <= 0`.
    #[inline]
    #[must_use]
    pub fn density_of(&self, raw: f32) -> f32 {
        if !(raw > 0.0) {
            return 0.0;
        }
        match self.field {
            DensityField::Slab { .. } => self.density,
            DensityField::Clouds { .. } => self.density * raw.min(1.0),
        }
    }

    /// Density `ρ(p)`.
    #[inline]
    #[must_use]
    pub fn density_at(&self, p: Vec3) -> f32 {
        self.density_of(self.raw(p))
    }

    /// Transmittance toward the light from `p` along the unit direction `l`: the light march.
    #[inline]
    fn sun_transmittance(&self, p: Vec3, l: Vec3, c: &mut Counters) -> f32 {
        let exit = ray_box(&Ray { origin: p, dir: l }, self.min, self.max).map_or(0.0, |t| t.y);
        let mut depth = 0.0;
        let mut t = 0.0;
        for _ in 0..self.light_steps {
            if t >= exit {
                break;
            }
            let dl = self.light_step.min(exit - t);
            let raw = self.raw_octaves(p + l * (t + 0.5 * dl), LIGHT_OCTAVES);
            depth += self.density_of(raw) * dl;
            c.volume_light_steps += 1;
            t += dl;
        }
        (-self.sigma * depth).exp()
    }

    /// March `ray` through the medium up to `t_max` (the solid's hit distance, or infinity).
    /// `sun` is the unit direction toward the light and its radiance; `None` (or a zero
    /// radiance) scatters only the ambient light. Density samples are counted in
    /// `c.volume_steps`, light-march samples in `c.volume_light_steps`.
    #[must_use]
    pub fn integrate(
        &self,
        ray: &Ray,
        t_max: f32,
        sun: Option<(Vec3, Vec3)>,
        c: &mut Counters,
    ) -> VolumeSample {
        let mut out = VolumeSample {
            transmittance: 1.0,
            radiance: Vec3::ZERO,
            steps: 0,
        };
        let Some(span) = ray_box(ray, self.min, self.max) else {
            return out;
        };
        let (mut t, end) = (span.x, span.y.min(t_max));
        let inv_l = 1.0 / self.lipschitz();
        let phase = sun.map_or(0.0, |(l, _)| {
            henyey_greenstein(ray.dir.dot(l), self.phase_g)
        });
        while t < end && out.steps < self.max_steps {
            let dt = self.step.min(end - t);
            let pm = ray.at(t + 0.5 * dt);
            let raw = self.raw(pm);
            out.steps += 1;
            if raw > 0.0 {
                let rho = self.density_of(raw);
                let dtr = (-self.sigma * rho * dt).exp();
                let mut light = self.ambient;
                if let Some((l, radiance)) = sun {
                    let ts = if self.light_march {
                        self.sun_transmittance(pm, l, c)
                    } else {
                        1.0
                    };
                    light += radiance * (ts * phase);
                }
                out.radiance += out.transmittance * (1.0 - dtr) * self.albedo * light;
                out.transmittance *= dtr;
                if out.transmittance < self.min_transmittance {
                    break;
                }
                t += dt;
            } else if self.adaptive {
                // The ball of radius −raw / L around the midpoint holds no density.
                t += dt.max(0.5 * dt - raw * inv_l);
            } else {
                t += dt;
            }
        }
        c.volume_steps += u64::from(out.steps);
        out
    }

    /// Transmittance along `ray` up to `t_max` (no light, for tests and the accuracy tool).
    #[must_use]
    pub fn transmittance(&self, ray: &Ray, t_max: f32, c: &mut Counters) -> VolumeSample {
        self.integrate(ray, t_max, None, c)
    }
}

/// Renders a scene whose effects ask for a volume: the solid (first hit, lit as the
/// [`SceneShader`] lights it, no reflections) seen through the medium. A scene without a
/// volume is drawn by its [`SceneShader`] unchanged, with zero volume work.
#[derive(Clone, Debug)]
pub struct VolumeShader<'a, S> {
    /// The scene's own shader (lighting, sky, display).
    pub inner: SceneShader<'a, S>,
    /// The clouds' lattice values, where the caller keeps them (`Lattice::fill`): the fast
    /// path's noise takes corners from it (the same values; `None` hashes them).
    pub lattice: Option<&'a Lattice>,
}

impl<'a, S: Sdf> VolumeShader<'a, S> {
    /// The volume shader of `scene`.
    #[must_use]
    pub fn new(scene: &'a Scene<S>) -> VolumeShader<'a, S> {
        VolumeShader {
            inner: SceneShader::new(scene),
            lattice: None,
        }
    }

    /// The volume shader of `scene` with its clouds' corners from `lattice`.
    #[must_use]
    pub fn with_lattice(scene: &'a Scene<S>, lattice: &'a Lattice) -> VolumeShader<'a, S> {
        VolumeShader {
            lattice: Some(lattice),
            ..VolumeShader::new(scene)
        }
    }

    /// Linear radiance of the first solid hit along `ray` (or the sky), and its distance
    /// (infinity for the sky).
    fn solid(&self, ray: &Ray, c: &mut Counters) -> (Vec3, f32) {
        let scene = self.inner.scene;
        let r = self.inner.trace(ray);
        c.primary(&r);
        match r.outcome {
            Outcome::Hit => {}
            Outcome::StepLimit if r.distance.abs() <= 0.01 * r.t.max(1.0) => c.near_hits += 1,
            Outcome::Miss | Outcome::StepLimit => {
                return (scene.effects.sky.colour(ray.dir), f32::INFINITY)
            }
            Outcome::Inside => return (Vec3::ZERO, r.t),
            Outcome::Invalid => return (Vec3::new(1.0, 0.0, 1.0), r.t),
        }
        let p = ray.at(r.t);
        let id = scene.sdf.sample(p).material;
        let lit = scene.effects.shading.uses_lights();
        let n = if lit {
            normal(&scene.sdf, p, scene.normals, DEFAULT_NORMAL_STEP, -ray.dir)
        } else {
            -ray.dir
        };
        c.sdf_evals += 1 + if lit {
            u64::from(scene.normals.evals())
        } else {
            0
        };
        (self.inner.direct(p, n, -ray.dir, id, c), r.t)
    }
}

impl<S: Sdf> PixelShader for VolumeShader<'_, S> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let scene = self.inner.scene;
        let Some(volume) = &scene.effects.volume else {
            return self.inner.shade(x, y, width, height, c);
        };
        let ray = scene.camera.ray_for_pixel(x, y, width, height);
        let (solid, t) = self.solid(&ray, c);
        let sun = scene.lights.first().map(|l| {
            let inc = l.incident(ray.origin);
            (inc.dir, inc.radiance)
        });
        let v = volume.integrate(&ray, t, sun, c);
        let linear = v.radiance + v.transmittance * solid;
        let uv01 = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        self.inner.display(linear, uv01)
    }

    fn max_steps(&self) -> u32 {
        self.inner.scene.march.max_steps
    }

    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        c: &mut Counters,
    ) {
        let scene = self.inner.scene;
        let Some(volume) = &scene.effects.volume else {
            // No medium: the scene shader's own (packet) path.
            return self.inner.shade_span(x0, y, width, height, out, steps, c);
        };
        let n = out.len().min(LANES);
        let (rays, active) = span_rays(&scene.camera, x0, y, width, height, n);
        let suns: [Option<(Vec3, Vec3)>; LANES] = std::array::from_fn(|i| {
            scene.lights.first().map(|l| {
                let inc = l.incident(rays[i].origin);
                (inc.dir, inc.radiance)
            })
        });
        if textbook() || n == 0 || suns[..n].iter().any(|s| *s != suns[0]) {
            // The plain way, pixel by pixel.
            for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
                let before = c.primary_steps;
                *o = self.shade(x0 + i as u32, y, width, height, c);
                *s = (c.primary_steps - before) as u32;
            }
            return;
        }
        // The solids (as one packet where the first hit's light is all `radiance` adds: no
        // reflections, no fog), then the eight volume marches in lockstep
        // (`Volume::integrate_x8`, equal to `integrate` lane by lane).
        let mut solid = [Vec3::ZERO; LANES];
        let mut t_max = [f32::INFINITY; LANES];
        let plan = &self.inner.plan;
        let packet = (plan.bounces == 0 && !plan.fog)
            .then(|| self.inner.radiance_results_x8(&rays, n, c))
            .flatten();
        if let Some((linear, results)) = packet {
            for i in 0..n {
                let r = &results[i];
                solid[i] = linear[i];
                t_max[i] = match r.outcome {
                    Outcome::Hit | Outcome::Inside | Outcome::Invalid => r.t,
                    Outcome::StepLimit if r.distance.abs() <= 0.01 * r.t.max(1.0) => r.t,
                    Outcome::Miss | Outcome::StepLimit => f32::INFINITY,
                };
                steps[i] = r.steps;
            }
        } else {
            for i in 0..n {
                let before = c.primary_steps;
                (solid[i], t_max[i]) = self.solid(&rays[i], c);
                steps[i] = (c.primary_steps - before) as u32;
            }
        }
        let v = volume.integrate_lattice_x8(&rays, &t_max, active, suns[0], self.lattice, c);
        for (i, o) in out.iter_mut().enumerate().take(n) {
            let linear = v[i].radiance + v[i].transmittance * solid[i];
            let uv01 = Vec2::new(
                ((x0 + i as u32) as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            *o = self.inner.display(linear, uv01);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn slab(density: f32, adaptive: bool) -> Volume {
        Volume {
            min: Vec3::new(-5.0, -10.0, -5.0),
            max: Vec3::new(5.0, 10.0, 5.0),
            field: DensityField::Slab {
                bottom: -1.0,
                top: 1.0,
            },
            density,
            sigma: 0.6,
            albedo: Vec3::ONE,
            step: 0.02,
            adaptive,
            max_steps: 10_000,
            light_march: true,
            light_steps: 8,
            light_step: 0.2,
            phase_g: 0.0,
            ambient: Vec3::splat(0.1),
            min_transmittance: 0.0,
        }
    }

    fn clouds(density: f32, adaptive: bool) -> Volume {
        Volume {
            min: Vec3::new(-6.0, 1.0, -6.0),
            max: Vec3::new(6.0, 3.0, 6.0),
            field: DensityField::Clouds {
                frequency: 0.7,
                octaves: 4,
                coverage: 0.1,
                falloff: 1.5,
                offset: Vec3::ZERO,
            },
            step: 0.05,
            ..slab(density, adaptive)
        }
    }

    fn down() -> Ray {
        Ray {
            origin: Vec3::new(0.3, 12.0, 0.2),
            dir: -Vec3::Y,
        }
    }

    #[test]
    fn an_empty_volume_lets_everything_through_exactly() {
        let mut c = Counters::default();
        for v in [slab(0.0, false), slab(0.0, true), clouds(0.0, false)] {
            let s = v.transmittance(&down(), f32::INFINITY, &mut c);
            assert_eq!(s.transmittance, 1.0);
            assert_eq!(s.radiance, Vec3::ZERO);
        }
        // A ray that misses the box takes no sample at all.
        let before = c;
        let miss = Ray {
            origin: Vec3::new(20.0, 0.0, 0.0),
            dir: Vec3::X,
        };
        let s = slab(5.0, false).transmittance(&miss, f32::INFINITY, &mut c);
        assert_eq!((s.transmittance, s.steps), (1.0, 0));
        assert_eq!(c, before);
    }

    #[test]
    fn a_constant_slab_matches_beer_lambert_with_fixed_and_adaptive_steps() {
        let mut c = Counters::default();
        for (density, dir) in [
            (1.0, -Vec3::Y),
            (2.5, Vec3::new(0.4, -1.0, 0.1).normalize()),
        ] {
            let ray = Ray {
                origin: Vec3::new(0.0, 9.0, 0.0),
                dir,
            };
            let path = 2.0 / -dir.y; // the slab is 2 thick
            let exact = (-0.6 * density * path).exp();
            let fixed = slab(density, false).transmittance(&ray, f32::INFINITY, &mut c);
            let adaptive = slab(density, true).transmittance(&ray, f32::INFINITY, &mut c);
            // The midpoint rule can count at most half a step too much or too little at
            // each face: |ln T − ln exact| <= σ ρ Δt.
            let bound = 0.6 * density * 0.02;
            for s in [fixed, adaptive] {
                let err = (s.transmittance.ln() - exact.ln()).abs();
                assert!(
                    err <= bound,
                    "{} vs {exact}: {err} > {bound}",
                    s.transmittance
                );
            }
            eprintln!(
                "density {density}: fixed {} steps, adaptive {} steps",
                fixed.steps, adaptive.steps
            );
            assert!(
                adaptive.steps * 3 < fixed.steps,
                "adaptive {} vs fixed {}",
                adaptive.steps,
                fixed.steps
            );
        }
        // Stopping at a solid inside the slab: only the part before it absorbs.
        let half = slab(1.0, true).transmittance(&down(), 12.0, &mut c);
        assert!((half.transmittance - (-0.6_f32).exp()).abs() < 0.01);
    }

    #[test]
    fn transmittance_falls_monotonically_with_density() {
        let mut c = Counters::default();
        for adaptive in [false, true] {
            let mut last = 1.0;
            for i in 0..12 {
                let d = i as f32 * 0.4;
                let r = Ray {
                    origin: Vec3::new(-8.0, 2.2, 0.5),
                    dir: Vec3::new(1.0, -0.05, 0.1).normalize(),
                };
                let s = clouds(d, adaptive).transmittance(&r, f32::INFINITY, &mut c);
                assert!(s.transmittance <= last, "density {d}");
                assert!((0.0..=1.0).contains(&s.transmittance));
                last = s.transmittance;
            }
            assert!(last < 0.9, "the cloud absorbs something: {last}");
        }
    }

    #[test]
    fn adaptive_clouds_agree_with_fixed_steps_in_fewer_steps() {
        let (mut cf, mut ca) = (Counters::default(), Counters::default());
        let sun = Some((Vec3::new(0.3, 1.0, 0.2).normalize(), Vec3::splat(3.0)));
        let mut worst: f32 = 0.0;
        for i in 0..40 {
            let a = i as f32 * 0.157;
            let r = Ray {
                origin: Vec3::new(0.0, 0.0, -9.0),
                dir: Vec3::new(a.sin() * 0.5, 0.2 + 0.01 * i as f32, 1.0).normalize(),
            };
            let f = clouds(1.5, false).integrate(&r, f32::INFINITY, sun, &mut cf);
            let ad = clouds(1.5, true).integrate(&r, f32::INFINITY, sun, &mut ca);
            worst = worst.max((f.transmittance - ad.transmittance).abs());
            assert!(f.radiance.is_finite() && ad.radiance.is_finite());
        }
        assert!(worst < 0.05, "{worst}");
        assert!(
            ca.volume_steps < cf.volume_steps,
            "{} vs {}",
            ca.volume_steps,
            cf.volume_steps
        );
        assert!(cf.volume_light_steps > 0);
    }

    #[test]
    fn no_nan_for_any_direction_or_setting() {
        let mut c = Counters::default();
        let sun = Some((Vec3::Y, Vec3::splat(2.0)));
        for i in 0..200 {
            let f = i as f32;
            let dir = Vec3::new((f * 0.7).sin(), (f * 1.3).cos(), (f * 0.3).sin());
            let dir = if i % 17 == 0 {
                Vec3::Y
            } else {
                dir.normalize()
            };
            let r = Ray {
                origin: Vec3::new(0.0, 2.0, 0.0),
                dir,
            };
            for v in [clouds(3.0, true), clouds(50.0, false), slab(1e6, true)] {
                let s = v.integrate(&r, 5.0, sun, &mut c);
                assert!(
                    s.transmittance.is_finite() && s.radiance.is_finite(),
                    "{dir}"
                );
            }
        }
        assert!(henyey_greenstein(1.0, 0.99).is_finite());
    }

    #[test]
    fn henyey_greenstein_integrates_to_4pi_and_leans_forward() {
        for g in [0.0, 0.3, -0.5, 0.8] {
            // ∫ p dω = 2π ∫ p(cos) dcos, here p · 4π, so the integral is 4π · 1.
            let n = 20_000;
            let sum: f32 = (0..n)
                .map(|i| henyey_greenstein(-1.0 + 2.0 * (i as f32 + 0.5) / n as f32, g))
                .sum::<f32>()
                * (2.0 / n as f32)
                * std::f32::consts::TAU;
            assert!(
                (sum / (4.0 * std::f32::consts::PI) - 1.0).abs() < 0.01,
                "g {g}: {sum}"
            );
        }
        assert!(henyey_greenstein(1.0, 0.5) > henyey_greenstein(-1.0, 0.5));
    }

    #[test]
    fn bad_settings_name_the_field() {
        let ok = clouds(1.0, true);
        assert!(ok.validate().is_ok());
        for (bad, word) in [
            (
                Volume {
                    density: -1.0,
                    ..ok
                },
                "density",
            ),
            (Volume { step: 0.0, ..ok }, "step"),
            (Volume { phase_g: 1.0, ..ok }, "phase"),
            (Volume { max: ok.min, ..ok }, "box"),
        ] {
            assert!(bad.validate().unwrap_err().contains(word), "{bad:?}");
        }
    }
}
