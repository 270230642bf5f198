//! The "PBR playground" (slide ⑥, the talk's pbr-playground demo): a 5 × 5 grid of spheres,
//! roughness rising to the right, metalness rising upward, over a dark floor, two lights.

use glam::Vec3;

use crate::accel::{floor_alone_in_layout_x8, Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{round_x8, sd_plane_x8, sd_sphere_x8, Vec3x8, F8};
use crate::primitives::{sd_plane, sd_sphere};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};

/// Grid of spheres varying PBR roughness (columns) and metallic (rows).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PbrPlayground;

impl PbrPlayground {
    /// Spheres per row and per column.
    pub const N: usize = 5;
    /// Sphere radius.
    pub const RADIUS: f32 = 0.42;
    /// Centre-to-centre spacing.
    pub const SPACING: f32 = 1.0;
    /// Centre of the lower-left sphere.
    pub const ORIGIN: Vec3 = Vec3::new(-2.0, 0.6, 0.0);
    /// Material id of the floor; sphere `(col, row)` has id `2 + row * N + col`.
    pub const FLOOR: u16 = 1;

    /// Material id of the sphere in column `col` (roughness) and row `row` (metallic).
    #[must_use]
    pub const fn sphere_id(col: usize, row: usize) -> u16 {
        (2 + row * Self::N + col) as u16
    }

    /// Roughness of column `col`: 0.05 to 1.
    #[must_use]
    pub fn roughness(col: usize) -> f32 {
        0.05 + 0.95 * col as f32 / (Self::N - 1) as f32
    }

    /// Metalness of row `row`: 0 to 1.
    #[must_use]
    pub fn metallic(row: usize) -> f32 {
        row as f32 / (Self::N - 1) as f32
    }

    /// Materials: 0 unused, 1 the floor, then the 25 spheres.
    #[must_use]
    pub fn materials() -> Vec<Material> {
        let gold = Vec3::new(0.95, 0.64, 0.25);
        let mut m = vec![
            Material::matte(Vec3::ONE),
            Material::matte(Vec3::new(0.30, 0.22, 0.16)).with_pbr(0.9, 0.0),
        ];
        for row in 0..Self::N {
            for col in 0..Self::N {
                m.push(
                    Material::glossy(gold, 80.0)
                        .with_pbr(Self::roughness(col), Self::metallic(row)),
                );
            }
        }
        m
    }

    /// The default view: a little from the left, slightly above.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(-1.8, 3.0, -6.4), Vec3::new(0.0, 2.3, 0.0), 1.7)
    }

    /// The scene: a key light with soft shadows and a dimmer fill light, PBR shading.
    #[must_use]
    pub fn scene(shading: ShadingModel) -> Scene<PbrPlayground> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: PbrPlayground,
            materials: Self::materials(),
            lights: vec![
                Light::point(
                    Vec3::new(-4.0, 6.0, -5.0),
                    Vec3::new(1.0, 0.96, 0.9),
                    3.0,
                    9.0,
                    Shadows::Improved { k: 12.0 },
                ),
                Light::directional(
                    Vec3::new(0.8, 0.4, -0.5),
                    Vec3::new(0.6, 0.7, 1.0),
                    0.5,
                    Shadows::None,
                ),
            ],
            camera,
            march: MarchSettings {
                max_distance: 50.0,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading,
                ambient: Vec3::splat(0.03),
                vignette: Some(0.25),
                ..Effects::default()
            },
        }
    }
}

