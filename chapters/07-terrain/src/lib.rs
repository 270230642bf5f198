//! Chapter 7, slide ⑨ "Von der Ebene zur Landschaft" ("How to raise mountains"): terrain
//! from a height field.
//!
//! The camera flies over an fbm of value noise (or a height map, T toggles) with a lake, a
//! sun, a sky and height fog. The height difference `y − h` is not a distance; the march
//! divides it by `sqrt(1 + L²)` (`L` the fbm's Lipschitz bound) or brackets the crossing and
//! bisects it. The technique lives in `sdf_core::noise`, `sdf_core::terrain` and
//! `sdf_core::scenes::TerrainScene`; this crate is flags, keys and the height-map asset.

use std::sync::Arc;

use clap::Parser;
use glam::Vec2;
use sdf_app::{render_shader, Chapter, CommonArgs, Counters, Frame, FrameContext, Key};
use sdf_core::noise::{fbm_tileable, MAX_OCTAVES};
use sdf_core::scene::Scene;
use sdf_core::scenes::TerrainScene;
use sdf_core::terrain::{Terrain, TerrainMarch, TerrainShader, TextureHeightField};

/// The shipped height map: 256 × 256, 16-bit grey, made by [`generate_height_map`].
pub const HEIGHT_MAP_PNG: &[u8] = include_bytes!("../assets/height-map.png");
/// Side of the height map in texels.
pub const HEIGHT_MAP_SIZE: usize = 256;
/// World units per height-map texel (the map repeats every 64 units).
pub const HEIGHT_MAP_CELL: f32 = 0.25;
/// Height of white above black in the height map.
pub const HEIGHT_MAP_SCALE: f32 = 5.5;
/// Height of black in the height map.
pub const HEIGHT_MAP_OFFSET: f32 = -2.0;

/// Flags of `ch07-terrain`.
#[derive(Parser, Clone, Debug)]
#[command(name = "ch07-terrain", about = "Chapter 7: terrain from height fields")]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Height source: fbm (value-noise fbm) or texture (the shipped height map); T toggles.
    #[arg(long, default_value = "fbm")]
    pub source: String,
    /// Octaves of the fbm, 1..=12 (+/- change them).
    #[arg(long, default_value_t = TerrainScene::DEFAULT_OCTAVES)]
    pub octaves: u32,
    /// Terrain march: bounded (Lipschitz step), bisection (larger steps + bisection) or talk
    /// (the talk's overshooting 1.1 step, for comparison); M cycles.
    #[arg(long, default_value = "bounded")]
    pub march: String,
}

/// The height map as 16-bit samples, row-major: a tileable fbm (5 octaves, gain 0.5, first
/// octave 8 cells across the map), stretched to the full 0..65535 range.
#[must_use]
pub fn generate_height_map(size: usize) -> Vec<u16> {
    let cells = 8;
    let raw: Vec<f32> = (0..size * size)
        .map(|k| {
            let (i, j) = (k % size, k / size);
            let p = Vec2::new(i as f32, j as f32) * (cells as f32 / size as f32);
            fbm_tileable(p, cells, 5, 0.5)
        })
        .collect();
    let (lo, hi) = raw
        .iter()
        .fold((f32::MAX, f32::MIN), |(a, b), &v| (a.min(v), b.max(v)));
    raw.iter()
        .map(|&v| ((v - lo) / (hi - lo) * 65535.0).round() as u16)
        .collect()
}

/// Decode a 16-bit (or 8-bit) grey PNG into a height field with the chapter's scale.
pub fn load_height_map(png: &[u8]) -> Result<TextureHeightField, String> {
    let img = image::load_from_memory(png).map_err(|e| format!("height map: {e}"))?;
    let grey = img.to_luma16();
    let (w, h) = (grey.width() as usize, grey.height() as usize);
    TextureHeightField::from_luma16(
        w,
        h,
        grey.as_raw(),
        HEIGHT_MAP_CELL,
        HEIGHT_MAP_SCALE,
        HEIGHT_MAP_OFFSET,
    )
}

/// The chapter: a flight over the landscape.
pub struct Demo {
    /// The scene (its terrain is the current source).
    pub scene: Scene<TerrainScene>,
    /// The height map, loaded once.
    pub texture: Arc<TextureHeightField>,
    /// Octaves of the fbm source.
    pub octaves: u32,
    /// How the terrain is marched.
    pub method: TerrainMarch,
    /// Look offset right of the flight direction (radians; drag).
    pub yaw: f32,
    /// Look offset up (radians; drag).
    pub pitch: f32,
}

