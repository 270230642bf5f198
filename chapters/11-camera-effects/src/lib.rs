//! Chapter 11, the outlook "Aussicht auf Teil 2": *Tiefenunschärfe / Depth-of-field* and
//! *Überstrahlung / Bloom*, two camera effects.
//!
//! Depth of field: a thin lens of radius `--aperture` focused at `--focus`; every pixel
//! averages `--dof-samples` rays from a golden-angle spiral on the lens (`sdf_core::
//! camera_effects`). Bloom: the linear radiance above `--threshold` is spread by a separable
//! Gaussian and added back (`sdf_core::bloom`). Both are post effects the scene asks for
//! (`Effects::depth_of_field`, `Effects::bloom`); the HDR frame that applies them is
//! [`render::render_effects`]. Keys: D depth of field, +/- aperture, F/N focus farther /
//! nearer, B bloom, T/G threshold up / down.

pub mod render;

use clap::Parser;
use sdf_app::{Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::bloom::Bloom;
use sdf_core::camera_effects::DepthOfField;
use sdf_core::scene::Scene;
use sdf_core::scenes::CameraEffectsScene;
use sdf_core::OrbitCamera;

pub use render::{render_effects, HdrBuffers};

/// Largest aperture the keys reach.
pub const MAX_APERTURE: f32 = 2.0;

/// Flags of `ch11-camera-effects`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch11-camera-effects",
    about = "Chapter 11: depth of field (thin lens) and bloom"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Lens radius in world units; 0 is a pinhole (+/- change it).
    #[arg(long, default_value_t = CameraEffectsScene::DOF.aperture, allow_negative_numbers = true)]
    pub aperture: f32,
    /// Distance of the plane in focus, along the view (F/N move it).
    #[arg(long, default_value_t = CameraEffectsScene::DOF.focus_distance, allow_negative_numbers = true)]
    pub focus: f32,
    /// Rays per pixel on the lens, 1 to 256.
    #[arg(long, default_value_t = CameraEffectsScene::DOF.samples)]
    pub dof_samples: u32,
    /// Start with depth of field off (key D).
    #[arg(long)]
    pub no_dof: bool,
    /// Luminance above which light blooms (T/G change it).
    #[arg(long, default_value_t = CameraEffectsScene::BLOOM.threshold, allow_negative_numbers = true)]
    pub threshold: f32,
    /// Bloom radius (Gaussian sigma) as a fraction of the image height, in (0, 0.25].
    #[arg(long, default_value_t = CameraEffectsScene::BLOOM.radius, allow_negative_numbers = true)]
    pub bloom_radius: f32,
    /// Fraction of the light above the threshold that is spread, in [0, 1].
    #[arg(long, default_value_t = CameraEffectsScene::BLOOM.intensity, allow_negative_numbers = true)]
    pub bloom_intensity: f32,
    /// Start with bloom off (key B).
    #[arg(long)]
    pub no_bloom: bool,
}

/// The chapter: the scene, its orbit, the effect settings (kept while an effect is off) and
/// the HDR buffers.
pub struct Demo {
    /// The scene; its effects say which camera effects are on.
    pub scene: Scene<CameraEffectsScene>,
    /// The orbit.
    pub orbit: OrbitCamera,
    /// Depth-of-field settings (used when on).
    pub dof: DepthOfField,
    /// Bloom settings (used when on).
    pub bloom: Bloom,
    /// Depth of field on.
    pub dof_on: bool,
    /// Bloom on.
    pub bloom_on: bool,
    buffers: HdrBuffers,
}

impl Demo {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        let dof = DepthOfField {
            aperture: args.aperture,
            focus_distance: args.focus,
            samples: args.dof_samples,
        };
        dof.validate().map_err(|e| flag_error(&e))?;
        let bloom = Bloom {
            threshold: args.threshold,
            radius: args.bloom_radius,
            intensity: args.bloom_intensity,
        };
        bloom.validate().map_err(|e| flag_error(&e))?;
        let mut d = Demo {
            scene: CameraEffectsScene::scene(None, None),
            orbit: CameraEffectsScene::orbit(),
            dof,
            bloom,
            dof_on: !args.no_dof,
            bloom_on: !args.no_bloom,
            buffers: HdrBuffers::default(),
        };
        d.sync();
        d.scene.validate()?;
        d.scene.effects.validate_part2()?;
        Ok(d)
    }

    /// Put the settings into the scene's effects.
    fn sync(&mut self) {
        self.scene.effects.depth_of_field = self.dof_on.then_some(self.dof);
        self.scene.effects.bloom = self.bloom_on.then_some(self.bloom);
    }
}

