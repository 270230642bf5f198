//! Rendering a [`Scene`]: the render plan, and the shader that follows it.
//!
//! [`RenderPlan::of`] looks at the scene once per frame and decides what work exists at all:
//! which lights march shadow rays, which materials have a specular term, whether any material
//! reflects, whether there is fog, tone mapping or a vignette. [`SceneShader`] then does that
//! work and nothing else, and counts it ([`Counters`]: `shadow_rays`, `reflection_rays`,
//! `sdf_evals`), so `--stats` proves that a scene without reflections casts no reflection rays.

use glam::{Vec2, Vec3};

use crate::accel::{hard_shadow_layout, march_layout, textbook};
use crate::camera::Camera;
use crate::counters::Counters;
use crate::lighting::{blinn_phong, cook_torrance, fresnel_schlick, lambert};
use crate::march::{march, MarchResult, MarchSettings, Outcome};
use crate::normals::{normal, DEFAULT_NORMAL_STEP};
use crate::post::{fog_exponential_amount, height_fog_depth};
use crate::ray::Ray;
use crate::scene::{Fog, Material, Scene, ShadingModel, Shadows, MAX_LIGHTS};
use crate::sdf::Sdf;
use crate::shading::PixelShader;
use crate::shadows::{hard_shadow, shadow_origin, soft_shadow, soft_shadow_improved};

mod light_lanes;
mod rays_x8;
mod reflect;
mod span;

/// The work a frame of a scene needs, derived once per frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderPlan {
    /// Shadow mode actually used per light (`None` where the light casts none, or where the
    /// shading model uses no lights).
    pub shadows: [Shadows; MAX_LIGHTS],
    /// Lights the shading uses (0 for flat shading).
    pub lights: usize,
    /// Bit `i` set: material `i` has a Blinn-Phong specular term to compute.
    pub specular: u64,
    /// Bit `i` set: material `i` casts reflection rays.
    pub reflective: u64,
    /// Reflection bounces to follow (0 when no material reflects).
    pub bounces: u32,
    /// Whether fog is applied.
    pub fog: bool,
    /// Ambient occlusion of the ambient term (`None`: no AO evaluations).
    pub ambient_occlusion: Option<crate::occlusion::AmbientOcclusion>,
}

impl RenderPlan {
    /// What `scene` asks for.
    #[must_use]
    pub fn of<S>(scene: &Scene<S>) -> RenderPlan {
        let e = &scene.effects;
        let lights = if e.shading.uses_lights() {
            scene.lights.len().min(MAX_LIGHTS)
        } else {
            0
        };
        let mut shadows = [Shadows::None; MAX_LIGHTS];
        for (slot, light) in shadows.iter_mut().zip(&scene.lights).take(lights) {
            *slot = light.shadows;
        }
        let mut specular = 0u64;
        let mut reflective = 0u64;
        for (i, m) in scene.materials.iter().enumerate().take(64) {
            if e.shading == ShadingModel::BlinnPhong && m.has_specular() {
                specular |= 1 << i;
            }
            if m.reflectivity > 0.0 {
                reflective |= 1 << i;
            }
        }
        let bounces = if reflective == 0 {
            0
        } else {
            e.reflections.bounces
        };
        if bounces == 0 {
            reflective = 0;
        }
        RenderPlan {
            shadows,
            lights,
            specular,
            reflective,
            bounces,
            fog: e.fog.is_some(),
            ambient_occlusion: e.ambient_occlusion.filter(|_| e.shading.uses_lights()),
        }
    }

    /// Number of lights that march shadow rays.
    #[must_use]
    pub fn shadow_lights(&self) -> usize {
        self.shadows[..self.lights]
            .iter()
            .filter(|s| s.casts())
            .count()
    }

    #[inline]
    fn bit(mask: u64, id: usize) -> bool {
        id < 64 && mask & (1 << id) != 0
    }
}

