use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch04_shadows::Args::parse();
    match ch04_shadows::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
