//! Chapter 9's scene (part 2, "Kontaktschatten/Ambient Occlusion"): objects resting on a floor
//! in the corner of two walls, lit mostly by ambient light, so that what ambient occlusion
//! darkens (creases, contacts, the corner) is what the eye sees.

use glam::Vec3;

use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::occlusion::AmbientOcclusion;
use crate::packet::{
    sd_box_x8, sd_plane_x8, sd_round_box_x8, sd_sphere_x8, sd_torus_x8, SampleX8, Vec3x8, F8, LANES,
};
use crate::primitives::{sd_box, sd_plane, sd_round_box, sd_sphere, sd_torus};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};

/// The ambient-occlusion scene: floor, two walls meeting in a corner, a sphere, a torus
/// lying flat, a rounded box against the back wall and steps of three boxes.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct OcclusionScene;

impl OcclusionScene {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the walls.
    pub const WALL: MaterialId = 2;
    /// Material id of the sphere.
    pub const SPHERE: MaterialId = 3;
    /// Material id of the torus.
    pub const TORUS: MaterialId = 4;
    /// Material id of the boxes.
    pub const BOXES: MaterialId = 5;
    /// The back wall is the plane `z = BACK` (solid behind it).
    pub const BACK: f32 = 2.0;
    /// The left wall is the plane `x = LEFT` (solid left of it).
    pub const LEFT: f32 = -3.0;
    /// Centre of the sphere resting on the floor.
    pub const SPHERE_CENTRE: Vec3 = Vec3::new(0.2, 0.8, 0.0);
    /// Radius of that sphere.
    pub const SPHERE_RADIUS: f32 = 0.8;
    /// Centre of the torus lying on the floor (major radius 0.6, minor 0.2).
    pub const TORUS_CENTRE: Vec3 = Vec3::new(2.1, 0.2, -0.6);
    /// A point on the open floor, far from every object (the AO there is 1).
    pub const OPEN_FLOOR: Vec3 = Vec3::new(2.5, 0.0, -3.5);
    /// A point on the floor in the corner of the two walls.
    pub const CORNER: Vec3 = Vec3::new(-2.97, 0.0, 1.97);

    /// The ambient occlusion the chapter starts with: 5 samples 0.1 apart, strength 2.5.
    pub const AO: AmbientOcclusion = AmbientOcclusion {
        samples: 5,
        step: 0.1,
        strength: 2.5,
    };

    /// The default view: into the corner, from the front right and above.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(2.0, 2.4, -3.6), Vec3::new(-0.6, 0.6, 0.8), 1.4)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The materials by id (0 unused): light grey floor and walls, coloured objects; matte, so
    /// the ambient term shows.
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::new(1.0, 0.0, 1.0)),
            Material::matte(Vec3::new(0.70, 0.68, 0.64)),
            Material::matte(Vec3::new(0.62, 0.64, 0.70)),
            Material::matte(Vec3::new(0.80, 0.30, 0.20)),
            Material::matte(Vec3::new(0.85, 0.65, 0.20)),
            Material::matte(Vec3::new(0.25, 0.55, 0.75)),
        ]
    }

    /// The scene with ambient occlusion `ao` (`None`: the same scene without AO): a strong
    /// sky-coloured ambient term and one weak directional light without shadows, so every
    /// darkening in the picture is the occlusion's.
    #[must_use]
    pub fn scene(ao: Option<AmbientOcclusion>) -> Scene<OcclusionScene> {
        Scene {
            sdf: OcclusionScene,
            materials: Self::materials(),
            lights: vec![Light::directional(
                Vec3::new(-0.4, 0.9, -0.6),
                Vec3::ONE,
                0.6,
                Shadows::None,
            )],
            camera: Self::camera(),
            march: MarchSettings {
                max_distance: 40.0,
                max_steps: 128,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading: ShadingModel::Lambert,
                ambient: Vec3::new(0.55, 0.60, 0.70),
                ambient_occlusion: ao,
                ..Effects::default()
            },
        }
    }
}

impl Sdf for OcclusionScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let walls = (Self::BACK - p.z).min(p.x - Self::LEFT);
        let steps = sd_box(p - Vec3::new(-2.4, 0.25, 0.3), Vec3::new(0.6, 0.25, 0.9))
            .min(sd_box(
                p - Vec3::new(-2.55, 0.75, 0.6),
                Vec3::new(0.45, 0.25, 0.6),
            ))
            .min(sd_box(
                p - Vec3::new(-2.7, 1.25, 0.9),
                Vec3::new(0.3, 0.25, 0.3),
            ));
        let block = sd_round_box(
            p - Vec3::new(-0.4, 0.5, 1.5),
            Vec3::new(0.5, 0.5, 0.5),
            0.04,
        );
        Sample::new(sd_plane(p, 0.0), Self::FLOOR)
            .union(Sample::new(walls, Self::WALL))
            .union(Sample::new(
                sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
            ))
            .union(Sample::new(
                sd_torus(p - Self::TORUS_CENTRE, 0.6, 0.2),
                Self::TORUS,
            ))
            .union(Sample::new(steps.min(block), Self::BOXES))
    }

    const SIMD: bool = true;

    /// The whole field in SIMD lanes, bit-equal to `distance`.
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        self.sample_x8(p).distance
    }

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; LANES] {
        self.sample_x8(p).materials()
    }
}

impl OcclusionScene {
    /// `sample` in SIMD lanes, the same operations in the same order.
    #[inline(always)]
    fn sample_x8(&self, p: Vec3x8) -> SampleX8 {
        let walls = (F8::splat(Self::BACK) - p.z).min(p.x - F8::splat(Self::LEFT));
        let steps = sd_box_x8(p - Vec3::new(-2.4, 0.25, 0.3), Vec3::new(0.6, 0.25, 0.9))
            .min(sd_box_x8(
                p - Vec3::new(-2.55, 0.75, 0.6),
                Vec3::new(0.45, 0.25, 0.6),
            ))
            .min(sd_box_x8(
                p - Vec3::new(-2.7, 1.25, 0.9),
                Vec3::new(0.3, 0.25, 0.3),
            ));
        let block = sd_round_box_x8(
            p - Vec3::new(-0.4, 0.5, 1.5),
            Vec3::new(0.5, 0.5, 0.5),
            0.04,
        );
        SampleX8::new(sd_plane_x8(p, 0.0), Self::FLOOR)
            .union(SampleX8::new(walls, Self::WALL))
            .union(SampleX8::new(
                sd_sphere_x8(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
            ))
            .union(SampleX8::new(
                sd_torus_x8(p - Self::TORUS_CENTRE, 0.6, 0.2),
                Self::TORUS,
            ))
            .union(SampleX8::new(steps.min(block), Self::BOXES))
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;
    use crate::accel::Aabb;

    #[test]
    fn packet_form_equals_scalar() {
        let region = Aabb::new(Vec3::new(-3.5, -0.5, -4.0), Vec3::new(3.5, 3.0, 2.5));
        assert_eq!(
            crate::packet::lane_mismatch(&OcclusionScene, region, 5000),
            None
        );
    }
}
