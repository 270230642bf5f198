//! Chapter 13's scene (outlook "Teil 2": better materials): five objects on a floor, each
//! with a procedural material (wood, marble, brushed metal, plastic, leather), lit with
//! Cook-Torrance by a key light that circles the scene.

use glam::Vec3;

use crate::accel::{floor_alone_in_layout_x8, Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{
    sd_capped_cylinder_x8, sd_plane_x8, sd_round_box_x8, sd_sphere_x8, sd_torus_x8, Vec3x8, F8,
};
use crate::primitives::{sd_capped_cylinder, sd_plane, sd_round_box, sd_sphere, sd_torus};
use crate::procedural::{Procedural, ProceduralKind};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};

/// Five objects (ids 2..=6) on a floor (id 1).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaterialsScene;

impl MaterialsScene {
    /// Material id of the floor (a plain material).
    pub const FLOOR: MaterialId = 1;
    /// Centres of the objects: sphere, rounded box, cylinder, torus, sphere.
    pub const CENTRES: [Vec3; 5] = [
        Vec3::new(-2.6, 0.7, 0.6),
        Vec3::new(-1.1, 0.5, -0.3),
        Vec3::new(0.4, 0.75, 0.7),
        Vec3::new(1.8, 0.25, -0.4),
        Vec3::new(3.0, 0.7, 0.8),
    ];
    /// Pattern scale per object.
    const SCALES: [f32; 5] = [1.6, 1.8, 1.6, 2.0, 1.6];
    /// Tint per object (plastic's colour).
    const TINTS: [Vec3; 5] = [
        Vec3::new(0.8, 0.2, 0.15),
        Vec3::new(0.15, 0.5, 0.8),
        Vec3::new(0.9, 0.75, 0.2),
        Vec3::new(0.2, 0.7, 0.3),
        Vec3::new(0.85, 0.85, 0.85),
    ];

    /// A box around each object (its extent plus 0.01): the layout's parts.
    pub const PARTS: [Aabb; 5] = {
        let (c, m) = (Self::CENTRES, 0.01);
        [
            Aabb::around(c[0], Vec3::splat(0.7), m),
            Aabb::around(c[1], Vec3::splat(0.5), m),
            Aabb::around(c[2], Vec3::new(0.5, 0.75, 0.5), m),
            Aabb::around(c[3], Vec3::new(0.8, 0.25, 0.8), m),
            Aabb::around(c[4], Vec3::splat(0.7), m),
        ]
    };

    /// The default assignment of kinds to the five objects.
    pub const KINDS: [ProceduralKind; 5] = ProceduralKind::ALL;

    /// The default view.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.2, 2.1, -4.4), Vec3::new(0.2, 0.45, 0.2), 1.6)
    }

    /// Materials for `kinds` on the five objects, bump on or off.
    #[must_use]
    pub fn materials(kinds: [ProceduralKind; 5], bump: bool) -> Vec<Material> {
        let mut m = vec![
            Material::matte(Vec3::ONE),
            Material::matte(Vec3::new(0.45, 0.45, 0.47)).with_pbr(0.8, 0.0),
        ];
        for (i, kind) in kinds.into_iter().enumerate() {
            let mut p = Procedural::new(kind, Self::CENTRES[i], Self::SCALES[i], Self::TINTS[i]);
            if !bump {
                p.bump = 0.0;
            }
            m.push(Material::matte(Self::TINTS[i]).with_procedural(p));
        }
        m
    }

    /// The key light at angle `light_angle` (radians) around the scene.
    #[must_use]
    pub fn key_light(light_angle: f32) -> Light {
        let (s, c) = light_angle.sin_cos();
        Light::point(
            Vec3::new(-5.0 * c, 5.5, -5.0 * s),
            Vec3::new(1.0, 0.96, 0.9),
            4.0,
            8.0,
            Shadows::Improved { k: 10.0 },
        )
    }

    /// The scene with `kinds` on the objects, bump mapping on or off, the key light at
    /// `light_angle`.
    #[must_use]
    pub fn scene(
        kinds: [ProceduralKind; 5],
        bump: bool,
        light_angle: f32,
    ) -> Scene<MaterialsScene> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: MaterialsScene,
            materials: Self::materials(kinds, bump),
            lights: vec![
                Self::key_light(light_angle),
                Light::directional(
                    Vec3::new(0.8, 0.5, -0.3),
                    Vec3::new(0.6, 0.7, 1.0),
                    0.6,
                    Shadows::None,
                ),
            ],
            camera,
            march: MarchSettings {
                max_distance: 40.0,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading: ShadingModel::Pbr,
                ambient: Vec3::splat(0.04),
                vignette: Some(0.2),
                ..Effects::default()
            },
        }
    }
}

