use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch09_occlusion::Args::parse();
    match ch09_occlusion::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
