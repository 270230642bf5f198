//! `exercises`: list the workshop exercises and check them.
//!
//! ```text
//! exercises list
//! exercises check ID [--solution] [--png PATH]
//! exercises check all [--solution]
//! ```
//!
//! Exit code 0 when every check is right, 1 when one is wrong, 2 for bad arguments (an unknown
//! id is answered with the list of ids).

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use exercises::check::{quiet_panics, Verdict};
use exercises::{find, Exercise, Variant, EXERCISES};

const USAGE: &str = "usage: exercises list | exercises check ID|all [--solution] [--png PATH]";

fn list() -> String {
    let mut s = String::from("id      minutes  title (starting point; test name)\n");
    for e in EXERCISES {
        s.push_str(&format!(
            "{:<7} {:>4}     {} ({}; cargo test --release -p exercises {})\n",
            e.id, e.minutes, e.title, e.file, e.test_name
        ));
    }
    s
}

/// The reference picture goes next to yours: `out.png` -> `out-reference.png`.
fn reference_path(path: &Path) -> PathBuf {
    let stem = path
        .file_stem()
        .map_or_else(|| "out".into(), |s| s.to_string_lossy().into_owned());
    let ext = path
        .extension()
        .map_or_else(|| "png".into(), |s| s.to_string_lossy().into_owned());
    path.with_file_name(format!("{stem}-reference.{ext}"))
}

fn check_one(e: &Exercise, variant: Variant, png: Option<&Path>) -> Result<bool, String> {
    let who = match variant {
        Variant::Starter => e.file,
        Variant::Solution => e.solution,
    };
    let report = e.run(variant);
    let verdict = match report.verdict {
        Verdict::Right => "RIGHT",
        Verdict::Wrong => "WRONG",
        Verdict::NotImplemented => "NOT IMPLEMENTED YET",
    };
    println!("{} {} ({}): {verdict}", e.id, e.title, who);
    for line in report.message.lines() {
        println!("  {line}");
    }
    if let Some(path) = png {
        let Some(pictures) = e.pictures else {
            return Err(format!(
                "{} has no picture to write (it is not a visual exercise)",
                e.id
            ));
        };
        let (yours, reference) = match exercises::check::guarded_value(|| pictures(variant)) {
            Ok(p) => p,
            Err(msg) => {
                // The check has already said so; no picture is not a usage error.
                println!("  no picture written: {msg}");
                return Ok(report.passed());
            }
        };
        let reference_file = reference_path(path);
        yours.write_png(path)?;
        reference.write_png(&reference_file)?;
        println!(
            "  wrote {} (yours) and {} (the reference)",
            path.display(),
            reference_file.display()
        );
    }
    Ok(report.passed())
}

fn run(args: &[String]) -> Result<bool, (u8, String)> {
    let bad = |msg: String| Err((2, format!("{msg}\n{USAGE}")));
    match args.first().map(String::as_str) {
        Some("list") if args.len() == 1 => {
            print!("{}", list());
            Ok(true)
        }
        Some("check") => {
            let mut id = None;
            let mut variant = Variant::Starter;
            let mut png = None;
            let mut it = args[1..].iter();
            while let Some(a) = it.next() {
                match a.as_str() {
                    "--solution" => variant = Variant::Solution,
                    "--png" => match it.next() {
                        Some(p) => png = Some(PathBuf::from(p)),
                        None => return bad("--png needs a file name".into()),
                    },
                    flag if flag.starts_with("--") => return bad(format!("unknown flag {flag}")),
                    other if id.is_none() => id = Some(other.to_string()),
                    other => return bad(format!("one exercise id at a time (got {other} too)")),
                }
            }
            let Some(id) = id else {
                return bad("check needs an exercise id or `all`".into());
            };
            if let Some(path) = &png {
                sdf_app::output::check_writable(path).map_err(|e| (2, e))?;
            }
            if id == "all" {
                if png.is_some() {
                    return bad("--png takes one exercise, not all".into());
                }
                let mut passed = 0;
                for e in EXERCISES {
                    passed += usize::from(check_one(e, variant, None).map_err(|e| (2, e))?);
                }
                println!("{passed} of {} exercises right", EXERCISES.len());
                return Ok(passed == EXERCISES.len());
            }
            match find(&id) {
                Some(e) => check_one(e, variant, png.as_deref()).map_err(|e| (2, e)),
                None => Err((
                    2,
                    format!("unknown exercise id `{id}`; the ids are:\n{}", list()),
                )),
            }
        }
        Some(other) => bad(format!("unknown command `{other}`")),
        None => bad("no command".into()),
    }
}

fn main() -> ExitCode {
    quiet_panics();
    let args: Vec<String> = std::env::args().skip(1).collect();
    match run(&args) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err((code, msg)) => {
            eprintln!("error: {msg}");
            ExitCode::from(code)
        }
    }
}
