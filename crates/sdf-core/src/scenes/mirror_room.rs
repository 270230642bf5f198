//! The talk's mirror room (slide ⑧ "Spieglein, Spieglein an der Wand"): an inside-out box whose
//! walls are covered with repeated rounded cubes, a wobbling sphere, three lights.

use glam::Vec3;

use crate::accel::{Aabb, Ball, EmptySpace, Layout};
use crate::camera::{Camera, OrbitCamera};
use crate::march::MarchSettings;
use crate::normals::NormalMethod;
use crate::operators::{op_intersect, op_repeat};
use crate::packet::{round_x8, sd_box_x8, sd_round_box_x8, Vec3x8, F8, LANES};
use crate::primitives::{sd_box, sd_round_box, sd_sphere};
use crate::scene::{Effects, Light, Material, Reflections, Scene, ShadingModel, Shadows};
use crate::sdf::{MaterialId, Sample, Sdf};
use wide::{CmpGe, CmpLt};

/// The mirror room at animation time `time` (the sphere wobbles).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MirrorRoom {
    /// Animation time in seconds.
    pub time: f32,
}

impl MirrorRoom {
    /// Half extents of the room (walls at ±x, ±y, ±z).
    pub const HALF: Vec3 = Vec3::new(6.0, 4.0, 6.0);
    /// Material id of the walls.
    pub const WALL: u16 = 1;
    /// Material id of the cubes.
    pub const CUBE: u16 = 2;
    /// Material id of the sphere.
    pub const SPHERE: u16 = 3;
    /// Sphere radius before wobbling.
    pub const RADIUS: f32 = 1.7;
    /// Wobble amplitude and spatial frequency; the displacement's gradient is at most
    /// `AMP · FREQ · √3`, so the distance is divided by `1 + AMP · FREQ · √3` to stay a bound.
    pub const AMP: f32 = 0.14;
    /// Spatial frequency of the wobble.
    pub const FREQ: f32 = 3.0;

    /// Materials: walls, cubes, sphere (all reflect a little, the sphere most).
    #[must_use]
    pub fn materials() -> Vec<Material> {
        vec![
            Material::matte(Vec3::ONE),
            Material::glossy(Vec3::splat(0.12), 30.0)
                .with_pbr(0.6, 0.0)
                .with_reflectivity(0.15),
            Material::glossy(Vec3::new(0.22, 0.25, 0.28), 60.0)
                .with_pbr(0.35, 0.0)
                .with_reflectivity(0.35),
            Material::glossy(Vec3::new(0.85, 0.86, 0.9), 120.0)
                .with_pbr(0.1, 1.0)
                .with_reflectivity(0.8),
        ]
    }

    /// The default view from the front of the room.
    #[must_use]
    pub fn orbit() -> OrbitCamera {
        OrbitCamera::from_eye(Vec3::new(0.0, 0.6, -4.6), Vec3::ZERO, 1.2)
    }

    /// The scene at `time` with `bounces` reflection bounces.
    #[must_use]
    pub fn scene(time: f32, bounces: u32) -> Scene<MirrorRoom> {
        let camera: Camera = Self::orbit().camera().expect("valid default orbit");
        Scene {
            sdf: MirrorRoom { time },
            materials: Self::materials(),
            lights: vec![
                Light::point(
                    Vec3::new(-3.5, 3.0, -3.5),
                    Vec3::new(1.0, 0.9, 0.8),
                    1.1,
                    5.0,
                    Shadows::Hard,
                ),
                Light::point(
                    Vec3::new(3.5, 2.5, -2.0),
                    Vec3::new(0.7, 0.8, 1.0),
                    0.6,
                    5.0,
                    Shadows::None,
                ),
                Light::point(
                    Vec3::new(0.0, -3.0, 3.5),
                    Vec3::new(0.9, 0.7, 0.9),
                    0.5,
                    5.0,
                    Shadows::None,
                ),
            ],
            camera,
            march: MarchSettings {
                max_distance: 40.0,
                step_factor: 0.9,
                max_steps: 160,
                ..MarchSettings::default()
            },
            normals: NormalMethod::Tetrahedron,
            effects: Effects {
                shading: ShadingModel::BlinnPhong,
                ambient: Vec3::splat(0.02),
                reflections: Reflections {
                    bounces,
                    fresnel: false,
                    min_weight: 0.02,
                },
                vignette: Some(0.25),
                ..Effects::default()
            },
        }
    }

