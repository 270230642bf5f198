//! Chapter 2's basic objects (slide ⑤ "Beispiele für Objekte"), and the lit scene chapters 3
//! and 4 build on them.

use glam::Vec3;

use crate::accel::{floor_nearer_than_parts_x8, Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::operators::op_union;
use crate::packet::{sd_box_x8, sd_capped_cylinder_x8, sd_plane_x8, sd_sphere_x8, Vec3x8, F8};
use crate::primitives::{sd_box, sd_capped_cylinder, sd_plane, sd_sphere};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};
use wide::CmpLt;

/// Chapter 2's scene, the slide "Basic Objects": a floor plane, a sphere, a (capped)
/// cylinder and a box, each with its own material id.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BasicObjects;

impl BasicObjects {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the sphere.
    pub const SPHERE: MaterialId = 2;
    /// Material id of the cylinder.
    pub const CYLINDER: MaterialId = 3;
    /// Material id of the box.
    pub const BOX: MaterialId = 4;
    /// Centre and radius of the sphere.
    pub const SPHERE_CENTRE: Vec3 = Vec3::new(-2.3, 1.0, 0.6);
    /// Sphere radius.
    pub const SPHERE_RADIUS: f32 = 1.0;
    /// Centre of the cylinder (radius 0.45, half height 1.4).
    pub const CYLINDER_CENTRE: Vec3 = Vec3::new(0.0, 1.4, 1.3);
    /// Centre of the box (half extents 0.65).
    pub const BOX_CENTRE: Vec3 = Vec3::new(2.2, 0.65, 0.0);
    /// Half extents of the box.
    pub const BOX_HALF: Vec3 = Vec3::splat(0.65);
    /// A box around each object, 0.01 larger on every side (the layout's parts: a ray that
    /// passes between the objects is not marched).
    pub const PARTS: [Aabb; 3] = [
        Self::around(Self::SPHERE_CENTRE, Vec3::splat(Self::SPHERE_RADIUS)),
        Self::around(Self::CYLINDER_CENTRE, Vec3::new(0.45, 1.4, 0.45)),
        Self::around(Self::BOX_CENTRE, Self::BOX_HALF),
    ];

    /// The box `centre ± (half + 0.01)`.
    const fn around(c: Vec3, h: Vec3) -> Aabb {
        Aabb::around(c, h, 0.01)
    }

    /// The view of the talk's screenshot: slightly above, looking at the three objects.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.0, 2.4, -5.2), Vec3::new(0.0, 0.9, 0.6), 1.5)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The base colour of each material id (linear RGB), index = id.
    pub const PALETTE: [Vec3; 5] = [
        Vec3::new(1.0, 0.0, 1.0),
        Vec3::new(0.55, 0.50, 0.45),
        Vec3::new(0.80, 0.18, 0.12),
        Vec3::new(0.15, 0.55, 0.20),
        Vec3::new(0.15, 0.30, 0.75),
    ];
}

impl Sdf for BasicObjects {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        let floor = sd_plane(p, 0.0);
        let sphere = sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS);
        let cylinder = sd_capped_cylinder(p - Self::CYLINDER_CENTRE, 0.45, 1.4);
        let cube = sd_box(p - Self::BOX_CENTRE, Self::BOX_HALF);
        op_union(op_union(floor, sphere), op_union(cylinder, cube))
    }

    /// The floor `y = 0` and a box around the sphere, cylinder and cube (grown by 0.01).
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let [a, b, c] = Self::PARTS;
        Some(Layout {
            floor: Some(0.0),
            bounds: a.union(b).union(c),
        })
    }

    #[inline]
    fn layout_parts(&self) -> &[Aabb] {
        &Self::PARTS
    }

    /// Within `radius` of `p` the floor is at most `p.y + radius` away and every object at
    /// least its box's distance minus `radius` (the shapes are exact): where the second is
    /// larger (with a margin for rounding), `min` picks the floor's distance bit for bit.
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        let alone = floor_nearer_than_parts_x8(&Self::PARTS, 0.0, p, radius);
        (alone, Self::FLOOR)
    }

    const SIMD: bool = true;

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; 8] {
        // `sample`'s chain of unions: a later shape wins only where it is strictly nearer.
        let mut d = sd_plane_x8(p, 0.0);
        let mut id = F8::splat(f32::from(Self::FLOOR));
        for (dist, which) in [
            (
                sd_sphere_x8(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
            ),
            (
                sd_capped_cylinder_x8(p - Self::CYLINDER_CENTRE, 0.45, 1.4),
                Self::CYLINDER,
            ),
            (sd_box_x8(p - Self::BOX_CENTRE, Self::BOX_HALF), Self::BOX),
        ] {
            let nearer = dist.cmp_lt(d);
            d = nearer.blend(dist, d);
            id = nearer.blend(F8::splat(f32::from(which)), id);
        }
        id.to_array().map(|x| x as MaterialId)
    }

    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let floor = sd_plane_x8(p, 0.0);
        let sphere = sd_sphere_x8(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS);
        let cylinder = sd_capped_cylinder_x8(p - Self::CYLINDER_CENTRE, 0.45, 1.4);
        let cube = sd_box_x8(p - Self::BOX_CENTRE, Self::BOX_HALF);
        floor.fast_min(sphere).fast_min(cylinder.fast_min(cube))
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        Sample::new(sd_plane(p, 0.0), Self::FLOOR)
            .union(Sample::new(
                sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
            ))
            .union(Sample::new(
                sd_capped_cylinder(p - Self::CYLINDER_CENTRE, 0.45, 1.4),
                Self::CYLINDER,
            ))
            .union(Sample::new(
                sd_box(p - Self::BOX_CENTRE, Self::BOX_HALF),
                Self::BOX,
            ))
    }
}

