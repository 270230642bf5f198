//! `ch09-occlusion` as a user runs it: bad flags are clear errors; --png and --stats work;
//! without AO there is no AO work, with it exactly `samples` evaluations per AO point.

use sdf_tests::cli::{assert_clear_errors, assert_writes_png, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch09-occlusion");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn stats_show_the_ao_work() {
    let off = small(&["--no-ao"]);
    assert_eq!(counter(&off, "ao_points"), 0);
    assert_eq!(counter(&off, "ao_evals"), 0);
    for samples in ["1", "5", "16"] {
        let on = small(&["--samples", samples]);
        let n: u64 = samples.parse().unwrap();
        assert_eq!(counter(&on, "ao_evals"), n * counter(&on, "ao_points"));
        assert_eq!(
            counter(&on, "sdf_evals"),
            counter(&off, "sdf_evals") + counter(&on, "ao_evals")
        );
        assert_eq!(counter(&on, "nonfinite_pixels"), 0);
    }
    let only = small(&["--ao-only"]);
    assert_eq!(counter(&only, "ao_points"), counter(&only, "hits"));
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch09.png", (64, 36), &[]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--samples", "0"],
            &["--samples", "65"],
            &["--samples", "x"],
            &["--step", "0"],
            &["--step", "-0.1"],
            &["--strength", "-1"],
            &["--strength", "nan"],
        ],
    );
}

#[test]
fn the_window_shows_the_a_key_change_in_its_title() {
    use sdf_tests::xwindow::{display_available, AppWindow};
    use std::time::Duration;
    if !display_available() {
        return;
    }
    let w = AppWindow::open(
        std::path::Path::new(BIN),
        &["--paused", "--width", "160", "--height", "90"],
        "ch09-occlusion",
    );
    w.press("a");
    std::thread::sleep(Duration::from_millis(1500));
    assert!(w.title().contains("AO off"), "title after A: {}", w.title());
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "{status}: {err}");
}
