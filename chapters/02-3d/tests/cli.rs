//! The chapter binary as a user runs it: flags, PNG output, errors, the window.

use std::time::Duration;

use sdf_tests::cli::{assert_clear_errors, assert_no_display_hint};
use sdf_tests::golden::{compare, Tolerance};
use sdf_tests::xwindow::{display_available, AppWindow};

const BIN: &str = env!("CARGO_BIN_EXE_ch02-3d");

fn run(args: &[&str]) -> std::process::Output {
    sdf_tests::cli::run(BIN, args)
}

#[test]
fn png_is_written_atomically_and_deterministically() {
    let dir = tempfile_dir();
    let a = dir.join("a.png");
    let b = dir.join("b.png");
    let stats = dir.join("stats.json");
    let out = run(&[
        "--png",
        a.to_str().unwrap(),
        "--time",
        "2",
        "--stats",
        stats.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(run(&["--png", b.to_str().unwrap(), "--time", "2"])
        .status
        .success());
    assert_eq!(
        std::fs::read(&a).unwrap(),
        std::fs::read(&b).unwrap(),
        "same flags, same bytes"
    );
    let img = image::open(&a).unwrap();
    assert_eq!((img.width(), img.height()), (640, 360));
    let json = std::fs::read_to_string(&stats).unwrap();
    for key in [
        "\"width\": 640",
        "\"height\": 360",
        "\"primary_rays\": 230400",
        "\"shadow_rays\": 0",
        "\"reflection_rays\": 0",
    ] {
        assert!(json.contains(key), "stats lack {key}: {json}");
    }
    for key in ["sdf_evals", "steps_mean", "steps_max", "render_ms"] {
        assert!(json.contains(key), "stats lack {key}");
    }
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
}

#[test]
fn unwritable_path_is_a_clear_error_and_leaves_nothing() {
    let dir = tempfile_dir();
    let target = dir.join("missing").join("out.png");
    let out = run(&["--png", target.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with("error: cannot write") && err.contains("does not exist"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");
    assert!(!target.exists());
}

#[test]
fn bad_flags_are_errors_not_panics() {
    assert_clear_errors(
        BIN,
        &[
            &["--width", "0"],
            &["--height", "-3"],
            &["--epsilon", "-1", "--png", "/tmp/never.png"],
            &["--max-steps", "0", "--png", "/tmp/never.png"],
            &["--time", "NaN", "--png", "/tmp/never.png"],
            &["--shading", "glossy"],
            &["--bogus"],
        ],
    );
}

#[test]
fn no_display_says_how_to_render_headless() {
    assert_no_display_hint(BIN);
}

/// Under Xvfb: the window opens, shows the same picture as `--png`, H switches to the heat
/// map, and ESC closes it.
#[test]
fn window_shows_the_frame_and_escape_closes_it() {
    if !display_available() {
        return;
    }
    let dir = tempfile_dir();
    let png = dir.join("ref.png");
    assert!(run(&["--png", png.to_str().unwrap(), "--time", "0"])
        .status
        .success());
    let reference = image::open(&png).unwrap().to_rgb8();

    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &["--paused", "--time", "0"],
        "ch02-3d",
    );
    let shot = w.screenshot();
    assert_eq!(shot.dimensions(), (640, 360), "window size");
    let cmp = compare(&shot, &reference, &Tolerance::SCREENSHOT);
    assert!(
        cmp.within(&Tolerance::SCREENSHOT),
        "window differs from --png: {cmp:?}"
    );
    assert!(w.title().contains("paused"), "title: {}", w.title());

    w.press("h");
    std::thread::sleep(Duration::from_millis(600));
    let heat = w.screenshot();
    let cmp = compare(&heat, &reference, &Tolerance::SCREENSHOT);
    assert!(
        !cmp.within(&Tolerance::SCREENSHOT),
        "H did not change the picture"
    );

    // The accuracy keys: ] multiplies epsilon by 10, R turns on over-relaxation; the title
    // shows the settings and the evaluations per pixel.
    assert!(
        w.title().contains("eps 1e-3 textbook") && w.title().contains("evals/px"),
        "{}",
        w.title()
    );
    w.press("bracketright");
    w.press("r");
    std::thread::sleep(Duration::from_millis(900));
    assert!(
        w.title().contains("eps 1e-2 relaxed 1.6"),
        "title after ] and R: {}",
        w.title()
    );

    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "exit {status}: {err}");
    assert!(!err.contains("panicked"), "{err}");
}

fn tempfile_dir() -> std::path::PathBuf {
    let base = std::env::temp_dir().join(format!(
        "ch02-cli-{}-{:?}",
        std::process::id(),
        std::thread::current().id()
    ));
    let _ = std::fs::remove_dir_all(&base);
    std::fs::create_dir_all(&base).unwrap();
    base
}