    /// Centre of the sphere at this time: it bobs gently.
    #[must_use]
    pub fn sphere_centre(&self) -> Vec3 {
        Vec3::new(0.0, 0.3 * (0.7 * self.time).sin(), 0.0)
    }

    /// The room's empty middle: inside the box `HALF - CUBE_TOP - BOX_MARGIN` the walls and
    /// the cubes are farther than that box's boundary, so the only surface there is the
    /// sphere's, inside the ball of radius `RADIUS + AMP` (the wobble moves the surface by at
    /// most `AMP`) grown by [`Self::BALL_MARGIN`].
    ///
    /// Why the cubes stay outside it: the cut keeps a cube only outside `HALF - 0.5`, and the
    /// cubes are centred on the unit lattice with an outer half size of 0.36, so the cubes
    /// centred one unit in from a wall (reaching `0.64` from it) are cut away entirely, and
    /// what is left inside the room are the cubes centred on the wall planes, reaching
    /// [`Self::CUBE_TOP`] from them. (Until the fifth session the box was the cut's own
    /// `HALF - 0.5`: a shadow ray leaving a cube's top face then had to climb another 0.14 to
    /// the box, about ten short steps.)
    #[must_use]
    pub fn empty_middle(&self) -> EmptySpace {
        let inner = Self::HALF - Vec3::splat(Self::CUBE_TOP + Self::BOX_MARGIN);
        EmptySpace {
            room: Aabb::new(-inner, inner),
            ball: Ball {
                centre: self.sphere_centre(),
                radius: Self::RADIUS + Self::AMP + Self::BALL_MARGIN,
            },
            // The wobble moves the surface in by at most `AMP`: the ball `RADIUS - AMP` is
            // solid, and so (by a margin for the march's epsilon and rounding) is this one.
            core: Some(Ball {
                centre: self.sphere_centre(),
                radius: Self::RADIUS - Self::AMP - Self::BALL_MARGIN,
            }),
        }
    }

    /// No point of a unit cell is farther than this from the cell's rounded cube (a corner:
    /// `|(0.5 - 0.28)·(1, 1, 1)| - 0.08 ≈ 0.301`), with room for rounding.
    pub const CUBE_REACH: f32 = 0.31;

    /// How far the cubes reach from their wall into the room: their outer half size.
    pub const CUBE_TOP: f32 = 0.36;

    /// How far inside the cubes' reach [`Self::empty_middle`]'s box stays: a march stops where
    /// the distance is below its epsilon, so up to that far from a surface; the margin holds
    /// every epsilon up to `0.005` (as [`Self::BALL_MARGIN`] does for the sphere), with room for
    /// rounding.
    pub const BOX_MARGIN: f32 = 0.01;

    /// How far the sphere's bounding ball reaches past `RADIUS + AMP`: a march stops where
    /// the (Lipschitz-divided) distance is below its epsilon, up to `epsilon · lipschitz`
    /// outside the surface, so the ball holds every point a march with an epsilon up to
    /// `0.005` can stop at.
    pub const BALL_MARGIN: f32 = 0.01;

    /// The divisor that keeps the wobbling sphere's distance a bound, `1 + AMP · FREQ · √3`.
    #[inline]
    fn lipschitz() -> f32 {
        1.0 + Self::AMP * Self::FREQ * 3f32.sqrt()
    }

