//! Chapter 7's landscape (slide ⑨ "Von der Ebene zur Landschaft", "How to raise mountains"):
//! an fbm or height-map terrain, a lake at a fixed level, a sun, a sky and fog.
//!
//! [`TerrainScene`] implements [`Sdf`] with the Lipschitz bound
//! `max((y − h)/sqrt(1 + L²), y − max h)` united with the water plane, so the generic
//! pipeline ([`crate::render::SceneShader`], `sdf trace`) renders it correctly (with
//! finite-difference normals of the bound). The chapter draws it with
//! [`crate::terrain::TerrainShader`] instead: the height-field march of
//! [`crate::terrain::march_terrain`] (bounded or bisection), analytic normals
//! `normalize(−∂h/∂x, 1, −∂h/∂z)` from the fbm gradient, albedo blended by height and slope, a
//! soft terrain shadow, a reflecting lake, sky and height fog.

use std::sync::Arc;

use glam::{Vec2, Vec3};

use crate::camera::Camera;
use crate::march::MarchSettings;
use crate::noise::{value_noise, Fbm};
use crate::normals::NormalMethod;
use crate::scene::{Effects, Fog, Light, Material, Scene, ShadingModel, Shadows, Sky};
use crate::sdf::{MaterialId, Sample, Sdf};
use crate::terrain::{
    bound_distance, height_normal, smoothstep, FbmTerrain, HeightField, LocalBounds, Terrain,
};

/// The landscape: a height field and a lake.
#[derive(Clone, Debug)]
pub struct TerrainScene {
    /// The height field.
    pub terrain: Terrain,
    /// Height of the water plane.
    pub water_level: f32,
    /// Height above which flat enough ground is snow.
    pub snow_line: f32,
    /// Local height and slope bounds of an fbm terrain over the flight's region
    /// ([`TerrainScene::LOCAL_REGION`]), built once with the terrain; the packet march uses
    /// them when they belong to `terrain` ([`TerrainScene::set_terrain`] keeps them so).
    pub local_bounds: Option<Arc<LocalBounds>>,
}

impl TerrainScene {
    /// Default number of fbm octaves.
    pub const DEFAULT_OCTAVES: u32 = 7;
    /// Material id of the water.
    pub const WATER: MaterialId = 1;
    /// Material id of bare rock (steep slopes).
    pub const ROCK: MaterialId = 2;
    /// Material id of grass (gentle slopes, low).
    pub const GRASS: MaterialId = 3;
    /// Material id of snow (high and not too steep).
    pub const SNOW: MaterialId = 4;
    /// Material id of the sandy shore.
    pub const SAND: MaterialId = 5;

    /// The chapter's fbm: first octave 12.5 units wide and 3.2 high, gain 0.47, lacunarity
    /// 1.97, iq's rotation.
    #[must_use]
    pub fn fbm(octaves: u32) -> FbmTerrain {
        FbmTerrain::new(
            Fbm {
                octaves,
                lacunarity: 1.97,
                gain: 0.47,
                frequency: 0.08,
                amplitude: 3.2,
                ..Fbm::default()
            },
            0.9,
        )
    }

    /// Where [`TerrainScene::local_bounds`] are kept: `(x0, z0, tile, nx, nz)`, tiles of one
    /// unit from `x = −96` to `96` and `z = −64` to `224`, the flight's first two minutes and
    /// 90 units (the march's far limit) around them. Outside, the global bound alone.
    pub const LOCAL_REGION: (f32, f32, f32, usize, usize) = (-96.0, -64.0, 1.0, 192, 288);

    /// The landscape over `terrain` with the lake at 0 and snow above 2.2 (and the local bounds
    /// of an fbm terrain).
    #[must_use]
    pub fn new(terrain: Terrain) -> TerrainScene {
        let mut scene = TerrainScene {
            terrain: Terrain::Fbm(Self::fbm(1)),
            water_level: 0.0,
            snow_line: 2.2,
            local_bounds: None,
        };
        scene.set_terrain(terrain);
        scene
    }

    /// Replace the height field, and build the local bounds for it (an fbm's, over
    /// [`TerrainScene::LOCAL_REGION`]; none for a height map).
    pub fn set_terrain(&mut self, terrain: Terrain) {
        self.local_bounds = match &terrain {
            Terrain::Fbm(f) => {
                let (x0, z0, tile, nx, nz) = Self::LOCAL_REGION;
                LocalBounds::new(f, x0, z0, tile, nx, nz).map(Arc::new)
            }
            Terrain::Texture(_) => None,
        };
        self.terrain = terrain;
    }