/// Renders a [`Scene`] by its [`RenderPlan`].
#[derive(Clone, Debug)]
pub struct SceneShader<'a, S> {
    /// The scene.
    pub scene: &'a Scene<S>,
    /// What to do for it.
    pub plan: RenderPlan,
    /// March less where the scene allows it ([`Sdf::layout`], see [`crate::accel`]): primary
    /// and hard-shadow rays meet the floor analytically and march only inside the box.
    pub march_less: bool,
    /// The vignette's factor per image column (`post::vignette_axis`), worked out once per
    /// frame by the packet path for images up to [`VIGNETTE_COLUMNS`] wide.
    columns: std::sync::OnceLock<(u32, [f32; VIGNETTE_COLUMNS])>,
}

/// The widest image whose vignette columns [`SceneShader`] keeps (wider ones compute the
/// factor per pixel).
pub const VIGNETTE_COLUMNS: usize = 4096;

impl<'a, S: Sdf> SceneShader<'a, S> {
    /// The shader of `scene`, with its plan.
    #[must_use]
    pub fn new(scene: &'a Scene<S>) -> SceneShader<'a, S> {
        SceneShader {
            scene,
            plan: RenderPlan::of(scene),
            march_less: true,
            columns: std::sync::OnceLock::new(),
        }
    }

    /// This shader marching less or not ([`Self::march_less`]).
    #[must_use]
    pub fn with_march_less(mut self, on: bool) -> SceneShader<'a, S> {
        self.march_less = on;
        self
    }

    fn material_index(&self, id: u16) -> usize {
        (id as usize).min(self.scene.materials.len().saturating_sub(1))
    }

    /// Visibility of light `i` from `p` (normal `n`) toward `dir`, `distance` away.
    #[inline]
    fn visibility(
        &self,
        i: usize,
        p: Vec3,
        n: Vec3,
        dir: Vec3,
        distance: f32,
        c: &mut Counters,
    ) -> f32 {
        let mode = self.plan.shadows[i];
        if !mode.casts() {
            return 1.0;
        }
        let m = &self.scene.march;
        let origin = shadow_origin(p, n, m.epsilon);
        let reach = distance.min(m.max_distance);
        let steps = self.scene.effects.shadow_steps;
        let s = &self.scene.sdf;
        let ray = match mode {
            Shadows::None => return 1.0,
            Shadows::Hard => {
                let settings = MarchSettings {
                    max_distance: reach,
                    ..*m
                };
                match self.layout() {
                    Some(layout) => hard_shadow_layout(s, &layout, origin, dir, reach, &settings),
                    None => hard_shadow(s, origin, dir, reach, &settings),
                }
            }
            Shadows::Soft { k } => soft_shadow(s, origin, dir, reach, k, steps),
            Shadows::Improved { k } => soft_shadow_improved(s, origin, dir, reach, k, steps),
        };
        ray.record(c);
        ray.visibility
    }

    /// Light leaving the surface point `p` (normal `n`) toward the viewer along `v`.
    #[inline]
    pub fn direct(&self, p: Vec3, n: Vec3, v: Vec3, id: u16, c: &mut Counters) -> Vec3 {
        self.direct_with(p, n, v, id, &mut Vis::Trace, c)
    }

    /// [`Self::direct`], with the lights' visibility from `vis`.
    #[inline]
    fn direct_with(
        &self,
        p: Vec3,
        n: Vec3,
        v: Vec3,
        id: u16,
        vis: &mut Vis<'_>,
        c: &mut Counters,
    ) -> Vec3 {
        let (m, n) = self.patterned(p, n, id, c);
        if self.scene.effects.shading == ShadingModel::Flat {
            return m.albedo;
        }
        let computed;
        let terms: &LightTerms = match vis {
            Vis::Replay(_, terms) => terms,
            _ => {
                computed = self.light_terms(p, n, v, id, &m);
                &computed
            }
        };
        let mut sum = terms.ambient;
        if let Some(ao) = &self.plan.ambient_occlusion {
            sum *= crate::occlusion::ambient_occlusion_counted(&self.scene.sdf, p, n, ao, c);
        }
        for i in 0..self.plan.lights {
            if terms.lit & (1 << i) == 0 {
                continue;
            }
            let vis = match vis {
                Vis::Trace => self.visibility(i, p, n, terms.dir[i], terms.distance[i], c),
                Vis::Replay(answers, _) => answers[i],
            };
            sum += terms.light[i] * vis;
        }
        sum
    }

