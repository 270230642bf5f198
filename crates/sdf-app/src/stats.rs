//! Per-frame statistics, the `--stats` JSON.

use sdf_core::Counters;
use serde::Serialize;

use crate::frame::Frame;

/// What one frame cost. Serialised as the `--stats` JSON object.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrameStats {
    /// The chapter that rendered it.
    pub chapter: String,
    /// Image width in pixels.
    pub width: u32,
    /// Image height in pixels.
    pub height: u32,
    /// Animation time of the frame (seconds).
    pub time: f32,
    /// Camera rays marched.
    pub primary_rays: u64,
    /// Rays marched toward lights.
    pub shadow_rays: u64,
    /// Rays marched along reflections.
    pub reflection_rays: u64,
    /// All SDF evaluations.
    pub sdf_evals: u64,
    /// SDF evaluations spent on shadow rays.
    pub shadow_evals: u64,
    /// SDF evaluations spent on reflection rays.
    pub reflection_evals: u64,
    /// Mean primary steps per primary ray.
    pub steps_mean: f64,
    /// Largest primary step count of one pixel.
    pub steps_max: u32,
    /// Primary rays that hit.
    pub hits: u64,
    /// Primary rays that missed.
    pub misses: u64,
    /// Primary rays that ran out of steps.
    pub step_limits: u64,
    /// Of those, the ones shaded as a hit because they stopped within 1 % of `t` of a surface.
    pub near_hits: u64,
    /// Primary rays that started inside a solid or met a NaN distance.
    pub other_outcomes: u64,
    /// Pixels whose colour was not finite and was replaced by black (should be 0).
    pub nonfinite_pixels: u64,
    /// Wall-clock time of the render in milliseconds.
    pub render_ms: f64,
    /// SDF evaluations per second of that render.
    pub sdf_evals_per_second: f64,
    /// Threads rayon rendered with.
    pub threads: usize,
    /// Surface points where ambient occlusion was estimated.
    pub ao_points: u64,
    /// SDF evaluations spent on ambient occlusion (part of `sdf_evals`).
    pub ao_evals: u64,
    /// Extra primary rays cast for anti-aliasing (part of `primary_rays`).
    pub aa_samples: u64,
    /// Pixels that got more than one sample or a coverage blend.
    pub aa_pixels: u64,
    /// Extra primary rays cast for depth of field.
    pub dof_samples: u64,
    /// Pixels above the bloom threshold.
    pub bloom_pixels: u64,
    /// Density samples along camera rays through a volume.
    pub volume_steps: u64,
    /// Density samples along light rays inside a volume.
    pub volume_light_steps: u64,
    /// Shading points with a procedural material.
    pub procedural_shades: u64,
}

impl FrameStats {
    /// Statistics of `frame`, rendered by `chapter` at `time` in `render_ms`.
    #[must_use]
    pub fn new(
        chapter: &str,
        frame: &Frame,
        c: &Counters,
        time: f32,
        render_ms: f64,
    ) -> FrameStats {
        FrameStats {
            chapter: chapter.to_string(),
            width: frame.width,
            height: frame.height,
            time,
            primary_rays: c.primary_rays,
            shadow_rays: c.shadow_rays,
            reflection_rays: c.reflection_rays,
            sdf_evals: c.sdf_evals,
            shadow_evals: c.shadow_evals,
            reflection_evals: c.reflection_evals,
            steps_mean: c.steps_mean(),
            steps_max: c.primary_steps_max,
            hits: c.hits,
            misses: c.misses,
            step_limits: c.step_limits,
            near_hits: c.near_hits,
            other_outcomes: c.other_outcomes,
            nonfinite_pixels: c.nonfinite_pixels,
            render_ms,
            sdf_evals_per_second: if render_ms > 0.0 {
                c.sdf_evals as f64 / (render_ms / 1e3)
            } else {
                0.0
            },
            threads: rayon::current_num_threads(),
            ao_points: c.ao_points,
            ao_evals: c.ao_evals,
            aa_samples: c.aa_samples,
            aa_pixels: c.aa_pixels,
            dof_samples: c.dof_samples,
            bloom_pixels: c.bloom_pixels,
            volume_steps: c.volume_steps,
            volume_light_steps: c.volume_light_steps,
            procedural_shades: c.procedural_shades,
        }
    }
}
