//! Chapter 8's scene (part 2, "Krümmung/Faltung/Wiederholung vom Raum"): one operator on
//! space at a time, over a floor.
//!
//! [`DomainMode`] picks the operator: infinite and limited repetition, mirroring, the
//! tetrahedral fold (a Sierpinski tetrahedron), polar repetition, twist and bend (operators
//! in [`crate::domain`]). Twist and bend are not distance-preserving: their distance is
//! divided by the Lipschitz constant **measured** over the region where it is used
//! ([`DomainScene::measured_lipschitz`]), unless the correction is switched off to show what
//! goes wrong.

use glam::{BVec3, Vec2, Vec3};

use crate::accel::{Aabb, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::domain::{
    dom_bend, dom_twist, estimate_lipschitz, op_fold_tetra, op_mirror, op_polar, op_repeat,
    op_repeat_limited, repeat_cell,
};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::packet::{
    dom_bend_x8, dom_twist_x8, op_fold_tetra_x8, op_mirror_x8, op_polar_x8, op_repeat_limited_x8,
    op_repeat_x8, repeat_cell_x8, sd_box_x8, sd_capped_cylinder_x8, sd_capsule_x8, sd_plane_x8,
    sd_round_box_x8, sd_sphere_x8, SampleX8, Vec3x8, F8, LANES,
};
use crate::primitives::{
    sd_box, sd_capped_cylinder, sd_capsule, sd_plane, sd_round_box, sd_sphere,
};
use crate::scene::{Effects, Light, Material, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};
use wide::CmpGt;

/// Which operator on space the scene shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum DomainMode {
    /// Infinite repetition of a sphere on the floor (`op_repeat`).
    Repeat,
    /// 5 × 5 pillars (`op_repeat_limited`).
    RepeatLimited,
    /// An arm and a ball mirrored in x and z (`op_mirror`).
    Mirror,
    /// A Sierpinski tetrahedron: five tetrahedral folds and scalings (`op_fold_tetra`).
    Fold,
    /// Eight blocks around the y axis (`op_polar`).
    Polar,
    /// A twisted column (`dom_twist`): not a distance.
    Twist,
    /// A bent plank (`dom_bend`): not a distance.
    Bend,
}

impl DomainMode {
    /// All modes, in the order keys 1-7 select them.
    pub const ALL: [DomainMode; 7] = [
        DomainMode::Repeat,
        DomainMode::RepeatLimited,
        DomainMode::Mirror,
        DomainMode::Fold,
        DomainMode::Polar,
        DomainMode::Twist,
        DomainMode::Bend,
    ];

    /// The command-line name.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            DomainMode::Repeat => "repeat",
            DomainMode::RepeatLimited => "repeat-limited",
            DomainMode::Mirror => "mirror",
            DomainMode::Fold => "fold",
            DomainMode::Polar => "polar",
            DomainMode::Twist => "twist",
            DomainMode::Bend => "bend",
        }
    }

    /// Parse a command-line name; the error lists the known names.
    pub fn parse(name: &str) -> Result<DomainMode, String> {
        Self::ALL.into_iter().find(|m| m.name() == name).ok_or_else(|| {
            format!(
                "unknown domain operator `{name}` (repeat, repeat-limited, mirror, fold, polar, twist, bend)"
            )
        })
    }

    /// Whether the operator stretches space (twist, bend), so the distance needs correcting.
    #[must_use]
    pub const fn distorts(self) -> bool {
        matches!(self, DomainMode::Twist | DomainMode::Bend)
    }

    /// The default strength `k` of twist (radians per unit height) and bend (radians per unit
    /// length); ignored by the other modes.
    #[must_use]
    pub const fn default_strength(self) -> f32 {
        match self {
            DomainMode::Bend => 0.6,
            _ => 3.0,
        }
    }
}

/// The domain-operators scene.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DomainScene {
    /// The operator shown.
    pub mode: DomainMode,
    /// Twist or bend strength `k`.
    pub strength: f32,
    /// Divide the distorted distance by the measured Lipschitz constant.
    pub corrected: bool,
    /// The measured Lipschitz constant of the distorted object (1 for the isometries).
    pub lipschitz: f32,
}

impl Default for DomainScene {
    fn default() -> Self {
        DomainScene::new(
            DomainMode::Twist,
            DomainMode::Twist.default_strength(),
            true,
        )
    }
}