    /// The wobble `AMP · sin(FREQ q.x + 1.1 t) · sin(FREQ q.y + 0.7 t) · sin(FREQ q.z + 1.3 t)`
    /// at eight points `q` (relative to the sphere's centre), [`Self::wobble_x8_with`].
    #[inline]
    fn wobble_x8(&self, q: Vec3x8) -> F8 {
        let t = self.time;
        let phase = Vec3::new(1.1 * t, 0.7 * t, 1.3 * t);
        Self::wobble_x8_with(q, Self::AMP, Self::FREQ, phase)
    }

    /// A product-of-sines displacement at eight points,
    /// `amp · sin(freq q.x + phase.x) · sin(freq q.y + phase.y) · sin(freq q.z + phase.z)`,
    /// its gradient at most `amp · freq · √3`. The sines are `wide`'s `f32x8::sin` (a
    /// polynomial, within a few ulps of `f32::sin`) in all eight lanes, clamped to `[-1, 1]`
    /// so that the value stays within `±amp` as computed. [`Self::wobble`] is one lane of it,
    /// so the scalar and the packet forms (and a scene file's `Wobble`) compute the same bits.
    #[inline]
    #[must_use]
    pub fn wobble_x8_with(q: Vec3x8, amp: f32, freq: f32, phase: Vec3) -> F8 {
        let sine = |x: F8, phase: f32| {
            (F8::splat(freq) * x + F8::splat(phase))
                .sin()
                .fast_max(-F8::ONE)
                .fast_min(F8::ONE)
        };
        F8::splat(amp) * sine(q.x, phase.x) * sine(q.y, phase.y) * sine(q.z, phase.z)
    }

    /// [`Self::wobble_x8_with`] at one point.
    #[inline]
    #[must_use]
    pub fn wobble(q: Vec3, amp: f32, freq: f32, phase: Vec3) -> f32 {
        Self::wobble_x8_with(Vec3x8::splat(q), amp, freq, phase).to_array()[0]
    }

    /// [`Sdf::sample`] at eight points: distance and material (as `f32`) per lane, bit for
    /// bit those of `sample`.
    ///
    /// The walls and the shell of cubes are the scalar formulas lane-wise. The wobbling
    /// sphere is the costly part (three `sin`), and most evaluations happen near the walls,
    /// far from it. Its distance is never below `(|q| - R - AMP) / lipschitz` *as computed
    /// in f32* (the wobble is a product of `AMP` and three sines in `[-1, 1]`, and rounding
    /// is monotonic), so where that bound is not below the walls' and cubes' distance the
    /// union keeps theirs and the sphere need not be evaluated: the answer is the same bits.
    /// Where some lane is near it, the sphere is evaluated in all eight lanes at once
    /// ([`Self::wobble_x8`], which `sample` uses too) and kept in the near lanes.
    ///
    /// Deep in the room (`near_walls` at least [`Self::CUBE_REACH`] in every lane) the cubes'
    /// cut `max(cube, near_walls)` is `near_walls` itself, bit for bit: no point of a cell is
    /// farther than `CUBE_REACH` from its cube. And the walls' `-sd_box(p, HALF)` is larger
    /// than `near_walls`, `-sd_box(p, HALF - 0.5)`, so the union keeps the cubes' value. There
    /// the cells and the walls need not be evaluated: rays crossing the room's middle cost a
    /// box distance (and the sphere where it is near).
    #[inline(always)]
    fn sample_x8(&self, p: Vec3x8) -> (F8, F8) {
        let near_walls = -sd_box_x8(p, Self::HALF - Vec3::splat(0.5));
        let cube = F8::splat(f32::from(Self::CUBE));
        let (mut d, mut id) = if near_walls.cmp_ge(F8::splat(Self::CUBE_REACH)).move_mask() == 0xff
        {
            (near_walls, cube)
        } else {
            let walls = -sd_box_x8(p, Self::HALF);
            // `op_repeat(p, 1)`: `p - 1 · round(p / 1)` is `p - round(p)` exactly.
            let cell = Vec3x8 {
                x: p.x - round_x8(p.x),
                y: p.y - round_x8(p.y),
                z: p.z - round_x8(p.z),
            };
            let cubes = sd_round_box_x8(cell, Vec3::splat(Self::CUBE_TOP), 0.08);
            let cubes = cubes.fast_max(near_walls);
            let nearer = cubes.cmp_lt(walls);
            (
                nearer.blend(cubes, walls),
                nearer.blend(cube, F8::splat(f32::from(Self::WALL))),
            )
        };
        let centre = self.sphere_centre();
        let q = p - centre;
        let lipschitz = F8::splat(Self::lipschitz());
        let base = q.length() - F8::splat(Self::RADIUS);
        let bound = (base - F8::splat(Self::AMP)) / lipschitz;
        let near = bound.cmp_lt(d).move_mask() as u32;
        if near != 0 {
            let sphere = (base + self.wobble_x8(q)) / lipschitz;
            let sphere = bound.cmp_lt(d).blend(sphere, F8::splat(f32::MAX));
            let nearer = sphere.cmp_lt(d);
            d = nearer.blend(sphere, d);
            id = nearer.blend(F8::splat(f32::from(Self::SPHERE)), id);
        }
        (d, id)
    }
}

