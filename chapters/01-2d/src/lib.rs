//! Chapter 1, slide ③ "Grundlagen in 2D": signed distance functions and the march, in 2D.
//!
//! The talk's CPU demo (raymarcher-nongl) and a step beyond it: an orbiting circle, a circle
//! at the mouse and a rotating rounded box, joined by `min` (or the smooth union); the field
//! drawn per pixel with iso-lines at integer distances; and one ray marched from the left
//! toward the mouse, a circle of radius `d` drawn at every step, so the audience sees why the
//! march converges and why it crawls past a grazing edge. The distance functions, operators
//! and the march are `sdf-core`'s ([`sdf_core::primitives2d`], [`sdf_core::operators`],
//! [`sdf_core::march_2d`]); [`scene`] places the shapes, [`draw`] draws, this file wires flags
//! and keys.

pub mod args;
pub mod draw;
pub mod scene;
pub mod view;

pub use args::{parse_point, Args};

use glam::Vec2;
use sdf_app::{Chapter, Counters, Frame, FrameContext, Key};
use sdf_core::MarchSettings;
use tiny_skia::Pixmap;

use scene::{aim, graze_dir, DemoRay, Scene2d, DEFAULT_K, DEFAULT_TARGET, GRAZE_GAP};
use view::View;

/// Smallest and largest smooth-union width the keys reach.
pub const K_RANGE: (f32, f32) = (0.1, 4.0);
/// How far an arrow key moves the ray start, world units.
pub const START_STEP: f32 = 0.5;

/// The chapter: the 2D scene, its view, the demo ray and the two pixmaps it is drawn into
/// (the field, and the march and text drawn on a transparent layer over it).
pub struct Basics2d {
    /// The scene of the last frame.
    pub scene: Scene2d,
    /// The view (world units per pixel).
    pub view: View,
    /// Start of the demo ray.
    pub start: Vec2,
    /// Fixed ray target (`--target`), or `None` to aim at the mouse circle.
    pub target: Option<Vec2>,
    /// Whether the mouse has been over the window (until then the ray aims at
    /// [`DEFAULT_TARGET`]).
    pub mouse_seen: bool,
    /// Mouse circle centre: the last mouse position, or the `--mouse` point.
    pub mouse: Vec2,
    /// Aim to graze the rounded box instead.
    pub graze: bool,
    /// Smooth union on (`k` is used) or the sharp `min`.
    pub smooth: bool,
    /// Smooth-union width.
    pub k: f32,
    /// March settings of the demo ray (its maximum distance is set per frame: the view edge).
    pub march: MarchSettings,
    /// The demo ray of the last frame.
    pub ray: DemoRay,
    /// Animation time of the last frame, seconds.
    pub time: f32,
    pixmap: Pixmap,
    overlay: Pixmap,
}

impl Basics2d {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Basics2d, String> {
        args.common.validate()?;
        let (w, h) = (args.common.width, args.common.height);
        let pixmap = Pixmap::new(w, h).ok_or_else(|| format!("cannot allocate a {w}x{h} image"))?;
        let overlay = pixmap.clone();
        let view = View::new(w, h);
        if let Some(k) = args.smooth {
            if !(k > 0.0 && k.is_finite()) {
                return Err(format!("--smooth must be a positive width, got {k}"));
            }
        }
        if !view.contains(args.start) {
            let e = view.half_extent();
            return Err(format!(
                "--start {},{} is outside the view (|x| <= {:.2}, |y| <= {:.2})",
                args.start.x, args.start.y, e.x, e.y
            ));
        }
        let march = MarchSettings {
            max_steps: args.max_steps,
            step_factor: args.step_factor,
            max_distance: 1.0,
            ..MarchSettings::default()
        };
        march
            .validate()
            .map_err(|e| format!("--max-steps/--step-factor: {e}"))?;
        let mut chapter = Basics2d {
            scene: Scene2d::at_time(0.0, args.mouse, None),
            view,
            start: args.start,
            target: args.target,
            mouse_seen: false,
            mouse: args.mouse,
            graze: args.graze,
            smooth: args.smooth.is_some(),
            k: args.smooth.unwrap_or(DEFAULT_K),
            march,
            ray: DemoRay::default(),
            time: args.common.time,
            pixmap,
            overlay,
        };
        chapter.update(args.common.time);
        Ok(chapter)
    }

    /// Place the scene at `time` and trace the demo ray (no drawing).
    pub fn update(&mut self, time: f32) {
        self.time = time;
        let k = self.smooth.then_some(self.k);
        self.scene = Scene2d::at_time(time, self.mouse, k);
        let dir = if self.graze {
            graze_dir(&self.scene, self.start, GRAZE_GAP)
        } else {
            aim(
                self.start,
                self.target.unwrap_or(if self.mouse_seen {
                    self.mouse
                } else {
                    DEFAULT_TARGET
                }),
            )
        };
        let settings = MarchSettings {
            max_distance: self.view.exit_distance(self.start, dir),
            ..self.march
        };
        self.ray.trace(&self.scene, self.start, dir, &settings);
    }