/// Name the command-line flag a settings error is about.
fn flag_error(e: &str) -> String {
    let flag = [
        ("aperture", "--aperture"),
        ("focus", "--focus"),
        ("samples", "--dof-samples"),
        ("threshold", "--threshold"),
        ("radius", "--bloom-radius"),
        ("intensity", "--bloom-intensity"),
    ]
    .iter()
    .find(|(word, _)| e.contains(word))
    .map_or("", |(_, f)| f);
    format!("{flag}: {e}")
}

/// One press of + or − on the aperture: × or ÷ 1.25, from 0 up to 0.02, to 0 below it.
#[must_use]
pub fn step_aperture(a: f32, up: bool) -> f32 {
    let next = if up {
        (a * 1.25).max(0.02)
    } else if a / 1.25 < 0.02 {
        0.0
    } else {
        a / 1.25
    };
    next.clamp(0.0, MAX_APERTURE)
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch11-camera-effects"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "D: depth of field on/off",
            "+ / -: aperture (lens radius)",
            "F / N: focus farther / nearer",
            "B: bloom on/off",
            "T / G: bloom threshold up / down",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        self.sync();
        render_effects(frame, &self.scene, ctx.heat_map, &mut self.buffers)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        match key {
            Key::D => self.dof_on = !self.dof_on,
            Key::Equal | Key::NumPadPlus => {
                self.dof.aperture = step_aperture(self.dof.aperture, true)
            }
            Key::Minus | Key::NumPadMinus => {
                self.dof.aperture = step_aperture(self.dof.aperture, false);
            }
            Key::F => self.dof.focus_distance = (self.dof.focus_distance * 1.1).min(100.0),
            Key::N => self.dof.focus_distance = (self.dof.focus_distance / 1.1).max(0.1),
            Key::B => self.bloom_on = !self.bloom_on,
            Key::T => self.bloom.threshold = (self.bloom.threshold * 1.25).min(100.0),
            Key::G => self.bloom.threshold /= 1.25,
            _ => return None,
        }
        self.sync();
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.scene.march)
    }

    fn status(&self) -> String {
        let dof = if self.dof_on {
            format!(
                "dof a {:.3} f {:.2} x{}",
                self.dof.aperture, self.dof.focus_distance, self.dof.samples
            )
        } else {
            "dof off".to_string()
        };
        let bloom = if self.bloom_on {
            format!("bloom > {:.2}", self.bloom.threshold)
        } else {
            "bloom off".to_string()
        };
        format!("{dof} | {bloom}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from(
            [&["ch11-camera-effects"], flags].concat(),
        ))
    }

    #[test]
    fn keys_toggle_and_change_the_effects() {
        let mut d = demo(&[]).unwrap();
        assert!(d.scene.effects.depth_of_field.is_some() && d.scene.effects.bloom.is_some());
        d.key(Key::D);
        d.key(Key::B);
        assert_eq!(d.scene.effects.depth_of_field, None);
        assert_eq!(d.scene.effects.bloom, None);
        assert_eq!(d.status(), "dof off | bloom off");
        d.key(Key::D);
        let a = d.dof.aperture;
        d.key(Key::Equal);
        assert!((d.dof.aperture - a * 1.25).abs() < 1e-6);
        assert_eq!(
            d.scene.effects.depth_of_field.unwrap().aperture,
            d.dof.aperture
        );
        for _ in 0..60 {
            d.key(Key::Minus);
        }
        assert_eq!(d.dof.aperture, 0.0);
        let f = d.dof.focus_distance;
        d.key(Key::F);
        assert!(d.dof.focus_distance > f);
        d.key(Key::N);
        d.key(Key::N);
        assert!(d.dof.focus_distance < f);
        let t = d.bloom.threshold;
        d.key(Key::T);
        assert!(d.bloom.threshold > t);
        d.key(Key::G);
        d.key(Key::G);
        assert!(d.bloom.threshold < t);
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        for (flags, word) in [
            (&["--aperture", "-0.1"][..], "--aperture"),
            (&["--aperture", "nan"][..], "--aperture"),
            (&["--focus", "0"][..], "--focus"),
            (&["--dof-samples", "0"][..], "--dof-samples"),
            (&["--dof-samples", "300"][..], "--dof-samples"),
            (&["--threshold", "-1"][..], "--threshold"),
            (&["--bloom-radius", "0"][..], "--bloom-radius"),
            (&["--bloom-intensity", "2"][..], "--bloom-intensity"),
        ] {
            let e = demo(flags).err().unwrap();
            assert!(e.contains(word), "{flags:?}: {e}");
        }
        let d = demo(&["--no-dof", "--aperture", "0", "--no-bloom"]).unwrap();
        assert!(!d.dof_on && !d.bloom_on);
    }
}
