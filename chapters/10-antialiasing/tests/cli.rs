//! `ch10-antialiasing` as a user runs it: bad flags are clear errors; --png and --stats work;
//! each method's extra rays show in `aa_samples`.

use sdf_tests::cli::{assert_clear_errors, assert_writes_png, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch10-antialiasing");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn stats_show_the_extra_samples() {
    let pixels = 160 * 90;
    let none = small(&["--aa", "none"]);
    assert_eq!(counter(&none, "aa_samples"), 0);
    assert_eq!(counter(&none, "primary_rays"), pixels);
    let grid = small(&["--aa", "grid3"]);
    assert_eq!(counter(&grid, "aa_samples"), 8 * pixels);
    assert_eq!(counter(&grid, "primary_rays"), 9 * pixels);
    let adaptive = small(&["--aa", "adaptive"]);
    let refined = counter(&adaptive, "aa_pixels");
    assert!(refined > 0 && refined < pixels / 4, "{adaptive}");
    assert_eq!(counter(&adaptive, "aa_samples"), 4 * refined);
    let cone = small(&["--aa", "cone"]);
    assert_eq!(counter(&cone, "aa_samples"), 0);
    assert!(counter(&cone, "aa_pixels") > 0);
    for s in [none, grid, adaptive, cone] {
        assert_eq!(counter(&s, "nonfinite_pixels"), 0);
    }
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch10.png", (64, 36), &["--show-mask"]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--aa", "msaa"],
            &["--aa", "grid17"],
            &["--threshold", "0"],
            &["--threshold", "2"],
            &["--threshold", "nan"],
        ],
    );
}

#[test]
fn the_window_shows_the_6_key_change_in_its_title() {
    use sdf_tests::xwindow::{display_available, AppWindow};
    use std::time::Duration;
    if !display_available() {
        return;
    }
    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &["--paused", "--width", "160", "--height", "90"],
        "ch10-antialiasing",
    );
    w.press("6");
    std::thread::sleep(Duration::from_millis(1500));
    assert!(w.title().contains("cone"), "title after 6: {}", w.title());
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "{status}: {err}");
}