impl BasicObjects {
    /// Where the point light of the lit scene sits: above and to the front left.
    pub const LIGHT_POSITION: Vec3 = Vec3::new(-3.0, 6.0, -3.5);

    /// The materials of the lit scene, by id (0 unused).
    #[must_use]
    pub fn materials() -> Vec<Material> {
        let p = Self::PALETTE;
        vec![
            Material::matte(p[0]),
            Material::matte(p[1]).with_pbr(0.8, 0.0),
            Material::glossy(p[2], 50.0).with_pbr(0.3, 0.0),
            Material::glossy(p[3], 50.0).with_pbr(0.5, 0.0),
            Material::glossy(p[4], 50.0).with_pbr(0.25, 1.0),
        ]
    }

    /// The lit scene (chapters 3 and 4): one point light with a hard shadow, Blinn-Phong.
    #[must_use]
    pub fn scene(shading: ShadingModel, shadows: Shadows) -> Scene<BasicObjects> {
        Scene {
            sdf: BasicObjects,
            materials: Self::materials(),
            lights: vec![Light::point(
                Self::LIGHT_POSITION,
                Vec3::ONE,
                2.2,
                8.0,
                shadows,
            )],
            camera: Self::camera(),
            march: MarchSettings {
                max_distance: 60.0,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Central,
            effects: Effects {
                shading,
                ambient: Vec3::splat(0.04),
                vignette: Some(0.15),
                ..Effects::default()
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{layout_violation, parts_violation};

    #[test]
    fn floor_alone_is_the_floor_bit_for_bit() {
        let mut seed = 77u32;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 17;
            seed ^= seed << 5;
            seed as f32 / u32::MAX as f32
        };
        let radius = 0.02;
        let (mut claimed, mut refused) = (0, 0);
        for _ in 0..4000 {
            // Points on and just above the floor, all over the scene.
            let p: [Vec3; 8] = std::array::from_fn(|_| {
                Vec3::new(rnd() * 10.0 - 5.0, rnd() * 0.01, rnd() * 8.0 - 3.0)
            });
            let (alone, id) = BasicObjects.floor_alone_x8(Vec3x8::from_lanes(&p), radius);
            assert_eq!(id, BasicObjects::FLOOR);
            for (i, &p) in p.iter().enumerate() {
                if alone & (1 << i) == 0 {
                    refused += 1;
                    continue;
                }
                claimed += 1;
                for k in 0..16 {
                    let a = k as f32 * 0.4;
                    let o = Vec3::new(a.cos(), (a * 1.7).sin(), a.sin()) * radius * 0.99;
                    let s = BasicObjects.sample(p + o);
                    assert_eq!(s.distance.to_bits(), sd_plane(p + o, 0.0).to_bits(), "{p}");
                    assert_eq!(s.material, BasicObjects::FLOOR);
                }
            }
        }
        assert!(claimed > 20_000 && refused > 1_000, "{claimed} {refused}");
    }

    #[test]
    fn layout_is_a_bound() {
        let layout = BasicObjects.layout().unwrap();
        let region = Aabb::new(Vec3::new(-8.0, -1.0, -8.0), Vec3::new(8.0, 6.0, 8.0));
        assert_eq!(
            layout_violation(&BasicObjects, &layout, region, 200_000, 1.0),
            None
        );
        // Each object in its own box, the floor aside.
        let parts = BasicObjects.layout_parts();
        assert_eq!(parts.len(), 3);
        assert_eq!(
            parts_violation(&BasicObjects, layout.floor, parts, region, 200_000, 1.0),
            None
        );
        assert!(parts
            .iter()
            .all(|p| layout.bounds.contains(p.min) && layout.bounds.contains(p.max)));
        let without_cube = &parts[..2];
        assert!(parts_violation(
            &BasicObjects,
            layout.floor,
            without_cube,
            region,
            200_000,
            1.0
        )
        .is_some());
        // The check is real: a box that misses the cube is caught.
        let small = Layout {
            bounds: Aabb::new(layout.bounds.min, Vec3::new(1.0, 3.0, 2.0)),
            ..layout
        };
        assert!(layout_violation(&BasicObjects, &small, region, 200_000, 1.0).is_some());
    }

    #[test]
    fn packet_distance_equals_scalar() {
        let region = Aabb::new(Vec3::new(-4.0, -1.0, -4.0), Vec3::new(4.0, 3.0, 4.0));
        assert_eq!(
            crate::packet::lane_mismatch(&BasicObjects, region, 2000),
            None
        );
    }
}