    /// What each light contributes at `p` before its shadow: the ambient term, and per
    /// light that reaches the surface (`n·l > 0` and a non-zero BRDF) the BRDF times the
    /// light's radiance, its direction and distance.
    #[inline]
    fn light_terms(&self, p: Vec3, n: Vec3, v: Vec3, id: u16, m: &Material) -> LightTerms {
        let e = &self.scene.effects;
        let specular = RenderPlan::bit(self.plan.specular, self.material_index(id));
        let mut terms = LightTerms {
            ambient: e.ambient * m.albedo,
            ..LightTerms::default()
        };
        for (i, light) in self.scene.lights.iter().enumerate().take(self.plan.lights) {
            let inc = light.incident(p);
            if n.dot(inc.dir) <= 0.0 {
                continue; // the unlit side: no shading, no shadow ray
            }
            let f = match e.shading {
                ShadingModel::Flat => continue,
                ShadingModel::Lambert => m.albedo * lambert(n, inc.dir),
                ShadingModel::BlinnPhong => {
                    let diffuse = m.albedo * lambert(n, inc.dir);
                    if specular {
                        diffuse + m.specular * blinn_phong(n, v, inc.dir, m.shininess)
                    } else {
                        diffuse
                    }
                }
                ShadingModel::Pbr => {
                    cook_torrance(n, v, inc.dir, m.albedo, m.roughness, m.metallic)
                }
            };
            if f.max_element() <= 0.0 {
                continue;
            }
            terms.lit |= 1 << i;
            terms.light[i] = f * inc.radiance;
            terms.dir[i] = inc.dir;
            terms.distance[i] = inc.distance;
        }
        terms
    }

    /// The material and normal that shade `p`: a procedural material (chapter 13) replaces
    /// albedo, roughness, metallic and normal (counted in `procedural_shades`); a plain one
    /// (`procedural: None`) is used as it is.
    #[inline]
    fn patterned(
        &self,
        p: Vec3,
        n: Vec3,
        id: u16,
        c: &mut Counters,
    ) -> (std::borrow::Cow<'a, Material>, Vec3) {
        let m: &'a Material = self.scene.material(id);
        match m.procedural {
            None => (std::borrow::Cow::Borrowed(m), n),
            Some(kind) => {
                c.procedural_shades += 1;
                let s = kind.surface(p, n);
                (std::borrow::Cow::Owned(s.apply(m)), s.normal)
            }
        }
    }

    /// Fog over the segment `0..t` of `ray`: (fraction of the light that gets through, the
    /// fog's colour). Without fog, `(1, 0)`.
    #[inline]
    fn fog_segment(&self, ray: &Ray, t: f32) -> (f32, Vec3) {
        match self.scene.effects.fog {
            _ if !self.plan.fog => (1.0, Vec3::ZERO),
            None => (1.0, Vec3::ZERO),
            Some(Fog::Exponential { density, colour }) => {
                (1.0 - fog_exponential_amount(t, density), colour)
            }
            Some(Fog::Height {
                density,
                falloff,
                colour,
            }) => (
                (-height_fog_depth(ray.origin, ray.dir, t, density, falloff)).exp(),
                colour,
            ),
        }
    }

