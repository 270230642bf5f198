//! The chapter binary as a user runs it: PNG output, errors, the window under Xvfb.

use std::time::Duration;

use sdf_tests::cli::{assert_clear_errors, assert_no_display_hint};
use sdf_tests::golden::{compare, Tolerance};
use sdf_tests::xwindow::{display_available, AppWindow};

const BIN: &str = env!("CARGO_BIN_EXE_ch01-2d");

fn run(args: &[&str]) -> std::process::Output {
    sdf_tests::cli::run(BIN, args)
}

fn temp_png(name: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("ch01-cli-{}-{name}.png", std::process::id()))
}

#[test]
fn png_same_flags_same_bytes() {
    let (a, b) = (temp_png("a"), temp_png("b"));
    for p in [&a, &b] {
        let out = run(&["--png", p.to_str().unwrap(), "--time", "1.5"]);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
}

#[test]
fn errors_are_clear() {
    assert_clear_errors(
        BIN,
        &[
            &["--smooth", "-1"],
            &["--target", "1,2,3"],
            &["--max-steps", "0"],
            &["--png", "/no/such/dir/x.png"],
        ],
    );
    assert_no_display_hint(BIN);
}

/// Under Xvfb: the window shows the headless frame; ESC closes it.
#[test]
fn window_shows_the_frame_and_escape_closes_it() {
    if !display_available() {
        return;
    }
    let png = temp_png("ref");
    assert!(run(&["--png", png.to_str().unwrap(), "--time", "1.5"])
        .status
        .success());
    let reference = image::open(&png).unwrap().to_rgb8();
    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &["--paused", "--time", "1.5"],
        "ch01-2d",
    );
    // The pointer is outside the window until `press` moves it in, so the mouse circle is at
    // its default place, as in the PNG.
    let shot = w.screenshot();
    let cmp = compare(&shot, &reference, &Tolerance::SCREENSHOT);
    assert!(
        cmp.within(&Tolerance::SCREENSHOT),
        "window differs from --png: {cmp:?}"
    );
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "exit {status}: {err}");
}
