//! Chapter 13, the outlook "Aussicht auf Teil 2": *bessere Materialien (Holz, Leder, Marmor,
//! Blech, Plastik...)*.
//!
//! Five objects, each with a procedural material: a small function of the shading point and
//! normal that returns albedo, roughness, metallic and a (bump-mapped) normal, lit by
//! Cook-Torrance. The patterns live in `sdf_core::procedural`, the scene in
//! `sdf_core::scenes::MaterialsScene`; the scene's materials say which pattern (a plain
//! material takes the plain path in `sdf_core::render`). Keys: M cycles the materials over
//! the objects, B bump mapping on/off, Left/Right rotate the key light.

use clap::Parser;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::procedural::ProceduralKind;
use sdf_core::scene::Scene;
use sdf_core::scenes::MaterialsScene;
use sdf_core::OrbitCamera;

/// How far one press of Left/Right turns the key light (15°).
pub const LIGHT_STEP: f32 = std::f32::consts::PI / 12.0;
/// The key light's default angle (radians).
pub const DEFAULT_LIGHT_ANGLE: f32 = 0.9;

/// Flags of `ch13-materials`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch13-materials",
    about = "Chapter 13: procedural materials (wood, marble, brushed metal, plastic, leather)"
)]
pub struct Args {
    /// Rotate the materials over the objects this many places (0-4; key M adds one).
    #[arg(long, default_value_t = 0)]
    pub cycle: u32,
    /// One material on all five objects instead: wood, marble, brushed-metal, plastic,
    /// leather.
    #[arg(long)]
    pub all: Option<String>,
    /// Bump mapping off (key B).
    #[arg(long)]
    pub no_bump: bool,
    /// Angle of the key light around the scene in degrees (Left/Right turn it).
    #[arg(long, default_value_t = DEFAULT_LIGHT_ANGLE.to_degrees(), allow_negative_numbers = true)]
    pub light_angle: f32,
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// The chapter: the scene, its orbit, and the state the keys change.
pub struct Demo {
    /// The scene.
    pub scene: Scene<MaterialsScene>,
    /// The orbit.
    pub orbit: OrbitCamera,
    /// The material of each object.
    pub kinds: [ProceduralKind; 5],
    /// Bump mapping on.
    pub bump: bool,
    /// Key light angle (radians).
    pub light_angle: f32,
}

impl Demo {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if args.cycle > 4 {
            return Err(format!("--cycle must be in 0..=4, got {}", args.cycle));
        }
        if !(args.light_angle.is_finite() && args.light_angle.abs() <= 3600.0) {
            return Err(format!(
                "--light-angle must be a finite number of degrees (|a| <= 3600), got {}",
                args.light_angle
            ));
        }
        let mut kinds = MaterialsScene::KINDS;
        kinds.rotate_left(args.cycle as usize);
        if let Some(name) = &args.all {
            let k = ProceduralKind::parse(name).map_err(|e| format!("--all: {e}"))?;
            kinds = [k; 5];
        }
        let light_angle = args.light_angle.to_radians();
        let scene = MaterialsScene::scene(kinds, !args.no_bump, light_angle);
        scene.validate()?;
        Ok(Demo {
            scene,
            orbit: MaterialsScene::orbit(),
            kinds,
            bump: !args.no_bump,
            light_angle,
        })
    }

    fn rebuild(&mut self) {
        self.scene.materials = MaterialsScene::materials(self.kinds, self.bump);
        self.scene.lights[0] = MaterialsScene::key_light(self.light_angle);
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch13-materials"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "M: cycle the materials over the objects",
            "B: bump mapping on/off",
            "Left / Right: rotate the key light",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        render_scene(frame, &self.scene, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        match key {
            Key::M => self.kinds.rotate_left(1),
            Key::B => self.bump = !self.bump,
            Key::Left => self.light_angle -= LIGHT_STEP,
            Key::Right => self.light_angle += LIGHT_STEP,
            _ => return None,
        }
        self.light_angle = self.light_angle.rem_euclid(std::f32::consts::TAU);
        self.rebuild();
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.scene.march)
    }

    fn status(&self) -> String {
        let names: Vec<&str> = self.kinds.iter().map(|k| k.name()).collect();
        format!(
            "{} | bump {} | light {:.0}°",
            names.join(" "),
            if self.bump { "on" } else { "off" },
            self.light_angle.to_degrees()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch13-materials"], flags].concat()))
    }

    #[test]
    fn keys_cycle_materials_toggle_bump_and_turn_the_light() {
        let mut d = demo(&[]).unwrap();
        assert_eq!(
            d.status(),
            "wood marble brushed-metal plastic leather | bump on | light 52°"
        );
        d.key(Key::M);
        assert_eq!(d.kinds[0], ProceduralKind::Marble);
        assert_eq!(
            d.scene.materials[2].procedural.unwrap().kind,
            ProceduralKind::Marble
        );
        d.key(Key::B);
        assert!(d.scene.materials[2..]
            .iter()
            .all(|m| m.procedural.unwrap().bump == 0.0));
        let before = d.scene.lights[0];
        d.key(Key::Right);
        assert_ne!(d.scene.lights[0], before);
        d.key(Key::Left);
        assert!((d.light_angle - DEFAULT_LIGHT_ANGLE).abs() < 1e-5);
        let pos = |l: &sdf_core::scene::Light| match l.kind {
            sdf_core::scene::LightKind::Point { position, .. } => position,
            sdf_core::scene::LightKind::Directional { .. } => unreachable!("a point light"),
        };
        assert!((pos(&d.scene.lights[0]) - pos(&before)).length() < 1e-4);
        for _ in 0..4 {
            d.key(Key::M);
        }
        assert_eq!(d.kinds, MaterialsScene::KINDS);
        assert_eq!(d.key(Key::Q), None);
        // The floor stays a plain material whatever the keys do.
        assert_eq!(d.scene.materials[1].procedural, None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        for (flags, word) in [
            (&["--cycle", "5"][..], "--cycle"),
            (&["--all", "velvet"][..], "--all"),
            (&["--light-angle", "nan"][..], "--light-angle"),
            (&["--light-angle", "inf"][..], "--light-angle"),
        ] {
            assert!(demo(flags).err().unwrap().contains(word), "{flags:?}");
        }
        let d = demo(&["--all", "marble", "--no-bump", "--cycle", "2"]).unwrap();
        assert_eq!(d.kinds, [ProceduralKind::Marble; 5]);
        assert!(!d.bump);
    }
}
