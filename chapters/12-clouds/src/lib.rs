//! Chapter 12, the outlook "Aussicht auf Teil 2": *volumetrische Effekte: z.B. Wolken*.
//!
//! A layer of fbm clouds in a box over a meadow, with a tower and a ball reaching into it.
//! Each camera ray first finds the solid (sphere tracing), then marches the medium up to it:
//! Beer-Lambert absorption, a light march toward the sun per sample (self-shadowing) and the
//! Henyey-Greenstein phase; the solid shows through, dimmed by the transmittance. The
//! technique is `sdf_core::volume` ([`sdf_core::volume::VolumeShader`]), the scene
//! `sdf_core::scenes::CloudsScene`. Keys: A adaptive / fixed steps, +/- step size, U/J
//! density up / down, L light march on/off, V clouds on/off.

use clap::Parser;
use sdf_app::{render_shader, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scene::Scene;
use sdf_core::scenes::CloudsScene;
use sdf_core::volume::{Volume, VolumeShader};
use sdf_core::volume_x8::Lattice;
use sdf_core::OrbitCamera;

/// Smallest and largest step the flag accepts and the keys reach.
pub const STEP_RANGE: (f32, f32) = (0.02, 2.0);
/// Largest density the flag accepts and the keys reach.
pub const MAX_DENSITY: f32 = 50.0;

/// Flags of `ch12-clouds`.
#[derive(Parser, Clone, Debug)]
#[command(name = "ch12-clouds", about = "Chapter 12: volumetric clouds")]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Step along camera rays inside the clouds, in [0.02, 2] (+/- change it).
    #[arg(long, default_value_t = CloudsScene::volume(0.0).step, allow_negative_numbers = true)]
    pub step: f32,
    /// Fixed steps everywhere in the box instead of jumping through empty space (key A).
    #[arg(long)]
    pub fixed: bool,
    /// Cloud density scale, in [0, 50] (U/J change it).
    #[arg(long, default_value_t = CloudsScene::volume(0.0).density, allow_negative_numbers = true)]
    pub density: f32,
    /// No light march toward the sun: the clouds do not shadow themselves (key L).
    #[arg(long)]
    pub no_light_march: bool,
    /// No clouds at all: the plain scene, zero volume work (key V).
    #[arg(long)]
    pub no_clouds: bool,
}

/// The chapter: the scene, its orbit, and the volume settings (kept while clouds are off).
pub struct Demo {
    /// The scene; `effects.volume` is the clouds when on.
    pub scene: Scene<CloudsScene>,
    /// The orbit.
    pub orbit: OrbitCamera,
    /// The cloud settings (the wind offset follows the frame's time).
    pub volume: Volume,
    /// Clouds on.
    pub clouds_on: bool,
    /// The clouds' lattice values over the box, kept between frames (the fast path's noise
    /// corners; filled again when the wind moves the box's cells).
    pub lattice: Lattice,
}

impl Demo {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if !(args.step >= STEP_RANGE.0 && args.step <= STEP_RANGE.1) {
            return Err(format!(
                "--step must be a number in [{}, {}], got {}",
                STEP_RANGE.0, STEP_RANGE.1, args.step
            ));
        }
        if !(args.density >= 0.0 && args.density <= MAX_DENSITY) {
            return Err(format!(
                "--density must be a number in [0, {MAX_DENSITY}], got {}",
                args.density
            ));
        }
        let volume = Volume {
            step: args.step,
            adaptive: !args.fixed,
            density: args.density,
            light_march: !args.no_light_march,
            ..CloudsScene::volume(args.common.time)
        };
        let mut d = Demo {
            scene: CloudsScene::scene(None),
            orbit: CloudsScene::orbit(),
            volume,
            clouds_on: !args.no_clouds,
            lattice: Lattice::default(),
        };
        d.sync(args.common.time);
        d.scene.validate()?;
        d.scene.effects.validate_part2()?;
        Ok(d)
    }

    /// Put the settings (and the wind at `time`) into the scene.
    fn sync(&mut self, time: f32) {
        let wind = CloudsScene::volume(time).field;
        self.volume.field = wind;
        self.scene.effects.volume = self.clouds_on.then_some(self.volume);
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch12-clouds"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "A: adaptive / fixed steps",
            "+ / -: step size",
            "U / J: density up / down",
            "L: light march (self-shadowing) on/off",
            "V: clouds on/off",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        self.sync(ctx.time);
        if let Some(v) = &self.scene.effects.volume {
            self.lattice.fill(v);
        }
        let shader = VolumeShader::with_lattice(&self.scene, &self.lattice);
        render_shader(frame, &shader, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let v = &mut self.volume;
        match key {
            Key::A => v.adaptive = !v.adaptive,
            Key::Equal | Key::NumPadPlus => v.step = (v.step * 1.25).min(STEP_RANGE.1),
            Key::Minus | Key::NumPadMinus => v.step = (v.step / 1.25).max(STEP_RANGE.0),
            Key::U => v.density = (v.density * 1.25).clamp(0.05, MAX_DENSITY),
            Key::J => v.density /= 1.25,
            Key::L => v.light_march = !v.light_march,
            Key::V => self.clouds_on = !self.clouds_on,
            _ => return None,
        }
        // The field keeps the wind of the last frame; the next frame moves it on.
        self.scene.effects.volume = self.clouds_on.then_some(self.volume);
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.scene.march)
    }

    fn status(&self) -> String {
        if !self.clouds_on {
            return "clouds off".to_string();
        }
        let v = &self.volume;
        format!(
            "{} step {:.3} | density {:.2} | light march {}",
            if v.adaptive { "adaptive" } else { "fixed" },
            v.step,
            v.density,
            if v.light_march { "on" } else { "off" }
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch12-clouds"], flags].concat()))
    }

    #[test]
    fn keys_change_the_volume() {
        let mut d = demo(&[]).unwrap();
        assert_eq!(
            d.status(),
            "adaptive step 0.200 | density 2.00 | light march on"
        );
        d.key(Key::A);
        d.key(Key::Equal);
        d.key(Key::U);
        d.key(Key::L);
        let v = d.scene.effects.volume.unwrap();
        assert!(!v.adaptive && !v.light_march);
        assert!((v.step - 0.25).abs() < 1e-6 && (v.density - 2.5).abs() < 1e-6);
        for _ in 0..40 {
            d.key(Key::Minus);
        }
        assert_eq!(d.volume.step, STEP_RANGE.0);
        d.key(Key::J);
        assert!((d.volume.density - 2.0).abs() < 1e-6);
        d.key(Key::V);
        assert_eq!(d.scene.effects.volume, None);
        assert_eq!(d.status(), "clouds off");
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        for (flags, word) in [
            (&["--step", "0"][..], "--step"),
            (&["--step", "nan"][..], "--step"),
            (&["--step", "5"][..], "--step"),
            (&["--density", "-1"][..], "--density"),
            (&["--density", "inf"][..], "--density"),
        ] {
            assert!(demo(flags).err().unwrap().contains(word), "{flags:?}");
        }
        let d = demo(&["--fixed", "--no-light-march", "--no-clouds"]).unwrap();
        assert!(!d.volume.adaptive && !d.volume.light_march && !d.clouds_on);
    }
}
