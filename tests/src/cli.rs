//! Running a chapter binary headless, as a user would from a terminal without a display.

use std::path::PathBuf;
use std::process::{Command, Output};

/// Run `bin` with `args` and no `DISPLAY`, capturing its output.
///
/// # Panics
/// When the binary cannot be started.
#[must_use]
pub fn run(bin: &str, args: &[&str]) -> Output {
    Command::new(bin)
        .args(args)
        .env_remove("DISPLAY")
        .output()
        .unwrap_or_else(|e| panic!("cannot run {bin}: {e}"))
}

/// A path for a temporary output file, unique to this process and `name`.
#[must_use]
pub fn temp_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sdf-tests-{}-{name}", std::process::id()))
}

/// Render one frame headless with `args` and return its `--stats` JSON.
///
/// # Panics
/// When the render fails or the stats are not JSON.
#[must_use]
pub fn stats(bin: &str, args: &[&str]) -> serde_json::Value {
    let png = temp_path(&format!("{}.png", args.join("_").replace(['/', ' '], "-")));
    let mut all = vec![
        "--png",
        png.to_str().expect("utf-8 temp path"),
        "--stats",
        "-",
    ];
    all.extend_from_slice(args);
    let out = run(bin, &all);
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_file(&png);
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| panic!("stats are not JSON ({e})"))
}

/// A counter of a stats object.
///
/// # Panics
/// When it is missing or not an unsigned integer.
#[must_use]
pub fn counter(stats: &serde_json::Value, key: &str) -> u64 {
    stats[key]
        .as_u64()
        .unwrap_or_else(|| panic!("stats have no counter {key}: {stats}"))
}

/// Assert that each argument list is refused the way a user should see it: exit code 2, a
/// line starting with `error`, and no panic.
///
/// # Panics
/// When one is not.
pub fn assert_clear_errors(bin: &str, cases: &[&[&str]]) {
    for args in cases {
        let out = run(bin, args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

/// Assert that running `bin` without a display fails clearly and says how to use `--png`.
///
/// # Panics
/// When it does not.
pub fn assert_no_display_hint(bin: &str) {
    let out = run(bin, &[]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no display") && err.contains("--png"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

/// Assert that `bin --png FILE --width W --height H` plus `extra` flags succeeds and writes a
/// PNG of that size (in the temporary folder, under `name`, removed afterwards).
///
/// # Panics
/// When it does not.
pub fn assert_writes_png(bin: &str, name: &str, (w, h): (u32, u32), extra: &[&str]) {
    let png = temp_path(name);
    let (ws, hs) = (w.to_string(), h.to_string());
    let mut args = vec![
        "--png",
        png.to_str().unwrap(),
        "--width",
        &ws,
        "--height",
        &hs,
    ];
    args.extend_from_slice(extra);
    let out = run(bin, &args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (w, h));
    let _ = std::fs::remove_file(&png);
}
