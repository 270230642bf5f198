//! The talk's boolean-operations demo (slide ⑧ "Boolsche Operationen"): a rounded cube minus
//! three bars (a frame), a sphere and a cube each minus a cross of three bars, three pairs of
//! spheres combined by the selected operator, a floor.
//!
//! The operator of the sphere pairs ([`BoolOp`], in [`crate::operators`]), the smooth
//! variant ([`SmoothKind`]) and its reach `k` are fields of [`BooleansScene`]; the smooth
//! variant and `k` apply to every combination in the scene (the bars' union, the cuts, the
//! pairs).

use glam::Vec3;

use crate::accel::{floor_nearer_than_parts_x8, Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::operators::{
    op_smooth_intersect_with, op_smooth_subtract_with, op_smooth_union_with, BoolOp, SmoothKind,
};
use crate::operators_x8::{
    op_smooth_intersect_with_x8, op_smooth_subtract_with_x8, op_smooth_union_with_x8,
};
use crate::packet::{sd_box_x8, sd_plane_x8, sd_round_box_x8, sd_sphere_x8, Vec3x8, F8};
use crate::primitives::{sd_box, sd_plane, sd_round_box, sd_sphere};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};
use wide::{CmpGe, CmpGt, CmpLe, CmpLt};

/// The boolean-operations scene; its fields are the operator, smooth variant and `k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BooleansScene {
    /// Operator of the three sphere pairs.
    pub op: BoolOp,
    /// Smooth variant of every combination (`None`: sharp `min` / `max`).
    pub smooth: Option<SmoothKind>,
    /// Reach of the smooth blend (ignored when `smooth` is `None`; 0 is sharp).
    pub k: f32,
}

impl Default for BooleansScene {
    fn default() -> Self {
        BooleansScene {
            op: BoolOp::Union,
            smooth: None,
            k: Self::DEFAULT_K,
        }
    }
}

impl BooleansScene {
    /// The default blend reach `k`.
    pub const DEFAULT_K: f32 = 0.2;
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the frame (rounded cube minus three bars).
    pub const FRAME: MaterialId = 2;
    /// Material id of the cube minus the cross.
    pub const CUBE: MaterialId = 3;
    /// Material id of the sphere minus the cross.
    pub const SPHERE: MaterialId = 4;
    /// Material id of the left sphere of each pair (`A`).
    pub const PAIR_A: MaterialId = 5;
    /// Material id of the right sphere of each pair (`B`); cut faces of `A − B` show it.
    pub const PAIR_B: MaterialId = 6;

    /// Centre of the frame.
    pub const FRAME_CENTRE: Vec3 = Vec3::new(0.0, 0.95, 0.0);
    /// Half extent of the frame's rounded cube.
    pub const FRAME_HALF: f32 = 0.95;
    /// Edge radius of the frame's rounded cube.
    pub const FRAME_ROUND: f32 = 0.12;
    /// Half width of the bars cut out of the frame (the beams are `FRAME_HALF − FRAME_BAR`).
    pub const FRAME_BAR: f32 = 0.66;
    /// Centre of the cube minus the cross.
    pub const CUBE_CENTRE: Vec3 = Vec3::new(-2.7, 0.8, 0.9);
    /// Half extent of that cube.
    pub const CUBE_HALF: f32 = 0.8;
    /// Centre of the sphere minus the cross.
    pub const SPHERE_CENTRE: Vec3 = Vec3::new(2.7, 0.95, 0.9);
    /// Radius of that sphere.
    pub const SPHERE_RADIUS: f32 = 0.95;
    /// Half width of the crosses' bars.
    pub const CROSS_BAR: f32 = 0.36;
    /// Centres of the three sphere pairs (left to right).
    pub const PAIR_CENTRES: [Vec3; 3] = [
        Vec3::new(-2.9, 3.1, 2.6),
        Vec3::new(0.0, 3.1, 2.6),
        Vec3::new(2.9, 3.1, 2.6),
    ];
    /// Half the distance between the two spheres of each pair (more overlap to the right).
    pub const PAIR_OFFSETS: [f32; 3] = [0.5, 0.4, 0.3];
    /// Unit direction from `A` to `B` in each pair: right, a little up and toward the camera,
    /// so the bite of `A − B` faces the viewer.
    pub const PAIR_AXIS: Vec3 = Vec3::new(0.767_326_2, 0.230_197_9, -0.598_514_4);
    /// Radius of the pairs' spheres.
    pub const PAIR_RADIUS: f32 = 0.75;
    /// Beyond this distance from an object's bounding shape, that shape's distance stands in
    /// for the object's.
    pub const BOUNDING_MARGIN: f32 = 1.0;
    /// Where the point light sits: above and to the front left.
    pub const LIGHT_POSITION: Vec3 = Vec3::new(-4.0, 7.5, -4.5);

