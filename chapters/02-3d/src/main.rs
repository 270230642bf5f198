use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch02_3d::Args::parse();
    match ch02_3d::BasicObjectsChapter::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