impl DomainScene {
    /// Material id of the floor.
    pub const FLOOR: MaterialId = 1;
    /// Material id of the objects.
    pub const OBJECT: MaterialId = 2;
    /// Material id of the second colour (alternate cells, the mirrored ball).
    pub const ACCENT: MaterialId = 3;
    /// Beyond this distance from an object's bounding shape, that shape's distance stands in.
    pub const BOUNDING_MARGIN: f32 = 0.5;
    /// Centre of the twisted column and of the bent plank.
    pub const CENTRE: Vec3 = Vec3::new(0.0, 1.4, 0.0);
    /// Half extents of the twisted column.
    pub const COLUMN_HALF: Vec3 = Vec3::new(0.45, 1.3, 0.45);
    /// Half extents of the bent plank.
    pub const PLANK_HALF: Vec3 = Vec3::new(1.7, 0.14, 0.45);
    /// Safety margin on the measured Lipschitz constant, for peaks between the samples.
    pub const LIPSCHITZ_MARGIN: f32 = 1.05;
    /// Samples of the Lipschitz measurement.
    pub const LIPSCHITZ_SAMPLES: u32 = 20_000;
    /// Largest strength accepted.
    pub const MAX_STRENGTH: f32 = 4.0;

    /// The scene showing `mode` with strength `k`, its Lipschitz constant measured now.
    #[must_use]
    pub fn new(mode: DomainMode, strength: f32, corrected: bool) -> DomainScene {
        let mut s = DomainScene {
            mode,
            strength,
            corrected,
            lipschitz: 1.0,
        };
        if mode.distorts() && strength > 0.0 {
            s.lipschitz = (s.measured_lipschitz(Self::LIPSCHITZ_SAMPLES, 0x5EED)
                * Self::LIPSCHITZ_MARGIN)
                .max(1.0);
        }
        s
    }

    /// The distorted object's raw distance (twist or bend, not divided by anything), relative
    /// to [`Self::CENTRE`]; `None` for the other modes.
    #[inline]
    #[must_use]
    pub fn raw_distorted(&self, q: Vec3) -> Option<f32> {
        match self.mode {
            DomainMode::Twist => Some(sd_box(dom_twist(q, self.strength), Self::COLUMN_HALF)),
            DomainMode::Bend => Some(sd_box(dom_bend(q, self.strength), Self::PLANK_HALF)),
            _ => None,
        }
    }

    /// The exact distance to a shape containing the distorted object (relative to
    /// [`Self::CENTRE`]): the column's cylinder, or the plank's cylinder around z (bending
    /// rotates about z, so radii from the z axis are kept).
    #[inline]
    #[must_use]
    pub fn distorted_bound(&self, q: Vec3) -> f32 {
        match self.mode {
            DomainMode::Bend => {
                let h = Self::PLANK_HALF;
                sd_capped_cylinder(Vec3::new(q.x, q.z, q.y), Vec2::new(h.x, h.y).length(), h.z)
            }
            _ => {
                let h = Self::COLUMN_HALF;
                sd_capped_cylinder(q, Vec2::new(h.x, h.z).length(), h.y)
            }
        }
    }

    /// The largest gradient of the raw distorted distance found at `samples` seeded points
    /// within [`Self::BOUNDING_MARGIN`] of its bounding shape, where the scene uses it.
    #[must_use]
    pub fn measured_lipschitz(&self, samples: u32, seed: u64) -> f32 {
        let reach = Vec3::splat(Self::PLANK_HALF.x + Self::BOUNDING_MARGIN + 0.1)
            .max(Self::COLUMN_HALF + Self::BOUNDING_MARGIN + 0.1);
        estimate_lipschitz(
            |q| self.raw_distorted(q).unwrap_or(0.0),
            -reach,
            reach,
            samples,
            seed,
            |q| self.distorted_bound(q) <= Self::BOUNDING_MARGIN,
        )
    }

    /// The distorted object's distance as the scene uses it (relative to [`Self::CENTRE`]):
    /// farther than [`Self::BOUNDING_MARGIN`] from the bounding shape, the bound's (exact)
    /// distance; nearer, `max(bound, raw / L)` when corrected (the larger of two lower bounds
    /// is one, and continuous at the switch), `max(bound, raw)` when not.
    #[inline]
    #[must_use]
    pub fn distorted(&self, q: Vec3) -> f32 {
        let bound = self.distorted_bound(q);
        if bound > Self::BOUNDING_MARGIN {
            return bound;
        }
        let raw = self.raw_distorted(q).unwrap_or(bound);
        if self.corrected {
            bound.max(raw / self.lipschitz)
        } else {
            bound.max(raw)
        }
    }

