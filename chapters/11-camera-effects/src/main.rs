use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch11_camera_effects::Args::parse();
    match ch11_camera_effects::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