impl Sdf for MaterialsScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let c = Self::CENTRES;
        Sample::new(sd_plane(p, 0.0), Self::FLOOR)
            .union(Sample::new(sd_sphere(p - c[0], 0.7), 2))
            .union(Sample::new(
                sd_round_box(p - c[1], Vec3::splat(0.5), 0.1),
                3,
            ))
            .union(Sample::new(sd_capped_cylinder(p - c[2], 0.5, 0.75), 4))
            .union(Sample::new(sd_torus(p - c[3], 0.55, 0.25), 5))
            .union(Sample::new(sd_sphere(p - c[4], 0.7), 6))
    }

    const SIMD: bool = true;

    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let c = Self::CENTRES;
        sd_plane_x8(p, 0.0)
            .fast_min(sd_sphere_x8(p - c[0], 0.7))
            .fast_min(sd_round_box_x8(p - c[1], Vec3::splat(0.5), 0.1))
            .fast_min(sd_capped_cylinder_x8(p - c[2], 0.5, 0.75))
            .fast_min(sd_torus_x8(p - c[3], 0.55, 0.25))
            .fast_min(sd_sphere_x8(p - c[4], 0.7))
    }

    /// Every object is exact and inside the layout's box: where the floor is nearer than
    /// the box, the field is the floor's bit for bit.
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        (
            floor_alone_in_layout_x8(self.layout(), p, radius),
            Self::FLOOR,
        )
    }

    /// Each object in its own box ([`MaterialsScene::PARTS`]).
    #[inline]
    fn layout_parts(&self) -> &[Aabb] {
        &Self::PARTS
    }

    /// The floor `y = 0` and the box around the five objects.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let c = Self::CENTRES;
        let around = |c: Vec3, h: Vec3| Aabb::new(c - h, c + h);
        let bounds = around(c[0], Vec3::splat(0.7))
            .union(around(c[1], Vec3::splat(0.5)))
            .union(around(c[2], Vec3::new(0.5, 0.75, 0.5)))
            .union(around(c[3], Vec3::new(0.8, 0.25, 0.8)))
            .union(around(c[4], Vec3::splat(0.7)));
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.01),
        })
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;
    use crate::accel::{floor_alone_violation, layout_violation, Aabb};
    use crate::packet::lane_mismatch;

    #[test]
    fn layout_bounds_and_packet_distance_equals_scalar() {
        let scene = MaterialsScene;
        let layout = scene.layout().unwrap();
        let region = Aabb::new(Vec3::new(-8.0, -1.0, -6.0), Vec3::new(8.0, 8.0, 12.0));
        assert_eq!(
            layout_violation(&scene, &layout, region, 200_000, 1.0),
            None
        );
        assert_eq!(lane_mismatch(&scene, region, 3000), None);
        // Each object in its own box, inside the layout's; without the torus's it is caught.
        let parts = scene.layout_parts();
        assert!(parts
            .iter()
            .all(|p| layout.bounds.contains(p.min) && layout.bounds.contains(p.max)));
        let check = |parts: &[Aabb]| {
            crate::accel::parts_violation(&scene, layout.floor, parts, region, 200_000, 1.0)
        };
        assert_eq!(check(parts), None);
        assert!(check(&[parts[0], parts[1], parts[2], parts[4]]).is_some());
    }

    #[test]
    fn floor_alone_is_the_floor_bit_for_bit() {
        // All over the scene, and on and just above the floor (where shadow rays start).
        let everywhere = Aabb::new(Vec3::new(-8.0, -0.5, -6.0), Vec3::new(8.0, 6.0, 8.0));
        let low = Aabb::new(Vec3::new(-5.0, 0.0, -4.0), Vec3::new(5.0, 0.05, 4.0));
        for (region, radius) in [(everywhere, 0.0), (low, 0.0), (low, 0.02)] {
            let (bad, claimed) = floor_alone_violation(&MaterialsScene, 0.0, region, 3000, radius);
            assert_eq!(bad, None);
            assert!(claimed > 2000 && claimed < 24_000, "{claimed}");
        }
    }
}
