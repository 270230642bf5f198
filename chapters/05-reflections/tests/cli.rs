//! `ch05-reflections` as a user runs it: bounces show in the stats; errors are clear; the
//! window opens under Xvfb and + adds a bounce.

use std::time::Duration;

use sdf_tests::cli::{assert_clear_errors, counter, stats};
use sdf_tests::xwindow::{display_available, AppWindow};

const BIN: &str = env!("CARGO_BIN_EXE_ch05-reflections");

/// (reflection rays, primary hits) of a small frame.
fn reflection_rays(bounces: &str) -> (u64, u64) {
    let s = stats(
        BIN,
        &["--width", "96", "--height", "54", "--bounces", bounces],
    );
    (
        counter(&s, "reflection_rays"),
        counter(&s, "hits") + counter(&s, "near_hits"),
    )
}

#[test]
fn more_bounces_cast_more_reflection_rays_and_zero_casts_none() {
    let ((zero, _), (one, hits), (three, _)) = (
        reflection_rays("0"),
        reflection_rays("1"),
        reflection_rays("3"),
    );
    assert_eq!(zero, 0);
    assert!(one > 0 && three > one, "{one} {three}");
    // Every surface in the room reflects more than the minimum weight: one bounce is exactly
    // one reflection ray per shaded primary surface (hits and near hits).
    assert_eq!(one, hits);
    assert!(hits > 96 * 54 * 99 / 100, "almost every pixel hits: {hits}");
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(BIN, &[&["--bounces", "99"], &["--bounces", "-1"]]);
}

#[test]
fn window_opens_and_plus_adds_a_bounce() {
    if !display_available() {
        return;
    }
    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &[
            "--paused",
            "--width",
            "320",
            "--height",
            "180",
            "--bounces",
            "1",
        ],
        "ch05-reflections",
    );
    assert!(w.title().contains("1 bounces"), "{}", w.title());
    w.press("plus");
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        w.title().contains("2 bounces"),
        "title after +: {}",
        w.title()
    );
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "{status}: {err}");
}
