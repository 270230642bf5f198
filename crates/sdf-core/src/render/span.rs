//! The packet path of [`SceneShader`]: a span of eight pixels at once.
//!
//! The primary rays march as one packet (through the scene's layout when it has one), their
//! normals and materials are estimated eight at once, the lights' terms before shadowing are
//! computed in SIMD lanes where the shading model allows it, and every shadow ray of the span
//! is answered by one packet march per light. Each step repeats the plain path's operations
//! in the same order, so the pixels and counters equal [`SceneShader`]'s pixel-by-pixel
//! `shade` bit for bit (`tests/tests/packets.rs`).

use glam::{Vec2, Vec3};

use super::{LightTerms, SceneShader, Vis};
use crate::accel::{march_layout_x8, textbook};
use crate::counters::Counters;
use crate::march::Outcome;
use crate::normals::DEFAULT_NORMAL_STEP;
use crate::packet::{
    hard_shadows_x8, march_x8, normal_x8, soft_shadows_x8, ShadowQuery, Vec3x8, LANES,
};
use crate::scene::{Shadows, MAX_LIGHTS};
use crate::sdf::Sdf;
use crate::shading::{packet_of, span_rays, PixelShader};
use crate::shadows::{Penumbra, SoftShadowSettings};

impl<S: Sdf> SceneShader<'_, S> {
    #[allow(clippy::too_many_arguments)]
    pub(super) fn shade_span_packets(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        c: &mut Counters,
    ) {
        let scene = self.scene;
        if !S::SIMD || scene.march.relaxation > 1.0 || textbook() {
            // No packet form: pixel by pixel, the plain way.
            for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
                let before = c.primary_steps;
                *o = self.shade(x0 + i as u32, y, width, height, c);
                *s = (c.primary_steps - before) as u32;
            }
            return;
        }
        let (rays, active) = span_rays(&scene.camera, x0, y, width, height, out.len());
        let results = match self.layout() {
            Some(layout) => march_layout_x8(&scene.sdf, &layout, &rays, active, &scene.march),
            None => {
                let (o, d) = packet_of(&rays);
                march_x8(&scene.sdf, o, d, active, &scene.march).results
            }
        };
        // The normals of the primary hits, eight at once (bit-equal to `normal`), when the
        // shading or a reflection needs them.
        let wants_normal = scene.effects.shading.uses_lights() || self.plan.bounces > 0;
        let surfaces = results
            .iter()
            .any(|r| r.outcome == Outcome::Hit || Self::nearly_hit(r));
        let normals = (wants_normal && surfaces).then(|| {
            let p = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].at(results[i].t)));
            let back = Vec3x8::from_lanes(&std::array::from_fn(|i| -rays[i].dir));
            normal_x8(&scene.sdf, p, scene.normals, DEFAULT_NORMAL_STEP, back).to_lanes()
        });
        // Shadow rays as packets too: a first pass records the rays the shading asks for,
        // one packet march per light answers them, and the real pass uses the answers.
        // Their materials, eight at once (`Sdf::material_x8`, equal to `sample`'s).
        let materials = surfaces.then(|| {
            let p = Vec3x8::from_lanes(&std::array::from_fn(|i| rays[i].at(results[i].t)));
            scene.sdf.material_x8(p)
        });
        let mut answers = [[1.0_f32; MAX_LIGHTS]; LANES];
        let mut terms = [LightTerms::default(); LANES];
        let packet_shadows = self.plan.shadow_lights() > 0 && self.plan.bounces == 0;
        if let (true, Some(normals), Some(materials)) = (packet_shadows, normals, materials) {
            let mut points = [Vec3::ZERO; LANES];
            let mut lit_normals = normals;
            let mut lit = 0u32;
            for i in 0..out.len() {
                let r = &results[i];
                if !(r.outcome == Outcome::Hit || Self::nearly_hit(r)) {
                    continue;
                }
                // The surface point as `radiance_from` finds it (same p, n and material).
                points[i] = rays[i].at(r.t);
                let mut uncounted = Counters::default();
                let (m, n) = self.patterned(points[i], normals[i], materials[i], &mut uncounted);
                lit_normals[i] = n;
                terms[i] = self.light_terms(points[i], n, -rays[i].dir, materials[i], &m);
                lit |= 1 << i;
            }
            self.packet_shadows(&points, &lit_normals, &terms, lit, &mut answers, c);
        }
        for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
            let n = normals.map(|n| n[i]);
            let vis = if packet_shadows && normals.is_some() {
                Vis::Replay(&answers[i], &terms[i])
            } else {
                Vis::Trace
            };
            let id = materials.map(|m| m[i]);
            let linear = self.radiance_from(&rays[i], Some((results[i], n, id)), vis, c);
            let uv01 = Vec2::new(
                ((x0 + i as u32) as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            *o = self.display(linear, uv01);
            *s = results[i].steps;
        }
    }

    /// Answer the shadow rays a span's shading asks for, one packet march per light, and
    /// count the rays as the scalar path would.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    fn packet_shadows(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        terms: &[LightTerms; LANES],
        lit: u32,
        answers: &mut [[f32; MAX_LIGHTS]; LANES],
        c: &mut Counters,
    ) {
        let scene = self.scene;
        let layout = self.layout();
        let steps = scene.effects.shadow_steps;
        let rules = SoftShadowSettings::default();
        for light in 0..self.plan.lights {
            let lane: [Option<ShadowQuery>; LANES] = std::array::from_fn(|i| {
                let reaches = lit & (1 << i) != 0 && terms[i].lit & (1 << light) != 0;
                reaches
                    .then(|| self.shadow_query(light, points[i], normals[i], &terms[i]))
                    .flatten()
            });
            if lane.iter().all(Option::is_none) {
                continue;
            }
            let rays = match self.plan.shadows[light] {
                Shadows::None => continue,
                Shadows::Hard => hard_shadows_x8(&scene.sdf, layout.as_ref(), &lane, &scene.march),
                Shadows::Soft { k } => {
                    soft_shadows_x8(&scene.sdf, &lane, k, steps, Penumbra::Classic, &rules)
                }
                Shadows::Improved { k } => {
                    soft_shadows_x8(&scene.sdf, &lane, k, steps, Penumbra::Improved, &rules)
                }
            };
            for (i, r) in rays.iter().enumerate() {
                if let Some(r) = r {
                    r.record(c);
                    answers[i][light] = r.visibility;
                }
            }
        }
    }
}
