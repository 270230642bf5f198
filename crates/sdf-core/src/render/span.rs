//! The packet path of [`SceneShader`]: a span of eight pixels at once.
//!
//! The primary rays march as one packet (through the scene's layout when it has one), their
//! normals and materials are estimated eight at once, the lights' terms before shadowing are
//! computed in SIMD lanes where the shading model allows it, and every shadow ray of the span
//! is answered by one packet march per light. Each step repeats the plain path's operations
//! in the same order, so the pixels and counters equal [`SceneShader`]'s pixel-by-pixel
//! `shade` bit for bit (`tests/tests/packets.rs`).

use glam::{Vec2, Vec3};

use super::light_lanes::{lane_mask, sky_colour_x8};
use super::{LightTerms, SceneShader, Vis, VIGNETTE_COLUMNS};
use crate::accel::{march_layout_lanes_x8, textbook, FloorPlane, RayLanes};
use crate::counters::Counters;
use crate::march::{MarchResult, Outcome};
use crate::normals::DEFAULT_NORMAL_STEP;
use crate::packet::{march_x8, normal_x8, Vec3x8, F8, LANES};
use crate::post::vignette_axis;
use crate::ray::Ray;
use crate::scene::{Material, MAX_LIGHTS};
use crate::sdf::Sdf;
use crate::shading::{packet_of, span_rays, PixelShader};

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
        for (s, r) in steps.iter_mut().zip(&results) {
            *s = r.steps;
        }
        self.display_span(x0, y, width, height, &linear[..n], out);
    }

    /// [`Self::shade_span_packets`] of two spans of row `y`: where the reflections have a
    /// packet form, both spans' camera rays and then their reflection rays of each bounce
    /// march two packets at once ([`Self::trace2_x8`], [`Self::radiance2_x8`]), so the two
    /// dependent chains overlap; each lane marches as alone, so every pixel and count is the
    /// one span by span gives (`mirror_packets.rs`). Otherwise one span after the other.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn shade_spans2_packets(
        &self,
        x0: [u32; 2],
        y: u32,
        width: u32,
        height: u32,
        out: [&mut [Vec3]; 2],
        steps: [&mut [u32]; 2],
        c: &mut Counters,
    ) {
        let scene = self.scene;
        let ([oa, ob], [sa, sb]) = (out, steps);
        if !self.reflections_have_packet_form() || oa.is_empty() || ob.is_empty() {
            self.shade_span_packets(x0[0], y, width, height, oa, sa, c);
            self.shade_span_packets(x0[1], y, width, height, ob, sb, c);
            return;
        }
        let lens = [oa.len().min(LANES), ob.len().min(LANES)];
        let rays = [0, 1].map(|k| span_rays(&scene.camera, x0[k], y, width, height, lens[k]).0);
        let active = lens.map(|n| (1u32 << n) - 1);
        let results = self.trace2_x8([(&rays[0], active[0]), (&rays[1], active[1])]);
        let surfaces =
            [0, 1].map(|k| self.primary_surfaces(packet_of(&rays[k]), lens[k], &results[k]));
        let spans = [0, 1].map(|k| super::reflect::SpanHits {
            rays: &rays[k],
            active: active[k],
            first: &results[k],
            normals: surfaces[k].normals,
            materials: surfaces[k].materials,
        });
        let linear = self.radiance2_x8(spans, c);
        for ((out, steps), k) in [(oa, sa), (ob, sb)].into_iter().zip(0..) {
            for (s, r) in steps.iter_mut().zip(&results[k]) {
                *s = r.steps;
            }
            self.display_span(x0[k], y, width, height, &linear[k][..lens[k]], out);
        }
    }

    /// [`Self::display`] of the pixels `x0 .. x0 + out.len()` (at most [`LANES`]) of row `y`
    /// from their linear colours `linear` into `out`: eight at once in SIMD lanes
    /// (`Effects::display_with_x8`, bit-equal lane by lane) with the vignette's column
    /// factors worked out once per frame; pixel by pixel for images wider than
    /// [`VIGNETTE_COLUMNS`] with a vignette.
    pub fn display_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        linear: &[Vec3],
        out: &mut [Vec3],
    ) {
        let n = out.len().min(linear.len()).min(LANES);
        if n == 0 {
            return;
        }
        let effects = &self.scene.effects;
        let vignette = self.vignette_factors(x0, y, width, height, n);
        if vignette.is_none() && effects.vignette.is_some() {
            for (i, (o, &linear)) in out.iter_mut().zip(linear).enumerate() {
                let uv01 = Vec2::new(
                    ((x0 + i as u32) as f32 + 0.5) / width as f32,
                    (y as f32 + 0.5) / height as f32,
                );
                *o = self.display(linear, uv01);
            }
            return;
        }
        // Lanes past the span's end repeat its last pixel and are not written back.
        let lanes = Vec3x8::from_lanes(&std::array::from_fn(|i| linear[i.min(n - 1)]));
        let encoded = effects
            .display_with_x8(lanes, vignette.map(F8::from))
            .to_lanes();
        for (o, e) in out.iter_mut().zip(&encoded[..n]) {
            *o = *e;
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
        self.radiance_marched_x8((rays, (o, d)), results, n, c, linear);
    }

    /// The part of [`Self::radiance_into_x8`] after the primary march: into `linear`, the
    /// radiance of the first `n` lanes of `rays` (in SIMD lanes `(o, d)`) from their march
    /// `results`, which must be what `radiance_into_x8` marches for them.
    pub(crate) fn radiance_marched_x8(
        &self,
        (rays, (o, d)): (&[Ray; LANES], (Vec3x8, Vec3x8)),
        results: &[MarchResult; LANES],
        n: usize,
        c: &mut Counters,
        linear: &mut [Vec3; LANES],
    ) {
        let scene = self.scene;
        let n = n.clamp(1, LANES);
        let active = (1u32 << n) - 1;
        let PrimarySurfaces {
            at,
            back,
            lanes: surface_lanes,
            normals,
            materials,
        } = self.primary_surfaces((o, d), n, results);
        let (ends, views) = (at.to_lanes(), back.to_lanes());
        let mut lit = 0u32;
        let mut procedural = 0u32;
        // Without reflections the light terms and shadows of the whole span are worked out
        // first: the terms in SIMD lanes where the model allows, every shadow ray of a light
        // in one packet march. With nothing after the direct light (no reflection or fog) a
        // lit lane's colour is that sum itself (its ambient term occluded by the packet AO),
        // kept in lanes (`direct`): `radiance_from` would return exactly it, so it is summed
        // there with the same counts (`packets.rs` and `part2_packets.rs` hold them equal).
        // With fog the per-pixel pass below replays the terms and answers (`replayed`).
        let replay = self.plan.bounces == 0 && scene.effects.shading.uses_lights();
        let direct_only = replay && !self.plan.fog && self.light_terms_have_packet_form();
        let mut direct = None;
        let mut replayed = None;
        if let (true, Some(normals), Some(materials)) = (replay, normals, materials) {
            // The surface points as `radiance_from` finds them (same p, n and material).
            lit = surface_lanes;
            let points = std::array::from_fn(|i| {
                if lit & (1 << i) != 0 {
                    ends[i]
                } else {
                    Vec3::ZERO
                }
            });
            let mut lit_normals = normals;
            // Each lit lane's material and shading normal: a procedural lane's pattern is
            // evaluated here, once (counted where its colour is summed).
            let mut applied: [Option<Material>; LANES] = [None; LANES];
            procedural =
                self.patterned_span(&points, &materials, lit, &mut lit_normals, &mut applied);
            let mats: [&Material; LANES] = std::array::from_fn(|i| {
                applied[i]
                    .as_ref()
                    .unwrap_or_else(|| scene.material(materials[i]))
            });
            if direct_only {
                // (With fog the lanes take `radiance_from`, which estimates its own AO.)
                let occlusion = self.plan.ambient_occlusion.as_ref().map(|ao| {
                    crate::occlusion::span_occlusion(&scene.sdf, &points, &lit_normals, lit, ao)
                });
                let lanes = (at, Vec3x8::from_lanes(&lit_normals), back);
                direct = Some(self.direct_x8(lanes, &materials, &mats, lit, occlusion.as_ref(), c));
            } else {
                let mut terms = [LightTerms::default(); LANES];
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
                let mut answers = [[1.0_f32; MAX_LIGHTS]; LANES];
                if self.plan.shadow_lights() > 0 {
                    self.packet_shadows(&points, &lit_normals, &terms, lit, &mut answers, c);
                }
                replayed = Some((answers, terms));
            }
        }
        // The lanes whose colour is final here: the lit ones summed above, and the primary
        // misses, which see the sky along the ray (times a throughput of one), in lanes.
        let mut done = 0u32;
        if direct_only {
            let mut sky = 0u32;
            for (i, r) in results.iter().enumerate().take(n) {
                if r.outcome == Outcome::Miss
                    || (r.outcome == Outcome::StepLimit && !Self::nearly_hit(r))
                {
                    sky |= 1 << i;
                }
            }
            let lanes = match (direct, sky != 0) {
                (Some(direct), false) => Some(direct),
                (direct, true) => {
                    let colour = sky_colour_x8(&scene.effects.sky, &d);
                    Some(match direct {
                        Some(direct) => {
                            let lit = lane_mask(lit);
                            Vec3x8 {
                                x: lit.blend(direct.x, colour.x),
                                y: lit.blend(direct.y, colour.y),
                                z: lit.blend(direct.z, colour.z),
                            }
                        }
                        None => colour,
                    })
                }
                (None, false) => None,
            };
            if let Some(lanes) = lanes {
                done = if direct.is_some() { lit | sky } else { sky };
                let colours = lanes.to_lanes();
                if done == (1 << LANES) - 1 {
                    *linear = colours;
                } else {
                    for i in (0..n).filter(|i| done & (1 << i) != 0) {
                        linear[i] = colours[i];
                    }
                }
                for i in (0..n).filter(|i| done & (1 << i) != 0) {
                    c.primary(&results[i]);
                }
                if direct.is_some() {
                    let shaded = u64::from(lit.count_ones());
                    c.procedural_shades += u64::from((procedural & lit).count_ones());
                    let near = results.iter().take(n).filter(|r| Self::nearly_hit(r));
                    c.near_hits += near.count() as u64;
                    c.sdf_evals += shaded * (1 + u64::from(scene.normals.evals()));
                    if let Some(ao) = &self.plan.ambient_occlusion {
                        for _ in 0..shaded {
                            ao.record(c);
                        }
                    }
                }
            }
        }
        // With reflections, the span's reflection rays march in packets too (`reflect.rs`).
        let reflected = (!replay && self.reflections_have_packet_form())
            .then(|| self.radiance_x8(rays, active, results, normals, materials, c));
        for i in (0..n).filter(|i| done & (1 << i) == 0) {
            let r = results[i];
            let id = materials.map(|m| m[i]);
            linear[i] = if let Some(linear) = &reflected {
                linear[i]
            } else {
                let n = normals.map(|n| n[i]);
                let vis = match &replayed {
                    Some((answers, terms)) => Vis::Replay(&answers[i], &terms[i]),
                    None => Vis::Trace,
                };
                self.radiance_from(&rays[i], Some((r, n, id)), vis, c)
            };
        }
    }

    /// Where the first `n` lanes' primary marches `results` stopped, the way back to the eye,
    /// the lanes that found a surface, and there (when the shading or a reflection needs
    /// them) the normals and materials, eight at once.
    fn primary_surfaces(
        &self,
        (o, d): (Vec3x8, Vec3x8),
        n: usize,
        results: &[MarchResult; LANES],
    ) -> PrimarySurfaces {
        let scene = self.scene;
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
        PrimarySurfaces {
            at,
            back,
            lanes: surface_lanes,
            normals,
            materials,
        }
    }

    /// `patterned` of the lit lanes with a procedural material: `normals` (the geometric
    /// ones) become the shading normals and `applied` holds the patterned materials. The
    /// lanes on one material take its pattern eight at once (`Procedural::surfaces_x8`, each
    /// lane's bit for bit); a lane alone on its material, or under [`textbook`], the plain
    /// way (uncounted here: counted where its colour is summed). Returns the lanes whose
    /// material is procedural.
    fn patterned_span(
        &self,
        points: &[Vec3; LANES],
        materials: &[u16; LANES],
        lit: u32,
        normals: &mut [Vec3; LANES],
        applied: &mut [Option<Material>; LANES],
    ) -> u32 {
        let scene = self.scene;
        let mut todo = lit;
        let mut procedural = 0u32;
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
            procedural |= same;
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
        procedural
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
}

/// What a span's primary marches found, for the shading after them.
struct PrimarySurfaces {
    /// Where each ray stopped (`Ray::at` lane-wise).
    at: Vec3x8,
    /// The way back to the eye (`-dir`, the sign bit flipped).
    back: Vec3x8,
    /// The lanes that hit a surface or nearly did.
    lanes: u32,
    /// The normals at those hits, where the shading or a reflection needs them.
    normals: Option<[Vec3; LANES]>,
    /// The materials there.
    materials: Option<[u16; LANES]>,
}
