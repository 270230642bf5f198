//! [`SceneShader::radiance`] of eight arbitrary rays at once: the packet path of
//! [`super::span`] for rays that are not one camera's pinhole rays (depth of field's lens
//! rays, `camera_effects::span_radiance`), returning linear radiance before the display chain.
//!
//! It is the span's packet path itself (`SceneShader::radiance_into_x8` in `span.rs`: the
//! primary rays as one packet through the layout, normals and materials eight at once, the
//! light terms in SIMD lanes, one packet shadow march per light, packet AO and reflections,
//! the plain `radiance_from` for whatever else follows), given any eight rays. Each lane
//! equals `radiance` of its ray bit for bit, with the same counts
//! (`tests/tests/camera_effects_packets.rs`).

use glam::Vec3;

use super::SceneShader;
use crate::accel::{march2_layout_lanes_x8, textbook, RayLanes};
use crate::counters::Counters;
use crate::march::{MarchResult, Outcome};
use crate::packet::{Vec3x8, F8, LANES};
use crate::ray::Ray;
use crate::sdf::Sdf;
use crate::shading::packet_of;

impl<S: Sdf> SceneShader<'_, S> {
    /// Linear radiance along the first `n` (at most [`LANES`]) of `rays`, as
    /// [`SceneShader::radiance`] gives it for each, and each ray's primary march steps.
    /// Lanes past `n` are not shaded (their entries are zero).
    pub fn radiance_of_rays_x8(
        &self,
        rays: &[Ray; LANES],
        n: usize,
        c: &mut Counters,
    ) -> ([Vec3; LANES], [u32; LANES]) {
        self.radiance_of_ray_lanes_x8(rays, None, n, c)
    }

    /// [`Self::radiance_of_rays_x8`] with the rays also given in SIMD lanes (`lanes`, the
    /// origins and directions of `rays` bit for bit, as [`crate::shading::packet_of`] makes
    /// them), which the packet path then takes instead of converting `rays` again.
    pub fn radiance_of_ray_lanes_x8(
        &self,
        rays: &[Ray; LANES],
        lanes: Option<&(Vec3x8, Vec3x8)>,
        n: usize,
        c: &mut Counters,
    ) -> ([Vec3; LANES], [u32; LANES]) {
        let n = n.min(LANES);
        let mut linear = [Vec3::ZERO; LANES];
        let mut steps = [0u32; LANES];
        let mut results = [MarchResult::stopped(Outcome::Miss, 0.0, 0, f32::MAX); LANES];
        if self.radiance_results_into_x8(rays, lanes, n, &mut linear, &mut results, c) {
            for (s, r) in steps.iter_mut().zip(&results).take(n) {
                *s = r.steps;
            }
            return (linear, steps);
        }
        // No packet form: ray by ray, the plain way.
        for i in 0..n {
            let before = c.primary_steps;
            linear[i] = self.radiance(&rays[i], c);
            steps[i] = (c.primary_steps - before) as u32;
        }
        (linear, steps)
    }

    /// [`Self::radiance_of_ray_lanes_x8`] of two packets of rays, each with its lanes: where
    /// the packet path applies to full packets through the scene's layout, both packets'
    /// primary rays march at once ([`march2_layout_lanes_x8`], each lane as alone) and each
    /// is then shaded as alone; otherwise one packet after the other. Either way each
    /// packet's answer and counts are its own call's, bit for bit.
    pub fn radiance2_of_ray_lanes_x8(
        &self,
        rays: [&[Ray; LANES]; 2],
        lanes: [&(Vec3x8, Vec3x8); 2],
        n: usize,
        c: &mut Counters,
    ) -> [([Vec3; LANES], [u32; LANES]); 2] {
        let packets = S::SIMD && !(self.scene.march.relaxation > 1.0) && !textbook();
        let layout = self.layout().filter(|_| packets && n >= LANES);
        let Some(layout) = layout else {
            return [0, 1].map(|k| self.radiance_of_ray_lanes_x8(rays[k], Some(lanes[k]), n, c));
        };
        let m = &self.scene.march;
        let reach = F8::splat(m.max_distance);
        let ray_lanes = lanes.map(|&(o, d)| RayLanes { o, d, reach });
        let mut results = [[MarchResult::stopped(Outcome::Miss, 0.0, 0, f32::MAX); LANES]; 2];
        let [ra, rb] = &mut results;
        let active = (1u32 << LANES) - 1;
        let both = [(&ray_lanes[0], active), (&ray_lanes[1], active)];
        march2_layout_lanes_x8(&self.scene.sdf, &layout, None, both, m, [ra, rb]);
        let mut out = [([Vec3::ZERO; LANES], [0u32; LANES]); 2];
        for (k, (linear, steps)) in out.iter_mut().enumerate() {
            self.radiance_marched_x8((rays[k], *lanes[k]), &results[k], LANES, c, linear);
            for (s, r) in steps.iter_mut().zip(&results[k]) {
                *s = r.steps;
            }
        }
        out
    }

    /// [`Self::radiance_of_rays_x8`]'s packet path, with each ray's primary march; `None` (and no
    /// work done) where the scene has no packet form or the fast paths are off.
    pub(crate) fn radiance_results_x8(
        &self,
        rays: &[Ray; LANES],
        n: usize,
        c: &mut Counters,
    ) -> Option<([Vec3; LANES], [MarchResult; LANES])> {
        let mut linear = [Vec3::ZERO; LANES];
        let mut results = [MarchResult::stopped(Outcome::Miss, 0.0, 0, f32::MAX); LANES];
        self.radiance_results_into_x8(rays, None, n, &mut linear, &mut results, c)
            .then_some((linear, results))
    }

    /// [`Self::radiance_results_x8`] into `linear` and `results` (the first `n` lanes): whether
    /// the packet path applied (if not, nothing was written). A full span's rays are marched
    /// as they are (with their `lanes` when given), a short one's with its last ray repeated.
    fn radiance_results_into_x8(
        &self,
        rays: &[Ray; LANES],
        lanes: Option<&(Vec3x8, Vec3x8)>,
        n: usize,
        linear: &mut [Vec3; LANES],
        results: &mut [MarchResult; LANES],
        c: &mut Counters,
    ) -> bool {
        let n = n.min(LANES);
        if !S::SIMD || self.scene.march.relaxation > 1.0 || textbook() || n == 0 {
            return false;
        }
        if n == LANES {
            let lanes = lanes.copied().unwrap_or_else(|| packet_of(rays));
            self.radiance_into_x8(rays, lanes, n, linear, results, c);
        } else {
            // Lanes past `n` repeat the last ray (and are masked off).
            let rays: [Ray; LANES] = std::array::from_fn(|i| rays[i.min(n - 1)]);
            self.radiance_into_x8(&rays, packet_of(&rays), n, linear, results, c);
        }
        true
    }
}
