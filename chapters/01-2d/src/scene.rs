//! The chapter's scene: three shapes in world units, and the demo ray marched through them.
//!
//! World units: the view is [`VIEW_WIDTH`] units wide (its height follows the image's aspect
//! ratio), y up, the origin in the middle. The distance functions, the operators and the march
//! are `sdf-core`'s; this module only places the shapes and aims the ray.

use std::f32::consts::{PI, TAU};

use glam::{Mat2, Vec2};
use sdf_core::operators::{op_smooth_union, op_union};
use sdf_core::primitives2d::{rotate_2d, sd_circle, sd_round_box_2d};
use sdf_core::{march_2d, MarchResult, MarchSettings, Outcome};

/// Width of the view in world units; the height follows the aspect ratio.
pub const VIEW_WIDTH: f32 = 16.0;
/// Radius of the orbiting circle (the talk's 1.25).
pub const ORBIT_CIRCLE_RADIUS: f32 = 1.25;
/// Centre of the orbit the small circle follows.
pub const ORBIT_CENTRE: Vec2 = Vec2::new(-2.0, 1.6);
/// Radius of that orbit.
pub const ORBIT_RADIUS: f32 = 3.0;
/// Angular speed of the orbit in radians per second.
pub const ORBIT_SPEED: f32 = 0.7;
/// Radius of the circle at the mouse (the talk's 2).
pub const MOUSE_CIRCLE_RADIUS: f32 = 2.0;
/// Where the mouse circle sits when there is no mouse (PNG output), unless `--mouse` says.
pub const DEFAULT_MOUSE: Vec2 = Vec2::new(-2.0, 1.6);
/// Centre of the rotating rounded box.
pub const BOX_CENTRE: Vec2 = Vec2::new(4.5, -1.8);
/// Half extents of the rounded box.
pub const BOX_HALF: Vec2 = Vec2::new(1.7, 0.8);
/// Corner radius of the rounded box.
pub const BOX_ROUND: f32 = 0.35;
/// Angle of the box at time 0, radians.
pub const BOX_ANGLE0: f32 = 0.25;
/// Rotation speed of the box in radians per second.
pub const BOX_SPEED: f32 = 0.3;
/// Default start of the demo ray (the left side of the view).
pub const DEFAULT_START: Vec2 = Vec2::new(-7.2, -3.4);
/// Where the ray aims until the mouse is seen (PNG output), unless `--target` says.
pub const DEFAULT_TARGET: Vec2 = Vec2::new(3.2, -1.0);
/// Gap the grazing ray (key G) leaves between itself and the rounded box, world units.
pub const GRAZE_GAP: f32 = 0.04;
/// Default width `k` of the smooth union.
pub const DEFAULT_K: f32 = 1.0;

/// The scene at one moment: where the shapes are and how they are combined.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scene2d {
    orbit: Vec2,
    mouse: Vec2,
    box_centre: Vec2,
    box_angle: f32,
    /// Rotation by `-box_angle`: `rotate_2d(p, -box_angle)` with the sine and cosine taken
    /// once per frame instead of once per pixel.
    box_inverse: Mat2,
    smooth_k: Option<f32>,
}

impl Scene2d {
    /// A scene with the circles at `orbit` and `mouse`, the box at `box_centre` turned by
    /// `box_angle` radians; `smooth_k` `None` joins them by `min`, `Some(k)` smoothly.
    #[must_use]
    pub fn new(
        orbit: Vec2,
        mouse: Vec2,
        box_centre: Vec2,
        box_angle: f32,
        smooth_k: Option<f32>,
    ) -> Scene2d {
        Scene2d {
            orbit,
            mouse,
            box_centre,
            box_angle,
            box_inverse: Mat2::from_angle(-box_angle),
            smooth_k,
        }
    }

    /// The scene at `time` seconds with the mouse circle at `mouse`.
    #[must_use]
    pub fn at_time(time: f32, mouse: Vec2, smooth_k: Option<f32>) -> Scene2d {
        let a = ORBIT_SPEED * time;
        let orbit = ORBIT_CENTRE + ORBIT_RADIUS * Vec2::new(a.cos(), a.sin());
        let angle = BOX_ANGLE0 + BOX_SPEED * time;
        Scene2d::new(orbit, mouse, BOX_CENTRE, angle, smooth_k)
    }

    /// Centre of the orbiting circle.
    #[must_use]
    pub fn orbit(&self) -> Vec2 {
        self.orbit
    }

    /// Centre of the mouse circle.
    #[must_use]
    pub fn mouse(&self) -> Vec2 {
        self.mouse
    }

    /// Centre of the rounded box.
    #[must_use]
    pub fn box_centre(&self) -> Vec2 {
        self.box_centre
    }

