//! The talk's mirror room (slide ⑧ "Spieglein, Spieglein an der Wand"): an inside-out box whose
//! walls are covered with repeated rounded cubes, a wobbling sphere, three lights.

use glam::Vec3;

use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::operators::{op_intersect, op_repeat};
use crate::primitives::{sd_box, sd_round_box, sd_sphere};
use crate::scene::{Effects, Light, Material, Reflections, Scene, ShadingModel, Shadows};
use crate::sdf::{Sample, Sdf};

/// The mirror room at animation time `time` (the sphere wobbles).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MirrorRoom {
    /// Animation time in seconds.
    pub time: f32,
}

impl MirrorRoom {
    /// Half extents of the room (walls at ±x, ±y, ±z).
    pub const HALF: Vec3 = Vec3::new(6.0, 4.0, 6.0);
    /// Material id of the walls.
    pub const WALL: u16 = 1;
    /// Material id of the cubes.
    pub const CUBE: u16 = 2;
    /// Material id of the sphere.
    pub const SPHERE: u16 = 3;
    /// Sphere radius before wobbling.
    pub const RADIUS: f32 = 1.7;
    /// Wobble amplitude and spatial frequency; the displacement's gradient is at most
    /// `AMP · FREQ · √3`, so the distance is divided by `1 + AMP · FREQ · √3` to stay a bound.
    pub const AMP: f32 = 0.14;
    /// Spatial frequency of the wobble.
    pub const FREQ: f32 = 3.0;

    /// Materials: walls, cubes, sphere (all reflect a little, the sphere most).
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::ONE),
            Material::glossy(Vec3::splat(0.12), 30.0)
                .with_pbr(0.6, 0.0)
                .with_reflectivity(0.15),
            Material::glossy(Vec3::new(0.22, 0.25, 0.28), 60.0)
                .with_pbr(0.35, 0.0)
                .with_reflectivity(0.35),
            Material::glossy(Vec3::new(0.85, 0.86, 0.9), 120.0)
                .with_pbr(0.1, 1.0)
                .with_reflectivity(0.8),
        ]
    }

    /// The default view from the front of the room.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.0, 0.6, -4.6), Vec3::ZERO, 1.2)
    }

    /// The scene at `time` with `bounces` reflection bounces.
    #[must_use]
    pub fn scene(time: f32, bounces: u32) -> Scene<MirrorRoom> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: MirrorRoom { time },
            materials: Self::materials(),
            lights: vec![
                Light::point(
                    Vec3::new(-3.5, 3.0, -3.5),
                    Vec3::new(1.0, 0.9, 0.8),
                    1.1,
                    5.0,
                    Shadows::Hard,
                ),
                Light::point(
                    Vec3::new(3.5, 2.5, -2.0),
                    Vec3::new(0.7, 0.8, 1.0),
                    0.6,
                    5.0,
                    Shadows::None,
                ),
                Light::point(
                    Vec3::new(0.0, -3.0, 3.5),
                    Vec3::new(0.9, 0.7, 0.9),
                    0.5,
                    5.0,
                    Shadows::None,
                ),
            ],
            camera,
            march: MarchSettings {
                max_distance: 40.0,
                step_factor: 0.9,
                max_steps: 160,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::splat(0.02),
                reflections: Reflections {
                    bounces,
                    fresnel: false,
                    min_weight: 0.02,
                },
                vignette: Some(0.25),
                ..Effects::default()
            },
        }
    }

    /// Centre of the sphere at this time: it bobs gently.
    #[must_use]
    pub fn sphere_centre(&self) -> Vec3 {
        Vec3::new(0.0, 0.3 * (0.7 * self.time).sin(), 0.0)
    }
}

impl Sdf for MirrorRoom {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        // Inside-out box: positive inside the room, the walls are its boundary.
        let walls = -sd_box(p, Self::HALF);
        // Rounded cubes on a unit grid, kept only in the layer next to the walls; their
        // centres lie on the wall planes, so half of each cube sticks out into the room.
        let cubes = sd_round_box(op_repeat(p, Vec3::ONE), Vec3::splat(0.36), 0.08);
        let near_walls = -sd_box(p, Self::HALF - Vec3::splat(0.5));
        let cubes = op_intersect(cubes, near_walls);
        // The wobbling sphere: displaced, then scaled by its Lipschitz bound.
        let q = p - self.sphere_centre();
        let t = self.time;
        let wobble = Self::AMP
            * (Self::FREQ * q.x + 1.1 * t).sin()
            * (Self::FREQ * q.y + 0.7 * t).sin()
            * (Self::FREQ * q.z + 1.3 * t).sin();
        let lipschitz = 1.0 + Self::AMP * Self::FREQ * 3f32.sqrt();
        let sphere = (sd_sphere(q, Self::RADIUS) + wobble) / lipschitz;
        Sample::new(walls, Self::WALL)
            .union(Sample::new(cubes, Self::CUBE))
            .union(Sample::new(sphere, Self::SPHERE))
    }
}
