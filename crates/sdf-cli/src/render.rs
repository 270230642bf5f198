//! `sdf render FILE --png OUT`: one frame of a scene file, headless, with the chapters' flags.

use std::path::PathBuf;

use clap::Args;
use sdf_app::CommonArgs;

use crate::view::{headless, with_resolution, FileScene};

/// Flags of `sdf render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// The scene file (RON, see docs/scene-format.md).
    pub file: PathBuf,
    /// Flags every chapter shares (`--png` is required here).
    #[command(flatten)]
    pub common: CommonArgs,
}

/// `sdf render`: parse, render, write the PNG atomically.
pub fn run(args: &RenderArgs) -> Result<(), String> {
    args.common.validate()?;
    let Some(png) = &args.common.png else {
        return Err("sdf render needs --png OUT (for a window use `sdf view FILE`)".into());
    };
    let mut scene = FileScene::load(&args.file)?;
    let common = with_resolution(&args.common, &scene);
    if let Some(n) = common.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| format!("cannot set up {n} render threads: {e}"))?;
    }
    headless(&mut scene, &common, png)
}