    /// Whether a ray that ran out of steps stopped so close to a surface (its last distance
    /// below 1 % of `t`, less than a pixel at any usual field of view) that it is shaded as a
    /// hit there, instead of as sky. In a closed room the sky is never right.
    #[inline]
    fn nearly_hit(r: &crate::march::MarchResult) -> bool {
        r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0)
    }

    /// Linear radiance seen along `ray`: the primary march (counted as primary), then up to
    /// the plan's bounces of reflection (counted as reflection rays).
    pub fn radiance(&self, ray: &Ray, c: &mut Counters) -> Vec3 {
        self.radiance_from(ray, None, Vis::Trace, c)
    }

    /// The scene's layout when this shader marches less (and the settings allow it).
    #[inline]
    pub(crate) fn layout(&self) -> Option<crate::accel::Layout> {
        if self.march_less && !(self.scene.march.relaxation > 1.0) && !textbook() {
            self.scene.sdf.layout()
        } else {
            None
        }
    }

    /// March `ray` through the scene: through its layout when this shader marches less.
    #[inline]
    pub(crate) fn trace(&self, ray: &Ray) -> MarchResult {
        let scene = self.scene;
        match self.layout() {
            Some(layout) => march_layout(&scene.sdf, &layout, ray, &scene.march),
            None => march(&scene.sdf, ray, &scene.march),
        }
    }

    /// [`Self::radiance`] of a ray whose primary march `r` (and the normal and material at
    /// its end, where known) a packet path has done: for packet paths outside this module
    /// (`antialias`'s sub-sample rays). Shadow rays are traced here, one by one.
    #[inline]
    pub(crate) fn radiance_marched(
        &self,
        ray: &Ray,
        r: MarchResult,
        normal: Option<Vec3>,
        material: Option<u16>,
        c: &mut Counters,
    ) -> Vec3 {
        self.radiance_from(ray, Some((r, normal, material)), Vis::Trace, c)
    }

    /// [`Self::radiance`], with the primary march (and the normal at its hit) already done
    /// when `first` is given (the packet path marches eight primary rays at once).
    fn radiance_from(
        &self,
        ray: &Ray,
        first: Option<(MarchResult, Option<Vec3>, Option<u16>)>,
        mut first_vis: Vis<'_>,
        c: &mut Counters,
    ) -> Vec3 {
        let scene = self.scene;
        let e = &scene.effects;
        let mut colour = Vec3::ZERO;
        let mut throughput = Vec3::ONE;
        let mut ray = *ray;
        for depth in 0..=self.plan.bounces {
            let (r, known_normal, known_material) = match (depth, first) {
                (0, Some(f)) => f,
                _ => (self.trace(&ray), None, None),
            };
            if depth == 0 {
                c.primary(&r);
            } else {
                c.reflection_rays += 1;
                c.sdf_evals += u64::from(r.evals);
                c.reflection_evals += u64::from(r.evals);
            }
            match r.outcome {
                Outcome::Hit => {}
                Outcome::StepLimit if Self::nearly_hit(&r) => {
                    if depth == 0 {
                        c.near_hits += 1;
                    }
                }
                Outcome::Miss | Outcome::StepLimit => {
                    colour += throughput * e.sky.colour(ray.dir);
                    break;
                }
                Outcome::Inside => break,
                Outcome::Invalid => {
                    colour += throughput * Vec3::new(1.0, 0.0, 1.0);
                    break;
                }
            }
            let p = ray.at(r.t);
            let id = known_material.unwrap_or_else(|| scene.sdf.sample(p).material);
            let reflects = depth < self.plan.bounces
                && RenderPlan::bit(self.plan.reflective, self.material_index(id));
            // Flat shading without a reflection needs no normal: do not pay for one.
            let needs_normal = e.shading.uses_lights() || reflects;
            let n = if needs_normal {
                known_normal.unwrap_or_else(|| {
                    normal(&scene.sdf, p, scene.normals, DEFAULT_NORMAL_STEP, -ray.dir)
                })
            } else {
                -ray.dir
            };
            let surface_evals = 1 + if needs_normal {
                u64::from(scene.normals.evals())
            } else {
                0
            };
            c.sdf_evals += surface_evals;
            if depth > 0 {
                c.reflection_evals += surface_evals;
            }
            let local = if depth == 0 {
                self.direct_with(p, n, -ray.dir, id, &mut first_vis, c)
            } else {
                self.direct(p, n, -ray.dir, id, c)
            };
            // Fog between the ray's origin and this hit dims everything seen here, the
            // reflection included, and adds its own colour once.
            let (through, fog_colour) = self.fog_segment(&ray, r.t);
            colour += throughput * (1.0 - through) * fog_colour;
            throughput *= through;

            let m = scene.material(id);
            let weight = if reflects {
                if e.reflections.fresnel {
                    fresnel_schlick(n.dot(-ray.dir).max(0.0), Vec3::splat(m.reflectivity))
                } else {
                    Vec3::splat(m.reflectivity)
                }
            } else {
                Vec3::ZERO
            };
            if (throughput * weight).max_element() < e.reflections.min_weight {
                // Nothing worth a reflection ray: the surface's own colour takes all the weight.
                colour += throughput * local;
                break;
            }
            colour += throughput * (Vec3::ONE - weight) * local;
            throughput *= weight;
            let dir = ray.dir - 2.0 * ray.dir.dot(n) * n;
            ray = Ray {
                origin: shadow_origin(p, n, scene.march.epsilon),
                dir: dir.normalize_or(n),
            };
        }
        colour
    }

    /// Post effects on a linear colour: tone map, gamma, vignette (`uv01` the pixel in `[0,1]²`).
    #[inline]
    #[must_use]
    pub fn display(&self, linear: Vec3, uv01: Vec2) -> Vec3 {
        self.scene.effects.display(linear, uv01)
    }

    /// The scene's camera.
    #[inline]
    #[must_use]
    pub fn camera(&self) -> &Camera {
        &self.scene.camera
    }
}

