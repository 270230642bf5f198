//! The packet path of [`SceneShader`]: a span of eight pixels at once.
//!
//! The primary rays march as one packet (through the scene's layout when it has one), their
//! normals and materials are estimated eight at once, the lights' terms before shadowing are
//! computed in SIMD lanes where the shading model allows it, and every shadow ray of the span
//! is answered by one packet march per light. Each step repeats the plain path's operations
//! in the same order, so the pixels and counters equal [`SceneShader`]'s pixel-by-pixel
//! `shade` bit for bit (`tests/tests/packets.rs`).

use glam::{Vec2, Vec3};

use wide::CmpGt;

use super::{LightTerms, RenderPlan, SceneShader, Vis, VIGNETTE_COLUMNS};
use crate::accel::{march_layout_lanes_x8, textbook, FloorPlane, RayLanes};
use crate::counters::Counters;
use crate::lighting::sanitize_shininess;
use crate::lighting_x8::{half_vector_x8, CookTorranceLanes};
use crate::march::{MarchResult, Outcome};
use crate::normals::DEFAULT_NORMAL_STEP;
use crate::packet::{
    hard_shadows_lanes_x8, march_x8, normal_x8, soft_shadows_lanes_x8, ShadowLanes, Vec3x8, F8,
    LANES,
};
use crate::post::vignette_axis;
use crate::ray::Ray;
use crate::scene::{LightKind, Material, ShadingModel, Shadows, MAX_LIGHTS};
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
        let (rays, _) = span_rays(&scene.camera, x0, y, width, height, out.len());
        let n = out.len().min(LANES);
        let mut linear = [Vec3::ZERO; LANES];
        let mut results = [MarchResult::stopped(Outcome::Miss, 0.0, 0, f32::MAX); LANES];
        self.radiance_into_x8(&rays, packet_of(&rays), n, &mut linear, &mut results, c);
        let vignette = self.vignette_factors(x0, y, width, height, out.len());
        for (i, (o, s)) in out.iter_mut().zip(steps.iter_mut()).enumerate() {
            let linear = linear[i];
            *o = match (vignette, scene.effects.vignette) {
                (None, Some(_)) => {
                    let uv01 = Vec2::new(
                        ((x0 + i as u32) as f32 + 0.5) / width as f32,
                        (y as f32 + 0.5) / height as f32,
                    );
                    self.display(linear, uv01)
                }
                // Encoded below, eight at once.
                _ => linear,
            };
            *s = results[i].steps;
        }
        // `display_with` of the span in SIMD lanes (bit-equal, lane by lane); lanes past the
        // span's end repeat its last pixel and are not written back.
        let n = out.len();
        if n > 0 && (vignette.is_some() || scene.effects.vignette.is_none()) {
            let linear = Vec3x8::from_lanes(&std::array::from_fn(|i| out[i.min(n - 1)]));
            let encoded = scene
                .effects
                .display_with_x8(linear, vignette.map(F8::from))
                .to_lanes();
            out.copy_from_slice(&encoded[..n]);
        }
    }

    /// Linear radiance along eight rays at once, [`SceneShader::radiance`] of each lane bit for
    /// bit with the same counts, for the first `n` lanes (lanes past `n` must repeat lane
    /// `n - 1`, as [`span_rays`] gives them, and are not counted), and each ray's primary
    /// march. `lanes` are the rays in SIMD lanes ([`packet_of`]). The caller has checked that
    /// the packet path applies (`S::SIMD`, no relaxation, not [`textbook`]).
    pub(crate) fn radiance_into_x8(
        &self,
        rays: &[Ray; LANES],
        (o, d): (Vec3x8, Vec3x8),
        n: usize,
        linear: &mut [Vec3; LANES],
        results: &mut [MarchResult; LANES],
        c: &mut Counters,
    ) {
        let scene = self.scene;
        let n = n.clamp(1, LANES);
        let active = (1u32 << n) - 1;
        match self.layout() {
            Some(layout) => {
                let (m, sdf) = (&scene.march, &scene.sdf);
                let lanes = RayLanes {
                    o,
                    d,
                    reach: F8::splat(m.max_distance),
                };
                march_layout_lanes_x8(sdf, &layout, None, &lanes, active, m, results);
            }
            None => *results = march_x8(&scene.sdf, o, d, active, &scene.march).results,
        }
        // The normals of the primary hits, eight at once (bit-equal to `normal`), when the
        // shading or a reflection needs them.
        let wants_normal = scene.effects.shading.uses_lights() || self.plan.bounces > 0;
        let surfaces = results
            .iter()
            .any(|r| r.outcome == Outcome::Hit || Self::nearly_hit(r));
        // Where each ray stopped (`Ray::at` lane-wise), and the way back to the eye (the sign
        // bit flipped, as `-dir` does), once for the span.
        let at = o + d * F8::from(std::array::from_fn::<f32, LANES, _>(|i| results[i].t));
        let flip = |v: F8| v ^ F8::splat(-0.0);
        let back = Vec3x8 {
            x: flip(d.x),
            y: flip(d.y),
            z: flip(d.z),
        };
        let (ends, views) = (at.to_lanes(), back.to_lanes());
        // Where every surface lane lies on the floor far from the objects, the scene's field
        // around it is the floor plane's, bit for bit (`Sdf::floor_alone_x8`): its normal and
        // material come from the plane without evaluating the objects.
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
            let h = DEFAULT_NORMAL_STEP;
            match floor {
                Some((y, _)) => normal_x8(&FloorPlane(y), at, scene.normals, h, back),
                None => normal_x8(&scene.sdf, at, scene.normals, h, back),
            }
            .to_lanes()
        });
        // Their materials, eight at once (`Sdf::material_x8`, equal to `sample`'s).
        let materials = surfaces.then(|| match floor {
            Some((_, id)) => [id; LANES],
            None => scene.sdf.material_x8(at),
        });
        let mut answers = [[1.0_f32; MAX_LIGHTS]; LANES];
        let mut terms = [LightTerms::default(); LANES];
        let mut lit = 0u32;
        // The ambient occlusion of the lit lanes, eight at once (`occlusion::span_occlusion`).
        let mut occlusion = None;
        // Without reflections the light terms and shadows of the whole span are worked out
        // first: the terms in SIMD lanes where the model allows, every shadow ray of a light
        // in one packet march; the per-pixel pass below then replays them.
        let replay = self.plan.bounces == 0 && scene.effects.shading.uses_lights();
        if let (true, Some(normals), Some(materials)) = (replay, normals, materials) {
            let mut points = [Vec3::ZERO; LANES];
            let mut lit_normals = normals;
            for i in 0..n {
                let r = &results[i];
                if r.outcome == Outcome::Hit || Self::nearly_hit(r) {
                    // The surface point as `radiance_from` finds it (same p, n and material).
                    points[i] = ends[i];
                    lit |= 1 << i;
                }
            }
            // Each lit lane's material and shading normal: a procedural lane's pattern is
            // evaluated here, once (counted where its colour is summed).
            let mut applied: [Option<Material>; LANES] = [None; LANES];
            self.patterned_span(&points, &materials, lit, &mut lit_normals, &mut applied);
            let mats: [&Material; LANES] = std::array::from_fn(|i| {
                applied[i]
                    .as_ref()
                    .unwrap_or_else(|| scene.material(materials[i]))
            });
            if self.light_terms_have_packet_form() {
                self.light_terms_with_x8(
                    &points,
                    &lit_normals,
                    &views,
                    &materials,
                    &mats,
                    &mut terms,
                );
            } else {
                for i in (0..LANES).filter(|i| lit & (1 << i) != 0) {
                    let (p, n) = (points[i], lit_normals[i]);
                    terms[i] = self.light_terms(p, n, views[i], materials[i], mats[i]);
                }
            }
            if self.plan.shadow_lights() > 0 {
                self.packet_shadows(&points, &lit_normals, &terms, lit, &mut answers, c);
            }
            // (With fog the lanes take `radiance_from`, which estimates its own.)
            if let (Some(ao), false) = (&self.plan.ambient_occlusion, self.plan.fog) {
                let sdf = &scene.sdf;
                occlusion = Some(crate::occlusion::span_occlusion(
                    sdf,
                    &points,
                    &lit_normals,
                    lit,
                    ao,
                ));
            }
        }
        // With nothing after the direct light (no reflection or fog), a lit lane's colour is
        // the replayed sum itself (its ambient term occluded by the packet AO): `radiance_from`
        // would return exactly it, so it is summed here with the same counts (`packets.rs`
        // and `part2_packets.rs` hold them equal).
        let direct_only = replay && !self.plan.fog;
        // With reflections, the span's reflection rays march in packets too (`reflect.rs`).
        let reflected = (!replay && self.reflections_have_packet_form())
            .then(|| self.radiance_x8(rays, active, results, normals, materials, c));
        for i in 0..n {
            let r = results[i];
            let id = materials.map(|m| m[i]);
            let procedural = id.is_some_and(|id| scene.material(id).procedural.is_some());
            linear[i] = if direct_only && lit & (1 << i) != 0 {
                // (A procedural lane's pattern was evaluated once above, for its terms.)
                if procedural {
                    c.procedural_shades += 1;
                }
                c.primary(&r);
                if r.outcome != Outcome::Hit {
                    c.near_hits += 1;
                }
                c.sdf_evals += 1 + u64::from(scene.normals.evals());
                let t = &terms[i];
                let mut sum = t.ambient;
                if let (Some(ao), Some(occ)) = (&self.plan.ambient_occlusion, &occlusion) {
                    ao.record(c);
                    sum *= occ[i];
                }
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
                // A primary miss with nothing after the direct light: `radiance_from` returns
                // the sky along the ray (times a throughput of one), counted the same way.
                c.primary(&r);
                scene.effects.sky.colour(rays[i].dir)
            } else if let Some(linear) = &reflected {
                linear[i]
            } else {
                let n = normals.map(|n| n[i]);
                let vis = if replay && normals.is_some() {
                    Vis::Replay(&answers[i], &terms[i])
                } else {
                    Vis::Trace
                };
                self.radiance_from(&rays[i], Some((r, n, id)), vis, c)
            };
        }
    }

    /// `patterned` of the lit lanes with a procedural material: `normals` (the geometric
    /// ones) become the shading normals and `applied` holds the patterned materials. The
    /// lanes on one material take its pattern eight at once (`Procedural::surfaces_x8`, each
    /// lane's bit for bit); a lane alone on its material, or under [`textbook`], the plain
    /// way (uncounted here: counted where its colour is summed).
    fn patterned_span(
        &self,
        points: &[Vec3; LANES],
        materials: &[u16; LANES],
        lit: u32,
        normals: &mut [Vec3; LANES],
        applied: &mut [Option<Material>; LANES],
    ) {
        let scene = self.scene;
        let mut todo = lit;
        while todo != 0 {
            let i = todo.trailing_zeros() as usize;
            let id = materials[i];
            let same = (0..LANES)
                .filter(|&j| todo & (1 << j) != 0 && materials[j] == id)
                .fold(0u32, |m, j| m | 1 << j);
            todo &= !same;
            let m = scene.material(id);
            let Some(pattern) = m.procedural else {
                continue;
            };
            let pick = |j: usize| if same & (1 << j) != 0 { j } else { i };
            let p = std::array::from_fn(|j| points[pick(j)]);
            let n = std::array::from_fn(|j| normals[pick(j)]);
            let lanes = (same.count_ones() > 1).then(|| pattern.surfaces_x8(&p, &n));
            match lanes.flatten() {
                Some(surfaces) => {
                    for j in (0..LANES).filter(|j| same & (1 << j) != 0) {
                        normals[j] = surfaces[j].normal;
                        applied[j] = Some(surfaces[j].apply(m));
                    }
                }
                None => {
                    for j in (0..LANES).filter(|j| same & (1 << j) != 0) {
                        let mut uncounted = Counters::default();
                        let (m, n) = self.patterned(points[j], normals[j], id, &mut uncounted);
                        normals[j] = n;
                        applied[j] = Some(*m);
                    }
                }
            }
        }
    }

    /// The vignette factors of the span's pixels, `vignette_axis(u) · vignette_axis(v)` as
    /// `post::vignette_factor` computes them, with the columns' factors worked out once per
    /// frame; `None` without a vignette or for images wider than [`VIGNETTE_COLUMNS`].
    fn vignette_factors(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        n: usize,
    ) -> Option<[f32; LANES]> {
        let strength = self.scene.effects.vignette?;
        if width as usize > VIGNETTE_COLUMNS {
            return None;
        }
        let (w, columns) = self.columns.get_or_init(|| {
            let mut c = [0.0; VIGNETTE_COLUMNS];
            for (x, f) in c.iter_mut().enumerate().take(width as usize) {
                *f = vignette_axis((x as f32 + 0.5) / width as f32, strength);
            }
            (width, c)
        });
        if *w != width {
            return None;
        }
        let row = vignette_axis((y as f32 + 0.5) / height as f32, strength);
        Some(std::array::from_fn(|i| {
            columns[(x0 as usize + i.min(n.max(1) - 1)).min(VIGNETTE_COLUMNS - 1)] * row
        }))
    }

    /// Whether [`Self::light_terms_x8`] can stand in for `light_terms` (Lambert, Blinn-Phong
    /// and Cook-Torrance).
    #[inline]
    pub(super) fn light_terms_have_packet_form(&self) -> bool {
        matches!(
            self.scene.effects.shading,
            ShadingModel::Lambert | ShadingModel::BlinnPhong | ShadingModel::Pbr
        )
    }

    /// [`Self::light_terms_with_x8`] of plain (not procedural) materials, from their ids.
    pub(super) fn light_terms_x8(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        views: &[Vec3; LANES],
        ids: &[u16; LANES],
        out: &mut [LightTerms; LANES],
    ) {
        let mats = ids.map(|id| self.scene.material(id));
        self.light_terms_with_x8(points, normals, views, ids, &mats, out);
    }

    /// [`SceneShader::light_terms`] of eight surface points in SIMD lanes: the incident light,
    /// Lambert, the Blinn-Phong half vector and Cook-Torrance ([`CookTorranceLanes`])
    /// lane-wise, with the same operations in the same order (the highlight's `powf` per
    /// lane), so each lane's terms equal the scalar ones bit for bit. `mats` are the lanes'
    /// materials as `light_terms` gets them (a procedural lane's with its pattern applied),
    /// `ids` their ids.
    pub(super) fn light_terms_with_x8(
        &self,
        points: &[Vec3; LANES],
        normals: &[Vec3; LANES],
        views: &[Vec3; LANES],
        ids: &[u16; LANES],
        mats: &[&Material; LANES],
        out: &mut [LightTerms; LANES],
    ) {
        let scene = self.scene;
        let e = &scene.effects;
        let (p, n, v) = (
            Vec3x8::from_lanes(points),
            Vec3x8::from_lanes(normals),
            Vec3x8::from_lanes(views),
        );
        let albedos = mats.each_ref().map(|m| m.albedo);
        let pbr = (e.shading == ShadingModel::Pbr).then(|| {
            let (rough, metal) = (mats.map(|m| m.roughness), mats.map(|m| m.metallic));
            CookTorranceLanes::new(n, v, &albedos, &rough, &metal)
        });
        let albedo = Vec3x8::from_lanes(&albedos);
        let specular = Vec3x8::from_lanes(&std::array::from_fn(|i| mats[i].specular));
        let shiny: [bool; LANES] = std::array::from_fn(|i| {
            e.shading == ShadingModel::BlinnPhong
                && RenderPlan::bit(self.plan.specular, self.material_index(ids[i]))
        });
        let ambient = (Vec3x8::splat(e.ambient) * albedo).to_lanes();
        for (t, &a) in out.iter_mut().zip(&ambient) {
            *t = LightTerms {
                ambient: a,
                ..LightTerms::default()
            };
        }
        let (zero, one) = (F8::ZERO, F8::ONE);
        let saturate = |x: F8| x.cmp_gt(zero).blend(x.fast_min(one), zero);
        for (l, light) in scene.lights.iter().enumerate().take(self.plan.lights) {
            // `Light::incident`, lane-wise.
            let (dir, distance, radiance) = match light.kind {
                LightKind::Point { position, radius } => {
                    let to = Vec3x8::splat(position) - p;
                    let d = to.length();
                    let far = d.cmp_gt(F8::splat(1e-6));
                    let dir = Vec3x8 {
                        x: far.blend(to.x / d, zero),
                        y: far.blend(to.y / d, one),
                        z: far.blend(to.z / d, zero),
                    };
                    let q = d / F8::splat(radius);
                    let s = F8::splat(light.intensity) * (one / (one + q * q));
                    let c = light.colour;
                    let rad = Vec3x8 {
                        x: F8::splat(c.x) * s,
                        y: F8::splat(c.y) * s,
                        z: F8::splat(c.z) * s,
                    };
                    (dir, d, rad)
                }
                LightKind::Directional { direction } => (
                    Vec3x8::splat(direction),
                    F8::splat(f32::INFINITY),
                    Vec3x8::splat(light.colour * light.intensity),
                ),
            };
            let n_dot_l = n.dot(dir);
            let lambert = saturate(n_dot_l);
            let diffuse = albedo * lambert;
            let f = if let Some(pbr) = &pbr {
                pbr.eval(dir)
            } else if shiny.iter().any(|&s| s) {
                // `blinn_phong`: the half vector and n·h lane-wise, the power per lane.
                let h = half_vector_x8(v, dir);
                let (ndh, ndl) = (saturate(n.dot(h)).to_array(), n_dot_l.to_array());
                let mut highlight = [0.0; LANES];
                for (i, h) in highlight.iter_mut().enumerate() {
                    if shiny[i] && ndl[i] > 0.0 {
                        *h = ndh[i].powf(sanitize_shininess(mats[i].shininess));
                    }
                }
                let highlight = F8::from(highlight);
                let with = diffuse + specular * highlight;
                let mask = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                    if shiny[i] {
                        f32::from_bits(u32::MAX)
                    } else {
                        0.0
                    }
                }));
                Vec3x8 {
                    x: mask.blend(with.x, diffuse.x),
                    y: mask.blend(with.y, diffuse.y),
                    z: mask.blend(with.z, diffuse.z),
                }
            } else {
                diffuse
            };
            let reaches = n_dot_l.cmp_gt(zero) & f.max_element().cmp_gt(zero);
            let reaches = reaches.move_mask() as u32;
            if reaches == 0 {
                continue;
            }
            let (terms, dirs, d) = (
                (f * radiance).to_lanes(),
                dir.to_lanes(),
                distance.to_array(),
            );
            for (i, t) in out.iter_mut().enumerate() {
                if reaches & (1 << i) != 0 {
                    t.lit |= 1 << l;
                    t.light[l] = terms[i];
                    t.dir[l] = dirs[i];
                    t.distance[l] = d[i];
                }
            }
        }
    }

    /// Answer the shadow rays a span's shading asks for, one packet march per light, and
    /// count the rays as the scalar path would.
    #[allow(clippy::too_many_arguments, clippy::needless_range_loop)]
    pub(super) fn packet_shadows(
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
        let m = &scene.march;
        let (p, n) = (Vec3x8::from_lanes(points), Vec3x8::from_lanes(normals));
        for light in 0..self.plan.lights {
            // `shadow_query` of the lanes the light reaches, in SIMD lanes.
            let asked = (0..LANES)
                .filter(|&i| lit & (1 << i) != 0 && terms[i].lit & (1 << light) != 0)
                .fold(0u32, |a, i| a | 1 << i);
            if asked == 0 || !self.plan.shadows[light].casts() {
                continue;
            }
            let dir = Vec3x8::from_lanes(&std::array::from_fn(|i| terms[i].dir[light]));
            let far = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                terms[i].distance[light].min(m.max_distance)
            }));
            let lane = ShadowLanes::from_surfaces(asked, p, n, m.epsilon, dir, far);
            let sdf = &scene.sdf;
            let rays = match self.plan.shadows[light] {
                Shadows::None => continue,
                Shadows::Hard => hard_shadows_lanes_x8(sdf, layout.as_ref(), &lane, m),
                Shadows::Soft { k } => {
                    soft_shadows_lanes_x8(sdf, &lane, k, steps, Penumbra::Classic, &rules)
                }
                Shadows::Improved { k } => {
                    soft_shadows_lanes_x8(sdf, &lane, k, steps, Penumbra::Improved, &rules)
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