    /// The text drawn on the image: the blend, what the march found, where it stopped.
    #[must_use]
    pub fn panel_lines(&self) -> [String; 3] {
        let r = &self.ray.result;
        let blend = if self.smooth {
            format!("smooth k={:.2}", self.k)
        } else {
            "union (min)".to_string()
        };
        let aim = if self.graze { " graze" } else { "" };
        let d = if r.distance.abs() < 5e-5 {
            0.0
        } else {
            r.distance
        };
        [
            format!("{blend}{aim}"),
            format!("{} steps: {}", r.steps, outcome_text(r.outcome)),
            format!("t={:.2} d={:.4}", r.t, d),
        ]
    }

    /// Draw the last traced state and compose it into `frame`. The field (every pixel, in
    /// parallel) and the vector overlay (the march and the panel, tiny-skia, one thread) do
    /// not depend on each other, so they are drawn at the same time: the overlay goes onto a
    /// transparent layer while the field's rows fill the other cores, and the layer is laid
    /// over the field (source-over) as the frame is written.
    fn draw(&mut self, frame: &mut Frame, heat: bool) -> Counters {
        let lines = self.panel_lines();
        let lines = [lines[0].as_str(), &lines[1], &lines[2]];
        let (view, scene, start, ray) = (&self.view, &self.scene, self.start, &self.ray);
        let settings = self.march;
        let (field, overlay) = (&mut self.pixmap, &mut self.overlay);
        let (mut counters, ()) = rayon::join(
            || {
                if heat {
                    draw::shade_heat(field.data_mut(), view, scene, start, &settings)
                } else {
                    draw::shade_field(field.data_mut(), view, scene)
                }
            },
            || {
                overlay.fill(tiny_skia::Color::TRANSPARENT);
                draw::draw_march(overlay, view, ray, heat);
                draw::draw_panel(overlay, view, &lines);
            },
        );
        draw::compose_to_frame(&self.pixmap, &self.overlay, &mut frame.pixels);
        counters.primary(&self.ray.result);
        counters
    }

    /// Make the pixmap and view match `frame`; false when no pixmap of that size can be had.
    fn fit(&mut self, frame: &Frame) -> bool {
        if (self.pixmap.width(), self.pixmap.height()) != (frame.width, frame.height) {
            match Pixmap::new(frame.width, frame.height) {
                Some(p) => {
                    self.overlay = p.clone();
                    self.pixmap = p;
                }
                None => return false,
            }
            self.view = View::new(frame.width, frame.height);
            self.start = self.view.clamp(self.start, 0.0);
        }
        frame.pixels.len() == self.pixmap.pixels().len()
    }
}

impl Chapter for Basics2d {
    fn name(&self) -> &str {
        "ch01-2d"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "mouse: moves the big circle; the ray aims at it",
            "S: union (min) / smooth union",
            "+ / -: smooth-union width k",
            "G: aim the ray to graze the rounded box",
            "arrows: move the ray's start",
            "H: heat map: steps from the start to every pixel",
        ]
    }

    fn has_heat_map(&self) -> bool {
        true
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if !self.fit(frame) {
            frame.pixels.fill(0);
            return Counters::default();
        }
        if let Some((x, y)) = ctx.mouse {
            let p = self.view.to_world(x, y);
            if p.is_finite() {
                self.mouse = p;
                self.mouse_seen = true;
            }
        }
        self.update(ctx.time);
        self.draw(frame, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let step = match key {
            Key::Left => Vec2::NEG_X,
            Key::Right => Vec2::X,
            Key::Up => Vec2::Y,
            Key::Down => Vec2::NEG_Y,
            _ => Vec2::ZERO,
        };
        match key {
            Key::S => self.smooth = !self.smooth,
            Key::G => self.graze = !self.graze,
            Key::Equal | Key::NumPadPlus => self.k = (self.k * 1.25).min(K_RANGE.1),
            Key::Minus | Key::NumPadMinus => self.k = (self.k / 1.25).max(K_RANGE.0),
            Key::Left | Key::Right | Key::Up | Key::Down => {
                self.start = self.view.clamp(self.start + START_STEP * step, 0.0);
            }
            _ => return None,
        }
        self.update(self.time);
        Some(self.status())
    }

    fn status(&self) -> String {
        let blend = if self.smooth {
            format!("smooth k={:.2}", self.k)
        } else {
            "union".to_string()
        };
        let aim = if self.graze { " | graze" } else { "" };
        let r = &self.ray.result;
        let s = if r.steps == 1 { "" } else { "s" };
        format!(
            "{blend}{aim} | {} step{s} {}",
            r.steps,
            outcome_text(r.outcome)
        )
    }
}

/// An outcome as the panel and the status line spell it.
#[must_use]
pub fn outcome_text(o: sdf_core::Outcome) -> &'static str {
    match o {
        sdf_core::Outcome::StepLimit => "out of steps",
        o => o.name(),
    }
}

#[cfg(test)]
mod tests;
