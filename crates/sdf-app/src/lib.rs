//! # sdf-app: the runtime every chapter shares
//!
//! A chapter supplies a [`Chapter`] (its scene, its keys, how it draws a frame); this crate
//! does the rest, once for all chapters: the command-line flags ([`CommonArgs`]), the minifb
//! window loop ([`window`]), headless PNG output written atomically ([`output`]), rendering a
//! [`PixelShader`] on all cores into a [`Frame`] ([`frame`]), and per-frame statistics
//! ([`FrameStats`], `--stats`).
//!
//! A chapter's `main` is three lines:
//!
//! ```text
//! let args = MyArgs::parse();
//! let chapter = MyChapter::new(&args)?;
//! sdf_app::run(chapter, &args.common)
//! ```

pub mod args;
pub mod frame;
pub mod output;
pub mod stats;
pub mod text;
pub mod window;

pub use args::CommonArgs;
pub use frame::{render_scene, render_shader, Frame};
pub use minifb::Key;
pub use sdf_core::shading::PixelShader;
pub use sdf_core::Counters;
pub use stats::FrameStats;

use std::process::ExitCode;
use std::time::Instant;

/// What the runtime tells a chapter about the frame it is drawing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameContext {
    /// Animation time in seconds, read once per frame (fixed by `--time` for PNG output).
    pub time: f32,
    /// Draw the heat map of steps per pixel instead of the shaded image.
    pub heat_map: bool,
    /// Mouse position in pixels (x right, y down), when it is over the window and has moved
    /// since the window opened.
    pub mouse: Option<(f32, f32)>,
}

/// A chapter demo: its scene, keys and drawing. Everything else is the runtime's.
pub trait Chapter {
    /// Name shown in the window title and the stats (`ch02-3d`).
    fn name(&self) -> &str;

    /// One line per key the chapter handles, printed when the window opens.
    fn key_help(&self) -> Vec<&'static str> {
        Vec::new()
    }

    /// Whether H (heat map of steps per pixel) means something for this chapter.
    fn has_heat_map(&self) -> bool {
        true
    }

    /// Draw one frame into `frame` and return the work it counted.
    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters;

    /// A key was pressed; return a message to print if it changed something.
    fn key(&mut self, _key: Key) -> Option<String> {
        None
    }

    /// The mouse was dragged with the left button by `dx`, `dy` pixels.
    fn drag(&mut self, _dx: f32, _dy: f32) {}

    /// Short state for the window title (the current mode, a parameter).
    fn status(&self) -> String {
        String::new()
    }

    /// The march settings of the primary rays, for the runtime's accuracy keys (`[` and `]`
    /// divide or multiply epsilon by 10, R toggles over-relaxation, P the pixel-footprint
    /// epsilon). `None` (the default) switches those keys off.
    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        None
    }

    /// Asked once per window-loop pass: whether the chapter has something new to show even
    /// though nothing the runtime knows of changed (a scene file was saved, say). The default
    /// is `false`: a paused, untouched chapter is not re-rendered.
    fn wants_redraw(&mut self) -> bool {
        false
    }
}

/// Run a chapter as its flags say: one headless frame to `--png`, or the window.
/// Errors are printed as one line on stderr and give a non-zero exit code.
#[must_use]
pub fn run<C: Chapter>(mut chapter: C, args: &CommonArgs) -> ExitCode {
    match run_inner(&mut chapter, args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}

fn run_inner<C: Chapter>(chapter: &mut C, args: &CommonArgs) -> Result<(), String> {
    args.validate()?;
    sdf_core::accel::set_textbook(args.textbook);
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| format!("cannot set up {n} render threads: {e}"))?;
    }
    match &args.png {
        Some(path) => {
            output::check_writable(path)?;
            let (frame, stats) = render_once(chapter, args);
            output::write_png_atomic(path, &frame)?;
            eprintln!(
                "wrote {} ({}x{}, {:.1} ms, {:.1} steps/px mean, {} max)",
                path.display(),
                frame.width,
                frame.height,
                stats.render_ms,
                stats.steps_mean,
                stats.steps_max
            );
            if let Some(s) = &args.stats {
                output::write_stats(s, &stats)?;
            }
            Ok(())
        }
        None => window::run_window(chapter, args),
    }
}

/// Render one frame headless at the flags' size and time; return it with its statistics.
pub fn render_once<C: Chapter>(chapter: &mut C, args: &CommonArgs) -> (Frame, FrameStats) {
    let mut frame = Frame::new(args.width, args.height);
    let ctx = FrameContext {
        time: args.time,
        heat_map: args.heat,
        mouse: None,
    };
    let start = Instant::now();
    let counters = chapter.render(&mut frame, &ctx);
    let ms = start.elapsed().as_secs_f64() * 1e3;
    let stats = FrameStats::new(chapter.name(), &frame, &counters, ctx.time, ms);
    (frame, stats)
}
