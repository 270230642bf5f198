//! Chapter 10's scene (part 2, "AA-Strategien"): long, thin and slanted silhouettes against a
//! bright sky, where one ray per pixel shows stairs: a fence of thin bars, a box turned 30°,
//! a torus, a sphere and a slanted pole.

use glam::Vec3;

use crate::accel::{Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::domain::op_repeat_limited;
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{
    op_repeat_limited_x8, sd_box_x8, sd_capsule_x8, sd_plane_x8, sd_sphere_x8, sd_torus_x8,
    SampleX8, Vec3x8, F8, LANES,
};
use crate::primitives::{sd_box, sd_capsule, sd_plane, sd_sphere, sd_torus};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};
use wide::CmpGt;

/// The anti-aliasing scene.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AntialiasScene;

impl AntialiasScene {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the fence.
    pub const FENCE: MaterialId = 2;
    /// Material id of the box.
    pub const BOX: MaterialId = 3;
    /// Material id of the torus.
    pub const TORUS: MaterialId = 4;
    /// Material id of the sphere and the pole.
    pub const SPHERE: MaterialId = 5;
    /// Beyond this distance from an object's bounding shape, that shape's distance stands in.
    pub const BOUNDING_MARGIN: f32 = 0.5;

    /// The default view: low, from the front, most silhouettes against the sky.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.4, 1.5, -4.6), Vec3::new(0.2, 1.0, 0.6), 1.6)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The materials by id (0 unused): dark objects, so edges against the sky have contrast.
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::new(1.0, 0.0, 1.0)),
            Material::matte(Vec3::new(0.45, 0.42, 0.38)),
            Material::matte(Vec3::new(0.10, 0.10, 0.12)),
            Material::matte(Vec3::new(0.70, 0.20, 0.12)),
            Material::matte(Vec3::new(0.90, 0.75, 0.20)),
            Material::matte(Vec3::new(0.15, 0.35, 0.70)),
        ]
    }

    /// The lit scene: Lambert, one directional light without shadows (the edges are the
    /// geometry's), no fog, no reflections.
    #[must_use]
    pub fn scene() -> Scene<AntialiasScene> {
        Scene {
            sdf: AntialiasScene,
            materials: Self::materials(),
            lights: vec![Light::directional(
                Vec3::new(-0.4, 0.8, -0.5),
                Vec3::ONE,
                1.1,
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
                ambient: Vec3::splat(0.12),
                ..Effects::default()
            },
        }
    }
}

impl Sdf for AntialiasScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let mut s = Sample::new(sd_plane(p, 0.0), Self::FLOOR);
        // The fence: 11 bars 0.05 wide, 0.35 apart, and a rail, behind everything.
        let f = p - Vec3::new(0.0, 1.0, 2.5);
        let fb = sd_box(f, Vec3::new(2.0, 1.0, 0.05));
        s = s.union(Sample::new(
            if fb > Self::BOUNDING_MARGIN {
                fb
            } else {
                let bar = op_repeat_limited(f, Vec3::new(0.35, 0.0, 0.0), Vec3::new(5.0, 0.0, 0.0));
                sd_box(bar, Vec3::new(0.025, 1.0, 0.025)).min(sd_box(
                    f - Vec3::new(0.0, 0.8, 0.0),
                    Vec3::new(1.95, 0.03, 0.03),
                ))
            },
            Self::FENCE,
        ));
        // A box turned 30° about y.
        let q = p - Vec3::new(-1.5, 0.6, 0.4);
        // cos and sin of 30°, constant: no trigonometry per evaluation.
        const C: f32 = 0.866_025_4;
        const S: f32 = 0.5;
        let r = Vec3::new(C * q.x - S * q.z, q.y, S * q.x + C * q.z);
        s = s.union(Sample::new(sd_box(r, Vec3::splat(0.6)), Self::BOX));
        // A torus standing upright.
        let t = p - Vec3::new(0.6, 0.95, 0.6);
        s = s.union(Sample::new(
            sd_torus(Vec3::new(t.x, t.z, t.y), 0.7, 0.12),
            Self::TORUS,
        ));
        // A sphere and a slanted pole.
        s = s.union(Sample::new(
            sd_sphere(p - Vec3::new(2.0, 0.5, -0.4), 0.5).min(sd_capsule(
                p,
                Vec3::new(1.3, 0.0, 1.0),
                Vec3::new(2.6, 2.4, 1.4),
                0.04,
            )),
            Self::SPHERE,
        ));
        s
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

    /// The floor `y = 0` and the box around the fence, the turned box (its diagonal), the
    /// upright torus, the sphere and the pole.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let around = |c: Vec3, h: Vec3| Aabb::new(c - h, c + h);
        let turned = 0.6 * std::f32::consts::SQRT_2;
        let bounds = around(Vec3::new(0.0, 1.0, 2.5), Vec3::new(2.0, 1.0, 0.05))
            .union(around(
                Vec3::new(-1.5, 0.6, 0.4),
                Vec3::new(turned, 0.6, turned),
            ))
            .union(around(
                Vec3::new(0.6, 0.95, 0.6),
                Vec3::new(0.82, 0.82, 0.12),
            ))
            .union(around(Vec3::new(2.0, 0.5, -0.4), Vec3::splat(0.5)))
            .union(Aabb::new(
                Vec3::new(1.26, -0.04, 0.96),
                Vec3::new(2.64, 2.44, 1.44),
            ));
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.01),
        })
    }
}

