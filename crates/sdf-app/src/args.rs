//! The flags every chapter accepts (flatten [`CommonArgs`] into the chapter's own parser).

use std::path::PathBuf;

use clap::Args;

/// Largest accepted image side in pixels.
pub const MAX_SIDE: u32 = 16_384;
/// Largest accepted pixel count (64 megapixels, 256 MiB of frame buffer).
pub const MAX_PIXELS: u64 = 64 * 1024 * 1024;

/// Flags shared by all chapters.
#[derive(Args, Clone, Debug, PartialEq)]
pub struct CommonArgs {
    /// Render one frame headless to this PNG file and exit (no window needed).
    #[arg(long, value_name = "PATH")]
    pub png: Option<PathBuf>,

    /// Image width in pixels.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE as i64))]
    pub width: u32,

    /// Image height in pixels.
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(1..=MAX_SIDE as i64))]
    pub height: u32,

    /// Fix the animation time in seconds (deterministic output); the window starts there.
    #[arg(
        long,
        default_value_t = 0.0,
        value_name = "SECONDS",
        allow_negative_numbers = true
    )]
    pub time: f32,

    /// Write the frame's counters as JSON to this path (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    pub stats: Option<PathBuf>,

    /// Start with the heat map of steps per pixel instead of the shaded image (key H).
    #[arg(long)]
    pub heat: bool,

    /// Open the window with the animation paused (SPACE resumes).
    #[arg(long)]
    pub paused: bool,

    /// Render threads (default: all cores).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    pub threads: Option<u16>,

    /// March the slides' way: ray by ray through the whole scene, every fast path off
    /// (packets, layouts, skipped space). Slower; the counters are the plain loop's.
    #[arg(long)]
    pub textbook: bool,
}

impl CommonArgs {
    /// Checks clap cannot express: finite time, a frame that fits in memory.
    pub fn validate(&self) -> Result<(), String> {
        if !self.time.is_finite() {
            return Err(format!(
                "--time must be a finite number of seconds, got {}",
                self.time
            ));
        }
        let pixels = u64::from(self.width) * u64::from(self.height);
        if pixels > MAX_PIXELS {
            return Err(format!(
                "--width {} --height {} is {pixels} pixels, more than the limit of {MAX_PIXELS}",
                self.width, self.height
            ));
        }
        Ok(())
    }
}

impl Default for CommonArgs {
    fn default() -> Self {
        CommonArgs {
            png: None,
            width: 640,
            height: 360,
            time: 0.0,
            stats: None,
            heat: false,
            paused: false,
            threads: None,
            textbook: false,
        }
    }
}