    /// Rotation of the rounded box (radians, counter-clockwise).
    #[must_use]
    pub fn box_angle(&self) -> f32 {
        self.box_angle
    }

    /// `None`: sharp union (`min`); `Some(k)`: smooth union of width `k`.
    #[must_use]
    pub fn smooth_k(&self) -> Option<f32> {
        self.smooth_k
    }

    /// Distance to the rounded box alone.
    #[inline]
    #[must_use]
    pub fn box_distance(&self, p: Vec2) -> f32 {
        // Rotating the point by -angle rotates the shape by +angle.
        let local = self.box_inverse * (p - self.box_centre);
        sd_round_box_2d(local, BOX_HALF, BOX_ROUND)
    }

    /// Signed distance to the whole scene: negative inside, zero on the outline.
    #[inline]
    #[must_use]
    pub fn distance(&self, p: Vec2) -> f32 {
        let orbit = sd_circle(p - self.orbit, ORBIT_CIRCLE_RADIUS);
        let mouse = sd_circle(p - self.mouse, MOUSE_CIRCLE_RADIUS);
        let rbox = self.box_distance(p);
        match self.smooth_k {
            None => op_union(op_union(orbit, mouse), rbox),
            Some(k) => op_smooth_union(op_smooth_union(orbit, mouse, k), rbox, k),
        }
    }

    /// Corners of the box before rounding (half extents `BOX_HALF - BOX_ROUND`), in world units.
    #[must_use]
    pub fn box_inner_corners(&self) -> [Vec2; 4] {
        let h = BOX_HALF - Vec2::splat(BOX_ROUND);
        [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)].map(|(sx, sy)| {
            self.box_centre + rotate_2d(Vec2::new(sx * h.x, sy * h.y), self.box_angle)
        })
    }
}

/// Unit direction from `start` toward `target` (`+x` when they coincide).
#[must_use]
pub fn aim(start: Vec2, target: Vec2) -> Vec2 {
    (target - start).try_normalize().unwrap_or(Vec2::X)
}

/// Wrap an angle into `[-π, π)`.
fn wrap(a: f32) -> f32 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Direction from `start` whose line passes the rounded box at a distance of `gap`, on the
/// box's left-hand side as seen from `start` (above it, from the default start).
///
/// The rounded box is the unrounded box grown by `BOX_ROUND`, so the line must pass every
/// inner corner `c` at a perpendicular distance of at least `BOX_ROUND + gap`: with `c - start`
/// at angle `φ` and length `L`, that is `θ >= φ + asin((BOX_ROUND + gap) / L)`; the grazing
/// direction is the largest of these. A start too close to the box aims at its centre.
#[must_use]
pub fn graze_dir(scene: &Scene2d, start: Vec2, gap: f32) -> Vec2 {
    let to_box = scene.box_centre() - start;
    let reference = to_box.y.atan2(to_box.x);
    let reach = BOX_ROUND + gap.max(0.0);
    let mut best = f32::NEG_INFINITY;
    for c in scene.box_inner_corners() {
        let v = c - start;
        let len = v.length();
        if len <= reach || !len.is_finite() {
            return aim(start, scene.box_centre());
        }
        best = best.max(wrap(v.y.atan2(v.x) - reference) + (reach / len).asin());
    }
    let theta = reference + best;
    Vec2::new(theta.cos(), theta.sin())
}

/// The demo ray and every step of its march (kept across frames so tracing does not allocate).
#[derive(Clone, Debug, PartialEq)]
pub struct DemoRay {
    /// Where the ray starts.
    pub start: Vec2,
    /// Its unit direction.
    pub dir: Vec2,
    /// Every march step as `(t, d)`: position along the ray and distance there.
    pub steps: Vec<(f32, f32)>,
    /// How the march ended.
    pub result: MarchResult,
}

impl Default for DemoRay {
    fn default() -> Self {
        DemoRay {
            start: DEFAULT_START,
            dir: Vec2::X,
            steps: Vec::new(),
            result: MarchResult {
                outcome: Outcome::Miss,
                t: 0.0,
                steps: 0,
                evals: 0,
                distance: f32::MAX,
            },
        }
    }
}

impl DemoRay {
    /// March `scene` from `start` along the unit `dir`, recording every step.
    pub fn trace(&mut self, scene: &Scene2d, start: Vec2, dir: Vec2, settings: &MarchSettings) {
        self.start = start;
        self.dir = dir;
        self.steps.clear();
        let steps = &mut self.steps;
        self.result = march_2d(
            |p| scene.distance(p),
            start,
            dir,
            settings,
            |t, d| steps.push((t, d)),
        );
    }

    /// The point where the march stopped.
    #[must_use]
    pub fn end(&self) -> Vec2 {
        self.start + self.dir * self.result.t
    }
}
