//! Chapter 6, slide ⑧ "Boolsche Operationen": union `min(A, B)`, subtraction `max(−A, B)`,
//! intersection `max(A, B)`, and their smooth variants.
//!
//! The talk's scene: a rounded cube minus three bars (a frame), a cube and a sphere minus a
//! cross, three pairs of spheres combined by the selected operator, under one point light with
//! soft shadows. O cycles the pairs' operator, S the smooth variant (applied to every
//! combination), +/- change its reach `k`. The operators live in `sdf_core::operators`, the
//! scene in `sdf_core::scenes::BooleansScene`.

use clap::Parser;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::operators::{BoolOp, SmoothKind};
use sdf_core::scene::Scene;
use sdf_core::scenes::BooleansScene;
use sdf_core::OrbitCamera;

/// Smallest and largest blend reach `k` the flag accepts and the keys reach.
pub const K_RANGE: (f32, f32) = (0.0, 2.0);
/// The step + takes from `k = 0` (after that it multiplies by 1.25).
pub const K_STEP: f32 = 0.02;

/// Flags of `ch06-booleans`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch06-booleans",
    about = "Chapter 6: boolean operations, sharp and smooth"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Operator of the sphere pairs: union, subtract, intersect (key O).
    #[arg(long, default_value = "union")]
    pub op: String,
    /// Smooth variant of every combination: none, quadratic, cubic, exponential, root, round,
    /// chamfer (key S).
    #[arg(long, default_value = "none")]
    pub smooth: String,
    /// Reach k of the smooth blend, in [0, 2] (+/- change it); 0 is sharp.
    #[arg(long, default_value_t = BooleansScene::DEFAULT_K, allow_negative_numbers = true)]
    pub k: f32,
}

/// The chapter: the boolean-operations scene and its orbit.
pub struct Demo {
    /// The scene; its `sdf` holds the operator, smooth variant and `k`.
    pub scene: Scene<BooleansScene>,
    /// The orbit.
    pub orbit: OrbitCamera,
}

impl Demo {
    /// Build the chapter from its flags; a bad operator, variant or `k` is an error naming
    /// the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if !(args.k.is_finite() && args.k >= K_RANGE.0 && args.k <= K_RANGE.1) {
            return Err(format!(
                "--k must be a finite number in [{}, {}], got {}",
                K_RANGE.0, K_RANGE.1, args.k
            ));
        }
        let op = BoolOp::parse(&args.op).map_err(|e| format!("--op: {e}"))?;
        let smooth = SmoothKind::parse(&args.smooth).map_err(|e| format!("--smooth: {e}"))?;
        let scene = BooleansScene::scene(BooleansScene::new(op, smooth, args.k));
        scene.validate()?;
        Ok(Demo {
            scene,
            orbit: BooleansScene::orbit(),
        })
    }

    /// The operator, smooth variant and `k` now shown.
    #[must_use]
    pub fn state(&self) -> BooleansScene {
        self.scene.sdf
    }
}

/// `k` after one press of + (`up`) or -: × or ÷ 1.25, from 0 up by [`K_STEP`], down to 0
/// below it, within [`K_RANGE`].
#[must_use]
pub fn step_k(k: f32, up: bool) -> f32 {
    let next = if up {
        if k < K_STEP {
            K_STEP
        } else {
            k * 1.25
        }
    } else if k / 1.25 < K_STEP {
        0.0
    } else {
        k / 1.25
    };
    next.clamp(K_RANGE.0, K_RANGE.1)
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch06-booleans"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "O: operator of the sphere pairs (union, subtract, intersect)",
            "S: smooth variant (none, quadratic, cubic, exponential, root, round, chamfer)",
            "+ / -: blend reach k",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        render_scene(frame, &self.scene, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let s = &mut self.scene.sdf;
        match key {
            Key::O => s.op = s.op.next(),
            Key::S => s.smooth = SmoothKind::cycle(s.smooth),
            Key::Equal | Key::NumPadPlus => s.k = step_k(s.k, true),
            Key::Minus | Key::NumPadMinus => s.k = step_k(s.k, false),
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
        let smooth = s.smooth.map_or("sharp", SmoothKind::name);
        format!("{} | {smooth} | k {:.3}", s.op.name(), s.k)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch06-booleans"], flags].concat()))
    }

    #[test]
    fn keys_cycle_the_operator_and_variant_and_change_k() {
        let mut d = demo(&[]).unwrap();
        assert_eq!(d.status(), "union | sharp | k 0.200");
        d.key(Key::O);
        d.key(Key::S);
        assert_eq!(d.state().op, BoolOp::Subtract);
        assert_eq!(d.state().smooth, Some(SmoothKind::Quadratic));
        d.key(Key::Equal);
        assert!((d.state().k - 0.25).abs() < 1e-6);
        assert!(d.status().contains("subtract | quadratic | k 0.250"));
        for _ in 0..40 {
            d.key(Key::Minus);
        }
        assert_eq!(d.state().k, 0.0);
        d.key(Key::NumPadPlus);
        assert_eq!(d.state().k, K_STEP);
        for _ in 0..100 {
            d.key(Key::Equal);
        }
        assert_eq!(d.state().k, K_RANGE.1);
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        assert!(demo(&["--k", "2.5"]).err().unwrap().contains("--k"));
        assert!(demo(&["--k", "-0.1"]).err().unwrap().contains("--k"));
        assert!(demo(&["--k", "nan"]).err().unwrap().contains("--k"));
        assert!(demo(&["--k", "inf"]).err().unwrap().contains("--k"));
        assert!(demo(&["--op", "xor"]).err().unwrap().contains("--op"));
        assert!(demo(&["--smooth", "soft"])
            .err()
            .unwrap()
            .contains("--smooth"));
        let d = demo(&["--op", "intersect", "--smooth", "chamfer", "--k", "0"]).unwrap();
        assert_eq!(d.state().op, BoolOp::Intersect);
        assert_eq!(d.state().smooth, Some(SmoothKind::Chamfer));
        assert_eq!(d.state().k, 0.0);
    }
}