impl Sdf for MirrorRoom {
    #[inline]
    fn distance(&self, p: Vec3) -> f32 {
        self.sample(p).distance
    }

    #[inline]
    fn sample(&self, p: Vec3) -> Sample {
        // Inside-out box: positive inside the room, the walls are its boundary.
        let walls = -sd_box(p, Self::HALF);
        // Rounded cubes on a unit grid, kept only in the layer next to the walls; their
        // centres lie on the wall planes, so half of each cube sticks out into the room.
        let cubes = sd_round_box(op_repeat(p, Vec3::ONE), Vec3::splat(Self::CUBE_TOP), 0.08);
        let near_walls = -sd_box(p, Self::HALF - Vec3::splat(0.5));
        let cubes = op_intersect(cubes, near_walls);
        // The wobbling sphere: displaced, then scaled by its Lipschitz bound.
        let q = p - self.sphere_centre();
        let t = self.time;
        let wobble = Self::wobble(
            q,
            Self::AMP,
            Self::FREQ,
            Vec3::new(1.1 * t, 0.7 * t, 1.3 * t),
        );
        let lipschitz = Self::lipschitz();
        let sphere = (sd_sphere(q, Self::RADIUS) + wobble) / lipschitz;
        Sample::new(walls, Self::WALL)
            .union(Sample::new(cubes, Self::CUBE))
            .union(Sample::new(sphere, Self::SPHERE))
    }

    /// The room is solid outside its walls, so no box bounds it the way a layout means (with
    /// nothing outside): the layout's box is all of space, and the saving is the empty middle
    /// ([`Self::empty_middle`]), which rays cross without an evaluation.
    #[inline]
    fn layout(&self) -> Option<Layout> {
        Some(Layout {
            floor: None,
            bounds: Aabb::new(Vec3::splat(-f32::MAX), Vec3::splat(f32::MAX)),
        })
    }

    #[inline]
    fn empty_space(&self) -> Option<EmptySpace> {
        Some(self.empty_middle())
    }

    const SIMD: bool = true;

    #[inline(always)]
    fn distance_x8(&self, p: Vec3x8) -> F8 {
        self.sample_x8(p).0
    }