    /// With sharp operators, a box around each of the six objects (`centre ± (half + 0.02)`,
    /// each pair's box holding both its spheres): the layout's parts.
    pub const SHARP_PARTS: [Aabb; 6] = [
        Self::around(Self::FRAME_CENTRE, Vec3::splat(Self::FRAME_HALF)),
        Self::around(Self::CUBE_CENTRE, Vec3::splat(Self::CUBE_HALF)),
        Self::around(Self::SPHERE_CENTRE, Vec3::splat(Self::SPHERE_RADIUS)),
        Self::pair_box(0),
        Self::pair_box(1),
        Self::pair_box(2),
    ];

    /// The largest blend reach [`Self::SMOOTH_PARTS`] holds (the chapter's `k` range ends here).
    pub const SMOOTH_PARTS_K: f32 = 2.0;

    /// With a smooth kind and `k <= SMOOTH_PARTS_K`, the layout's parts: [`Self::SHARP_PARTS`]
    /// with each pair's box grown by `SMOOTH_PARTS_K / 2`. A smooth union's surface lies where
    /// `min(a, b) <= k / 2` (every kind lowers the minimum by at most `k / 2`), and the smooth
    /// cuts and intersections only remove, so every surface stays in its box.
    pub const SMOOTH_PARTS: [Aabb; 6] = [
        Self::SHARP_PARTS[0],
        Self::SHARP_PARTS[1],
        Self::SHARP_PARTS[2],
        Self::pair_box_grown(0, Self::SMOOTH_PARTS_K / 2.0),
        Self::pair_box_grown(1, Self::SMOOTH_PARTS_K / 2.0),
        Self::pair_box_grown(2, Self::SMOOTH_PARTS_K / 2.0),
    ];

    /// The box `centre ± (half + 0.02)`.
    const fn around(c: Vec3, h: Vec3) -> Aabb {
        Aabb::around(c, h, 0.02)
    }

    /// The box around pair `i`'s two spheres (sharp operators).
    const fn pair_box(i: usize) -> Aabb {
        Self::pair_box_grown(i, 0.0)
    }

    /// The box around pair `i`'s two spheres, each grown by `grow`.
    const fn pair_box_grown(i: usize, grow: f32) -> Aabb {
        let (a, o, r) = (
            Self::PAIR_AXIS,
            Self::PAIR_OFFSETS[i],
            Self::PAIR_RADIUS + grow,
        );
        // (`f32::abs` is `const` only from Rust 1.85, past the workspace's MSRV.)
        const fn abs(x: f32) -> f32 {
            if x < 0.0 {
                -x
            } else {
                x
            }
        }
        let half = Vec3::new(abs(a.x * o) + r, abs(a.y * o) + r, abs(a.z * o) + r);
        Self::around(Self::PAIR_CENTRES[i], half)
    }

    /// A scene showing `op` on the pairs, `smooth` with reach `k` everywhere.
    #[must_use]
    pub const fn new(op: BoolOp, smooth: Option<SmoothKind>, k: f32) -> BooleansScene {
        BooleansScene { op, smooth, k }
    }

    #[inline]
    fn k(&self) -> f32 {
        if self.smooth.is_some() {
            self.k
        } else {
            0.0
        }
    }

    #[inline]
    fn kind(&self) -> SmoothKind {
        self.smooth.unwrap_or_default()
    }

    /// Union with the scene's smooth variant (sharp `min` without one).
    #[inline]
    #[must_use]
    pub fn union(&self, a: f32, b: f32) -> f32 {
        op_smooth_union_with(self.kind(), a, b, self.k())
    }

    /// Intersection with the scene's smooth variant (sharp `max` without one).
    #[inline]
    #[must_use]
    pub fn intersect(&self, a: f32, b: f32) -> f32 {
        op_smooth_intersect_with(self.kind(), a, b, self.k())
    }

    /// `keep − remove` with the scene's smooth variant (sharp `max(keep, −remove)` without one).
    #[inline]
    #[must_use]
    pub fn subtract(&self, keep: f32, remove: f32) -> f32 {
        op_smooth_subtract_with(self.kind(), keep, remove, self.k())
    }

    /// The largest gradient the combinations can have: the round and chamfer fillets reach
    /// √2 where two surfaces are nearly parallel, so their objects' distances are divided by it.
    #[inline]
    #[must_use]
    pub fn lipschitz(&self) -> f32 {
        match self.smooth {
            Some(kind) if self.k() > 0.0 => kind.lipschitz(),
            _ => 1.0,
        }
    }

