//! Chapter 2, slides ④ "Schritt nach 3D" and ⑤ "Kernalgorithmus & Objektdefinitionen".
//!
//! The slide's basic objects (plane, sphere, cylinder, box) seen through the matrix-free
//! camera and marched with the slide's loop; a hit is coloured by its normal or by one light
//! (lighting proper is chapter 3), a miss by the sky. Everything taught lives in `sdf-core`:
//! [`sdf_core::scenes::BasicObjects`], [`sdf_core::march`](mod@sdf_core::march), [`sdf_core::normals`],
//! [`sdf_core::shading::SimpleShader`]. This crate wires flags, keys and the orbit.

use clap::{Parser, ValueEnum};
use glam::Vec3;
use sdf_app::{render_shader, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scenes::BasicObjects;
use sdf_core::shading::{SimpleMode, SimpleShader};
use sdf_core::{MarchSettings, NormalMethod, OrbitCamera};

/// How a hit is coloured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Shading {
    /// The normal as a colour.
    Normals,
    /// Material colour and one light.
    Light,
}

/// Normal estimation stencil.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Normals {
    /// Forward differences (the talk's), 4 evaluations.
    Forward,
    /// Central differences, 6 evaluations.
    Central,
    /// Tetrahedron, 4 evaluations.
    Tetrahedron,
}

impl From<Normals> for NormalMethod {
    fn from(n: Normals) -> NormalMethod {
        match n {
            Normals::Forward => NormalMethod::Forward,
            Normals::Central => NormalMethod::Central,
            Normals::Tetrahedron => NormalMethod::Tetrahedron,
        }
    }
}

/// Flags of `ch02-3d`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch02-3d",
    about = "Chapter 2: camera, march loop and the basic objects"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// How hits are coloured (key N toggles).
    #[arg(long, value_enum, default_value_t = Shading::Light)]
    pub shading: Shading,
    /// Normal estimation (keys 1-3).
    #[arg(long, value_enum, default_value_t = Normals::Central)]
    pub normals: Normals,
    /// Surface threshold of the march.
    #[arg(long, default_value_t = MarchSettings::default().epsilon)]
    pub epsilon: f32,
    /// Step budget of the march.
    #[arg(long, default_value_t = MarchSettings::default().max_steps)]
    pub max_steps: u32,
    /// March every ray through the whole scene, the textbook way (key A toggles). By default
    /// the floor is intersected analytically and only the box around the objects is marched.
    #[arg(long)]
    pub plain_march: bool,
}

/// The chapter: the basic-objects scene, an orbit camera and chapter 2's simple shading.
pub struct BasicObjectsChapter {
    /// The renderer (scene, camera, settings).
    pub shader: SimpleShader<BasicObjects>,
    /// The orbit the mouse turns.
    pub orbit: OrbitCamera,
}

impl BasicObjectsChapter {
    /// Build the chapter from its flags; bad march settings are an error naming the flag.
    pub fn new(args: &Args) -> Result<BasicObjectsChapter, String> {
        let march = MarchSettings {
            epsilon: args.epsilon,
            max_steps: args.max_steps,
            max_distance: 60.0,
            ..MarchSettings::default()
        };
        march
            .validate()
            .map_err(|e| format!("--epsilon/--max-steps: {e}"))?;
        let orbit = BasicObjects::orbit();
        let shader = SimpleShader {
            sdf: BasicObjects,
            camera: orbit.camera().map_err(|e| e.to_string())?,
            march,
            normals: args.normals.into(),
            mode: match args.shading {
                Shading::Normals => SimpleMode::Normals,
                Shading::Light => SimpleMode::Light,
            },
            light_dir: light_dir(0.0),
            palette: BasicObjects::PALETTE.to_vec(),
            march_less: !args.plain_march,
        };
        Ok(BasicObjectsChapter { shader, orbit })
    }
}

/// Direction toward the light at time `t`: high in the sky, circling slowly.
#[must_use]
pub fn light_dir(t: f32) -> Vec3 {
    let a = 0.9 + 0.3 * t;
    Vec3::new(-a.cos() * 0.6, 0.8, -a.sin() * 0.6).normalize()
}

impl Chapter for BasicObjectsChapter {
    fn name(&self) -> &str {
        "ch02-3d"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "N: normals / light",
            "1, 2, 3: forward / central / tetrahedron normals",
            "A: march less (analytic floor + bounding box) / the plain loop",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        self.shader.light_dir = light_dir(ctx.time);
        if let Ok(c) = self.orbit.camera() {
            self.shader.camera = c;
        }
        render_shader(frame, &self.shader, ctx.heat_map)
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let s = &mut self.shader;
        match key {
            Key::N => {
                s.mode = if s.mode == SimpleMode::Light {
                    SimpleMode::Normals
                } else {
                    SimpleMode::Light
                };
            }
            Key::Key1 => s.normals = NormalMethod::Forward,
            Key::Key2 => s.normals = NormalMethod::Central,
            Key::Key3 => s.normals = NormalMethod::Tetrahedron,
            Key::A => s.march_less = !s.march_less,
            _ => return None,
        }
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.shader.march)
    }

    fn status(&self) -> String {
        let march = if self.shader.march_less {
            "march less"
        } else {
            "plain march"
        };
        format!(
            "{:?} | {:?} normals | {march}",
            self.shader.mode, self.shader.normals
        )
        .to_lowercase()
    }
}
