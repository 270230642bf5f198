//! Chapter 12's scene (outlook "Teil 2": volumetric clouds): a layer of fbm clouds in a box
//! over a meadow, a tower and a ball that rise into it, under a low sun.

use glam::Vec3;

use crate::accel::{Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{sd_box_x8, sd_plane_x8, sd_sphere_x8, Vec3x8, F8};
use crate::primitives::{sd_box, sd_plane, sd_sphere};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows, Sky};
use crate::sdf::{MaterialId, Sample, Sdf};
use crate::volume::{DensityField, Volume};

/// Ground, a tower and a ball; the clouds are the scene's [`Volume`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CloudsScene;

impl CloudsScene {
    /// Material id of the ground.
    pub const GROUND: MaterialId = 1;
    /// Material id of the tower.
    pub const TOWER: MaterialId = 2;
    /// Material id of the ball.
    pub const BALL: MaterialId = 3;
    /// Centre of the tower (half extents [`Self::TOWER_HALF`]): it reaches into the clouds.
    pub const TOWER_CENTRE: Vec3 = Vec3::new(-2.2, 2.0, 2.0);
    /// Half extents of the tower.
    pub const TOWER_HALF: Vec3 = Vec3::new(0.5, 2.0, 0.5);
    /// Centre of the ball, inside the cloud layer.
    pub const BALL_CENTRE: Vec3 = Vec3::new(2.0, 3.1, 3.0);
    /// Radius of the ball.
    pub const BALL_RADIUS: f32 = 0.8;
    /// Wind: how the noise moves per second.
    pub const WIND: Vec3 = Vec3::new(0.12, 0.0, 0.05);

    /// The cloud layer: a 32 × 2 × 32 box from y = 2.4 to 4.4, fbm of 3 octaves, adaptive
    /// steps of 0.2 with a light march of 3 steps toward the sun.
    #[must_use]
    pub fn volume(time: f32) -> Volume {
        Volume {
            min: Vec3::new(-16.0, 2.4, -8.0),
            max: Vec3::new(16.0, 4.4, 24.0),
            field: DensityField::Clouds {
                frequency: 0.45,
                octaves: 3,
                coverage: 0.05,
                falloff: 1.3,
                offset: Self::WIND * time,
            },
            density: 2.0,
            sigma: 1.5,
            albedo: Vec3::splat(0.95),
            step: 0.2,
            adaptive: true,
            max_steps: 80,
            light_march: true,
            light_steps: 3,
            light_step: 0.4,
            phase_g: 0.3,
            ambient: Vec3::new(0.35, 0.42, 0.55),
            min_transmittance: 0.02,
        }
    }

    /// The default view: from the meadow, looking up into the layer.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.0, 1.4, -7.0), Vec3::new(0.0, 2.8, 2.0), 1.6)
    }

    /// The scene at `time` with the clouds `volume` (`None`: no clouds, no volume work).
    #[must_use]
    pub fn scene(volume: Option<Volume>) -> Scene<CloudsScene> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: CloudsScene,
            materials: vec![
                Material::matte(Vec3::ONE),
                Material::matte(Vec3::new(0.25, 0.40, 0.15)),
                Material::matte(Vec3::new(0.60, 0.55, 0.50)),
                Material::glossy(Vec3::new(0.80, 0.25, 0.15), 40.0),
            ],
            lights: vec![Light::directional(
                Vec3::new(0.45, 0.55, 0.7),
                Vec3::new(1.0, 0.92, 0.8),
                2.6,
                Shadows::Hard,
            )],
            camera,
            march: MarchSettings {
                max_distance: 60.0,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::new(0.06, 0.07, 0.09),
                sky: Sky {
                    horizon: Vec3::new(0.70, 0.78, 0.90),
                    zenith: Vec3::new(0.20, 0.38, 0.75),
                },
                volume,
                ..Effects::default()
            },
        }
    }
}

impl Sdf for CloudsScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        Sample::new(sd_plane(p, 0.0), Self::GROUND)
            .union(Sample::new(
                sd_box(p - Self::TOWER_CENTRE, Self::TOWER_HALF),
                Self::TOWER,
            ))
            .union(Sample::new(
                sd_sphere(p - Self::BALL_CENTRE, Self::BALL_RADIUS),
                Self::BALL,
            ))
    }

    const SIMD: bool = true;

    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        sd_plane_x8(p, 0.0)
            .fast_min(sd_box_x8(p - Self::TOWER_CENTRE, Self::TOWER_HALF))
            .fast_min(sd_sphere_x8(p - Self::BALL_CENTRE, Self::BALL_RADIUS))
    }

    /// The ground `y = 0` and the box around the tower and the ball.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let r = Vec3::splat(Self::BALL_RADIUS);
        let bounds = Aabb::new(
            Self::TOWER_CENTRE - Self::TOWER_HALF,
            Self::TOWER_CENTRE + Self::TOWER_HALF,
        )
        .union(Aabb::new(Self::BALL_CENTRE - r, Self::BALL_CENTRE + r));
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.01),
        })
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;
    use crate::accel::{layout_violation, Aabb};
    use crate::packet::lane_mismatch;

    #[test]
    fn layout_bounds_and_packet_distance_equals_scalar() {
        let scene = CloudsScene;
        let layout = scene.layout().unwrap();
        let region = Aabb::new(Vec3::new(-8.0, -1.0, -6.0), Vec3::new(8.0, 8.0, 12.0));
        assert_eq!(
            layout_violation(&scene, &layout, region, 200_000, 1.0),
            None
        );
        assert_eq!(lane_mismatch(&scene, region, 3000), None);
    }
}