impl AntialiasScene {
    /// `sample` in SIMD lanes, the same operations in the same order (the fence's bars only
    /// where some lane is near the fence).
    #[inline(always)]
    fn sample_x8(&self, p: Vec3x8) -> SampleX8 {
        let mut s = SampleX8::new(sd_plane_x8(p, 0.0), Self::FLOOR);
        let f = p - Vec3::new(0.0, 1.0, 2.5);
        let fb = sd_box_x8(f, Vec3::new(2.0, 1.0, 0.05));
        let far = fb.cmp_gt(F8::splat(Self::BOUNDING_MARGIN));
        let fence = if far.all() {
            fb
        } else {
            let bar = op_repeat_limited_x8(f, Vec3::new(0.35, 0.0, 0.0), Vec3::new(5.0, 0.0, 0.0));
            let bars = sd_box_x8(bar, Vec3::new(0.025, 1.0, 0.025)).fast_min(sd_box_x8(
                f - Vec3::new(0.0, 0.8, 0.0),
                Vec3::new(1.95, 0.03, 0.03),
            ));
            far.blend(fb, bars)
        };
        s = s.union(SampleX8::new(fence, Self::FENCE));
        let q = p - Vec3::new(-1.5, 0.6, 0.4);
        const C: f32 = 0.866_025_4;
        const S: f32 = 0.5;
        let (c, sn) = (F8::splat(C), F8::splat(S));
        let r = Vec3x8 {
            x: c * q.x - sn * q.z,
            y: q.y,
            z: sn * q.x + c * q.z,
        };
        s = s.union(SampleX8::new(sd_box_x8(r, Vec3::splat(0.6)), Self::BOX));
        let t = p - Vec3::new(0.6, 0.95, 0.6);
        let upright = Vec3x8 {
            x: t.x,
            y: t.z,
            z: t.y,
        };
        s = s.union(SampleX8::new(sd_torus_x8(upright, 0.7, 0.12), Self::TORUS));
        s.union(SampleX8::new(
            sd_sphere_x8(p - Vec3::new(2.0, 0.5, -0.4), 0.5).fast_min(sd_capsule_x8(
                p,
                Vec3::new(1.3, 0.0, 1.0),
                Vec3::new(2.6, 2.4, 1.4),
                0.04,
            )),
            Self::SPHERE,
        ))
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;

    #[test]
    fn packet_form_equals_scalar() {
        let region = Aabb::new(Vec3::new(-4.0, -0.5, -3.0), Vec3::new(4.0, 3.0, 3.5));
        let fence = Aabb::new(Vec3::new(-2.5, -0.1, 2.0), Vec3::new(2.5, 2.5, 3.0));
        for r in [region, fence] {
            assert_eq!(crate::packet::lane_mismatch(&AntialiasScene, r, 5000), None);
        }
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;
    use crate::accel::layout_violation;

    #[test]
    fn layout_is_a_bound() {
        let layout = AntialiasScene.layout().unwrap();
        let region = Aabb::new(Vec3::new(-6.0, -1.0, -5.0), Vec3::new(6.0, 5.0, 6.0));
        assert_eq!(
            layout_violation(&AntialiasScene, &layout, region, 300_000, 1.0),
            None
        );
    }
}
