//! The command line of `ch01-2d`: the shared flags plus the chapter's own.

use clap::Parser;
use glam::Vec2;
use sdf_app::CommonArgs;

/// Parse a point `X,Y` in world units (both finite numbers).
pub fn parse_point(s: &str) -> Result<Vec2, String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("expected X,Y (two numbers and a comma), got {s:?}"))?;
    let num = |v: &str| -> Result<f32, String> {
        let f: f32 = v
            .trim()
            .parse()
            .map_err(|_| format!("{v:?} in {s:?} is not a number"))?;
        if f.is_finite() {
            Ok(f)
        } else {
            Err(format!("{v:?} in {s:?} is not finite"))
        }
    };
    Ok(Vec2::new(num(x)?, num(y)?))
}

/// Flags of `ch01-2d`.
#[derive(Parser, Clone, Debug)]
#[command(
    name = "ch01-2d",
    about = "Chapter 1: 2D distance fields and the march as circles"
)]
pub struct Args {
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
    /// Start with the smooth union of width K (> 0; key S toggles, +/- change K).
    #[arg(long, value_name = "K", allow_negative_numbers = true)]
    pub smooth: Option<f32>,
    /// Aim the ray at this fixed point (world units) instead of the mouse circle
    /// [default while no mouse was seen: 3.2,-1].
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true)]
    pub target: Option<Vec2>,
    /// Centre of the mouse circle while there is no mouse (PNG output), world units.
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true,
          default_value = "-2,1.6")]
    pub mouse: Vec2,
    /// Start of the ray, world units (inside the view; arrow keys move it).
    #[arg(long, value_name = "X,Y", value_parser = parse_point, allow_hyphen_values = true,
          default_value = "-7.2,-3.4")]
    pub start: Vec2,
    /// Aim the ray so it grazes the rounded box (key G).
    #[arg(long)]
    pub graze: bool,
    /// Step budget of the ray's march (the talk's MAX_ITER).
    #[arg(long, default_value_t = 64,
          value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub max_steps: u32,
    /// Each step moves step-factor × d; above 1 it overshoots (try 1.6).
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub step_factor: f32,
}