    fn objects(&self, p: Vec3) -> Sample {
        match self.mode {
            DomainMode::Repeat => {
                let period = Vec3::new(1.6, 0.0, 1.6);
                let q = p - Vec3::new(0.0, 0.45, 0.0);
                let cell = repeat_cell(q, period);
                let id = if (cell.x + cell.z).rem_euclid(2.0) < 0.5 {
                    Self::OBJECT
                } else {
                    Self::ACCENT
                };
                Sample::new(sd_sphere(op_repeat(q, period), 0.45), id)
            }
            DomainMode::RepeatLimited => {
                let q = p - Vec3::new(0.0, 0.7, 0.0);
                let b = sd_box(q, Vec3::new(2.7, 0.7, 2.7));
                if b > Self::BOUNDING_MARGIN {
                    return Sample::new(b, Self::OBJECT);
                }
                let r = op_repeat_limited(q, Vec3::new(1.2, 0.0, 1.2), Vec3::new(2.0, 0.0, 2.0));
                Sample::new(
                    sd_round_box(r, Vec3::new(0.2, 0.6, 0.2), 0.08),
                    Self::OBJECT,
                )
            }
            DomainMode::Mirror => {
                let q = op_mirror(p, BVec3::new(true, false, true));
                let arm = sd_capsule(q, Vec3::new(0.0, 0.3, 0.0), Vec3::new(1.3, 1.6, 0.7), 0.18);
                let ball = sd_sphere(q - Vec3::new(1.3, 1.6, 0.7), 0.4);
                let foot = sd_sphere(q - Vec3::new(1.5, 0.35, 1.5), 0.35);
                Sample::new(arm, Self::OBJECT).union(Sample::new(ball.min(foot), Self::ACCENT))
            }
            DomainMode::Fold => {
                let c = Vec3::new(0.0, 1.25, 0.0);
                let bound = sd_sphere(p - c, 2.3);
                if bound > Self::BOUNDING_MARGIN {
                    return Sample::new(bound, Self::OBJECT);
                }
                // z ← fold(z) · 2 − (1, 1, 1) five times: each fold is an isometry, each
                // scaling by 2 is undone by halving the distance.
                const SIZE: f32 = 1.3;
                let mut z = (p - c) / SIZE;
                for _ in 0..5 {
                    z = op_fold_tetra(z) * 2.0 - Vec3::ONE;
                }
                let d = sd_sphere(z, 1.0) * SIZE / 32.0;
                Sample::new(d, Self::ACCENT)
            }
            DomainMode::Polar => {
                let q = p - Vec3::new(0.0, 0.6, 0.0);
                let bound = sd_capped_cylinder(q, 2.1, 0.6);
                if bound > Self::BOUNDING_MARGIN {
                    return Sample::new(bound, Self::OBJECT);
                }
                let r = op_polar(q, 8);
                let block = sd_round_box(
                    r - Vec3::new(1.6, 0.0, 0.0),
                    Vec3::new(0.3, 0.5, 0.14),
                    0.05,
                );
                let column = sd_capped_cylinder(q, 0.35, 0.6);
                Sample::new(block, Self::OBJECT).union(Sample::new(column, Self::ACCENT))
            }
            DomainMode::Twist | DomainMode::Bend => {
                Sample::new(self.distorted(p - Self::CENTRE), Self::OBJECT)
            }
        }
    }

