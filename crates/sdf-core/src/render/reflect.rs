//! Reflection rays in packets: [`SceneShader::radiance_from`] for the eight pixels of a span
//! at once.
//!
//! A scene with mirrors spends most of its evaluations after the primary hit: each pixel
//! follows its reflection ray (and that hit's shadow rays) for up to the plan's bounces. Eight
//! neighbouring pixels' reflections mostly leave the same wall in nearly the same direction,
//! so they march together in the lanes of one packet, as the primary rays do; a lane whose
//! path has ended (sky, too little weight left) is masked out of the next bounce.
//!
//! Only the costly parts run in lanes: the marches, the normals and materials at the hits,
//! the light terms and the shadow rays. The bookkeeping of each pixel's colour and throughput
//! is `radiance_from`'s own code, lane by lane, with the same operations in the same order,
//! so every pixel and every counter equals the plain path's bit for bit
//! (`tests/tests/mirror_packets.rs`). Off under [`crate::accel::textbook`] (the span falls
//! back to pixel by pixel before it gets here).

use glam::Vec3;

mod pair;

pub(crate) use pair::SpanHits;

use super::{LightTerms, RenderPlan, SceneShader, Vis};
use crate::accel::{march_layout_x8, textbook};
use crate::counters::Counters;
use crate::lighting::fresnel_schlick;
use crate::march::{MarchResult, Outcome};
use crate::normals::DEFAULT_NORMAL_STEP;
use crate::packet::{march_x8, normal_x8, Vec3x8, LANES};
use crate::ray::Ray;
use crate::scene::MAX_LIGHTS;
use crate::sdf::Sdf;
use crate::shading::packet_of;
use crate::shadows::shadow_origin;

