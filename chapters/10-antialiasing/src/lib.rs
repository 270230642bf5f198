//! Chapter 10, part 2 "AA-Strategien": supersampling on a regular and a rotated grid,
//! adaptive supersampling where neighbours differ, and Hart's cone coverage.
//!
//! Thin bars, a turned box, a torus, a sphere and a slanted pole against the sky. Keys 1-6
//! pick the method, M shows which pixels adaptive supersampling refined, +/- change its
//! threshold. The techniques live in `sdf_core::antialias`, the scene in
//! `sdf_core::scenes::AntialiasScene`.

use clap::Parser;
use glam::Vec2;
use sdf_app::{
    render_scene, render_shader, Chapter, CommonArgs, Counters, Frame, FrameContext, Key,
};
use sdf_core::antialias::{adaptive_mask_into, AaMethod, ConeShader, Pattern, Refine, Supersample};
use sdf_core::render::SceneShader;
use sdf_core::scene::Scene;
use sdf_core::scenes::AntialiasScene;
use sdf_core::{OrbitCamera, Sdf};

/// Flags of `ch10-antialiasing`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch10-antialiasing",
    about = "Chapter 10: anti-aliasing: supersampling, adaptive refinement, cone coverage"
)]
pub struct Args {
    /// Method: none, grid2 … grid16, rgss, adaptive, cone (keys 1-6).
    #[arg(long, default_value = "adaptive")]
    pub aa: String,
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Adaptive refinement threshold: largest channel difference to a neighbour, in (0, 1].
    #[arg(long, default_value_t = sdf_core::antialias::DEFAULT_THRESHOLD, allow_negative_numbers = true)]
    pub threshold: f32,
    /// Tint the pixels adaptive supersampling refined (key M).
    #[arg(long)]
    pub show_mask: bool,
}

/// Render `scene` with `method` into `frame`; with `show_mask`, adaptive's refined pixels
/// are tinted red. Returns the counters of every pass.
pub fn render_aa<S: Sdf>(
    frame: &mut Frame,
    scene: &Scene<S>,
    method: AaMethod,
    show_mask: bool,
) -> Counters {
    render_aa_with(frame, scene, method, show_mask, &mut AaBuffers::default())
}

/// What supersampling keeps from frame to frame so that a frame allocates nothing: the
/// pattern's offsets, and adaptive supersampling's first pass and mask.
#[derive(Clone, Debug, Default)]
pub struct AaBuffers {
    /// The first pass, packed.
    pub first: Vec<u32>,
    /// The pixels to refine.
    pub mask: Vec<bool>,
    /// The pattern whose offsets `offsets` holds.
    pub pattern: Option<Pattern>,
    /// That pattern's offsets ([`Pattern::offsets`]).
    pub offsets: Vec<Vec2>,
}

impl AaBuffers {
    /// `pattern`'s offsets, computed when the pattern differs from the last frame's.
    fn offsets(&mut self, pattern: Pattern) -> &[Vec2] {
        if self.pattern != Some(pattern) {
            self.offsets = pattern.offsets();
            self.pattern = Some(pattern);
        }
        &self.offsets
    }
}

/// [`render_aa`] with the buffers of adaptive supersampling kept in `buffers`.
pub fn render_aa_with<S: Sdf>(
    frame: &mut Frame,
    scene: &Scene<S>,
    method: AaMethod,
    show_mask: bool,
    buffers: &mut AaBuffers,
) -> Counters {
    let shader = SceneShader::new(scene);
    match method {
        AaMethod::None => render_shader(frame, &shader, false),
        AaMethod::Supersample(p) => {
            let offsets = buffers.offsets(p);
            render_shader(frame, &Supersample::with_offsets(&shader, offsets), false)
        }
        AaMethod::Cone => render_shader(frame, &ConeShader::new(shader), false),
        AaMethod::Adaptive { pattern, threshold } => {
            let first_counters = render_shader(frame, &shader, false);
            buffers.offsets(pattern);
            let AaBuffers {
                first,
                mask,
                offsets,
                ..
            } = buffers;
            adaptive_mask_into(&frame.pixels, frame.width, frame.height, threshold, mask);
            first.clear();
            first.extend_from_slice(&frame.pixels);
            let refine = Refine {
                inner: &shader,
                first,
                mask,
                offsets,
            };
            let c = first_counters.merge(render_shader(frame, &refine, false));
            if show_mask {
                for (px, &m) in frame.pixels.iter_mut().zip(mask.iter()) {
                    if m {
                        *px = (*px >> 1 & 0x007F_7F7F) | 0x0080_0000;
                    }
                }
            }
            c
        }
    }
}

/// The chapter: the anti-aliasing scene, its orbit and the method.
pub struct Demo {
    /// The scene.
    pub scene: Scene<AntialiasScene>,
    /// The method.
    pub method: AaMethod,
    /// Adaptive's threshold (kept while another method is shown).
    pub threshold: f32,
    /// Tint adaptive's refined pixels.
    pub show_mask: bool,
    /// The orbit.
    pub orbit: OrbitCamera,
    /// Adaptive supersampling's buffers, kept from frame to frame.
    pub buffers: AaBuffers,
}

