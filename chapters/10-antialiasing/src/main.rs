use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch10_antialiasing::Args::parse();
    match ch10_antialiasing::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
