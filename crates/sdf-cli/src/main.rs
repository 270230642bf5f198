//! `sdf`: tools around the sphere-tracing core.
//!
//! `sdf trace` marches one ray through a named scene and shows every step; `sdf bench`
//! renders chapter scenes headless and prints their cost per frame.

mod accuracy;
mod bench;
mod plot;
mod render;
mod trace;
mod view;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Tools around the sphere-tracing core.
#[derive(Parser, Debug)]
#[command(name = "sdf", version, about = "Tools around the sphere-tracing core")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Trace one ray through a scene and show the march step by step.
    Trace(trace::TraceArgs),
    /// Render chapter scenes headless for N frames and print what each frame costs.
    Bench(bench::BenchArgs),
    /// Sweep march methods and epsilons over scenes: time, evaluations and error vs a reference.
    Accuracy(accuracy::AccuracyArgs),
    /// Open a scene file (RON) in a window and reload it whenever it is saved.
    View(view::ViewArgs),
    /// Render a scene file (RON) headless to a PNG.
    Render(render::RenderArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Trace(args) => trace::run(&args),
        Command::Bench(args) => bench::run(&args),
        Command::Accuracy(args) => accuracy::run(&args),
        Command::View(args) => view::run(&args),
        Command::Render(args) => render::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
