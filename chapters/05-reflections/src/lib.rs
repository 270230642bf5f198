//! Chapter 5, slide ⑧ "Spieglein, Spieglein an der Wand": reflections in the mirror room.
//!
//! The slide's reflection (reflect V about N, march again from an offset point, modulate by the
//! material's reflectivity), with N bounces (keys +/-) that stop early once the remaining
//! weight is negligible, and optional Fresnel (key F). The room's walls are rounded cubes
//! repeated over space (`sdf_core::operators::op_repeat`). The reflection loop lives in
//! `sdf_core::render::SceneShader::radiance`.

use clap::Parser;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scene::{Scene, MAX_BOUNCES};
use sdf_core::scenes::MirrorRoom;
use sdf_core::OrbitCamera;

/// Flags of `ch05-reflections`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch05-reflections",
    about = "Chapter 5: reflections in the mirror room"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Reflection bounces after the primary hit (keys +/-).
    #[arg(long, default_value_t = 2)]
    pub bounces: u32,
    /// Scale reflectivity by Fresnel-Schlick (key F).
    #[arg(long)]
    pub fresnel: bool,
}

/// The chapter: the mirror room and its orbit.
pub struct Demo {
    /// The scene (its time is set every frame).
    pub scene: Scene<MirrorRoom>,
    /// The orbit.
    pub orbit: OrbitCamera,
}

impl Demo {
    /// Build the chapter from its flags.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if args.bounces > MAX_BOUNCES {
            return Err(format!(
                "--bounces must be at most {MAX_BOUNCES}, got {}",
                args.bounces
            ));
        }
        let mut scene = MirrorRoom::scene(args.common.time, args.bounces);
        scene.effects.reflections.fresnel = args.fresnel;
        scene.validate()?;
        Ok(Demo {
            scene,
            orbit: MirrorRoom::orbit(),
        })
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch05-reflections"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec!["+ / -: reflection bounces", "F: Fresnel on / off"]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        self.scene.sdf.time = ctx.time;
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        render_scene(frame, &self.scene, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let r = &mut self.scene.effects.reflections;
        match key {
            Key::Equal | Key::NumPadPlus => r.bounces = (r.bounces + 1).min(MAX_BOUNCES),
            Key::Minus | Key::NumPadMinus => r.bounces = r.bounces.saturating_sub(1),
            Key::F => r.fresnel = !r.fresnel,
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
        let r = &self.scene.effects.reflections;
        format!(
            "{} bounces{}",
            r.bounces,
            if r.fresnel { " | fresnel" } else { "" }
        )
    }
}
