//! Chapter 3, slide ⑥ "Beleuchtungsmodelle": flat colour, Lambert, Blinn-Phong, PBR.
//!
//! The talk's sequence on two scenes: the PBR playground (a grid of spheres, roughness to the
//! right, metalness upward) and the basic objects. Keys 1-4 switch the lighting model live,
//! TAB the scene, F the fog (none, exponential, height).
//! The models live in `sdf_core::lighting`; the scene model and the render plan in
//! `sdf_core::scene` and `sdf_core::render`. This crate wires flags, keys and the orbit.

use clap::{Parser, ValueEnum};
use glam::Vec3;
use sdf_app::{render_scene, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::scene::{Fog, Scene, ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, PbrPlayground};
use sdf_core::OrbitCamera;

/// Which scene the chapter shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Which {
    /// The grid of spheres varying roughness and metalness.
    Playground,
    /// Chapter 2's plane, sphere, cylinder and box.
    BasicObjects,
}

/// Flags of `ch03-lighting`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch03-lighting",
    about = "Chapter 3: flat, Lambert, Blinn-Phong and PBR lighting"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Lighting model: flat, lambert, blinn-phong, pbr (keys 1-4).
    #[arg(long, default_value = "pbr", value_parser = ShadingModel::parse)]
    pub shading: ShadingModel,
    /// Scene (key TAB switches).
    #[arg(long, value_enum, default_value_t = Which::Playground)]
    pub scene: Which,
    /// Fog (key F cycles): none, exponential, height.
    #[arg(long, value_enum, default_value_t = FogChoice::None)]
    pub fog: FogChoice,
}

/// The fog the chapter adds to its scenes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum FogChoice {
    /// No fog: no fog work at all.
    None,
    /// Exponential fog, `1 - exp(-density t)`.
    Exponential,
    /// Height fog: dense near the floor, thinning upward, finite for horizontal rays.
    Height,
}

impl FogChoice {
    /// The scene effect for this choice.
    #[must_use]
    pub fn effect(self) -> Option<Fog> {
        // The sky's horizon colour, so fogged floor meets the sky without a seam.
        let colour = sdf_core::scene::Sky::default().horizon;
        match self {
            FogChoice::None => None,
            FogChoice::Exponential => Some(Fog::Exponential {
                density: 0.05,
                colour,
            }),
            FogChoice::Height => Some(Fog::Height {
                density: 0.12,
                falloff: 0.9,
                colour,
            }),
        }
    }

    fn next(self) -> FogChoice {
        match self {
            FogChoice::None => FogChoice::Exponential,
            FogChoice::Exponential => FogChoice::Height,
            FogChoice::Height => FogChoice::None,
        }
    }
}

/// The chapter's state: both scenes, which one is shown, and the orbit.
pub struct Demo {
    /// The PBR playground.
    pub playground: Scene<PbrPlayground>,
    /// The basic objects, lit.
    pub basic: Scene<BasicObjects>,
    /// Which one is shown.
    pub which: Which,
    /// The orbit of the shown scene.
    pub orbit: OrbitCamera,
    /// The fog now added.
    pub fog: FogChoice,
    light_home: [Vec3; 2],
}

impl Demo {
    /// Build the chapter from its flags.
    pub fn new(args: &Args) -> Result<Demo, String> {
        // PBR's energy-conserving diffuse weight uses a table built on first use; build it
        // now so the first frame's time is the render's alone.
        let _ = sdf_core::lighting::specular_albedo(1.0, 0.5, Vec3::splat(0.04));
        let mut playground = PbrPlayground::scene(args.shading);
        let mut basic = BasicObjects::scene(args.shading, Shadows::Hard);
        playground.effects.fog = args.fog.effect();
        basic.effects.fog = args.fog.effect();
        playground.validate()?;
        basic.validate()?;
        let light_home = [light_position(&playground), light_position(&basic)];
        let orbit = match args.scene {
            Which::Playground => PbrPlayground::orbit(),
            Which::BasicObjects => BasicObjects::orbit(),
        };
        Ok(Demo {
            playground,
            basic,
            which: args.scene,
            orbit,
            fog: args.fog,
            light_home,
        })
    }

    /// The lighting model now shown.
    #[must_use]
    pub fn shading(&self) -> ShadingModel {
        self.playground.effects.shading
    }

    fn set_shading(&mut self, m: ShadingModel) {
        self.playground.effects.shading = m;
        self.basic.effects.shading = m;
    }
}

fn light_position<S>(scene: &Scene<S>) -> Vec3 {
    match scene.lights[0].kind {
        sdf_core::scene::LightKind::Point { position, .. } => position,
        sdf_core::scene::LightKind::Directional { direction } => direction,
    }
}

/// `home` turned around the y axis by `angle` radians: the key light circles the scene.
fn orbit_light(home: Vec3, angle: f32) -> Vec3 {
    let (s, c) = angle.sin_cos();
    Vec3::new(c * home.x - s * home.z, home.y, s * home.x + c * home.z)
}

fn place_key_light<S>(scene: &mut Scene<S>, home: Vec3, time: f32) {
    if let sdf_core::scene::LightKind::Point { position, .. } = &mut scene.lights[0].kind {
        *position = orbit_light(home, 0.4 * (0.5 * time).sin());
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch03-lighting"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "1 flat, 2 Lambert, 3 Blinn-Phong, 4 PBR",
            "TAB: playground / basic objects",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        let camera = self.orbit.camera().ok();
        match self.which {
            Which::Playground => {
                place_key_light(&mut self.playground, self.light_home[0], ctx.time);
                if let Some(c) = camera {
                    self.playground.camera = c;
                }
                render_scene(frame, &self.playground, ctx.heat_map)
            }
            Which::BasicObjects => {
                place_key_light(&mut self.basic, self.light_home[1], ctx.time);
                if let Some(c) = camera {
                    self.basic.camera = c;
                }
                render_scene(frame, &self.basic, ctx.heat_map)
            }
        }
    }

    fn key(&mut self, key: Key) -> Option<String> {
        match key {
            Key::Key1 => self.set_shading(ShadingModel::Flat),
            Key::Key2 => self.set_shading(ShadingModel::Lambert),
            Key::Key3 => self.set_shading(ShadingModel::BlinnPhong),
            Key::Key4 => self.set_shading(ShadingModel::Pbr),
            Key::F => {
                self.fog = self.fog.next();
                self.playground.effects.fog = self.fog.effect();
                self.basic.effects.fog = self.fog.effect();
            }
            Key::Tab => {
                self.which = match self.which {
                    Which::Playground => Which::BasicObjects,
                    Which::BasicObjects => Which::Playground,
                };
                self.orbit = match self.which {
                    Which::Playground => PbrPlayground::orbit(),
                    Which::BasicObjects => BasicObjects::orbit(),
                };
            }
            _ => return None,
        }
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(match self.which {
            Which::Playground => &mut self.playground.march,
            Which::BasicObjects => &mut self.basic.march,
        })
    }

    fn status(&self) -> String {
        let scene = match self.which {
            Which::Playground => "playground",
            Which::BasicObjects => "basic objects",
        };
        let fog = match self.fog {
            FogChoice::None => "",
            FogChoice::Exponential => " | exp fog",
            FogChoice::Height => " | height fog",
        };
        format!("{scene} | {}{fog}", self.shading().name())
    }
}
