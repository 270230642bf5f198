//! Chapter 4, slide ⑦ "Licht & Schatten" ("Mehr Schatten als Licht"): hard and soft shadows.
//!
//! The slide's hard shadow (march from the hit point toward the light: shadowed if something
//! is nearer than the light), then soft shadows: the classic penumbra estimate `min(k h / t)`
//! and the improved estimate that uses the previous step. Keys 1-4 switch none / hard / soft /
//! improved, +/- change `k`. The shadow functions live in `sdf_core::shadows`.

use clap::Parser;
use glam::Vec3;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scene::{LightKind, Scene, ShadingModel, Shadows};
use sdf_core::scenes::BasicObjects;
use sdf_core::OrbitCamera;

/// Smallest and largest penumbra sharpness `k` the keys reach.
pub const K_RANGE: (f32, f32) = (1.0, 128.0);

/// Flags of `ch04-shadows`.
#[derive(Parser, Clone, Debug)]
#[command(name = "ch04-shadows", about = "Chapter 4: hard and soft shadows")]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Shadow mode: none, hard, soft, improved (keys 1-4).
    #[arg(long, default_value = "improved")]
    pub shadows: String,
    /// Penumbra sharpness k of the soft modes (+/- change it); larger is harder.
    #[arg(long, default_value_t = 8.0)]
    pub k: f32,
}

/// The chapter: the basic objects under one moving point light.
pub struct Demo {
    /// The scene.
    pub scene: Scene<BasicObjects>,
    /// The orbit.
    pub orbit: OrbitCamera,
    /// Penumbra sharpness for the soft modes.
    pub k: f32,
}

impl Demo {
    /// Build the chapter from its flags; a bad mode or `k` is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if !(args.k >= K_RANGE.0 && args.k <= K_RANGE.1) {
            return Err(format!(
                "--k must be in [{}, {}], got {}",
                K_RANGE.0, K_RANGE.1, args.k
            ));
        }
        let shadows =
            Shadows::parse(&args.shadows, args.k).map_err(|e| format!("--shadows: {e}"))?;
        let scene = BasicObjects::scene(ShadingModel::BlinnPhong, shadows);
        scene.validate()?;
        Ok(Demo {
            scene,
            orbit: BasicObjects::orbit(),
            k: args.k,
        })
    }

    /// The shadow mode now used.
    #[must_use]
    pub fn shadows(&self) -> Shadows {
        self.scene.lights[0].shadows
    }

    fn set(&mut self, s: Shadows) {
        self.scene.lights[0].shadows = s;
    }
}

/// Where the light is at time `t`: it swings over the objects so the shadows sweep the floor.
#[must_use]
pub fn light_position(t: f32) -> Vec3 {
    let home = BasicObjects::LIGHT_POSITION;
    let a = 0.6 * (0.4 * t).sin();
    let (s, c) = a.sin_cos();
    Vec3::new(c * home.x - s * home.z, home.y, s * home.x + c * home.z)
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch04-shadows"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "1 none, 2 hard, 3 soft (classic), 4 soft (improved)",
            "+ / -: penumbra sharpness k",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let LightKind::Point { position, .. } = &mut self.scene.lights[0].kind {
            *position = light_position(ctx.time);
        }
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        render_scene(frame, &self.scene, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let k = self.k;
        match key {
            Key::Key1 => self.set(Shadows::None),
            Key::Key2 => self.set(Shadows::Hard),
            Key::Key3 => self.set(Shadows::Soft { k }),
            Key::Key4 => self.set(Shadows::Improved { k }),
            Key::Equal | Key::NumPadPlus | Key::Minus | Key::NumPadMinus => {
                let factor = if matches!(key, Key::Minus | Key::NumPadMinus) {
                    1.0 / 1.25
                } else {
                    1.25
                };
                self.k = (self.k * factor).clamp(K_RANGE.0, K_RANGE.1);
                let k = self.k;
                match self.shadows() {
                    Shadows::Soft { .. } => self.set(Shadows::Soft { k }),
                    Shadows::Improved { .. } => self.set(Shadows::Improved { k }),
                    _ => {}
                }
            }
            _ => return None,
        }
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.scene.march)
    }

    fn status(&self) -> String {
        match self.shadows() {
            Shadows::Soft { k } | Shadows::Improved { k } => {
                format!("{} shadows | k {k:.1}", self.shadows().name())
            }
            s => format!("{} shadows", s.name()),
        }
    }
}