    /// Three bars of half width `w` and half length `len` along x, y and z, united.
    #[inline]
    #[must_use]
    pub fn cross(&self, p: Vec3, w: f32, len: f32) -> f32 {
        let x = sd_box(p, Vec3::new(len, w, w));
        let y = sd_box(p, Vec3::new(w, len, w));
        let z = sd_box(p, Vec3::new(w, w, len));
        self.union(self.union(x, y), z)
    }

    /// The frame: the rounded cube minus three bars (the cross through its faces).
    #[inline]
    #[must_use]
    pub fn frame(&self, p: Vec3) -> Sample {
        let q = p - Self::FRAME_CENTRE;
        let cube = sd_round_box(q, Vec3::splat(Self::FRAME_HALF), Self::FRAME_ROUND);
        let bars = self.cross(q, Self::FRAME_BAR, 2.0 * Self::FRAME_HALF);
        Sample::new(self.subtract(cube, bars), Self::FRAME)
    }

    /// The cube minus the cross.
    #[inline]
    #[must_use]
    pub fn cube_minus_cross(&self, p: Vec3) -> Sample {
        let q = p - Self::CUBE_CENTRE;
        let cube = sd_box(q, Vec3::splat(Self::CUBE_HALF));
        let bars = self.cross(q, Self::CROSS_BAR, 2.0 * Self::CUBE_HALF);
        Sample::new(self.subtract(cube, bars), Self::CUBE)
    }

    /// The sphere minus the cross.
    #[inline]
    #[must_use]
    pub fn sphere_minus_cross(&self, p: Vec3) -> Sample {
        let q = p - Self::SPHERE_CENTRE;
        let sphere = sd_sphere(q, Self::SPHERE_RADIUS);
        let bars = self.cross(q, Self::CROSS_BAR, 2.0 * Self::SPHERE_RADIUS);
        Sample::new(self.subtract(sphere, bars), Self::SPHERE)
    }

    /// Pair `i` (0..3) combined by the scene's operator.
    #[inline]
    #[must_use]
    pub fn pair(&self, p: Vec3, i: usize) -> Sample {
        let q = p - Self::PAIR_CENTRES[i];
        let off = Self::PAIR_AXIS * Self::PAIR_OFFSETS[i];
        let a = sd_sphere(q + off, Self::PAIR_RADIUS);
        let b = sd_sphere(q - off, Self::PAIR_RADIUS);
        // The material is the sharp operator's choice: the operand that defines the surface.
        match self.op {
            BoolOp::Union => Sample::new(
                self.union(a, b),
                if a <= b { Self::PAIR_A } else { Self::PAIR_B },
            ),
            BoolOp::Subtract => Sample::new(
                self.subtract(a, b),
                if a >= -b { Self::PAIR_A } else { Self::PAIR_B },
            ),
            BoolOp::Intersect => Sample::new(
                self.intersect(a, b),
                if a >= b { Self::PAIR_A } else { Self::PAIR_B },
            ),
        }
    }

    /// The default view: from the front, above, all objects in frame.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(-1.6, 3.0, -5.3), Vec3::new(0.0, 1.45, 1.1), 1.55)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The materials by id (0 unused): warm floor, green frame, blue cube, red sphere, the
    /// pairs' gold (`A`) and teal (`B`).
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::new(1.0, 0.0, 1.0)),
            Material::matte(Vec3::new(0.50, 0.30, 0.20)).with_pbr(0.8, 0.0),
            Material::glossy(Vec3::new(0.12, 0.50, 0.14), 50.0),
            Material::glossy(Vec3::new(0.12, 0.26, 0.70), 50.0),
            Material::glossy(Vec3::new(0.75, 0.14, 0.10), 50.0),
            Material::glossy(Vec3::new(0.80, 0.55, 0.12), 50.0),
            Material::glossy(Vec3::new(0.10, 0.55, 0.55), 50.0),
        ]
    }

    /// The lit scene: one point light with improved soft shadows, Blinn-Phong.
    #[must_use]
    pub fn scene(sdf: BooleansScene) -> Scene<BooleansScene> {
        Scene {
            sdf,
            materials: Self::materials(),
            lights: vec![Light::point(
                Self::LIGHT_POSITION,
                Vec3::ONE,
                2.6,
                9.0,
                Shadows::Improved { k: 10.0 },
            )],
            camera: Self::camera(),
            march: MarchSettings {
                max_distance: 60.0,
                max_steps: 160,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Central,
            effects: Effects {
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::splat(0.05),
                vignette: Some(0.2),
                ..Effects::default()
            },
        }
    }
}