    /// [`Self::distorted`] in SIMD lanes, bit-equal lane by lane: the bound everywhere, the
    /// raw distance (its `sin_cos` per lane) only where some lane is near the bound.
    #[inline(always)]
    fn distorted_x8(&self, q: Vec3x8) -> F8 {
        let bound = match self.mode {
            DomainMode::Bend => {
                let h = Self::PLANK_HALF;
                let swapped = Vec3x8 {
                    x: q.x,
                    y: q.z,
                    z: q.y,
                };
                sd_capped_cylinder_x8(swapped, Vec2::new(h.x, h.y).length(), h.z)
            }
            _ => {
                let h = Self::COLUMN_HALF;
                sd_capped_cylinder_x8(q, Vec2::new(h.x, h.z).length(), h.y)
            }
        };
        let far = bound.cmp_gt(F8::splat(Self::BOUNDING_MARGIN));
        let near = !(far.move_mask() as u32) & 0xFF;
        if near == 0 {
            return bound;
        }
        let raw = match self.mode {
            DomainMode::Twist => sd_box_x8(dom_twist_x8(q, self.strength, near), Self::COLUMN_HALF),
            DomainMode::Bend => sd_box_x8(dom_bend_x8(q, self.strength, near), Self::PLANK_HALF),
            _ => bound,
        };
        let d = if self.corrected {
            bound.fast_max(raw / F8::splat(self.lipschitz))
        } else {
            bound.fast_max(raw)
        };
        far.blend(bound, d)
    }

    /// `objects` in SIMD lanes, bit-equal lane by lane; the material ids only when `IDS`
    /// (infinite repetition's alternating colours are worked out per lane).
    #[inline(always)]
    fn objects_x8<const IDS: bool>(&self, p: Vec3x8) -> SampleX8 {
        let margin = F8::splat(Self::BOUNDING_MARGIN);
        match self.mode {
            DomainMode::Repeat => {
                let period = Vec3::new(1.6, 0.0, 1.6);
                let q = p - Vec3::new(0.0, 0.45, 0.0);
                let d = sd_sphere_x8(op_repeat_x8(q, period), 0.45);
                let mut s = SampleX8::new(d, Self::OBJECT);
                if IDS {
                    let cell = repeat_cell_x8(q, period);
                    let sum = (cell.x + cell.z).to_array();
                    s.material = F8::from(std::array::from_fn::<f32, LANES, _>(|i| {
                        f32::from(if sum[i].rem_euclid(2.0) < 0.5 {
                            Self::OBJECT
                        } else {
                            Self::ACCENT
                        })
                    }));
                }
                s
            }
            DomainMode::RepeatLimited => {
                let q = p - Vec3::new(0.0, 0.7, 0.0);
                let b = sd_box_x8(q, Vec3::new(2.7, 0.7, 2.7));
                let far = b.cmp_gt(margin);
                let bound = SampleX8::new(b, Self::OBJECT);
                if far.all() {
                    return bound;
                }
                let r = op_repeat_limited_x8(q, Vec3::new(1.2, 0.0, 1.2), Vec3::new(2.0, 0.0, 2.0));
                let d = sd_round_box_x8(r, Vec3::new(0.2, 0.6, 0.2), 0.08);
                bound.or_near(far, SampleX8::new(d, Self::OBJECT))
            }
            DomainMode::Mirror => {
                let q = op_mirror_x8(p, BVec3::new(true, false, true));
                let arm =
                    sd_capsule_x8(q, Vec3::new(0.0, 0.3, 0.0), Vec3::new(1.3, 1.6, 0.7), 0.18);
                let ball = sd_sphere_x8(q - Vec3::new(1.3, 1.6, 0.7), 0.4);
                let foot = sd_sphere_x8(q - Vec3::new(1.5, 0.35, 1.5), 0.35);
                SampleX8::new(arm, Self::OBJECT)
                    .union(SampleX8::new(ball.fast_min(foot), Self::ACCENT))
            }
            DomainMode::Fold => {
                let c = Vec3::new(0.0, 1.25, 0.0);
                let b = sd_sphere_x8(p - c, 2.3);
                let far = b.cmp_gt(margin);
                let bound = SampleX8::new(b, Self::OBJECT);
                if far.all() {
                    return bound;
                }
                const SIZE: f32 = 1.3;
                let size = F8::splat(SIZE);
                let q = p - c;
                let mut z = Vec3x8 {
                    x: q.x / size,
                    y: q.y / size,
                    z: q.z / size,
                };
                for _ in 0..5 {
                    z = op_fold_tetra_x8(z) * F8::splat(2.0) - Vec3::ONE;
                }
                let d = sd_sphere_x8(z, 1.0) * size / F8::splat(32.0);
                bound.or_near(far, SampleX8::new(d, Self::ACCENT))
            }
            DomainMode::Polar => {
                let q = p - Vec3::new(0.0, 0.6, 0.0);
                let b = sd_capped_cylinder_x8(q, 2.1, 0.6);
                let far = b.cmp_gt(margin);
                let bound = SampleX8::new(b, Self::OBJECT);
                if far.all() {
                    return bound;
                }
                let r = op_polar_x8(q, 8);
                let block = sd_round_box_x8(
                    r - Vec3::new(1.6, 0.0, 0.0),
                    Vec3::new(0.3, 0.5, 0.14),
                    0.05,
                );
                let column = sd_capped_cylinder_x8(q, 0.35, 0.6);
                let near =
                    SampleX8::new(block, Self::OBJECT).union(SampleX8::new(column, Self::ACCENT));
                bound.or_near(far, near)
            }
            DomainMode::Twist | DomainMode::Bend => {
                SampleX8::new(self.distorted_x8(p - Self::CENTRE), Self::OBJECT)
            }
        }
    }

