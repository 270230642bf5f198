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
use wide::{CmpGt, CmpLt};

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

    /// Half the extent of each object's box around its centre.
    const HALF_EXTENTS: [Vec3; 5] = [
        Vec3::splat(0.7),
        Vec3::splat(0.5),
        Vec3::new(0.5, 0.75, 0.5),
        Vec3::new(0.8, 0.25, 0.8),
        Vec3::splat(0.7),
    ];

    /// A box around each object (its extent plus 0.01): the layout's parts.
    pub const PARTS: [Aabb; 5] = {
        let (c, h, m) = (Self::CENTRES, Self::HALF_EXTENTS, 0.01);
        [
            Aabb::around(c[0], h[0], m),
            Aabb::around(c[1], h[1], m),
            Aabb::around(c[2], h[2], m),
            Aabb::around(c[3], h[3], m),
            Aabb::around(c[4], h[4], m),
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

    /// `sample`'s chain of unions on distances: `x.fast_min(d)` keeps `d` where `x` is not
    /// strictly nearer, NaN and signed zeros included, as `Sample::union` does. Each object is
    /// skipped where every lane is nearer to what came before it than to the object's box
    /// ([`visit_x8`]).
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let take = |d: &mut F8, _: &mut (), x: F8, _: MaterialId| *d = x.fast_min(*d);
        objects_x8(p, sd_plane_x8(p, 0.0), (), take).0
    }

    /// `sample`'s chain of unions in SIMD lanes, a later object winning only where it is
    /// strictly nearer; an object skipped where every lane is nearer to what came before
    /// (it would win nowhere).
    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; 8] {
        let take = |d: &mut F8, id: &mut F8, x: F8, which: MaterialId| {
            let nearer = x.cmp_lt(*d);
            *d = nearer.blend(x, *d);
            *id = nearer.blend(F8::splat(f32::from(which)), *id);
        };
        let floor = F8::splat(f32::from(Self::FLOOR));
        let (_, id) = objects_x8(p, sd_plane_x8(p, 0.0), floor, take);
        id.to_array().map(|x| x as MaterialId)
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
        let (c, h) = (Self::CENTRES, Self::HALF_EXTENTS);
        let around = |i: usize| Aabb::new(c[i] - h[i], c[i] + h[i]);
        let bounds = around(0)
            .union(around(1))
            .union(around(2))
            .union(around(3))
            .union(around(4));
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.01),
        })
    }
}

/// How far outside an object's box (`centre ± half`) a point must lie before
/// [`visit_x8`] skips the object: well past the rounding of its distance.
const SKIP_MARGIN: f32 = 0.01;

/// The five objects of [`MaterialsScene`] in `sample`'s order, each handed to `take` (with
/// the running distance `d`, the caller's state `e` and the object's material id) through
/// [`visit_x8`].
#[inline(always)]
fn objects_x8<E>(
    p: Vec3x8,
    mut d: F8,
    mut e: E,
    mut take: impl FnMut(&mut F8, &mut E, F8, MaterialId),
) -> (F8, E) {
    let (c, h) = (MaterialsScene::CENTRES, MaterialsScene::HALF_EXTENTS);
    let t = &mut take;
    visit_x8(&mut d, &mut e, p - c[0], h[0], 2, t, |q| {
        sd_sphere_x8(q, 0.7)
    });
    visit_x8(&mut d, &mut e, p - c[1], h[1], 3, t, |q| {
        sd_round_box_x8(q, Vec3::splat(0.5), 0.1)
    });
    visit_x8(&mut d, &mut e, p - c[2], h[2], 4, t, |q| {
        sd_capped_cylinder_x8(q, 0.5, 0.75)
    });
    visit_x8(&mut d, &mut e, p - c[3], h[3], 5, t, |q| {
        sd_torus_x8(q, 0.55, 0.25)
    });
    visit_x8(&mut d, &mut e, p - c[4], h[4], 6, t, |q| {
        sd_sphere_x8(q, 0.7)
    });
    (d, e)
}