impl Sdf for PbrPlayground {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        // Nearest grid cell in x and y (the spheres sit in the plane z = 0).
        let last = (Self::N - 1) as f32;
        let local = (p - Self::ORIGIN) / Self::SPACING;
        let col = local.x.round().clamp(0.0, last);
        let row = local.y.round().clamp(0.0, last);
        let centre = Self::ORIGIN + Vec3::new(col, row, 0.0) * Self::SPACING;
        let sphere = Sample::new(
            sd_sphere(p - centre, Self::RADIUS),
            Self::sphere_id(col as usize, row as usize),
        );
        Sample::new(sd_plane(p, 0.0), Self::FLOOR).union(sphere)
    }

    const SIMD: bool = true;

    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let last = F8::splat((Self::N - 1) as f32);
        let s = F8::splat(Self::SPACING);
        let o = Self::ORIGIN;
        let col = round_x8((p.x - F8::splat(o.x)) / s)
            .fast_max(F8::ZERO)
            .fast_min(last);
        let row = round_x8((p.y - F8::splat(o.y)) / s)
            .fast_max(F8::ZERO)
            .fast_min(last);
        let centre = Vec3x8 {
            x: F8::splat(o.x) + col * s,
            y: F8::splat(o.y) + row * s,
            z: F8::splat(o.z) + F8::ZERO * s,
        };
        let sphere = sd_sphere_x8(p - centre, Self::RADIUS);
        sd_plane_x8(p, 0.0).fast_min(sphere)
    }

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [u16; 8] {
        let lanes = p.to_lanes();
        let last = (Self::N - 1) as f32;
        let s = F8::splat(Self::SPACING);
        let o = Self::ORIGIN;
        let col = round_x8((p.x - F8::splat(o.x)) / s)
            .fast_max(F8::ZERO)
            .fast_min(F8::splat(last));
        let row = round_x8((p.y - F8::splat(o.y)) / s)
            .fast_max(F8::ZERO)
            .fast_min(F8::splat(last));
        let sphere = {
            let centre = Vec3x8 {
                x: F8::splat(o.x) + col * s,
                y: F8::splat(o.y) + row * s,
                z: F8::splat(o.z) + F8::ZERO * s,
            };
            sd_sphere_x8(p - centre, Self::RADIUS).to_array()
        };
        let (col, row) = (col.to_array(), row.to_array());
        std::array::from_fn(|i| {
            if sphere[i] < sd_plane(lanes[i], 0.0) {
                Self::sphere_id(col[i] as usize, row[i] as usize)
            } else {
                Self::FLOOR
            }
        })
    }

    /// The spheres are exact and inside the layout's box: where the floor is nearer than
    /// the box, the field is the floor's bit for bit.
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        (
            floor_alone_in_layout_x8(self.layout(), p, radius),
            Self::FLOOR,
        )
    }

    /// The floor `y = 0` and the box around the 5 × 5 spheres.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let last = (Self::N - 1) as f32 * Self::SPACING;
        let r = Vec3::splat(Self::RADIUS);
        let bounds = Aabb::new(
            Self::ORIGIN - r,
            Self::ORIGIN + Vec3::new(last, last, 0.0) + r,
        );
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.01),
        })
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;
    use crate::accel::layout_violation;

    #[test]
    fn layout_is_a_bound() {
        let layout = PbrPlayground.layout().unwrap();
        let region = Aabb::new(Vec3::new(-6.0, -1.0, -4.0), Vec3::new(6.0, 7.0, 4.0));
        assert_eq!(
            layout_violation(&PbrPlayground, &layout, region, 200_000, 1.0),
            None
        );
    }

    #[test]
    fn floor_alone_is_the_floor_bit_for_bit() {
        let everywhere = Aabb::new(Vec3::new(-6.0, -0.5, -6.0), Vec3::new(6.0, 6.0, 4.0));
        let low = Aabb::new(Vec3::new(-5.0, 0.0, -5.0), Vec3::new(5.0, 0.05, 3.0));
        for (region, radius) in [(everywhere, 0.0), (low, 0.0), (low, 0.02)] {
            let (bad, claimed) =
                crate::accel::floor_alone_violation(&PbrPlayground, 0.0, region, 3000, radius);
            assert_eq!(bad, None);
            // Under the spheres' box the whole low slab is floor; above it, not everything.
            assert!(claimed > 1000, "{claimed}");
            assert!(
                radius > 0.0 || region == low || claimed < 24_000,
                "{claimed}"
            );
        }
    }

    #[test]
    fn packet_distance_equals_scalar() {
        let region = Aabb::new(Vec3::new(-4.0, -0.5, -1.5), Vec3::new(4.0, 5.5, 1.5));
        assert_eq!(
            crate::packet::lane_mismatch(&PbrPlayground, region, 5000),
            None
        );
    }
}
