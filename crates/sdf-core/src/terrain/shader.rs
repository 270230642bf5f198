//! Shading the terrain: analytic normals, blended materials, sun shadows, lake, sky, fog.

use glam::{Vec2, Vec3};

use crate::counters::Counters;
use crate::lighting::fresnel_schlick;
use crate::march::{MarchResult, MarchSettings, Outcome};
use crate::noise::value_noise;
use crate::post::height_fog_depth;
use crate::ray::Ray;
use crate::scene::{Fog, LightKind, Scene, Shadows};
use crate::scenes::TerrainScene;
use crate::sdf::MaterialId;
use crate::shading::PixelShader;

use super::*;

/// Visibility of the sun from `origin` over `field` toward `to_light`: iq's terrain penumbra
/// `min(k · (y − h) / t)`, stepping `max(0.5 (y − h), 0.02 + 0.005 t)` (larger than the
/// Lipschitz step: a shadow is an estimate, a ridge thinner than a step may leak) until the
/// ray is above the highest ground. Returns `(visibility in [0, 1], evaluations)`.
#[must_use]
pub fn terrain_shadow<H: HeightField + ?Sized>(
    field: &H,
    origin: Vec3,
    to_light: Vec3,
    k: f32,
    max_steps: u32,
) -> (f32, u32) {
    let top = field.max_height();
    let mut res = 1.0_f32;
    let mut t = 0.02_f32;
    let mut evals = 0;
    for _ in 0..max_steps {
        let p = origin + to_light * t;
        if p.y > top {
            break;
        }
        evals += 1;
        let gap = p.y - field.height(p.x, p.z);
        if gap < 0.0 {
            return (0.0, evals);
        }
        res = res.min(k * gap / t);
        if res < 1e-3 {
            return (0.0, evals);
        }
        t += (0.5 * gap).max(0.02 + 0.005 * t);
    }
    (smoothstep(0.0, 1.0, res), evals)
}

/// A ground point's normal, sun term and shadow ray start (`None`: no shadow ray).
#[derive(Clone, Copy, Debug)]
struct GroundPoint {
    n: Vec3,
    ndl: f32,
    shadow_origin: Option<Vec3>,
}

/// The chapter's renderer of a [`Scene<TerrainScene>`]: the height-field march, analytic
/// normals, blended ground colours, terrain shadows, a reflecting lake, sky and fog.
#[derive(Clone, Debug)]
pub struct TerrainShader<'a> {
    /// The scene.
    pub scene: &'a Scene<TerrainScene>,
    /// How primary (and lake reflection) rays march the height field.
    pub method: TerrainMarch,
    /// Over-relaxation of the packet path's bounded primary march
    /// ([`march_local_relaxed_x8`]); 1, with `local` false, is the plain march bit for bit.
    /// Default [`TerrainShader::RELAXATION`]. The plain path (`accel::textbook()`, `shade`)
    /// ignores it.
    pub relaxation: f32,
    /// Whether the packet path's bounded primary march uses the scene's
    /// [`TerrainScene::local_bounds`] ([`march_local_relaxed_x8`]); default true. With
    /// `relaxation` 1 and `local` false the packet path is the plain march bit for bit.
    pub local: bool,
}

impl<'a> TerrainShader<'a> {
    /// The packet path's over-relaxation: with the local bounds and one safe step after a failed
    /// overlap test, 1.5 took the fewest primary steps (320 × 180, `--time 0`: 13.0 per pixel;
    /// 1: 18.2, 1.3: 14.5, 1.4: 13.6, 1.6: 13.7, 1.7: 15.9). Without the local bounds 1.6 is
    /// best (30.1 per pixel, 1: 46.5).
    pub const RELAXATION: f32 = 1.5;