/// `take(d, e, object(q), id)` for an exact object inside the box `±half` around `q`'s
/// origin, unless every lane's `d` is below the box's slab distance along x,
/// `|q.x| - half.x - SKIP_MARGIN`. That is at most the box's distance (negative inside),
/// which is at most an exact object's inside it: there the object is farther than `d` in
/// every lane, a union with it changes nothing, and it is not evaluated. Where `d` or `q`
/// is not finite (a NaN `q.y` makes `d` NaN) the comparison is false: the object is
/// evaluated, so those lanes get what the chain without skipping gives them.
#[inline(always)]
fn visit_x8<E, T: FnMut(&mut F8, &mut E, F8, MaterialId)>(
    d: &mut F8,
    e: &mut E,
    q: Vec3x8,
    half: Vec3,
    id: MaterialId,
    take: &mut T,
    object: impl FnOnce(Vec3x8) -> F8,
) {
    // (`q.z · 0` is ±0 for finite `q.z`, NaN otherwise: a lane with a non-finite `q.z`
    // keeps the object, as one with a NaN `q.x` or `d` does.)
    let slab = q.x.abs() - F8::splat(half.x + SKIP_MARGIN) + q.z * F8::ZERO;
    if slab.cmp_gt(*d).move_mask() != 0xff {
        take(d, e, object(q), id);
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

#[cfg(test)]
pub(crate) mod skip_tests {
    use super::*;
    use crate::packet::LANES;

    /// The chain without skipping.
    fn unskipped_x8(p: Vec3x8) -> F8 {
        let c = MaterialsScene::CENTRES;
        let objects = [
            sd_sphere_x8(p - c[0], 0.7),
            sd_round_box_x8(p - c[1], Vec3::splat(0.5), 0.1),
            sd_capped_cylinder_x8(p - c[2], 0.5, 0.75),
            sd_torus_x8(p - c[3], 0.55, 0.25),
            sd_sphere_x8(p - c[4], 0.7),
        ];
        objects
            .into_iter()
            .fold(sd_plane_x8(p, 0.0), |d, x| x.fast_min(d))
    }

    /// Packets of eight nearby points (as rays of a span give them, so that objects are
    /// skipped) around centres in `region`, some with a NaN or infinite coordinate in one
    /// lane: `sdf`'s distances equal `unskipped` (its chain without skipping) in every lane,
    /// and its distances and materials equal `sample` in every finite lane (the packet
    /// primitives treat a NaN coordinate their own way; a zero may differ in sign). Returns the packets, for the caller's own checks.
    pub(crate) fn assert_skipping_changes_nothing<S: Sdf>(
        sdf: &S,
        unskipped: impl Fn(Vec3x8) -> F8,
        region: Aabb,
    ) -> Vec<[Vec3; LANES]> {
        let mut s = 7u32;
        let mut rnd = || {
            s = s.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (s >> 8) as f32 / (1 << 24) as f32
        };
        let specials = [f32::NAN, f32::INFINITY, f32::NEG_INFINITY, 1e30, -0.0];
        let same = |a: f32, b: f32| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
        let size = region.max - region.min;
        let mut packets = Vec::new();
        for round in 0..40_000 {
            let centre = region.min + Vec3::new(rnd(), rnd(), rnd()) * size;
            let spread = [0.001, 0.05, 0.4][round % 3];
            let mut p: [Vec3; LANES] =
                std::array::from_fn(|_| centre + (Vec3::new(rnd(), rnd(), rnd()) - 0.5) * spread);
            if round % 7 == 0 {
                let v = specials[(round / 7) % specials.len()];
                p[round % LANES][(round / 3) % 3] = v;
            }
            let v = Vec3x8::from_lanes(&p);
            let (d, m) = (sdf.distance_x8(v).to_array(), sdf.material_x8(v));
            let plain = unskipped(v).to_array();
            for i in 0..LANES {
                assert!(
                    same(d[i], plain[i]),
                    "{:?}: {} against {}",
                    p[i],
                    d[i],
                    plain[i]
                );
                if p[i].is_finite() {
                    let want = sdf.sample(p[i]);
                    // (Signed zeros too: the booleans' packet floor is +0 where the
                    // plain one is -0, as before skipping.)
                    let (got, w) = (d[i], want.distance);
                    assert!(same(got, w) || got == w, "{:?}: {got} against {w}", p[i]);
                    assert_eq!(m[i], want.material, "{:?}", p[i]);
                }
            }
            packets.push(p);
        }
        packets
    }

    #[test]
    fn skipping_objects_changes_no_lane() {
        let region = Aabb::new(Vec3::new(-5.0, -0.2, -2.5), Vec3::new(5.0, 2.8, 2.5));
        let packets = assert_skipping_changes_nothing(&MaterialsScene, unskipped_x8, region);
        // Some packets really skip: every lane nearer to the floor than to the last
        // sphere's box along x.
        let far = |p: &[Vec3; LANES]| p.iter().all(|q| (q.x - 3.0).abs() - 0.71 > q.y);
        let skipped = packets.iter().filter(|p| far(p)).count();
        assert!(skipped > 5000, "{skipped}");
    }
}
