//! Chapter 11's scene (outlook "Teil 2": depth of field and bloom): a row of spheres that
//! recedes from the camera over a floor, so each lies at another depth, and three small white
//! "bulbs" whose broad highlight (linear radiance up to ~7) blooms.

use glam::Vec3;
use wide::{CmpGt, CmpLt};

use crate::accel::{Aabb, Layout};
use crate::bloom::Bloom;
use crate::camera::{Camera, OrbitCamera};
use crate::camera_effects::DepthOfField;
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{sd_plane_x8, sd_sphere_x8, sd_spheres_x8, Vec3x8, F8, LANES};
use crate::primitives::{sd_plane, sd_sphere};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};

/// Spheres at rising depth, and bright bulbs.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CameraEffectsScene;

impl CameraEffectsScene {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the bulbs (white, lit far above the display's white).
    pub const BULB: MaterialId = 7;
    /// Radius of the row's spheres.
    pub const RADIUS: f32 = 0.5;
    /// Centres of the row's spheres (material ids 2..=6, nearest first).
    pub const SPHERES: [Vec3; 5] = [
        Vec3::new(-1.1, 0.5, -1.0),
        Vec3::new(-0.2, 0.5, 1.2),
        Vec3::new(0.7, 0.5, 3.4),
        Vec3::new(1.6, 0.5, 5.6),
        Vec3::new(2.5, 0.5, 7.8),
    ];
    /// Radius of the bulbs.
    pub const BULB_RADIUS: f32 = 0.14;
    /// Centres of the bulbs: near, at the focus, far.
    pub const BULBS: [Vec3; 3] = [
        Vec3::new(0.35, 0.14, -1.6),
        Vec3::new(0.9, 0.14, 1.0),
        Vec3::new(-0.6, 0.14, 6.0),
    ];
    /// Every ball in `sample`'s order: centre, radius, material id.
    pub const BALLS: [(Vec3, f32, MaterialId); 8] = {
        let (s, b) = (Self::SPHERES, Self::BULBS);
        let (r, q, bulb) = (Self::RADIUS, Self::BULB_RADIUS, Self::BULB);
        [
            (s[0], r, 2),
            (s[1], r, 3),
            (s[2], r, 4),
            (s[3], r, 5),
            (s[4], r, 6),
            (b[0], q, bulb),
            (b[1], q, bulb),
            (b[2], q, bulb),
        ]
    };
    /// The layout's parts: a box around each sphere (its own box grown by 0.01), the
    /// nearest and middle bulbs' boxes joined to the first and second sphere's, the far bulb's
    /// to the fourth's (fewer boxes to test a ray against, little more space to march).
    pub const PARTS: [Aabb; 5] = {
        let b = Self::BALLS;
        [
            join(ball_box(b[0].0, b[0].1), ball_box(b[5].0, b[5].1)),
            join(ball_box(b[1].0, b[1].1), ball_box(b[6].0, b[6].1)),
            ball_box(b[2].0, b[2].1),
            join(ball_box(b[3].0, b[3].1), ball_box(b[7].0, b[7].1)),
            ball_box(b[4].0, b[4].1),
        ]
    };
    /// The eye of the default view.
    pub const EYE: Vec3 = Vec3::new(0.0, 1.3, -4.5);
    /// The point looked at.
    pub const TARGET: Vec3 = Vec3::new(0.4, 0.5, 2.0);
    /// Default focus distance: the second sphere's depth along the view.
    pub const FOCUS: f32 = 5.7;
    /// The default depth of field: a small lens, 6 rays per pixel.
    pub const DOF: DepthOfField = DepthOfField {
        aperture: 0.12,
        focus_distance: Self::FOCUS,
        samples: 6,
    };
    /// The default bloom.
    pub const BLOOM: Bloom = Bloom {
        threshold: 1.0,
        radius: 0.02,
        intensity: 0.7,
    };

    /// The default view.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Self::EYE, Self::TARGET, 1.8)
    }

    /// Materials: 0 unused, the floor, five coloured spheres, the bulbs.
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::ONE),
            Material::matte(Vec3::new(0.42, 0.40, 0.38)),
            Material::glossy(Vec3::new(0.80, 0.15, 0.10), 60.0),
            Material::glossy(Vec3::new(0.90, 0.60, 0.10), 60.0),
            Material::glossy(Vec3::new(0.20, 0.60, 0.25), 60.0),
            Material::glossy(Vec3::new(0.15, 0.35, 0.80), 60.0),
            Material::glossy(Vec3::new(0.55, 0.20, 0.70), 60.0),
            // A broad, very strong highlight: up to ~7 times the display's white.
            Material {
                specular: Vec3::splat(3.0),
                ..Material::glossy(Vec3::ONE, 3.0)
            },
        ]
    }

    /// The scene with depth of field `dof` and bloom `bloom` (either may be `None`).
    #[must_use]
    pub fn scene(dof: Option<DepthOfField>, bloom: Option<Bloom>) -> Scene<CameraEffectsScene> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: CameraEffectsScene,
            materials: Self::materials(),
            lights: vec![
                Light::directional(
                    Vec3::new(-0.5, 0.9, -0.6),
                    Vec3::new(1.0, 0.95, 0.85),
                    2.2,
                    Shadows::Hard,
                ),
                Light::directional(
                    Vec3::new(0.7, 0.3, 0.2),
                    Vec3::new(0.4, 0.5, 0.8),
                    0.4,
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
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::splat(0.05),
                depth_of_field: dof,
                bloom,
                ..Effects::default()
            },
        }
    }
}