    /// A shader for `scene` marching with `method`.
    #[must_use]
    pub fn new(scene: &'a Scene<TerrainScene>, method: TerrainMarch) -> TerrainShader<'a> {
        TerrainShader {
            scene,
            method,
            relaxation: Self::RELAXATION,
            local: true,
        }
    }

    fn sun(&self) -> (Vec3, Vec3, Shadows) {
        match self.scene.lights.first() {
            Some(l) => match l.kind {
                LightKind::Directional { direction } => {
                    (direction, l.colour * l.intensity, l.shadows)
                }
                LightKind::Point { position, .. } => (
                    position.normalize_or(Vec3::Y),
                    l.colour * l.intensity,
                    l.shadows,
                ),
            },
            None => (Vec3::Y, Vec3::ZERO, Shadows::None),
        }
    }

    /// Sky seen along `dir`: the scene's gradient plus a sun disc and glow.
    #[must_use]
    pub fn sky(&self, dir: Vec3) -> Vec3 {
        let (sun, colour, _) = self.sun();
        let s = dir.dot(sun).max(0.0);
        self.scene.effects.sky.colour(dir) + colour * (0.06 * s.powi(8) + 0.5 * s.powi(600))
    }

    /// March `ray` over the terrain, stopping at the lake: the march result, and whether it
    /// ended on the water (then `t` is the water's).
    #[must_use]
    pub fn trace(&self, ray: &Ray, settings: &MarchSettings) -> (MarchResult, bool) {
        let water_t = self.water_t(ray);
        let limited = MarchSettings {
            max_distance: settings.max_distance.min(water_t),
            ..*settings
        };
        let r = march_terrain(&self.scene.sdf.terrain, ray, &limited, self.method);
        Self::onto_water(r, water_t, settings)
    }

    /// Where `ray` meets the lake (infinity if it does not come down to it).
    fn water_t(&self, ray: &Ray) -> f32 {
        let level = self.scene.sdf.water_level;
        if ray.dir.y < 0.0 && ray.origin.y > level {
            (ray.origin.y - level) / -ray.dir.y
        } else {
            f32::INFINITY
        }
    }

    /// A terrain march that missed before the lake ends on the water.
    fn onto_water(r: MarchResult, water_t: f32, settings: &MarchSettings) -> (MarchResult, bool) {
        if r.outcome == Outcome::Miss && water_t <= settings.max_distance {
            let water = MarchResult {
                outcome: Outcome::Hit,
                t: water_t,
                distance: 0.0,
                ..r
            };
            return (water, true);
        }
        (r, false)
    }

    /// [`TerrainShader::trace`] of eight rays (lanes outside `active` return a zero-step
    /// miss): the packet marches [`march_bounded_relaxed_x8`] and [`march_bisection_x8`]
    /// when the terrain is an fbm and the fast paths are on; else (a height map, the talk's
    /// march) ray by ray. Equal to `trace` lane by lane, bit for bit, with `relaxation` 1;
    /// with more, the same surface at other steps (`tests/tests/terrain_packets.rs` states
    /// the tolerance).
    #[must_use]
    pub fn trace_x8(
        &self,
        rays: &[Ray; TERRAIN_LANES],
        active: u8,
        settings: &MarchSettings,
    ) -> [(MarchResult, bool); TERRAIN_LANES] {
        let miss = MarchResult {
            outcome: Outcome::Miss,
            t: 0.0,
            steps: 0,
            evals: 0,
            distance: f32::MAX,
        };
        let mut out = [(miss, false); TERRAIN_LANES];
        match (&self.scene.sdf.terrain, self.method) {
            (Terrain::Fbm(fbm), TerrainMarch::Bounded | TerrainMarch::Bisection { .. })
                if !crate::accel::textbook() =>
            {
                let mut water_t = [f32::INFINITY; TERRAIN_LANES];
                let mut max_distance = [settings.max_distance; TERRAIN_LANES];
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        water_t[i] = self.water_t(&rays[i]);
                        max_distance[i] = settings.max_distance.min(water_t[i]);
                    }
                }
                let r = match self.method {
                    TerrainMarch::Bisection { factor, min_step } => march_bisection_x8(
                        fbm,
                        rays,
                        &max_distance,
                        settings,
                        factor,
                        min_step,
                        active,
                    ),
                    _ => march_local_relaxed_x8(
                        fbm,
                        self.scene
                            .sdf
                            .local_bounds
                            .as_deref()
                            .filter(|_| self.local),
                        rays,
                        &max_distance,
                        settings,
                        self.relaxation,
                        active,
                    ),
                };
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] = Self::onto_water(r[i], water_t[i], settings);
                    }
                }
            }
            _ => {
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] = self.trace(&rays[i], settings);
                    }
                }
            }
        }
        out
    }

    /// The sun's [`terrain_shadow`] from eight origins (lanes outside `active` give
    /// `(1, 0)`): in packet lanes over an fbm with the fast paths on, else ray by ray. Equal
    /// lane by lane, bit for bit.
    fn shadows_x8(
        &self,
        origins: &[Vec3; TERRAIN_LANES],
        active: u8,
    ) -> [(f32, u32); TERRAIN_LANES] {
        let (sun, _, mode) = self.sun();
        let k = Self::shadow_k(mode);
        let steps = self.scene.effects.shadow_steps;
        let terrain = &self.scene.sdf.terrain;
        match terrain {
            Terrain::Fbm(fbm) if !crate::accel::textbook() => {
                terrain_shadow_x8(fbm, origins, sun, k, steps, active)
            }
            _ => {
                let mut out = [(1.0, 0); TERRAIN_LANES];
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] = terrain_shadow(terrain, origins[i], sun, k, steps);
                    }
                }
                out
            }
        }
    }

    /// The terrain's shading gradients at eight points (lanes outside `active` give zero): in
    /// packet lanes over an fbm with the fast paths on, else point by point. Equal lane by
    /// lane, bit for bit.
    fn gradients_x8(&self, points: &[Vec3; TERRAIN_LANES], active: u8) -> [Vec2; TERRAIN_LANES] {
        let terrain = &self.scene.sdf.terrain;
        let mut out = [Vec2::ZERO; TERRAIN_LANES];
        match terrain {
            Terrain::Fbm(fbm) if !crate::accel::textbook() && active != 0 => {
                let lanes = |f: fn(&Vec3) -> f32| wide::f32x8::from(points.each_ref().map(f));
                let (gx, gz) = fbm.gradient_lanes(lanes(|p| p.x), lanes(|p| p.z), active);
                let (gx, gz) = (gx.to_array(), gz.to_array());
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] = Vec2::new(gx[i], gz[i]);
                    }
                }
            }
            _ => {
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] = terrain.shading_gradient(points[i].x, points[i].z);
                    }
                }
            }
        }
        out
    }

    /// The lake's reflection marches of eight rays (lanes outside `active` give a zero-step
    /// miss): [`march_bisection_x8`] over an fbm with the fast paths on, else ray by ray.
    /// Equal to [`TerrainShader::water`]'s march lane by lane, bit for bit.
    fn reflections_x8(
        &self,
        rays: &[Ray; TERRAIN_LANES],
        active: u8,
    ) -> [MarchResult; TERRAIN_LANES] {
        let settings = self.reflection_settings();
        let terrain = &self.scene.sdf.terrain;
        match (terrain, TerrainMarch::BISECTION) {
            (Terrain::Fbm(fbm), TerrainMarch::Bisection { factor, min_step })
                if !crate::accel::textbook() =>
            {
                let max_distance = [settings.max_distance; TERRAIN_LANES];
                march_bisection_x8(
                    fbm,
                    rays,
                    &max_distance,
                    &settings,
                    factor,
                    min_step,
                    active,
                )
            }
            _ => {
                let mut out = [MarchResult {
                    outcome: Outcome::Miss,
                    t: 0.0,
                    steps: 0,
                    evals: 0,
                    distance: f32::MAX,
                }; TERRAIN_LANES];
                for i in 0..TERRAIN_LANES {
                    if active & (1 << i) != 0 {
                        out[i] =
                            march_terrain(terrain, &rays[i], &settings, TerrainMarch::BISECTION);
                    }
                }
                out
            }
        }
    }

    /// Linear colour of the ground at `p` seen from direction `v` (toward the eye).
    fn ground(&self, p: Vec3, v: Vec3, shadows: bool, c: &mut Counters) -> Vec3 {
        let g = self.ground_point(p, shadows);
        let mut vis = 1.0;
        if let Some(origin) = g.shadow_origin {
            let (sun, _, mode) = self.sun();
            let (s, evals) = terrain_shadow(
                &self.scene.sdf.terrain,
                origin,
                sun,
                Self::shadow_k(mode),
                self.scene.effects.shadow_steps,
            );
            Self::count_shadow(evals, c);
            vis = s;
        }
        self.ground_lit(p, v, &g, vis)
    }

    /// The penumbra factor of the sun's shadow mode.
    fn shadow_k(mode: Shadows) -> f32 {
        match mode {
            Shadows::Soft { k } | Shadows::Improved { k } => k,
            _ => 1e4,
        }
    }

    fn count_shadow(evals: u32, c: &mut Counters) {
        c.shadow_rays += 1;
        c.sdf_evals += u64::from(evals);
        c.shadow_evals += u64::from(evals);
    }

    /// The ground's normal at `p`, and where its shadow ray starts if it needs one.
    fn ground_point(&self, p: Vec3, shadows: bool) -> GroundPoint {
        self.ground_point_from(
            p,
            self.scene.sdf.terrain.shading_gradient(p.x, p.z),
            shadows,
        )
    }

    /// [`TerrainShader::ground_point`] with the terrain's shading gradient `g` at `p` known.
    fn ground_point_from(&self, p: Vec3, g: Vec2, shadows: bool) -> GroundPoint {
        let n = height_normal(g);
        let (sun, _, mode) = self.sun();
        let ndl = n.dot(sun).max(0.0);
        let shadow_origin = (ndl > 0.0 && shadows && mode.casts())
            .then(|| p + n * (2.0 * self.scene.march.threshold(0.0)));
        GroundPoint {
            n,
            ndl,
            shadow_origin,
        }
    }

    /// The ground's colour at `p` (normal and sun term in `g`) with the sun's visibility `vis`.
    fn ground_lit(&self, p: Vec3, v: Vec3, g: &GroundPoint, vis: f32) -> Vec3 {
        let land = &self.scene.sdf;
        let (n, ndl) = (g.n, g.ndl);
        let w = land.ground_weights(Vec2::new(p.x, p.z), p.y, n);
        let albedo_of = |id: MaterialId| self.scene.material(id).albedo;
        let albedo = albedo_of(TerrainScene::ROCK) * w[0]
            + albedo_of(TerrainScene::GRASS) * w[1]
            + albedo_of(TerrainScene::SNOW) * w[2]
            + albedo_of(TerrainScene::SAND) * w[3];
        let (sun, sun_colour, _) = self.sun();
        let e = &self.scene.effects;
        let sky_light = e.ambient * (0.6 + 0.4 * n.y);
        let bounce = Vec3::new(0.05, 0.04, 0.03) * (1.0 - n.y).max(0.0);
        let mut light = sun_colour * ndl * vis + sky_light + bounce;
        // A little sheen on snow toward the sun.
        let h = (sun + v).normalize_or(n);
        light += sun_colour * w[2] * 0.15 * n.dot(h).max(0.0).powi(24) * vis;
        albedo * light
    }

    /// Fog over `0..t` of `ray`: `(transmittance, fog colour with sun glare)`.
    fn fog(&self, ray: &Ray, t: f32) -> (f32, Vec3) {
        match self.scene.effects.fog {
            Some(Fog::Height {
                density,
                falloff,
                colour,
            }) => {
                let (sun, sun_colour, _) = self.sun();
                let glare = ray.dir.dot(sun).max(0.0).powi(8);
                let tint = colour + sun_colour * 0.08 * glare;
                let depth = height_fog_depth(ray.origin, ray.dir, t, density, falloff);
                ((-depth).exp(), tint)
            }
            Some(Fog::Exponential { density, colour }) => ((-density * t).exp(), colour),
            None => (1.0, Vec3::ZERO),
        }
    }

    /// Linear radiance along a primary `ray`.
    pub fn radiance(&self, ray: &Ray, c: &mut Counters) -> Vec3 {
        let settings = self.scene.march;
        let (r, water) = self.trace(ray, &settings);
        self.radiance_traced(ray, r, water, c)
    }

    /// [`TerrainShader::radiance`] after the primary march: `r` and `water` are
    /// [`TerrainShader::trace`]'s answer for `ray`.
    fn radiance_traced(&self, ray: &Ray, r: MarchResult, water: bool, c: &mut Counters) -> Vec3 {
        c.primary(&r);
        let hit = r.outcome == Outcome::Hit
            || (r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0));
        if !hit {
            // The sky's horizon colour is the fog's: no fog over the sky itself.
            return self.sky(ray.dir);
        }
        if r.outcome == Outcome::StepLimit {
            c.near_hits += 1;
        }
        let p = ray.at(r.t);
        let v = -ray.dir;
        let local = if water {
            self.water(p, ray, c)
        } else {
            c.sdf_evals += 1;
            self.ground(p, v, true, c)
        };
        let (through, fog) = self.fog(ray, r.t);
        local * through + fog * (1.0 - through)
    }

    /// The lake at `p`: deep colour, Fresnel-weighted reflection of the terrain and sky, a
    /// sun glint.
    fn water(&self, p: Vec3, ray: &Ray, c: &mut Counters) -> Vec3 {
        let (rray, n) = self.water_ray(p, ray);
        let r = march_terrain(
            &self.scene.sdf.terrain,
            &rray,
            &self.reflection_settings(),
            TerrainMarch::BISECTION,
        );
        self.water_lit(ray, &rray, n, r, c)
    }

    /// The lake's rippled normal at `p` and the reflection ray of `ray` there.
    fn water_ray(&self, p: Vec3, ray: &Ray) -> (Ray, Vec3) {
        let ripple = value_noise(Vec2::new(p.x, p.z) * 3.0).gradient * 0.015;
        let n = Vec3::new(-ripple.x, 1.0, -ripple.y).normalize();
        let refl_dir = (ray.dir - 2.0 * ray.dir.dot(n) * n).normalize_or(Vec3::Y);
        let refl_dir = Vec3::new(refl_dir.x, refl_dir.y.abs().max(1e-3), refl_dir.z);
        let origin = p + Vec3::Y * 1e-3;
        let rray = Ray {
            origin,
            dir: refl_dir,
        };
        (rray, n)
    }

    /// Reflections are rippled and dim: the faster bisection march, a coarser epsilon.
    fn reflection_settings(&self) -> MarchSettings {
        MarchSettings {
            max_steps: 96,
            relative_epsilon: 4.0 * self.scene.march.relative_epsilon,
            ..self.scene.march
        }
    }

    /// The lake's colour for `ray`, given its reflection ray `rray`, normal `n` and the
    /// reflection's march `r`.
    fn water_lit(&self, ray: &Ray, rray: &Ray, n: Vec3, r: MarchResult, c: &mut Counters) -> Vec3 {
        let v = -ray.dir;
        let refl_dir = rray.dir;
        let m = self.scene.material(TerrainScene::WATER);
        c.reflection_rays += 1;
        c.sdf_evals += u64::from(r.evals);
        c.reflection_evals += u64::from(r.evals);
        let reflected = if r.outcome == Outcome::Hit {
            let q = rray.at(r.t);
            c.sdf_evals += 1;
            c.reflection_evals += 1;
            let col = self.ground(q, -refl_dir, false, c);
            let (through, fog) = self.fog(rray, r.t);
            col * through + fog * (1.0 - through)
        } else {
            self.sky(refl_dir)
        };
        let fresnel = fresnel_schlick(n.dot(v).max(0.0), Vec3::splat(0.02));
        let weight = (fresnel + Vec3::splat(m.reflectivity)).min(Vec3::ONE);
        let (sun, sun_colour, _) = self.sun();
        let h = (sun + v).normalize_or(n);
        let glint = sun_colour * n.dot(h).max(0.0).powf(m.shininess.max(1.0)) * 0.6;
        let body = m.albedo * (self.scene.effects.ambient * 2.0 + sun_colour * 0.1 * sun.y);
        body * (Vec3::ONE - weight) + reflected * weight + glint
    }

    /// Tone map, gamma and vignette of a linear colour.
    #[must_use]
    pub fn display(&self, linear: Vec3, uv01: Vec2) -> Vec3 {
        self.scene.effects.display(linear, uv01)
    }
}