impl Demo {
    /// Build the chapter from its flags; a bad method or threshold is an error naming the flag.
    pub fn new(args: &Args) -> Result<Demo, String> {
        if !(args.threshold > 0.0 && args.threshold <= 1.0) {
            return Err(format!(
                "--threshold must be in (0, 1], got {}",
                args.threshold
            ));
        }
        let method = match AaMethod::parse(&args.aa).map_err(|e| format!("--aa: {e}"))? {
            AaMethod::Adaptive { pattern, .. } => AaMethod::Adaptive {
                pattern,
                threshold: args.threshold,
            },
            m => m,
        };
        let scene = AntialiasScene::scene();
        scene.validate()?;
        Ok(Demo {
            scene,
            method,
            threshold: args.threshold,
            show_mask: args.show_mask,
            orbit: AntialiasScene::orbit(),
            buffers: AaBuffers::default(),
        })
    }

    fn set_threshold(&mut self, t: f32) {
        self.threshold = t.clamp(0.005, 1.0);
        if let AaMethod::Adaptive { threshold, .. } = &mut self.method {
            *threshold = self.threshold;
        }
    }
}

impl Chapter for Demo {
    fn name(&self) -> &str {
        "ch10-antialiasing"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec![
            "1 none, 2 grid 2x2, 3 grid 3x3, 4 rotated grid, 5 adaptive, 6 cone coverage",
            "M: show the pixels adaptive supersampling refines",
            "+ / -: adaptive threshold",
            "H: heat map of the centre rays' steps",
        ]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        if let Ok(c) = self.orbit.camera() {
            self.scene.camera = c;
        }
        if ctx.heat_map {
            // The march is the same for every method: the heat map shows the centre rays.
            return render_scene(frame, &self.scene, true);
        }
        render_aa_with(
            frame,
            &self.scene,
            self.method,
            self.show_mask,
            &mut self.buffers,
        )
    }

    fn key(&mut self, key: Key) -> Option<String> {
        let keys = [
            Key::Key1,
            Key::Key2,
            Key::Key3,
            Key::Key4,
            Key::Key5,
            Key::Key6,
        ];
        if let Some(i) = keys.iter().position(|&k| k == key) {
            self.method = match AaMethod::ALL[i] {
                AaMethod::Adaptive { pattern, .. } => AaMethod::Adaptive {
                    pattern,
                    threshold: self.threshold,
                },
                m => m,
            };
            return Some(self.status());
        }
        match key {
            Key::M => self.show_mask = !self.show_mask,
            Key::Equal | Key::NumPadPlus => self.set_threshold(self.threshold * 1.5),
            Key::Minus | Key::NumPadMinus => self.set_threshold(self.threshold / 1.5),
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
        let extra = match self.method {
            AaMethod::Adaptive { pattern, threshold } => format!(
                " | {} where a neighbour differs by > {:.3}{}",
                pattern.name(),
                threshold,
                if self.show_mask { " | mask" } else { "" }
            ),
            AaMethod::Supersample(p) => format!(" | {} samples/px", p.count()),
            _ => String::new(),
        };
        format!("{}{extra}", self.method.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn demo(flags: &[&str]) -> Result<Demo, String> {
        Demo::new(&Args::parse_from([&["ch10-antialiasing"], flags].concat()))
    }

    #[test]
    fn keys_switch_methods_mask_and_threshold() {
        let mut d = demo(&[]).unwrap();
        assert_eq!(
            d.status(),
            "adaptive | rgss where a neighbour differs by > 0.060"
        );
        d.key(Key::M);
        assert!(d.status().ends_with("| mask"));
        d.key(Key::Equal);
        assert!((d.threshold - 0.09).abs() < 1e-6);
        d.key(Key::Key3);
        assert_eq!(d.status(), "grid3 | 9 samples/px");
        d.key(Key::Key6);
        assert_eq!(d.method, AaMethod::Cone);
        d.key(Key::Key5);
        assert!(
            matches!(d.method, AaMethod::Adaptive { threshold, .. } if (threshold - 0.09).abs() < 1e-6)
        );
        assert_eq!(d.key(Key::Q), None);
    }

    #[test]
    fn flags_are_validated_and_name_the_flag() {
        assert!(demo(&["--aa", "msaa"]).err().unwrap().contains("--aa"));
        for bad in ["0", "-0.1", "1.5", "nan"] {
            assert!(
                demo(&["--threshold", bad])
                    .err()
                    .unwrap()
                    .contains("--threshold"),
                "{bad}"
            );
        }
        assert_eq!(
            demo(&["--aa", "grid5"]).unwrap().method,
            AaMethod::Supersample(sdf_core::antialias::Pattern::Grid(5))
        );
    }
}