    /// `sample` in SIMD lanes (the floor, then the mode's object).
    #[inline(always)]
    fn sample_x8<const IDS: bool>(&self, p: Vec3x8) -> SampleX8 {
        SampleX8::new(sd_plane_x8(p, 0.0), Self::FLOOR).union(self.objects_x8::<IDS>(p))
    }

    /// The default view: from the front right, above, the object in the middle.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(2.7, 3.3, -5.0), Vec3::new(0.0, 1.3, 0.0), 1.5)
    }

    /// [`Self::orbit`] as a camera.
    #[must_use]
    pub fn camera() -> Camera {
        Self::orbit()
            .camera()
            .expect("the default orbit is a valid camera")
    }

    /// The materials by id (0 unused): a light floor, copper objects, a teal accent.
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::new(1.0, 0.0, 1.0)),
            Material::matte(Vec3::new(0.55, 0.52, 0.48)),
            Material::glossy(Vec3::new(0.80, 0.38, 0.16), 40.0),
            Material::glossy(Vec3::new(0.12, 0.50, 0.55), 40.0),
        ]
    }

    /// The lit scene: one directional light with improved soft shadows, Blinn-Phong.
    #[must_use]
    pub fn scene(sdf: DomainScene) -> Scene<DomainScene> {
        Scene {
            sdf,
            materials: Self::materials(),
            lights: vec![Light::directional(
                Vec3::new(-0.5, 0.8, -0.35),
                Vec3::ONE,
                2.4,
                Shadows::Improved { k: 12.0 },
            )],
            camera: Self::camera(),
            march: MarchSettings {
                max_distance: 60.0,
                max_steps: 200,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Central,
            effects: Effects {
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::splat(0.06),
                vignette: Some(0.2),
                shadow_steps: 96,
                ..Effects::default()
            },
        }
    }
}

impl Sdf for DomainScene {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        Sample::new(sd_plane(p, 0.0), Self::FLOOR).union(self.objects(p))
    }

    const SIMD: bool = true;

    /// Every mode in SIMD lanes, bit-equal to `distance` (`packet::lane_mismatch` checks it).
    #[inline]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        self.sample_x8::<false>(p).distance
    }

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; LANES] {
        self.sample_x8::<true>(p).materials()
    }

    /// The floor `y = 0` and a box around each mode's object (for infinite repetition, the
    /// slab of heights the spheres fill: unbounded in x and z).
    #[inline]
    fn layout(&self) -> Option<Layout> {
        let around = |c: Vec3, h: Vec3| Aabb::new(c - h, c + h);
        let bounds = match self.mode {
            DomainMode::Repeat => Aabb::new(
                Vec3::new(f32::NEG_INFINITY, 0.0, f32::NEG_INFINITY),
                Vec3::new(f32::INFINITY, 0.9, f32::INFINITY),
            ),
            DomainMode::RepeatLimited => around(Vec3::new(0.0, 0.7, 0.0), Vec3::new(2.7, 0.7, 2.7)),
            DomainMode::Mirror => around(Vec3::new(0.0, 1.0, 0.0), Vec3::new(1.85, 1.0, 1.85)),
            DomainMode::Fold => around(Vec3::new(0.0, 1.25, 0.0), Vec3::splat(2.3)),
            DomainMode::Polar => around(Vec3::new(0.0, 0.6, 0.0), Vec3::new(2.1, 0.6, 2.1)),
            DomainMode::Twist => {
                let h = Self::COLUMN_HALF;
                let r = Vec2::new(h.x, h.z).length();
                around(Self::CENTRE, Vec3::new(r, h.y, r))
            }
            DomainMode::Bend => {
                let h = Self::PLANK_HALF;
                let r = Vec2::new(h.x, h.y).length();
                around(Self::CENTRE, Vec3::new(r, r, h.z))
            }
        };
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
    fn layout_is_a_bound_in_every_mode() {
        let region = Aabb::new(Vec3::new(-6.0, -1.0, -6.0), Vec3::new(6.0, 6.0, 6.0));
        for mode in DomainMode::ALL {
            for corrected in [true, false] {
                let scene = DomainScene::new(mode, mode.default_strength(), corrected);
                let layout = scene.layout().unwrap();
                // The fold's field is a loose bound near its fractal (distance / 32 per
                // level): what must hold is that no surface lies outside the box, so its
                // field is allowed to fall to a quarter of the distance to the box.
                let slack = if mode == DomainMode::Fold { 4.0 } else { 1.0 };
                assert_eq!(
                    layout_violation(&scene, &layout, region, 100_000, slack),
                    None,
                    "{mode:?} corrected={corrected}"
                );
            }
        }
    }
}