impl PixelShader for TerrainShader<'_> {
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

    /// The eight primary rays of a span march together ([`TerrainShader::trace_x8`]); the
    /// shading after it is [`TerrainShader::shade`]'s, pixel by pixel.
    fn shade_span(
        &self,
        x0: u32,
        y: u32,
        width: u32,
        height: u32,
        out: &mut [Vec3],
        steps: &mut [u32],
        counters: &mut Counters,
    ) {
        let n = out.len().min(TERRAIN_LANES);
        let mut rays = [Ray {
            origin: Vec3::ZERO,
            dir: Vec3::Y,
        }; TERRAIN_LANES];
        for (i, ray) in rays.iter_mut().enumerate().take(n) {
            *ray = self
                .scene
                .camera
                .ray_for_pixel(x0 + i as u32, y, width, height);
        }
        let active = ((1_u32 << n) - 1) as u8;
        let settings = self.scene.march;
        let traced = self.trace_x8(&rays, active, &settings);
        // radiance_traced in three passes, so the shadow rays of the span march together.
        let mut linear = [Vec3::ZERO; TERRAIN_LANES];
        let mut ground: [Option<(Vec3, GroundPoint)>; TERRAIN_LANES] = [None; TERRAIN_LANES];
        let mut fogged = [false; TERRAIN_LANES];
        let mut lake: [Option<Vec3>; TERRAIN_LANES] = [None; TERRAIN_LANES];
        let mut reflections = rays;
        let mut reflecting = 0_u8;
        // The ground's hit points, whose normals are found together.
        let (mut points, mut on_ground) = ([Vec3::ZERO; TERRAIN_LANES], 0_u8);
        for i in 0..n {
            let (r, water) = traced[i];
            counters.primary(&r);
            steps[i] = r.steps;
            let hit = r.outcome == Outcome::Hit
                || (r.outcome == Outcome::StepLimit && r.distance.abs() <= 0.01 * r.t.max(1.0));
            if !hit {
                linear[i] = self.sky(rays[i].dir);
                continue;
            }
            if r.outcome == Outcome::StepLimit {
                counters.near_hits += 1;
            }
            let p = rays[i].at(r.t);
            if water {
                let (rray, n) = self.water_ray(p, &rays[i]);
                lake[i] = Some(n);
                reflections[i] = rray;
                reflecting |= 1 << i;
            } else {
                counters.sdf_evals += 1;
                points[i] = p;
                on_ground |= 1 << i;
            }
            fogged[i] = true;
        }
        let gradients = self.gradients_x8(&points, on_ground);
        for i in 0..n {
            if on_ground & (1 << i) != 0 {
                ground[i] = Some((
                    points[i],
                    self.ground_point_from(points[i], gradients[i], true),
                ));
            }
        }
        let mut origins = [Vec3::ZERO; TERRAIN_LANES];
        let mut casting = 0_u8;
        for i in 0..n {
            if let Some((
                _,
                GroundPoint {
                    shadow_origin: Some(o),
                    ..
                },
            )) = ground[i]
            {
                origins[i] = o;
                casting |= 1 << i;
            }
        }
        let shadows = self.shadows_x8(&origins, casting);
        let reflected = self.reflections_x8(&reflections, reflecting);
        for i in 0..n {
            if let Some(normal) = lake[i] {
                linear[i] =
                    self.water_lit(&rays[i], &reflections[i], normal, reflected[i], counters);
            }
            if let Some((p, g)) = ground[i] {
                let mut vis = 1.0;
                if casting & (1 << i) != 0 {
                    let (s, evals) = shadows[i];
                    Self::count_shadow(evals, counters);
                    vis = s;
                }
                linear[i] = self.ground_lit(p, -rays[i].dir, &g, vis);
            }
            if fogged[i] {
                let (through, fog) = self.fog(&rays[i], traced[i].0.t);
                linear[i] = linear[i] * through + fog * (1.0 - through);
            }
            let uv01 = Vec2::new(
                ((x0 + i as u32) as f32 + 0.5) / width as f32,
                (y as f32 + 0.5) / height as f32,
            );
            out[i] = self.display(linear[i], uv01);
        }
    }
}