impl<S: Sdf> SceneShader<'_, S> {
    /// Whether [`Self::radiance_x8`] can stand in for `radiance_from` on this scene: a plan
    /// with reflections, a packet form, lights whose terms have a packet form, and no
    /// procedural material (its pattern bends the normal per pixel).
    #[inline]
    pub(super) fn reflections_have_packet_form(&self) -> bool {
        let scene = self.scene;
        S::SIMD
            && !textbook()
            && self.plan.bounces > 0
            && !(scene.march.relaxation > 1.0)
            && scene.effects.shading.uses_lights()
            && self.light_terms_have_packet_form()
            && scene.materials.iter().all(|m| m.procedural.is_none())
    }

    /// March the lanes `live` of `rays` as `trace` marches each of them.
    #[inline]
    fn trace_x8(&self, rays: &[Ray; LANES], live: u32) -> [MarchResult; LANES] {
        let scene = self.scene;
        match self.layout() {
            Some(layout) => march_layout_x8(&scene.sdf, &layout, rays, live, &scene.march),
            None => {
                let (o, d) = packet_of(rays);
                march_x8(&scene.sdf, o, d, live, &scene.march).results
            }
        }
    }

    /// `radiance_from` of the span's pixels (lanes `active` of `rays`), their primary
    /// marches `first` done, with the normals and materials at those hits (`None` when no
    /// lane hit anything). Call only where [`Self::reflections_have_packet_form`].
    pub(super) fn radiance_x8(
        &self,
        rays: &[Ray; LANES],
        active: u32,
        first: &[MarchResult; LANES],
        first_normals: Option<[Vec3; LANES]>,
        first_materials: Option<[u16; LANES]>,
        c: &mut Counters,
    ) -> [Vec3; LANES] {
        let mut paths = Paths::new(rays, active, first);
        for depth in 0..=self.plan.bounces {
            if paths.live == 0 {
                break;
            }
            if depth > 0 {
                paths.r = self.trace_x8(&paths.ray, paths.live);
            }
            self.bounce(depth, &mut paths, first_normals, first_materials, c);
        }
        paths.colour
    }

    /// One bounce of `paths`, their marches `paths.r` done: what each lane found, the
    /// surfaces' light and the next rays (`radiance_from`'s loop body, lane by lane). The
    /// first bounce's normals and materials may be given.
    fn bounce(
        &self,
        depth: u32,
        paths: &mut Paths,
        first_normals: Option<[Vec3; LANES]>,
        first_materials: Option<[u16; LANES]>,
        c: &mut Counters,
    ) {
        let mut hits = Surfaces::default();
        if self.surfaces(depth, paths, first_normals, first_materials, &mut hits, c) {
            if self.plan.shadow_lights() > 0 {
                let (p, n, t) = (&hits.points, &hits.normals, &hits.terms);
                self.packet_shadows(p, n, t, paths.live, &mut hits.answers, c);
            }
            self.shade_surfaces(depth, paths, &hits, c);
        }
    }

    /// The first part of [`Self::bounce`]: what each lane's march found (the ends of paths
    /// counted and coloured), and the surfaces to shade into `hits` with their light terms,
    /// their shadow answers still all 1; false when no lane hit one.
    #[allow(clippy::needless_range_loop)]
    fn surfaces(
        &self,
        depth: u32,
        paths: &mut Paths,
        first_normals: Option<[Vec3; LANES]>,
        first_materials: Option<[u16; LANES]>,
        hits: &mut Surfaces,
        c: &mut Counters,
    ) -> bool {
        let scene = self.scene;
        let e = &scene.effects;
        let Paths {
            colour,
            throughput,
            ray,
            live,
            r,
        } = paths;
        // What each lane's march found: a surface to shade, or the end of its path.
        let mut surface = 0u32;
        for i in 0..LANES {
            if *live & (1 << i) == 0 {
                continue;
            }
            let ri = &r[i];
            if depth == 0 {
                c.primary(ri);
            } else {
                c.reflection_rays += 1;
                c.sdf_evals += u64::from(ri.evals);
                c.reflection_evals += u64::from(ri.evals);
            }
            match ri.outcome {
                Outcome::Hit => surface |= 1 << i,
                Outcome::StepLimit if Self::nearly_hit(ri) => {
                    if depth == 0 {
                        c.near_hits += 1;
                    }
                    surface |= 1 << i;
                }
                Outcome::Miss | Outcome::StepLimit => {
                    colour[i] += throughput[i] * e.sky.colour(ray[i].dir);
                }
                Outcome::Inside => {}
                Outcome::Invalid => colour[i] += throughput[i] * Vec3::new(1.0, 0.0, 1.0),
            }
        }
        *live = surface;
        if *live == 0 {
            return false;
        }
        // The surface points, their materials and normals, eight at once.
        hits.points = std::array::from_fn(|i| ray[i].at(r[i].t));
        hits.views = std::array::from_fn(|i| -ray[i].dir);
        let at = Vec3x8::from_lanes(&hits.points);
        hits.ids = match (depth, first_materials) {
            (0, Some(m)) => m,
            _ => scene.sdf.material_x8(at),
        };
        hits.normals = match (depth, first_normals) {
            (0, Some(n)) => n,
            _ => {
                let back = Vec3x8::from_lanes(&hits.views);
                normal_x8(&scene.sdf, at, scene.normals, DEFAULT_NORMAL_STEP, back).to_lanes()
            }
        };
        let surface_evals = 1 + u64::from(scene.normals.evals());
        let count = u64::from(live.count_ones());
        c.sdf_evals += surface_evals * count;
        if depth > 0 {
            c.reflection_evals += surface_evals * count;
        }
        // The direct light's terms in lanes.
        let Surfaces {
            points,
            views,
            ids,
            normals,
            terms,
            answers,
        } = hits;
        *terms = [LightTerms::default(); LANES];
        self.light_terms_x8(points, normals, views, ids, terms);
        *answers = [[1.0_f32; MAX_LIGHTS]; LANES];
        true
    }

    /// The last part of [`Self::bounce`]: each surface's light with its shadow answers, and
    /// the next rays.
    #[allow(clippy::needless_range_loop)]
    fn shade_surfaces(&self, depth: u32, paths: &mut Paths, hits: &Surfaces, c: &mut Counters) {
        let scene = self.scene;
        let e = &scene.effects;
        let Paths {
            colour,
            throughput,
            ray,
            live,
            r,
        } = paths;
        let Surfaces {
            points,
            views,
            ids,
            normals,
            terms,
            answers,
        } = hits;
        for i in 0..LANES {
            if *live & (1 << i) == 0 {
                continue;
            }
            let (p, n, id) = (points[i], normals[i], ids[i]);
            let vis = &mut Vis::Replay(&answers[i], &terms[i]);
            let local = self.direct_with(p, n, views[i], id, vis, c);
            let (through, fog_colour) = self.fog_segment(&ray[i], r[i].t);
            colour[i] += throughput[i] * (1.0 - through) * fog_colour;
            throughput[i] *= through;
            let reflects = depth < self.plan.bounces
                && RenderPlan::bit(self.plan.reflective, self.material_index(id));
            let m = scene.material(id);
            let weight = if reflects {
                if e.reflections.fresnel {
                    fresnel_schlick(n.dot(-ray[i].dir).max(0.0), Vec3::splat(m.reflectivity))
                } else {
                    Vec3::splat(m.reflectivity)
                }
            } else {
                Vec3::ZERO
            };
            if (throughput[i] * weight).max_element() < e.reflections.min_weight {
                colour[i] += throughput[i] * local;
                *live &= !(1 << i);
                continue;
            }
            colour[i] += throughput[i] * (Vec3::ONE - weight) * local;
            throughput[i] *= weight;
            let dir = ray[i].dir - 2.0 * ray[i].dir.dot(n) * n;
            ray[i] = Ray {
                origin: shadow_origin(p, n, scene.march.epsilon),
                dir: dir.normalize_or(n),
            };
        }
    }
}

/// The surfaces a bounce's marches found, between [`SceneShader::surfaces`] and
/// [`SceneShader::shade_surfaces`]: the shadow rays are asked from here.
#[derive(Default)]
struct Surfaces {
    /// The surface points.
    points: [Vec3; LANES],
    /// The directions back toward where the rays came from.
    views: [Vec3; LANES],
    /// The materials there.
    ids: [u16; LANES],
    /// The normals there.
    normals: [Vec3; LANES],
    /// The light terms.
    terms: [LightTerms; LANES],
    /// Each lane's visibility of each light (1 until the shadow rays answer).
    answers: [[f32; MAX_LIGHTS]; LANES],
}

/// The paths of a span's pixels between two bounces: what [`SceneShader::bounce`] carries.
struct Paths {
    /// Each pixel's colour so far.
    colour: [Vec3; LANES],
    /// What reaches the eye of the light along each lane's next ray.
    throughput: [Vec3; LANES],
    /// Each lane's ray of this bounce.
    ray: [Ray; LANES],
    /// The lanes whose path goes on.
    live: u32,
    /// Each lane's march along `ray`.
    r: [MarchResult; LANES],
}

impl Paths {
    /// The camera rays `rays` (lanes `active`) and their marches `first`.
    fn new(rays: &[Ray; LANES], active: u32, first: &[MarchResult; LANES]) -> Paths {
        Paths {
            colour: [Vec3::ZERO; LANES],
            throughput: [Vec3::ONE; LANES],
            ray: *rays,
            live: active & ((1 << LANES) - 1),
            r: *first,
        }
    }
}
