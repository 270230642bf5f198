//! Per-frame work counters: what a frame cost, counted where the work is done.
//!
//! Shading code takes a `&mut Counters` and adds to it; the renderer keeps one per row and
//! sums them, so counting costs a few integer adds and no synchronisation.

use crate::march::{MarchResult, Outcome};

/// Work done while rendering (a pixel, a row or a frame).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counters {
    /// Camera rays marched.
    pub primary_rays: u64,
    /// Rays marched toward lights.
    pub shadow_rays: u64,
    /// Rays marched along reflections.
    pub reflection_rays: u64,
    /// Every SDF evaluation: marches, normals, shadows, reflections.
    pub sdf_evals: u64,
    /// The part of `sdf_evals` spent on shadow rays.
    pub shadow_evals: u64,
    /// The part of `sdf_evals` spent on reflection rays (their marches, normals, materials).
    pub reflection_evals: u64,
    /// Steps of primary marches (the heat map shows these per pixel).
    pub primary_steps: u64,
    /// Largest primary step count of one pixel.
    pub primary_steps_max: u32,
    /// Primary rays that hit a surface.
    pub hits: u64,
    /// Primary rays that left the scene.
    pub misses: u64,
    /// Primary rays that ran out of steps.
    pub step_limits: u64,
    /// Of those, the ones that stopped so near a surface that they were shaded as a hit.
    pub near_hits: u64,
    /// Primary rays that started inside a solid or met a NaN distance.
    pub other_outcomes: u64,
    /// Pixels whose colour was NaN or infinite and was replaced (should stay 0).
    pub nonfinite_pixels: u64,
    /// Surface points where ambient occlusion was estimated (0 unless the scene asks for it).
    pub ao_points: u64,
    /// The part of `sdf_evals` spent on ambient occlusion (samples along the normal).
    pub ao_evals: u64,
    /// Extra primary rays cast for anti-aliasing, beyond one per pixel (also in
    /// `primary_rays`).
    pub aa_samples: u64,
    /// Pixels that got more than one sample or a coverage blend.
    pub aa_pixels: u64,
    /// Extra primary rays cast for depth of field (lens samples beyond the first per pixel).
    pub dof_samples: u64,
    /// Pixels whose linear radiance was above the bloom threshold.
    pub bloom_pixels: u64,
    /// Density samples taken along camera rays through a volume.
    pub volume_steps: u64,
    /// Density samples taken along light rays toward the sun from inside a volume.
    pub volume_light_steps: u64,
    /// Shading points whose material was a procedural pattern.
    pub procedural_shades: u64,
}

impl Counters {
    /// Record one primary march.
    #[inline]
    pub fn primary(&mut self, r: &MarchResult) {
        self.primary_rays += 1;
        self.sdf_evals += u64::from(r.evals);
        self.primary_steps += u64::from(r.steps);
        self.primary_steps_max = self.primary_steps_max.max(r.steps);
        match r.outcome {
            Outcome::Hit => self.hits += 1,
            Outcome::Miss => self.misses += 1,
            Outcome::StepLimit => self.step_limits += 1,
            Outcome::Inside | Outcome::Invalid => self.other_outcomes += 1,
        }
    }

    /// Sum of two sets of counters.
    #[must_use]
    pub fn merge(mut self, o: Counters) -> Counters {
        self.primary_rays += o.primary_rays;
        self.shadow_rays += o.shadow_rays;
        self.reflection_rays += o.reflection_rays;
        self.sdf_evals += o.sdf_evals;
        self.shadow_evals += o.shadow_evals;
        self.reflection_evals += o.reflection_evals;
        self.primary_steps += o.primary_steps;
        self.primary_steps_max = self.primary_steps_max.max(o.primary_steps_max);
        self.hits += o.hits;
        self.misses += o.misses;
        self.step_limits += o.step_limits;
        self.near_hits += o.near_hits;
        self.other_outcomes += o.other_outcomes;
        self.nonfinite_pixels += o.nonfinite_pixels;
        self.ao_points += o.ao_points;
        self.ao_evals += o.ao_evals;
        self.aa_samples += o.aa_samples;
        self.aa_pixels += o.aa_pixels;
        self.dof_samples += o.dof_samples;
        self.bloom_pixels += o.bloom_pixels;
        self.volume_steps += o.volume_steps;
        self.volume_light_steps += o.volume_light_steps;
        self.procedural_shades += o.procedural_shades;
        self
    }

    /// Mean primary steps per primary ray (0 when there were none).
    #[must_use]
    pub fn steps_mean(&self) -> f64 {
        if self.primary_rays == 0 {
            0.0
        } else {
            self.primary_steps as f64 / self.primary_rays as f64
        }
    }
}
