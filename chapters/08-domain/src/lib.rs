//! Chapter 8, part 2 "Krümmung/Faltung/Wiederholung vom Raum": operators on space.
//!
//! One operator at a time over a floor: infinite and limited repetition, mirroring, the
//! tetrahedral fold (a Sierpinski tetrahedron), polar repetition, twist and bend. Twist and
//! bend stretch space, so their distance is divided by its measured Lipschitz constant; L
//! switches that off to show the overshoot, H (the runtime's heat map) shows the price. The
//! operators live in `sdf_core::domain`, the scene in `sdf_core::scenes::DomainScene`.

use clap::Parser;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scene::Scene;
use sdf_core::scenes::{DomainMode, DomainScene};
use sdf_core::OrbitCamera;

/// Flags of `ch08-domain`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch08-domain",
    about = "Chapter 8: repetition, mirroring, folding, twist and bend of space"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Operator on space: repeat, repeat-limited, mirror, fold, polar, twist, bend (keys 1-7).
    #[arg(long, default_value = "twist")]
    pub mode: String,
    /// Twist or bend strength k in radians per unit, in [0, 4] (default 3 for twist, 0.6 for
    /// bend; +/- change it).
    #[arg(long, allow_negative_numbers = true)]
    pub strength: Option<f32>,
    /// Do not divide the twisted or bent distance by its Lipschitz constant (key L).
    #[arg(long)]
    pub uncorrected: bool,
}

/// The chapter: the domain scene and its orbit.
pub struct Demo {
    /// The scene; its `sdf` holds the mode, strength and correction.
    pub scene: Scene<DomainScene>,
    /// The orbit.
    pub orbit: OrbitCamera,
}

impl Demo {
    /// Build the chapter from its flags; a bad mode or strength is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        let mode = DomainMode::parse(&args.mode).map_err(|e| format!("--mode: {e}"))?;
        let strength = args.strength.unwrap_or(mode.default_strength());
        if !(strength.is_finite() && (0.0..=DomainScene::MAX_STRENGTH).contains(&strength)) {
            return Err(format!(
                "--strength must be a finite number in [0, {}], got {strength}",
                DomainScene::MAX_STRENGTH
            ));
        }
        let scene = DomainScene::scene(DomainScene::new(mode, strength, !args.uncorrected));
        scene.validate()?;
        Ok(Demo {
            scene,
            orbit: DomainScene::orbit(),
        })
    }

    /// The mode, strength, correction and measured constant now shown.
    #[must_use]
    pub fn state(&self) -> DomainScene {
        self.scene.sdf
    }

    fn rebuild(&mut self, mode: DomainMode, strength: f32, corrected: bool) {
        self.scene.sdf = DomainScene::new(mode, strength, corrected);
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch08-domain"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "1 repeat, 2 repeat-limited, 3 mirror, 4 fold, 5 polar, 6 twist, 7 bend",
            "L: Lipschitz correction of twist and bend on/off",
            "+ / -: twist or bend strength k",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        render_scene(frame, &self.scene, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let s = self.state();
        let modes = [
            Key::Key1,
            Key::Key2,
            Key::Key3,
            Key::Key4,
            Key::Key5,
            Key::Key6,
            Key::Key7,
        ];
        if let Some(i) = modes.iter().position(|&k| k == key) {
            let mode = DomainMode::ALL[i];
            let strength = if mode.distorts() && s.mode.distorts() && mode == s.mode {
                s.strength
            } else {
                mode.default_strength()
            };
            self.rebuild(mode, strength, s.corrected);
            return Some(self.status());
        }
        match key {
            Key::L => self.rebuild(s.mode, s.strength, !s.corrected),
            Key::Equal | Key::NumPadPlus | Key::Minus | Key::NumPadMinus => {
                let up = matches!(key, Key::Equal | Key::NumPadPlus);
                let k = if up {
                    s.strength + 0.25
                } else {
                    s.strength - 0.25
                };
                self.rebuild(s.mode, k.clamp(0.0, DomainScene::MAX_STRENGTH), s.corrected);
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
        let s = self.state();
        if s.mode.distorts() {
            format!(
                "{} | k {:.2} | L {:.2} {}",
                s.mode.name(),
                s.strength,
                s.lipschitz,
                if s.corrected {
                    "corrected"
                } else {
                    "uncorrected"
                }
            )
        } else {
            format!("{} | distance-preserving", s.mode.name())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch08-domain"], flags].concat()))
    }

    #[test]
    fn keys_switch_the_operator_the_correction_and_the_strength() {
        let mut d = demo(&[]).unwrap();
        assert!(
            d.status().starts_with("twist | k 3.00 | L "),
            "{}",
            d.status()
        );
        assert!(d.status().ends_with(" corrected"));
        let l = d.state().lipschitz;
        d.key(Key::L);
        assert!(d.status().ends_with("uncorrected"));
        d.key(Key::Equal);
        assert!((d.state().strength - 3.25).abs() < 1e-6);
        assert!(d.state().lipschitz > l, "a stronger twist stretches more");
        d.key(Key::Key1);
        assert_eq!(d.state().mode, DomainMode::Repeat);
        assert_eq!(d.status(), "repeat | distance-preserving");
        d.key(Key::Key7);
        assert_eq!(d.state().mode, DomainMode::Bend);
        assert!((d.state().strength - 0.6).abs() < 1e-6);
        for _ in 0..40 {
            d.key(Key::Minus);
        }
        assert_eq!(d.state().strength, 0.0);
        assert_eq!(d.state().lipschitz, 1.0, "no bend, no stretch");
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        assert!(demo(&["--mode", "warp"]).err().unwrap().contains("--mode"));
        for bad in ["-0.1", "4.5", "nan", "inf"] {
            assert!(
                demo(&["--strength", bad])
                    .err()
                    .unwrap()
                    .contains("--strength"),
                "{bad}"
            );
        }
        let d = demo(&["--mode", "bend", "--strength", "1", "--uncorrected"]).unwrap();
        assert_eq!(d.state().mode, DomainMode::Bend);
        assert!(!d.state().corrected);
    }
}
