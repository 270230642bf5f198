use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch03_lighting::Args::parse();
    match ch03_lighting::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