impl Sdf for BooleansScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        let l = self.lipschitz();
        let k = self.k();
        // Each object is evaluated only near its bounding shape (the cube it is cut from, the
        // sphere, the pair's spheres); farther away the distance to that shape
        // stands in, a bound since the object lies inside it. The bounding shapes hug the
        // objects, so the switch barely changes the field (soft shadows would show a jump).
        let object = |bound: f32, id, f: &dyn Fn(Vec3) -> Sample| {
            if bound > Self::BOUNDING_MARGIN {
                Sample::new(bound / l, id)
            } else {
                let s = f(p);
                Sample::new(s.distance / l, s.material)
            }
        };
        let mut s = Sample::new(sd_plane(p, 0.0), Self::FLOOR)
            .union(object(
                sd_box(p - Self::FRAME_CENTRE, Vec3::splat(Self::FRAME_HALF)),
                Self::FRAME,
                &|p| self.frame(p),
            ))
            .union(object(
                sd_box(p - Self::CUBE_CENTRE, Vec3::splat(Self::CUBE_HALF)),
                Self::CUBE,
                &|p| self.cube_minus_cross(p),
            ))
            .union(object(
                sd_sphere(p - Self::SPHERE_CENTRE, Self::SPHERE_RADIUS),
                Self::SPHERE,
                &|p| self.sphere_minus_cross(p),
            ));
        for i in 0..3 {
            let q = p - Self::PAIR_CENTRES[i];
            let off = Self::PAIR_AXIS * Self::PAIR_OFFSETS[i];
            let (a, b) = (
                sd_sphere(q + off, Self::PAIR_RADIUS),
                sd_sphere(q - off, Self::PAIR_RADIUS),
            );
            // Union: both spheres, grown by the blend (every smooth union's surface lies where
            // min(a, b) <= k / 2). A − B lies inside A; A ∩ B inside the sharp intersection
            // (the smooth one only removes more).
            let bound = match self.op {
                BoolOp::Union => a.min(b) - 0.5 * k,
                BoolOp::Subtract => a,
                BoolOp::Intersect => a.max(b),
            };
            s = s.union(object(bound, Self::PAIR_A, &|p| self.pair(p, i)));
        }
        s
    }

    const SIMD: bool = true;

    /// The whole field in SIMD lanes, bit-equal to `distance`, sharp or smooth (the smooth
    /// operators of [`crate::operators_x8`]). Objects are skipped by their part boxes with
    /// sharp operators only: a smooth pair reaches beyond its box, and the fillets' field is
    /// divided by `√2`.
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        let take = |d: &mut F8, _: usize, x: F8, _: F8| *d = d.fast_min(x);
        let skip = !(self.k() > 0.0);
        self.each_object_x8(p, sd_plane_x8(p, 0.0), skip, take)
    }

    /// `sample`'s material in SIMD lanes: the same chain of unions over the same distances
    /// as [`Sdf::distance_x8`], a later shape winning only where it is strictly nearer.
    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; 8] {
        let (floor, objects, pair_ids) = self.objects_x8(p);
        let mut d = floor;
        let mut id = F8::splat(f32::from(Self::FLOOR));
        let ids = [
            F8::splat(f32::from(Self::FRAME)),
            F8::splat(f32::from(Self::CUBE)),
            F8::splat(f32::from(Self::SPHERE)),
            pair_ids[0],
            pair_ids[1],
            pair_ids[2],
        ];
        for (dist, which) in objects.into_iter().zip(ids) {
            let nearer = dist.cmp_lt(d);
            d = nearer.blend(dist, d);
            id = nearer.blend(which, id);
        }
        id.to_array().map(|x| x as MaterialId)
    }

    /// With sharp operators every object's distance is at least its layout box's (the
    /// objects are cut from shapes inside it), so where the floor is nearer than that box
    /// the field is the floor's bit for bit; smooth kinds claim no lane.
    #[inline]
    fn floor_alone_x8(&self, p: Vec3x8, radius: f32) -> (u32, MaterialId) {
        match self.layout() {
            Some(l) if !(self.k() > 0.0) => (
                floor_nearer_than_parts_x8(&[l.bounds], 0.0, p, radius),
                Self::FLOOR,
            ),
            _ => (0, Self::FLOOR),
        }
    }

    /// [`BooleansScene::SHARP_PARTS`] with sharp operators, [`BooleansScene::SMOOTH_PARTS`]
    /// with a smooth kind up to `k = SMOOTH_PARTS_K`; beyond it none (the layout's one box,
    /// grown for the blend, stands in).
    #[inline]
    fn layout_parts(&self) -> &[Aabb] {
        let k = self.k();
        if !(k > 0.0) {
            &Self::SHARP_PARTS
        } else if k <= Self::SMOOTH_PARTS_K {
            &Self::SMOOTH_PARTS
        } else {
            &[]
        }
    }

    /// The floor `y = 0` and the box around the frame, the cut cube and sphere and the three
    /// pairs (each pair's spheres grown by half the blend width, which bounds every smooth
    /// union). Subtractions and intersections only remove, so their first shape bounds them.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let around = |c: Vec3, half: Vec3| Aabb::new(c - half, c + half);
        let mut bounds = around(Self::FRAME_CENTRE, Vec3::splat(Self::FRAME_HALF))
            .union(around(Self::CUBE_CENTRE, Vec3::splat(Self::CUBE_HALF)))
            .union(around(
                Self::SPHERE_CENTRE,
                Vec3::splat(Self::SPHERE_RADIUS),
            ));
        let grow = Self::PAIR_RADIUS + 0.5 * self.k().max(0.0);
        for i in 0..3 {
            let reach = (Self::PAIR_AXIS * Self::PAIR_OFFSETS[i]).abs() + Vec3::splat(grow);
            bounds = bounds.union(around(Self::PAIR_CENTRES[i], reach));
        }
        Some(Layout {
            floor: Some(0.0),
            bounds: bounds.grown(0.02),
        })
    }
}

