use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch06_booleans::Args::parse();
    match ch06_booleans::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
