use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch05_reflections::Args::parse();
    match ch05_reflections::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
