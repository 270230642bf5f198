//! [`SceneShader::radiance`] of eight arbitrary rays at once: the packet path of
//! [`super::span`] for rays that are not one camera's pinhole rays (depth of field's lens
//! rays, `camera_effects::span_radiance`), returning linear radiance before the display chain.
//!
//! The same steps as the span's packet path: the primary rays march as one packet (through
//! the layout when there is one), normals and materials eight at once, the light terms in
//! SIMD lanes where the model allows, one packet shadow march per light, and the plain
//! `radiance_from` for whatever follows (reflections, fog). Each lane equals `radiance` of its
//! ray bit for bit, with the same counts (`tests/tests/camera_effects_packets.rs`).

use glam::Vec3;

use super::{LightTerms, SceneShader, Vis};
use crate::accel::{march_layout_x8, textbook, FloorPlane};
use crate::counters::Counters;
use crate::march::{MarchResult, Outcome};
use crate::normals::DEFAULT_NORMAL_STEP;
use crate::packet::{march_x8, normal_x8, Vec3x8, LANES};
use crate::ray::Ray;
use crate::scene::MAX_LIGHTS;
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
        let n = n.min(LANES);
        if let Some((linear, results)) = self.radiance_results_x8(rays, n, c) {
            return (
                linear,
                std::array::from_fn(|i| if i < n { results[i].steps } else { 0 }),
            );
        }
        // No packet form: ray by ray, the plain way.
        let mut linear = [Vec3::ZERO; LANES];
        let mut steps = [0u32; LANES];
        for i in 0..n {
            let before = c.primary_steps;
            linear[i] = self.radiance(&rays[i], c);
            steps[i] = (c.primary_steps - before) as u32;
        }
        (linear, steps)
    }

    /// [`Self::radiance_of_rays_x8`]'s packet path, with each ray's primary march; `None` (and no
    /// work done) where the scene has no packet form or the fast paths are off.
    pub(crate) fn radiance_results_x8(
        &self,
        rays: &[Ray; LANES],
        n: usize,
        c: &mut Counters,
    ) -> Option<([Vec3; LANES], [MarchResult; LANES])> {
        let scene = self.scene;
        let n = n.min(LANES);
        if !S::SIMD || scene.march.relaxation > 1.0 || textbook() || n == 0 {
            return None;
        }
        let mut linear = [Vec3::ZERO; LANES];
        // Lanes past `n` repeat the last ray (and are masked off).
        let rays: [Ray; LANES] = std::array::from_fn(|i| rays[i.min(n - 1)]);
        let active = (1u32 << n) - 1;
        let results = match self.layout() {
            Some(layout) => march_layout_x8(&scene.sdf, &layout, &rays, active, &scene.march),
            None => {
                let (o, d) = packet_of(&rays);
                march_x8(&scene.sdf, o, d, active, &scene.march).results
            }
        };
        let wants_normal = scene.effects.shading.uses_lights() || self.plan.bounces > 0;
        let surfaces = results[..n]
            .iter()
            .any(|r| r.outcome == Outcome::Hit || Self::nearly_hit(r));
        let ends: [Vec3; LANES] = std::array::from_fn(|i| rays[i].at(results[i].t));
        let views: [Vec3; LANES] = std::array::from_fn(|i| -rays[i].dir);
        let at = Vec3x8::from_lanes(&ends);
        // As the span does: where every surface lane lies on the floor far from the objects,
        // the normal and material come from the plane (`Sdf::floor_alone_x8`, bit-equal).
        let mut surface_lanes = 0u32;
        for (i, r) in results.iter().enumerate().take(n) {
            if r.outcome == Outcome::Hit || Self::nearly_hit(r) {
                surface_lanes |= 1 << i;
            }
        }
        let floor = match scene.sdf.layout().and_then(|l| l.floor) {
            Some(h) if surfaces => {
                let (alone, id) = scene.sdf.floor_alone_x8(at, 2.0 * DEFAULT_NORMAL_STEP);
                (alone & surface_lanes == surface_lanes).then_some((h, id))
            }
            _ => None,
        };
        let normals = (wants_normal && surfaces).then(|| {
            let back = Vec3x8::from_lanes(&views);
            let h = DEFAULT_NORMAL_STEP;
            match floor {
                Some((y, _)) => normal_x8(&FloorPlane(y), at, scene.normals, h, back),
                None => normal_x8(&scene.sdf, at, scene.normals, h, back),
            }
            .to_lanes()
        });
        let materials = surfaces.then(|| match floor {
            Some((_, id)) => [id; LANES],
            None => scene.sdf.material_x8(at),
        });
        let mut answers = [[1.0_f32; MAX_LIGHTS]; LANES];
        let mut terms = [LightTerms::default(); LANES];
        let mut lit = 0u32;
        let replay = self.plan.bounces == 0 && scene.effects.shading.uses_lights();
        if let (true, Some(normals), Some(materials)) = (replay, normals, materials) {
            let mut points = [Vec3::ZERO; LANES];
            let mut lit_normals = normals;
            for i in 0..n {
                let r = &results[i];
                if r.outcome == Outcome::Hit || Self::nearly_hit(r) {
                    points[i] = ends[i];
                    lit |= 1 << i;
                }
            }
            let plain = (0..LANES)
                .any(|i| lit & (1 << i) != 0 && scene.material(materials[i]).procedural.is_some());
            if self.light_terms_have_packet_form() && !plain {
                self.light_terms_x8(&points, &normals, &views, &materials, &mut terms);
            } else {
                for i in (0..LANES).filter(|i| lit & (1 << i) != 0) {
                    let mut uncounted = Counters::default();
                    let (m, nn) =
                        self.patterned(points[i], normals[i], materials[i], &mut uncounted);
                    lit_normals[i] = nn;
                    terms[i] = self.light_terms(points[i], nn, views[i], materials[i], &m);
                }
            }
            if self.plan.shadow_lights() > 0 {
                self.packet_shadows(&points, &lit_normals, &terms, lit, &mut answers, c);
            }
        }
        let direct_only = replay && !self.plan.fog && self.plan.ambient_occlusion.is_none();
        for i in 0..n {
            let r = results[i];
            let id = materials.map(|m| m[i]);
            let procedural = id.is_some_and(|id| scene.material(id).procedural.is_some());
            linear[i] = if direct_only && lit & (1 << i) != 0 && !procedural {
                c.primary(&r);
                if r.outcome != Outcome::Hit {
                    c.near_hits += 1;
                }
                c.sdf_evals += 1 + u64::from(scene.normals.evals());
                let t = &terms[i];
                let mut sum = t.ambient;
                let lights = t.light.iter().zip(&answers[i]).take(self.plan.lights);
                for (l, (term, vis)) in lights.enumerate() {
                    if t.lit & (1 << l) != 0 {
                        sum += *term * *vis;
                    }
                }
                sum
            } else if direct_only
                && (r.outcome == Outcome::Miss
                    || (r.outcome == Outcome::StepLimit && !Self::nearly_hit(&r)))
            {
                // A miss with nothing after the direct light: the sky, as `radiance_from`.
                c.primary(&r);
                scene.effects.sky.colour(rays[i].dir)
            } else {
                let nn = normals.map(|nn| nn[i]);
                let vis = if replay && normals.is_some() {
                    Vis::Replay(&answers[i], &terms[i])
                } else {
                    Vis::Trace
                };
                self.radiance_from(&rays[i], Some((r, nn, id)), vis, c)
            };
        }
        Some((linear, results))
    }
}