/// The box of the ball at `c` with radius `r`, grown by 0.01.
const fn ball_box(c: Vec3, r: f32) -> Aabb {
    Aabb::around(c, Vec3::splat(r), 0.01)
}

/// The box around boxes `a` and `b`.
const fn join(a: Aabb, b: Aabb) -> Aabb {
    const fn lo(a: f32, b: f32) -> f32 {
        if a < b {
            a
        } else {
            b
        }
    }
    const fn hi(a: f32, b: f32) -> f32 {
        if a > b {
            a
        } else {
            b
        }
    }
    let (l, h, m, k) = (a.min, a.max, b.min, b.max);
    Aabb::new(
        Vec3::new(lo(l.x, m.x), lo(l.y, m.y), lo(l.z, m.z)),
        Vec3::new(hi(h.x, k.x), hi(h.y, k.y), hi(h.z, k.z)),
    )
}

impl Sdf for CameraEffectsScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let mut s = Sample::new(sd_plane(p, 0.0), Self::FLOOR);
        for (i, c) in Self::SPHERES.iter().enumerate() {
            s = s.union(Sample::new(
                sd_sphere(p - *c, Self::RADIUS),
                2 + i as MaterialId,
            ));
        }
        for c in Self::BULBS {
            s = s.union(Sample::new(sd_sphere(p - c, Self::BULB_RADIUS), Self::BULB));
        }
        s
    }

    const SIMD: bool = true;

    /// `distance`'s union: the floor and [`Sdf::objects_x8`] (bit for bit: `min` is
    /// associative).
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        sd_plane_x8(p, 0.0).fast_min(self.objects_x8(p))
    }

    const SPLIT_FLOOR: Option<f32> = Some(0.0);

    /// The balls of each radius as one [`sd_spheres_x8`] (one square root for the five
    /// spheres, one for the three bulbs): the same minimum bit for bit; exact.
    #[inline]
    fn objects_x8(&self, p: Vec3x8) -> F8 {
        let spheres = sd_spheres_x8(p, &Self::SPHERES, Self::RADIUS);
        spheres.fast_min(sd_spheres_x8(p, &Self::BULBS, Self::BULB_RADIUS))
    }

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; LANES] {
        // `sample`'s chain of unions: a later ball wins only where it is strictly nearer.
        let mut d = sd_plane_x8(p, 0.0);
        let mut id = F8::splat(f32::from(Self::FLOOR));
        for (c, r, which) in Self::BALLS {
            let dist = sd_sphere_x8(p - c, r);
            let nearer = dist.cmp_lt(d);
            d = nearer.blend(dist, d);
            id = nearer.blend(F8::splat(f32::from(which)), id);
        }
        id.to_array().map(|x| x as MaterialId)
    }

    /// Within `radius` of `p` the floor is at most `p.y + radius` away and the balls at least
    /// their distance at `p` minus `radius` (they are exact, so 1-Lipschitz): where the second
    /// is larger (with a margin for rounding), `min` picks the floor's distance bit for bit.
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        let floor = sd_plane_x8(p, 0.0) + F8::splat(radius + 1e-3);
        let balls = self.objects_x8(p) - F8::splat(radius);
        (balls.cmp_gt(floor).move_mask() as u32, Self::FLOOR)
    }

    /// The floor `y = 0` and the box around the balls' boxes.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let mut bounds = Self::PARTS[0];
        for b in Self::PARTS {
            bounds = bounds.union(b);
        }
        Some(Layout {
            floor: Some(0.0),
            bounds,
        })
    }

    #[inline]
    fn layout_parts(&self) -> &[Aabb] {
        &Self::PARTS
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;
    use crate::accel::{floor_alone_violation, layout_violation, parts_violation, Aabb};
    use crate::packet::lane_mismatch;

    #[test]
    fn layout_bounds_and_packet_distance_equals_scalar() {
        let scene = CameraEffectsScene;
        let layout = scene.layout().unwrap();
        let region = Aabb::new(Vec3::new(-8.0, -1.0, -6.0), Vec3::new(8.0, 8.0, 12.0));
        assert_eq!(
            layout_violation(&scene, &layout, region, 200_000, 1.0),
            None
        );
        assert_eq!(lane_mismatch(&scene, region, 3000), None);
    }

    #[test]
    fn every_ball_lies_in_its_part() {
        let scene = CameraEffectsScene;
        let region = Aabb::new(Vec3::new(-8.0, -1.0, -6.0), Vec3::new(8.0, 8.0, 12.0));
        let parts = scene.layout_parts();
        assert_eq!(
            parts_violation(&scene, Some(0.0), parts, region, 200_000, 1.0),
            None
        );
        // The check is real: without the last sphere's box it is caught.
        assert!(parts_violation(&scene, Some(0.0), &parts[..4], region, 200_000, 1.0).is_some());
    }

    #[test]
    fn floor_alone_is_the_floor_bit_for_bit() {
        // All over the scene, and on and just above the floor (where shadow rays start).
        let everywhere = Aabb::new(Vec3::new(-6.0, -0.5, -5.0), Vec3::new(6.0, 3.0, 12.0));
        let low = Aabb::new(Vec3::new(-4.0, 0.0, -3.0), Vec3::new(5.0, 0.05, 10.0));
        for (region, radius) in [(everywhere, 0.0), (low, 0.0), (low, 0.02)] {
            let (bad, claimed) =
                floor_alone_violation(&CameraEffectsScene, 0.0, region, 3000, radius);
            assert_eq!(bad, None);
            // Between and around the balls the low slab is floor; next to them it is not.
            assert!(claimed > 2000 && claimed < 24_000, "{claimed}");
        }
    }
}