#[cfg(test)]
mod packet_tests {
    use super::*;

    #[test]
    fn packet_form_equals_scalar_in_every_mode() {
        let region = Aabb::new(Vec3::new(-4.0, -0.5, -4.0), Vec3::new(4.0, 4.0, 4.0));
        // Near the objects too, where the bounds switch to the exact fields.
        let near = Aabb::new(Vec3::new(-2.5, -0.1, -2.5), Vec3::new(2.5, 3.0, 2.5));
        for mode in DomainMode::ALL {
            for corrected in [true, false] {
                let scene = DomainScene::new(mode, mode.default_strength(), corrected);
                for r in [region, near] {
                    let mismatch = crate::packet::lane_mismatch(&scene, r, 3000);
                    assert_eq!(mismatch, None, "{mode:?} corrected={corrected}");
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_and_only_twist_and_bend_are_corrected() {
        for m in DomainMode::ALL {
            assert_eq!(DomainMode::parse(m.name()), Ok(m));
            let s = DomainScene::new(m, m.default_strength(), true);
            if m.distorts() {
                assert!(s.lipschitz > 1.2, "{m:?}: {}", s.lipschitz);
            } else {
                assert_eq!(s.lipschitz, 1.0);
            }
            assert!(DomainScene::scene(s).validate().is_ok());
        }
        assert!(DomainMode::parse("warp").unwrap_err().contains("twist"));
    }

    #[test]
    fn the_measured_constant_is_below_the_analytic_bound() {
        use crate::domain::{bend_lipschitz_bound, twist_lipschitz_bound};
        let t = DomainScene::new(DomainMode::Twist, 2.0, true);
        let r = Vec2::new(0.45, 0.45).length() + DomainScene::BOUNDING_MARGIN;
        let measured = t.lipschitz / DomainScene::LIPSCHITZ_MARGIN;
        assert!(
            measured <= twist_lipschitz_bound(2.0, r) * 1.01,
            "{measured}"
        );
        let b = DomainScene::new(DomainMode::Bend, 0.6, true);
        let r = Vec2::new(1.7, 0.14).length() + DomainScene::BOUNDING_MARGIN;
        let measured = b.lipschitz / DomainScene::LIPSCHITZ_MARGIN;
        assert!(
            measured <= bend_lipschitz_bound(0.6, r) * 1.01,
            "{measured}"
        );
    }

    #[test]
    fn every_mode_has_its_object_and_finite_distances() {
        for m in DomainMode::ALL {
            let s = DomainScene::new(m, m.default_strength(), true);
            let mut inside = 0;
            for i in 0..4000 {
                let t = i as f32 * 0.731;
                let p = Vec3::new(
                    2.5 * t.sin(),
                    0.05 + 1.4 * (1.0 + (1.7 * t).cos()),
                    2.5 * (1.3 * t).cos(),
                );
                let d = s.distance(p);
                assert!(d.is_finite(), "{m:?} at {p}");
                inside += usize::from(d < 0.0 && s.sample(p).material != DomainScene::FLOOR);
            }
            assert!(inside > 0, "{m:?}: no object found");
        }
    }
}
