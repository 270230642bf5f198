//! `ch08-domain` as a user runs it: bad flags are clear errors; --png and --stats work; the
//! Lipschitz correction costs steps.

use sdf_tests::cli::{assert_clear_errors, assert_writes_png, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch08-domain");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn every_operator_renders_finite_frames() {
    for mode in [
        "repeat",
        "repeat-limited",
        "mirror",
        "fold",
        "polar",
        "twist",
        "bend",
    ] {
        let s = small(&["--mode", mode]);
        assert_eq!(counter(&s, "nonfinite_pixels"), 0, "{mode}");
        assert_eq!(counter(&s, "reflection_rays"), 0, "{mode}");
        assert_eq!(counter(&s, "ao_evals"), 0, "{mode}");
        assert!(counter(&s, "hits") > 0, "{mode}");
    }
}

#[test]
fn the_correction_costs_steps() {
    let corrected = small(&["--mode", "twist"]);
    let raw = small(&["--mode", "twist", "--uncorrected"]);
    assert!(
        counter(&corrected, "sdf_evals") > counter(&raw, "sdf_evals"),
        "{corrected} {raw}"
    );
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch08.png", (64, 36), &[]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--mode", "warp"],
            &["--strength", "-1"],
            &["--strength", "9"],
            &["--strength", "nan"],
            &["--width", "0"],
        ],
    );
}

#[test]
fn the_window_shows_the_l_key_change_in_its_title() {
    use sdf_tests::xwindow::{display_available, AppWindow};
    use std::time::Duration;
    if !display_available() {
        return;
    }
    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &["--paused", "--width", "160", "--height", "90"],
        "ch08-domain",
    );
    w.press("l");
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        w.title().contains("uncorrected"),
        "title after L: {}",
        w.title()
    );
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "{status}: {err}");
}