    /// The fbm landscape with `octaves` octaves.
    #[must_use]
    pub fn with_octaves(octaves: u32) -> TerrainScene {
        Self::new(Terrain::Fbm(Self::fbm(octaves)))
    }

    /// Weights `(rock, grass, snow, sand)` (summing to 1) of the ground at height `y`, with
    /// unit normal `n`, at horizontal position `xz` (a little noise breaks the lines).
    #[inline]
    #[must_use]
    pub fn ground_weights(&self, xz: Vec2, y: f32, n: Vec3) -> [f32; 4] {
        let wobble = 0.35 * value_noise(xz * 0.7).value;
        let snow = smoothstep(self.snow_line - 0.25, self.snow_line + 0.25, y + wobble)
            * smoothstep(0.55, 0.75, n.y);
        let sand = 1.0 - smoothstep(0.08, 0.22, y - self.water_level + 0.1 * wobble);
        let grass =
            smoothstep(0.80, 0.90, n.y) * (1.0 - smoothstep(1.2, 1.8, y + wobble)) * (1.0 - sand);
        let rest = (1.0 - snow).max(0.0);
        let (grass, sand) = (grass * rest, sand * rest * (1.0 - grass));
        let rock = (1.0 - snow - grass - sand).max(0.0);
        [rock, grass, snow, sand]
    }

    /// The material of the ground at `p` with unit normal `n`: the largest weight.
    #[must_use]
    pub fn ground_material(&self, p: Vec3, n: Vec3) -> MaterialId {
        let w = self.ground_weights(Vec2::new(p.x, p.z), p.y, n);
        let ids = [Self::ROCK, Self::GRASS, Self::SNOW, Self::SAND];
        let mut best = 0;
        for i in 1..4 {
            if w[i] > w[best] {
                best = i;
            }
        }
        ids[best]
    }

    /// The materials by id (0 unused, then water, rock, grass, snow, sand).
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::new(1.0, 0.0, 1.0)),
            Material::glossy(Vec3::new(0.02, 0.07, 0.10), 80.0).with_reflectivity(0.3),
            Material::matte(Vec3::new(0.24, 0.20, 0.17)),
            Material::matte(Vec3::new(0.12, 0.22, 0.05)),
            Material::matte(Vec3::new(0.85, 0.88, 0.92)),
            Material::matte(Vec3::new(0.50, 0.43, 0.30)),
        ]
    }

    /// Direction toward the sun (normalised by [`Light::directional`]): low, about 24° up,
    /// to the right of the default view, so the slopes show their relief.
    pub const SUN: Vec3 = Vec3::new(0.75, 0.40, 0.52);

    /// Where the camera flies at `time`: `(position on the ground, unit heading)` in xz.
    #[must_use]
    pub fn flight_path(time: f32) -> (Vec2, Vec2) {
        let pos = |t: f32| {
            let t = t + 28.0;
            Vec2::new(9.0 * (0.11 * t).sin(), 1.4 * t - 6.0)
        };
        let here = pos(time);
        let heading = (pos(time + 0.5) - here).normalize_or(Vec2::Y);
        (here, heading)
    }

    /// The camera at `time`, looking `yaw` radians right of the flight direction and `pitch`
    /// radians up (negative: down). It flies 2.4 above the highest ground near it.
    #[must_use]
    pub fn flight_camera(&self, time: f32, yaw: f32, pitch: f32) -> Camera {
        let (xz, heading) = Self::flight_path(time);
        let mut ground = self.water_level;
        for k in 0..4 {
            let q = xz + heading * (k as f32 * 2.0);
            ground = ground.max(self.terrain.height(q.x, q.y));
        }
        let eye = Vec3::new(xz.x, ground + 2.4, xz.y);
        let base_yaw = heading.x.atan2(heading.y);
        let (sy, cy) = (base_yaw + yaw).sin_cos();
        let p = (-0.16 + pitch).clamp(-1.4, 1.4);
        let (sp, cp) = p.sin_cos();
        let dir = Vec3::new(sy * cp, sp, cy * cp);
        Camera::look_at(eye, eye + dir, Vec3::Y, 1.3).expect("finite flight camera")
    }

    /// The scene at `time` (camera on the flight path, looking ahead): the sun with improved
    /// soft shadows, height fog, a sky gradient, and a march with a relative epsilon.
    #[must_use]
    pub fn scene(time: f32, landscape: TerrainScene) -> Scene<TerrainScene> {
        let camera = landscape.flight_camera(time, 0.0, 0.0);
        Scene {
            sdf: landscape,
            materials: Self::materials(),
            lights: vec![Light::directional(
                Self::SUN,
                Vec3::new(1.0, 0.93, 0.80),
                1.5,
                Shadows::Improved { k: 24.0 },
            )],
            camera,
            march: MarchSettings {
                epsilon: 1e-3,
                relative_epsilon: 1e-3,
                max_steps: 400,
                max_distance: 90.0,
                step_factor: 1.0,
                relaxation: 1.0,
            },
            normals: NormalMethod::Central,
            effects: Effects {
                shading: ShadingModel::Lambert,
                ambient: Vec3::new(0.13, 0.16, 0.22),
                fog: Some(Fog::Height {
                    density: 0.014,
                    falloff: 0.3,
                    colour: Vec3::new(0.70, 0.77, 0.86),
                }),
                sky: Sky {
                    horizon: Vec3::new(0.74, 0.80, 0.88),
                    zenith: Vec3::new(0.16, 0.34, 0.72),
                },
                tone_map: false,
                vignette: Some(0.12),
                shadow_steps: 32,
                ..Effects::default()
            },
        }
    }
}