#[cfg(test)]
mod layout_tests {
    use super::*;
    use crate::accel::layout_violation;

    #[test]
    fn packet_distance_equals_scalar_for_every_operator() {
        let region = Aabb::new(Vec3::new(-4.5, -0.5, -2.0), Vec3::new(4.5, 4.5, 4.0));
        let smooth = std::iter::once(None).chain(SmoothKind::ALL.map(Some));
        for smooth in smooth {
            for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
                for k in [0.3, 2.0] {
                    let scene = BooleansScene::new(op, smooth, k);
                    let mismatch = crate::packet::lane_mismatch(&scene, region, 3000);
                    assert_eq!(mismatch, None, "{op:?} {smooth:?} {k}");
                }
            }
        }
    }

    #[test]
    fn floor_alone_is_the_floor_bit_for_bit_for_every_operator() {
        let everywhere = Aabb::new(Vec3::new(-7.0, -0.5, -5.0), Vec3::new(7.0, 6.0, 7.0));
        let low = Aabb::new(Vec3::new(-6.0, 0.0, -4.0), Vec3::new(6.0, 0.05, 6.0));
        for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
            for smooth in [None, Some(SmoothKind::Quadratic)] {
                let scene = BooleansScene::new(op, smooth, 0.3);
                for (region, radius) in [(everywhere, 0.0), (low, 0.0), (low, 0.02)] {
                    let (bad, claimed) =
                        crate::accel::floor_alone_violation(&scene, 0.0, region, 2000, radius);
                    assert_eq!(bad, None, "{op:?} {smooth:?}");
                    // Sharp operators claim floor lanes; smooth kinds none.
                    match smooth {
                        None => assert!(claimed > 1000 && claimed < 16_000, "{claimed}"),
                        Some(_) => assert_eq!(claimed, 0),
                    }
                }
            }
        }
    }

    #[test]
    fn sharp_parts_hold_every_object() {
        let region = Aabb::new(Vec3::new(-7.0, -1.0, -5.0), Vec3::new(7.0, 7.0, 7.0));
        for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
            let scene = BooleansScene::new(op, None, 0.3);
            let layout = scene.layout().unwrap();
            let parts = scene.layout_parts();
            assert_eq!(parts.len(), 6);
            assert!(parts
                .iter()
                .all(|p| layout.bounds.contains(p.min) && layout.bounds.contains(p.max)));
            let check = |parts: &[Aabb]| {
                crate::accel::parts_violation(&scene, layout.floor, parts, region, 100_000, 1.0)
            };
            assert_eq!(check(parts), None, "{op:?}");
            // The check is real: without the frame's box its surface lies outside the rest.
            assert!(check(&parts[1..]).is_some(), "{op:?}");
        }
        let beyond = BooleansScene::new(BoolOp::Union, Some(SmoothKind::Quadratic), 2.5);
        assert!(beyond.layout_parts().is_empty());
    }

    #[test]
    fn smooth_parts_hold_every_object_up_to_the_largest_k() {
        let region = Aabb::new(Vec3::new(-7.0, -1.0, -5.0), Vec3::new(7.0, 7.0, 7.0));
        for kind in SmoothKind::ALL {
            for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
                let scene = BooleansScene::new(op, Some(kind), BooleansScene::SMOOTH_PARTS_K);
                let layout = scene.layout().unwrap();
                let parts = scene.layout_parts();
                assert_eq!(parts, &BooleansScene::SMOOTH_PARTS[..]);
                assert!(parts
                    .iter()
                    .all(|p| layout.bounds.contains(p.min) && layout.bounds.contains(p.max)));
                let l = scene.lipschitz();
                let check = |parts: &[Aabb]| {
                    crate::accel::parts_violation(&scene, layout.floor, parts, region, 100_000, l)
                };
                assert_eq!(check(parts), None, "{kind:?} {op:?}");
                // The check is real: the sharp pairs' boxes do not hold a blended union.
                if op == BoolOp::Union {
                    let sharp = BooleansScene::SHARP_PARTS;
                    assert!(check(&sharp).is_some(), "{kind:?}");
                }
            }
        }
    }

    #[test]
    fn layout_is_a_bound_for_every_operator() {
        let region = Aabb::new(Vec3::new(-7.0, -1.0, -5.0), Vec3::new(7.0, 7.0, 7.0));
        for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
            for smooth in [None, Some(SmoothKind::Quadratic), Some(SmoothKind::Round)] {
                for k in [0.2, 0.8] {
                    let scene = BooleansScene::new(op, smooth, k);
                    let layout = scene.layout().unwrap();
                    let l = scene.lipschitz();
                    assert_eq!(
                        layout_violation(&scene, &layout, region, 100_000, l),
                        None,
                        "{op:?} {smooth:?} k={k}"
                    );
                }
            }
        }
    }
}

