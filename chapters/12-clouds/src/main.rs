use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = ch12_clouds::Args::parse();
    match ch12_clouds::Demo::new(&args) {
        Ok(chapter) => sdf_app::run(chapter, &args.common),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(2)
        }
    }
}
