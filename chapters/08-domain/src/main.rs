use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch08_domain::Args::parse();
    match ch08_domain::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
