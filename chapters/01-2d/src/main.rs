use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch01_2d::Args::parse();
    match ch01_2d::Basics2d::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