    #[inline]
    fn material_x8(&self, p: Vec3x8) -> [MaterialId; LANES] {
        self.sample_x8(p).1.to_array().map(|x| x as MaterialId)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accel::{empty_space_violation, layout_violation};
    use crate::packet::lane_mismatch;

    #[test]
    fn the_empty_middle_holds_no_surface_but_the_sphere() {
        let lipschitz = MirrorRoom::lipschitz();
        let settings = MirrorRoom::scene(0.0, 2).march;
        for time in [0.0, 1.0, 2.7, 13.0] {
            let room = MirrorRoom { time };
            let space = room.empty_middle();
            // Inside the cut's box `HALF - 0.5` the field itself reaches the box's boundary.
            let mut cut = space;
            let inner = MirrorRoom::HALF - Vec3::splat(0.5);
            cut.room = Aabb::new(-inner, inner);
            assert_eq!(
                empty_space_violation(&room, &cut, 200_000, lipschitz),
                None,
                "at {time}"
            );
            // Between it and the cubes' tops the field is the cut (a bound, smaller than the
            // way to the cubes), so there the claim is checked as skipping uses it: no march
            // from inside the box stops before it leaves the box or meets the ball.
            assert_eq!(
                space.march_violation(&room, 5_000, &settings),
                None,
                "at {time}"
            );
            // The checks can fail: a room reaching into the cubes, or only past their tops; a
            // ball too small.
            let mut wide = cut;
            wide.room = wide.room.grown(0.2);
            assert!(empty_space_violation(&room, &wide, 200_000, lipschitz).is_some());
            for grow in [0.2, 0.02] {
                let mut wide = space;
                wide.room = wide.room.grown(grow);
                let found = wide.march_violation(&room, 5_000, &settings);
                assert!(found.is_some(), "grown by {grow} at {time}");
            }
            // The sphere's core is solid, and a core as large as the sphere is not.
            assert_eq!(
                space.core_violation(&room, 200_000, 1e-3),
                None,
                "at {time}"
            );
            let mut big = space;
            big.core = big.core.map(|c| Ball {
                radius: MirrorRoom::RADIUS,
                ..c
            });
            assert!(big.core_violation(&room, 200_000, 1e-3).is_some());
            let mut small = space;
            small.ball.radius = MirrorRoom::RADIUS;
            assert!(empty_space_violation(&room, &small, 200_000, lipschitz).is_some());
            assert!(small.march_violation(&room, 5_000, &settings).is_some());
        }
        // The layout's box is all of space: nothing can lie outside it.
        let layout = MirrorRoom::default().layout().unwrap();
        let region = Aabb::new(-MirrorRoom::HALF * 2.0, MirrorRoom::HALF * 2.0);
        assert_eq!(
            layout_violation(&MirrorRoom::default(), &layout, region, 10_000, 1.0),
            None
        );
    }

    #[test]
    fn packet_form_equals_sample_bit_for_bit() {
        for time in [0.0, 1.0, 2.7, 13.0] {
            let room = MirrorRoom { time };
            // The whole room, a little beyond its walls, and the sphere's neighbourhood.
            let all = Aabb::new(-MirrorRoom::HALF - 0.5, MirrorRoom::HALF + 0.5);
            assert_eq!(lane_mismatch(&room, all, 20_000), None, "room at {time}");
            // Around where the cells and walls are skipped (`CUBE_REACH` inside the cut).
            let deep = MirrorRoom::HALF - Vec3::splat(0.5 + MirrorRoom::CUBE_REACH - 0.2);
            assert_eq!(
                lane_mismatch(&room, Aabb::new(-deep, deep), 100_000),
                None,
                "deep in the room at {time}"
            );
            let r = MirrorRoom::RADIUS + 2.0 * MirrorRoom::AMP;
            let c = room.sphere_centre();
            let sphere = Aabb::new(c - Vec3::splat(r), c + Vec3::splat(r));
            assert_eq!(
                lane_mismatch(&room, sphere, 20_000),
                None,
                "sphere at {time}"
            );
        }
    }

    #[test]
    fn skipping_pieces_share_one_step_budget() {
        use crate::accel::{march_x8_skipping, sample_points};
        use crate::march::Outcome;
        use crate::packet::{Vec3x8, F8};
        let room = MirrorRoom::default();
        let space = room.empty_middle();
        let inner = Aabb::new(-MirrorRoom::HALF * 0.9, MirrorRoom::HALF * 0.9);
        let mut point = sample_points(inner, 0x2545_f491);
        let generous = MarchSettings {
            max_steps: 4096,
            ..MirrorRoom::scene(0.0, 1).march
        };
        let mut limited = 0;
        for _ in 0..300 {
            let o: [Vec3; 8] = std::array::from_fn(|_| point());
            let d: [Vec3; 8] =
                std::array::from_fn(|i| (point() - o[i] + Vec3::splat(1e-3)).normalize());
            let (o, d) = (Vec3x8::from_lanes(&o), Vec3x8::from_lanes(&d));
            let (start, end) = (F8::splat(0.01), F8::splat(60.0));
            let free = march_x8_skipping(&room, &space, o, d, start, end, 0xff, &generous);
            for budget in [3, 8, 20, 45] {
                let settings = MarchSettings {
                    max_steps: budget,
                    ..generous
                };
                let got = march_x8_skipping(&room, &space, o, d, start, end, 0xff, &settings);
                for (i, (g, f)) in got.results.iter().zip(&free.results).enumerate() {
                    assert!(g.steps <= budget, "lane {i}: {} steps of {budget}", g.steps);
                    if f.steps <= budget {
                        assert_eq!(g, f, "lane {i} within the budget {budget}");
                    } else {
                        assert_eq!(
                            (g.outcome, g.steps),
                            (Outcome::StepLimit, budget),
                            "lane {i} past the budget {budget}"
                        );
                        limited += 1;
                    }
                }
            }
        }
        // The budget did bind (the test can fail), across pieces as well as within one.
        assert!(limited > 100, "{limited}");
    }
    #[test]
    fn rays_through_the_core_are_blocked_as_the_march_finds_them() {
        use crate::accel::{march_x8_skipping, sample_points};
        use crate::march::Outcome;
        use crate::packet::{march_x8_between, Vec3x8, F8};
        let settings = MirrorRoom::scene(0.0, 2).march;
        let mut blocked = 0;
        for time in [0.0, 2.7] {
            let room = MirrorRoom { time };
            let space = room.empty_middle();
            let core = space.core.unwrap();
            let inner = Aabb::new(-MirrorRoom::HALF * 0.9, MirrorRoom::HALF * 0.9);
            let mut point = sample_points(inner, 0x5bd1_e995);
            let mut near_core = sample_points(
                Aabb::new(
                    core.centre - Vec3::splat(1.6),
                    core.centre + Vec3::splat(1.6),
                ),
                0x1656_67b1,
            );
            for _ in 0..400 {
                // From outside the ball toward a point near the core, on to twice as far.
                let o: [Vec3; 8] = std::array::from_fn(|_| loop {
                    let p = point();
                    if !space.ball.contains(p) {
                        break p;
                    }
                });
                let aim: [Vec3; 8] = std::array::from_fn(|_| near_core());
                let d: [Vec3; 8] = std::array::from_fn(|i| (aim[i] - o[i]).normalize());
                let end: [f32; 8] = std::array::from_fn(|i| 2.0 * (aim[i] - o[i]).length());
                let (o, d, end) = (
                    Vec3x8::from_lanes(&o),
                    Vec3x8::from_lanes(&d),
                    F8::from(end),
                );
                let start = F8::splat(0.01);
                let got = march_x8_skipping(&room, &space, o, d, start, end, 0xff, &settings);
                let all = march_x8_between(&room, o, d, start, end, 0xff, &settings);
                for (g, a) in got.results.iter().zip(&all.results) {
                    if g.outcome == Outcome::Hit && g.steps == 0 {
                        // Skipped as blocked: the march through it is blocked too.
                        blocked += 1;
                        assert!(matches!(a.outcome, Outcome::Hit | Outcome::Inside), "{a:?}");
                    }
                }
            }
        }
        assert!(blocked > 1000, "{blocked}");
    }
}