/// Where the shading of a surface point gets each light's visibility from.
enum Vis<'q> {
    /// March the shadow ray here and now (the plain way).
    Trace,
    /// The answers of the packet march of the noted rays, and the light terms computed when
    /// they were noted.
    Replay(&'q [f32; MAX_LIGHTS], &'q LightTerms),
}

/// The lights' contributions at a surface point before shadowing
/// ([`SceneShader::light_terms`]).
#[derive(Clone, Copy, Debug, Default)]
struct LightTerms {
    /// `ambient · albedo`.
    ambient: Vec3,
    /// Bit `i`: light `i` reaches the surface.
    lit: u16,
    /// BRDF times radiance of each light that reaches it.
    light: [Vec3; MAX_LIGHTS],
    /// Unit direction toward each light.
    dir: [Vec3; MAX_LIGHTS],
    /// Distance to each light.
    distance: [f32; MAX_LIGHTS],
}

impl<S: Sdf> PixelShader for SceneShader<'_, S> {
    #[inline]
    fn shade(&self, x: u32, y: u32, width: u32, height: u32, c: &mut Counters) -> Vec3 {
        let ray = self.scene.camera.ray_for_pixel(x, y, width, height);
        let linear = self.radiance(&ray, c);
        let uv01 = Vec2::new(
            (x as f32 + 0.5) / width as f32,
            (y as f32 + 0.5) / height as f32,
        );
        self.display(linear, uv01)
    }

    fn max_steps(&self) -> u32 {
        self.scene.march.max_steps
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
        self.shade_span_packets(x0, y, width, height, out, steps, c);
    }

    fn shade_spans2(
        &self,
        x0: [u32; 2],
        y: u32,
        width: u32,
        height: u32,
        out: [&mut [Vec3]; 2],
        steps: [&mut [u32]; 2],
        c: &mut Counters,
    ) {
        self.shade_spans2_packets(x0, y, width, height, out, steps, c);
    }
}
