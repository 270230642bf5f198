//! Chapter 9, part 2 "Kontaktschatten/Ambient Occlusion": iq's ambient occlusion from a few
//! distance samples along the normal.
//!
//! Objects rest on a floor in the corner of two walls, lit mostly by a sky-coloured ambient
//! term. A toggles the occlusion of that term, +/- change the sample count, V shows the
//! occlusion alone. The estimate lives in `sdf_core::occlusion`, the scene in
//! `sdf_core::scenes::OcclusionScene`; the render plan runs it only when the scene's
//! `Effects::ambient_occlusion` asks for it.

use clap::Parser;
use sdf_app::{
    render_scene, render_shader, Chapter, CommonArgs, Counters, Frame, FrameContext, Key,
};
use sdf_core::occlusion::{AmbientOcclusion, AoView, MAX_AO_SAMPLES};
use sdf_core::scene::Scene;
use sdf_core::scenes::OcclusionScene;
use sdf_core::OrbitCamera;

/// Flags of `ch09-occlusion`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch09-occlusion",
    about = "Chapter 9: ambient occlusion along the normal (contact shadows)"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Render without ambient occlusion (key A).
    #[arg(long)]
    pub no_ao: bool,
    /// Samples along the normal, 1 to 64 (+/- change it).
    #[arg(long, default_value_t = OcclusionScene::AO.samples)]
    pub samples: u32,
    /// Distance between the samples, in (0, 1].
    #[arg(long, default_value_t = OcclusionScene::AO.step, allow_negative_numbers = true)]
    pub step: f32,
    /// Strength k of the occlusion, in [0, 20].
    #[arg(long, default_value_t = OcclusionScene::AO.strength, allow_negative_numbers = true)]
    pub strength: f32,
    /// Show the occlusion alone, as a grey image (key V).
    #[arg(long)]
    pub ao_only: bool,
}

/// The chapter: the occlusion scene, its orbit and the AO settings.
pub struct Demo {
    /// The scene; `effects.ambient_occlusion` is `Some(settings)` while AO is on.
    pub scene: Scene<OcclusionScene>,
    /// The settings, kept while AO is off.
    pub ao: AmbientOcclusion,
    /// Show the occlusion alone.
    pub ao_only: bool,
    /// The orbit.
    pub orbit: OrbitCamera,
}

impl Demo {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if args.samples == 0 || args.samples > MAX_AO_SAMPLES {
            return Err(format!(
                "--samples must be in 1..={MAX_AO_SAMPLES}, got {}",
                args.samples
            ));
        }
        if !(args.step > 0.0 && args.step <= 1.0) {
            return Err(format!("--step must be in (0, 1], got {}", args.step));
        }
        if !(args.strength >= 0.0 && args.strength <= 20.0) {
            return Err(format!(
                "--strength must be in [0, 20], got {}",
                args.strength
            ));
        }
        let ao = AmbientOcclusion {
            samples: args.samples,
            step: args.step,
            strength: args.strength,
        };
        let scene = OcclusionScene::scene((!args.no_ao).then_some(ao));
        scene.validate()?;
        Ok(Demo {
            scene,
            ao,
            ao_only: args.ao_only,
            orbit: OcclusionScene::orbit(),
        })
    }

    /// Whether the scene asks for ambient occlusion now.
    #[must_use]
    pub fn ao_on(&self) -> bool {
        self.scene.effects.ambient_occlusion.is_some()
    }

    fn apply(&mut self, on: bool) {
        self.scene.effects.ambient_occlusion = on.then_some(self.ao);
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch09-occlusion"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "A: ambient occlusion on/off",
            "+ / -: AO samples along the normal",
            "V: show the occlusion alone",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        if self.ao_only {
            let view = AoView {
                scene: &self.scene,
                ao: self.ao,
            };
            render_shader(frame, &view, ctx.heat_map)
        } else {
            render_scene(frame, &self.scene, ctx.heat_map)
        }
    }

    fn key(&mut self, key: Key) -> Option<String> {
        match key {
            Key::A => {
                let on = !self.ao_on();
                self.apply(on);
            }
            Key::Equal | Key::NumPadPlus => {
                self.ao.samples = (self.ao.samples + 1).min(MAX_AO_SAMPLES);
                self.apply(self.ao_on());
            }
            Key::Minus | Key::NumPadMinus => {
                self.ao.samples = self.ao.samples.saturating_sub(1).max(1);
                self.apply(self.ao_on());
            }
            Key::V => self.ao_only = !self.ao_only,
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
        format!(
            "AO {} | {} samples, step {:.2}, strength {:.1}{}",
            if self.ao_on() { "on" } else { "off" },
            self.ao.samples,
            self.ao.step,
            self.ao.strength,
            if self.ao_only { " | AO only" } else { "" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch09-occlusion"], flags].concat()))
    }

    #[test]
    fn keys_toggle_ao_change_samples_and_the_view() {
        let mut d = demo(&[]).unwrap();
        assert_eq!(d.status(), "AO on | 5 samples, step 0.10, strength 2.5");
        d.key(Key::A);
        assert!(!d.ao_on());
        d.key(Key::Equal);
        assert_eq!(d.ao.samples, 6);
        assert!(!d.ao_on(), "+ keeps AO off");
        d.key(Key::A);
        assert_eq!(d.scene.effects.ambient_occlusion.unwrap().samples, 6);
        for _ in 0..10 {
            d.key(Key::Minus);
        }
        assert_eq!(d.ao.samples, 1);
        for _ in 0..100 {
            d.key(Key::NumPadPlus);
        }
        assert_eq!(d.ao.samples, MAX_AO_SAMPLES);
        d.key(Key::V);
        assert!(d.status().ends_with("AO only"));
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        for (flag, bad) in [
            ("--samples", "0"),
            ("--samples", "65"),
            ("--step", "0"),
            ("--step", "nan"),
            ("--step", "2"),
            ("--strength", "-1"),
            ("--strength", "inf"),
        ] {
            assert!(
                demo(&[flag, bad]).err().unwrap().contains(flag),
                "{flag} {bad}"
            );
        }
        let d = demo(&["--no-ao", "--samples", "12", "--ao-only"]).unwrap();
        assert!(!d.ao_on() && d.ao_only && d.ao.samples == 12);
    }
}
