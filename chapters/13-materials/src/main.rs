use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch13_materials::Args::parse();
    match ch13_materials::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
