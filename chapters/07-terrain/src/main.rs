use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch07_terrain::Args::parse();
    match ch07_terrain::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