impl Demo {
    /// Build the chapter from its flags; a bad value is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if !(1..=MAX_OCTAVES).contains(&args.octaves) {
            return Err(format!(
                "--octaves must be in 1..={MAX_OCTAVES}, got {}",
                args.octaves
            ));
        }
        let method = TerrainMarch::parse(&args.march).map_err(|e| format!("--march: {e}"))?;
        let texture = Arc::new(load_height_map(HEIGHT_MAP_PNG)?);
        let terrain = match args.source.as_str() {
            "fbm" => Terrain::Fbm(TerrainScene::fbm(args.octaves)),
            "texture" => Terrain::Texture(Arc::clone(&texture)),
            other => {
                return Err(format!(
                    "--source: unknown height source `{other}` (fbm, texture)"
                ))
            }
        };
        let scene = TerrainScene::scene(args.common.time, TerrainScene::new(terrain));
        scene.validate()?;
        Ok(Demo {
            scene,
            texture,
            octaves: args.octaves,
            method,
            yaw: 0.0,
            pitch: 0.0,
        })
    }

    fn set_fbm(&mut self) {
        self.scene
            .sdf
            .set_terrain(Terrain::Fbm(TerrainScene::fbm(self.octaves)));
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch07-terrain"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "T: fbm / height-map texture",
            "+ / -: fbm octaves (1-12)",
            "M: march bounded / bisection / talk (overshooting 1.1)",
            "drag: look around",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        self.scene.camera = self.scene.sdf.flight_camera(ctx.time, self.yaw, self.pitch);
        render_shader(
            frame,
            &TerrainShader::new(&self.scene, self.method),
            ctx.heat_map,
        )
    }

    fn key(&mut self, key: Key) -> Option<String> {
        match key {
            Key::T => match self.scene.sdf.terrain {
                Terrain::Fbm(_) => {
                    self.scene
                        .sdf
                        .set_terrain(Terrain::Texture(Arc::clone(&self.texture)));
                }
                Terrain::Texture(_) => self.set_fbm(),
            },
            Key::Equal | Key::NumPadPlus | Key::Minus | Key::NumPadMinus => {
                self.octaves = if matches!(key, Key::Minus | Key::NumPadMinus) {
                    self.octaves.saturating_sub(1).max(1)
                } else {
                    (self.octaves + 1).min(MAX_OCTAVES)
                };
                if matches!(self.scene.sdf.terrain, Terrain::Fbm(_)) {
                    self.set_fbm();
                }
            }
            Key::M => {
                self.method = match self.method {
                    TerrainMarch::Bounded => TerrainMarch::BISECTION,
                    TerrainMarch::Bisection { .. } => TerrainMarch::TALK,
                    TerrainMarch::Overshoot { .. } => TerrainMarch::Bounded,
                };
            }
            _ => return None,
        }
        Some(self.status())
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        if dx.is_finite() && dy.is_finite() {
            self.yaw = (self.yaw + dx * 0.005) % std::f32::consts::TAU;
            self.pitch = (self.pitch - dy * 0.005).clamp(-1.2, 1.2);
        }
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.scene.march)
    }

    fn status(&self) -> String {
        let t = &self.scene.sdf.terrain;
        match t {
            Terrain::Fbm(_) => format!(
                "fbm | {} octaves | {} march",
                self.octaves,
                self.method.name()
            ),
            Terrain::Texture(_) => format!("texture | {} march", self.method.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sdf_core::terrain::HeightField;

    #[test]
    fn shipped_height_map_is_the_generated_one() {
        let generated = generate_height_map(HEIGHT_MAP_SIZE);
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/assets/height-map.png");
        if std::env::var_os("UPDATE_ASSET").is_some_and(|v| v == "1") {
            let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(
                HEIGHT_MAP_SIZE as u32,
                HEIGHT_MAP_SIZE as u32,
                generated.clone(),
            )
            .unwrap();
            img.save(path).unwrap();
            eprintln!("wrote {path}");
            return;
        }
        let field = load_height_map(HEIGHT_MAP_PNG).expect("the shipped height map decodes");
        assert_eq!(field.size(), (HEIGHT_MAP_SIZE, HEIGHT_MAP_SIZE));
        let expected =
            TextureHeightField::from_luma16(256, 256, &generated, 0.25, 5.5, -2.0).unwrap();
        assert!(
            field == expected,
            "the shipped height map is stale: regenerate with UPDATE_ASSET=1"
        );
        eprintln!(
            "height map: L {:.3}, heights {:.3}..{:.3}",
            field.lipschitz(),
            field.min_height(),
            field.max_height()
        );
        assert!(field.lipschitz() > 0.0 && field.lipschitz() < 20.0);
    }

    #[test]
    fn keys_toggle_and_status_says_so() {
        let args = Args::parse_from(["ch07-terrain"]);
        let mut d = Demo::new(&args).unwrap();
        assert_eq!(d.status(), "fbm | 7 octaves | bounded march");
        d.key(Key::Equal);
        assert_eq!(d.octaves, 8);
        d.key(Key::T);
        assert!(d.status().starts_with("texture"));
        d.key(Key::T);
        d.key(Key::M);
        assert_eq!(d.status(), "fbm | 8 octaves | bisection march");
        for _ in 0..20 {
            d.key(Key::Minus);
        }
        assert_eq!(d.octaves, 1);
    }
}