impl BooleansScene {
    /// The packet path's pieces (sharp operators): the floor's distance, the frame's, the cut
    /// cube's, the cut sphere's and the three pairs' (each the bounding shape's far from the
    /// object, its own near it), and each pair's material as `pair` chooses it.
    #[inline]
    fn objects_x8(&self, p: Vec3x8) -> (F8, [F8; 6], [F8; 3]) {
        let (mut objects, mut pair_ids) = ([F8::ZERO; 6], [F8::ZERO; 3]);
        let take = |_: &mut F8, i: usize, x: F8, id: F8| {
            objects[i] = x;
            if i >= 3 {
                pair_ids[i - 3] = id;
            }
        };
        self.each_object_x8(p, F8::ZERO, false, take);
        (sd_plane_x8(p, 0.0), objects, pair_ids)
    }

    /// Each object of the packet path in `distance`'s order (the frame, the cut cube, the
    /// cut sphere, the three pairs), handed to `take(d, index, distance, material)` (the
    /// material matters for the pairs only) with the running distance `d` (from `d0`). With
    /// `skip`, an object is not evaluated where every lane's `d` is below its box's slab
    /// distance along x ([`BooleansScene::SHARP_PARTS`]): every object is at least as far
    /// as its box (its bounding shape's distance far from it, a sharp cut of shapes inside
    /// the box near it), so a union with it would change nothing. Lanes with a NaN `d` or
    /// a non-finite point never skip.
    #[inline(always)]
    fn each_object_x8(
        &self,
        p: Vec3x8,
        d0: F8,
        skip: bool,
        mut take: impl FnMut(&mut F8, usize, F8, F8),
    ) -> F8 {
        let mut d = d0;
        // (±0 where `p.y` and `p.z` are finite, NaN otherwise.)
        let guard = (p.y + p.z) * F8::ZERO;
        let far_from = |i: usize, d: F8| {
            let b = Self::SHARP_PARTS[i];
            let slab = (F8::splat(b.min.x) - p.x).fast_max(p.x - F8::splat(b.max.x)) + guard;
            skip && slab.cmp_gt(d).move_mask() == 0xff
        };
        let margin = F8::splat(Self::BOUNDING_MARGIN);
        let (kind, k) = (self.kind(), self.k());
        let union = |a: F8, b: F8| op_smooth_union_with_x8(kind, a, b, k);
        let subtract = |keep: F8, remove: F8| op_smooth_subtract_with_x8(kind, keep, remove, k);
        // `sample` divides every object's distance by the combinations' Lipschitz bound
        // (1 for the sharp operators and iq's smooth minima: then nothing is divided).
        let l = self.lipschitz();
        let scaled = |d: F8| if l == 1.0 { d } else { d / F8::splat(l) };
        let cross = |q: Vec3x8, w: f32, len: f32| {
            let x = sd_box_x8(q, Vec3::new(len, w, w));
            let y = sd_box_x8(q, Vec3::new(w, len, w));
            let z = sd_box_x8(q, Vec3::new(w, w, len));
            union(union(x, y), z)
        };
        let none = F8::ZERO;
        if !far_from(0, d) {
            let q = p - Self::FRAME_CENTRE;
            let bound = sd_box_x8(q, Vec3::splat(Self::FRAME_HALF));
            let frame = object_x8(bound, margin, || {
                let cube = sd_round_box_x8(q, Vec3::splat(Self::FRAME_HALF), Self::FRAME_ROUND);
                subtract(cube, cross(q, Self::FRAME_BAR, 2.0 * Self::FRAME_HALF))
            });
            take(&mut d, 0, scaled(frame), none);
        }
        if !far_from(1, d) {
            let q = p - Self::CUBE_CENTRE;
            let cube = sd_box_x8(q, Vec3::splat(Self::CUBE_HALF));
            let cut = object_x8(cube, margin, || {
                subtract(cube, cross(q, Self::CROSS_BAR, 2.0 * Self::CUBE_HALF))
            });
            take(&mut d, 1, scaled(cut), none);
        }
        if !far_from(2, d) {
            let q = p - Self::SPHERE_CENTRE;
            let sphere = sd_sphere_x8(q, Self::SPHERE_RADIUS);
            let cut = object_x8(sphere, margin, || {
                subtract(sphere, cross(q, Self::CROSS_BAR, 2.0 * Self::SPHERE_RADIUS))
            });
            take(&mut d, 2, scaled(cut), none);
        }
        let (id_a, id_b) = (
            F8::splat(f32::from(Self::PAIR_A)),
            F8::splat(f32::from(Self::PAIR_B)),
        );
        for i in 0..3 {
            if far_from(3 + i, d) {
                continue;
            }
            let q = p - Self::PAIR_CENTRES[i];
            let off = Self::PAIR_AXIS * Self::PAIR_OFFSETS[i];
            let a = sd_sphere_x8(q + off, Self::PAIR_RADIUS);
            let b = sd_sphere_x8(q - off, Self::PAIR_RADIUS);
            let (bound, exact, first) = match self.op {
                BoolOp::Union => (a.fast_min(b) - F8::splat(0.5 * k), union(a, b), a.cmp_le(b)),
                BoolOp::Subtract => (a, subtract(a, b), a.cmp_ge(-b)),
                BoolOp::Intersect => (
                    a.fast_max(b),
                    op_smooth_intersect_with_x8(kind, a, b, k),
                    a.cmp_ge(b),
                ),
            };
            let pair = scaled(bound.cmp_gt(margin).blend(bound, exact));
            // Far from the pair `sample` names it A; near it, the operand `pair` picks.
            let far = bound.cmp_gt(margin);
            take(
                &mut d,
                3 + i,
                pair,
                far.blend(id_a, first.blend(id_a, id_b)),
            );
        }
        d
    }
}
/// `object` of the packet path: the bounding shape's distance in lanes farther than `margin`
/// from it, the exact field elsewhere. When every lane is far, the exact field is not
/// computed at all (the blend would pick `bound` in every lane anyway).
#[inline(always)]
fn object_x8(bound: F8, margin: F8, exact: impl FnOnce() -> F8) -> F8 {
    let far = bound.cmp_gt(margin);
    if far.move_mask() == 0xff {
        bound
    } else {
        far.blend(bound, exact())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skipping_objects_changes_no_lane() {
        let kinds = [None, Some(SmoothKind::Quadratic), Some(SmoothKind::Round)];
        for (op, smooth) in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect]
            .into_iter()
            .flat_map(|op| kinds.map(|s| (op, s)))
        {
            let scene = BooleansScene::new(op, smooth, 0.3);
            let unskipped = |v: Vec3x8| {
                let (floor, objects, _) = scene.objects_x8(v);
                objects.iter().fold(floor, |d, &x| d.fast_min(x))
            };
            let region = scene.layout().map(|l| l.bounds.grown(1.0)).unwrap();
            crate::scenes::materials::skip_tests::assert_skipping_changes_nothing(
                &scene, unskipped, region,
            );
        }
    }
    use crate::normals::{normal, DEFAULT_NORMAL_STEP};

    fn variants() -> Vec<BooleansScene> {
        let mut v = vec![BooleansScene::default()];
        for kind in SmoothKind::ALL {
            v.push(BooleansScene::new(BoolOp::Union, Some(kind), 0.1));
        }
        v
    }

    /// Crease points (on the surface, relative to the world) with the analytic outward normal
    /// of one of the faces meeting there.
    fn creases() -> Vec<(&'static str, Vec3, Vec3)> {
        let f = BooleansScene::FRAME_CENTRE;
        let h = BooleansScene::FRAME_HALF;
        let w = BooleansScene::FRAME_BAR;
        let s = BooleansScene::SPHERE_CENTRE;
        let r = BooleansScene::SPHERE_RADIUS;
        let c = BooleansScene::CROSS_BAR;
        let z = -(r * r - c * c).sqrt();
        let cube = BooleansScene::CUBE_CENTRE;
        let ch = BooleansScene::CUBE_HALF;
        vec![
            // Front face of the frame meets the wall of the z bar's hole.
            ("frame front/hole", f + Vec3::new(w, 0.0, -h), -Vec3::Z),
            ("frame top/hole", f + Vec3::new(0.0, h, w), Vec3::Y),
            // Inside the frame: two bars' walls meet along a concave edge.
            ("frame inner edge", f + Vec3::new(w, w, -0.8), -Vec3::X),
            // The sphere's surface meets the z bar's wall.
            (
                "sphere/cross",
                s + Vec3::new(c, 0.0, z),
                Vec3::new(c, 0.0, z) / r,
            ),
            // The cube's front face meets the z bar's wall, at the cross's corner.
            ("cube/cross corner", cube + Vec3::new(c, c, -ch), -Vec3::Z),
            ("cube/cross", cube + Vec3::new(c, 0.5, -ch), -Vec3::Z),
        ]
    }

    #[test]
    fn normals_at_creases_are_finite_unit_and_outward() {
        for scene in variants() {
            for (name, p, outward) in creases() {
                let sharp = scene.smooth.is_none();
                let d = scene.distance(p);
                // Sharp: on the surface. Smooth: the fillet moves the surface by at most ~k.
                assert!(d.abs() < if sharp { 1e-4 } else { 0.1 }, "{name}: d = {d}");
                for method in [
                    NormalMethod::Central,
                    NormalMethod::Forward,
                    NormalMethod::Tetrahedron,
                ] {
                    let n = normal(&scene, p, method, DEFAULT_NORMAL_STEP, Vec3::ZERO);
                    assert!(n.is_finite(), "{name} {method:?} {:?}: {n}", scene.smooth);
                    assert!(
                        (n.length() - 1.0).abs() < 1e-4,
                        "{name}: |n| = {}",
                        n.length()
                    );
                    assert!(
                        n.dot(outward) > 0.0,
                        "{name} {method:?} {:?}: n = {n}, face normal {outward}",
                        scene.smooth
                    );
                }
            }
        }
    }

    #[test]
    fn the_frame_has_holes_and_the_pairs_follow_the_operator() {
        let s = BooleansScene::default();
        // The frame's centre and the middle of each face are cut away; its corners remain.
        let f = BooleansScene::FRAME_CENTRE;
        assert!(s.frame(f).distance > 0.0);
        assert!(s.frame(f + Vec3::new(0.0, 0.0, -0.9)).distance > 0.0);
        assert!(s.frame(f + Vec3::splat(0.85)).distance < 0.0);
        // Pair 0: the left sphere's far side, the overlap, the right sphere's far side.
        let c = BooleansScene::PAIR_CENTRES[0];
        let ax = BooleansScene::PAIR_AXIS;
        let left = c - ax * 0.9;
        let mid = c;
        let right = c + ax * 0.9;
        let inside = |op, p| BooleansScene::new(op, None, 0.0).pair(p, 0).distance < 0.0;
        assert!(inside(BoolOp::Union, left) && inside(BoolOp::Union, right));
        assert!(inside(BoolOp::Subtract, left) && !inside(BoolOp::Subtract, mid));
        assert!(!inside(BoolOp::Subtract, right));
        assert!(inside(BoolOp::Intersect, mid) && !inside(BoolOp::Intersect, left));
        // The cut face of A − B has B's material.
        let cut_face = c - ax * 0.249;
        let m = BooleansScene::new(BoolOp::Subtract, None, 0.0).pair(cut_face, 0);
        assert_eq!(m.material, BooleansScene::PAIR_B);
        assert_eq!(BoolOp::parse("subtract"), Ok(BoolOp::Subtract));
        assert!(BoolOp::parse("xor").unwrap_err().contains("intersect"));
        assert_eq!(BoolOp::Intersect.next(), BoolOp::Union);
    }

    #[test]
    fn smooth_k_zero_is_the_sharp_scene_and_nothing_is_nan() {
        let sharp = BooleansScene::default();
        for kind in SmoothKind::ALL {
            for op in BoolOp::ALL {
                let zero = BooleansScene::new(op, Some(kind), 0.0);
                let smooth = BooleansScene::new(op, Some(kind), 2.0);
                let sharp = BooleansScene { op, ..sharp };
                for i in 0..500 {
                    let t = i as f32 * 0.37;
                    let p = Vec3::new(
                        4.0 * t.sin(),
                        2.0 + 2.0 * (1.3 * t).cos(),
                        3.0 * (0.7 * t).sin(),
                    );
                    assert_eq!(zero.sample(p), sharp.sample(p), "{kind:?} {op:?} at {p}");
                    assert!(smooth.distance(p).is_finite());
                }
            }
        }
        assert!(BooleansScene::scene(BooleansScene::default())
            .validate()
            .is_ok());
    }
}