impl Sdf for TerrainScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        bound_distance(&self.terrain, p).min(p.y - self.water_level)
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let water = p.y - self.water_level;
        let ground = bound_distance(&self.terrain, p);
        if water < ground {
            return Sample::new(water, Self::WATER);
        }
        let n = height_normal(self.terrain.shading_gradient(p.x, p.z));
        Sample::new(ground, self.ground_material(p, n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::march::march;
    use crate::terrain::{TerrainMarch, TerrainShader};

    #[test]
    fn the_generic_march_and_the_terrain_march_agree() {
        // The generic march stops on the *bound* below epsilon, the terrain march on the
        // height difference: with a tight epsilon both find the same surface.
        let mut s = TerrainScene::scene(2.0, TerrainScene::with_octaves(6));
        s.march.epsilon = 1e-5;
        s.march.relative_epsilon = 1e-5;
        s.march.max_steps = 5000;
        let shader = TerrainShader::new(&s, TerrainMarch::Bounded);
        let mut hits = 0;
        for i in 0..20 {
            let ray = s.camera.ray(Vec2::new(-1.5 + i as f32 * 0.15, -0.3));
            let generic = march(&s.sdf, &ray, &s.march);
            let (own, _) = shader.trace(&ray, &s.march);
            assert_eq!(generic.outcome, own.outcome, "ray {i}");
            if own.is_hit() {
                hits += 1;
                assert!(
                    (generic.t - own.t).abs() < 1e-2 * own.t,
                    "{} vs {}",
                    generic.t,
                    own.t
                );
            }
        }
        assert!(hits > 10);
    }

    #[test]
    fn scene_is_valid_and_camera_is_above_ground() {
        for t in [0.0, 2.0, 10.0, 60.0] {
            let s = TerrainScene::scene(t, TerrainScene::with_octaves(7));
            s.validate().unwrap();
            let e = s.camera.eye;
            assert!(e.y > s.sdf.terrain.height(e.x, e.z) + 1.0, "t {t}: {e}");
            assert!(s.sdf.distance(e) > 0.0);
        }
    }

    #[test]
    fn ground_weights_sum_to_one_and_snow_is_high() {
        let s = TerrainScene::with_octaves(4);
        for y in [-0.5, 0.05, 0.5, 1.5, 2.5, 4.0] {
            for ny in [0.5, 0.8, 0.95, 1.0] {
                let n = Vec3::new((1.0f32 - ny * ny).sqrt(), ny, 0.0);
                let w = s.ground_weights(Vec2::new(1.0, 2.0), y, n);
                let sum: f32 = w.iter().sum();
                assert!(
                    (sum - 1.0).abs() < 1e-4 && w.iter().all(|&x| x >= 0.0),
                    "{w:?}"
                );
            }
        }
        let top = Vec3::new(0.0, 5.0, 0.0);
        assert_eq!(s.ground_material(top, Vec3::Y), TerrainScene::SNOW);
        assert_eq!(
            s.ground_material(Vec3::new(0.0, 0.02, 0.0), Vec3::Y),
            TerrainScene::SAND
        );
        assert_eq!(
            s.ground_material(Vec3::new(0.0, 1.0, 0.0), Vec3::new(0.8, 0.6, 0.0)),
            TerrainScene::ROCK
        );
    }
}
