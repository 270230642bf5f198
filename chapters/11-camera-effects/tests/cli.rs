//! `ch11-camera-effects` as a user runs it: bad flags are clear errors; the counters show
//! exactly the extra lens rays and the bloomed pixels, and zero of each when an effect is off.

use sdf_tests::cli::{
    assert_clear_errors, assert_no_display_hint, assert_writes_png, counter, stats,
};
use sdf_tests::xwindow::assert_key_changes_title;

const BIN: &str = env!("CARGO_BIN_EXE_ch11-camera-effects");
const PIXELS: u64 = 160 * 90;

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn counters_are_the_effects_work_and_zero_when_off() {
    let both = small(&["--dof-samples", "5"]);
    assert_eq!(counter(&both, "primary_rays"), 5 * PIXELS);
    assert_eq!(counter(&both, "dof_samples"), 4 * PIXELS);
    assert!(counter(&both, "bloom_pixels") > 0);
    let off = small(&["--no-dof", "--no-bloom"]);
    assert_eq!(counter(&off, "primary_rays"), PIXELS);
    assert_eq!(counter(&off, "dof_samples"), 0);
    assert_eq!(counter(&off, "bloom_pixels"), 0);
    let pinhole = small(&["--aperture", "0", "--no-bloom"]);
    assert_eq!(counter(&pinhole, "dof_samples"), 0);
    assert_eq!(counter(&pinhole, "sdf_evals"), counter(&off, "sdf_evals"));
    let bloom_only = small(&["--no-dof"]);
    assert_eq!(counter(&bloom_only, "dof_samples"), 0);
    assert!(counter(&bloom_only, "bloom_pixels") > 0);
    assert_eq!(
        counter(&bloom_only, "sdf_evals"),
        counter(&off, "sdf_evals")
    );
    for s in [&both, &off, &pinhole, &bloom_only] {
        assert_eq!(counter(s, "nonfinite_pixels"), 0);
        assert_eq!(counter(s, "reflection_rays"), 0);
    }
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch11-cli.png", (96, 54), &[]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--aperture", "-1"],
            &["--aperture", "inf"],
            &["--focus", "0"],
            &["--focus", "nan"],
            &["--dof-samples", "0"],
            &["--dof-samples", "1000"],
            &["--threshold", "-0.5"],
            &["--bloom-radius", "0.5"],
            &["--bloom-intensity", "-1"],
            &["--frobnicate"],
        ],
    );
}

#[test]
fn without_a_display_it_says_how_to_render_headless() {
    assert_no_display_hint(BIN);
}

#[test]
fn window_opens_and_its_key_changes_the_title() {
    assert_key_changes_title(BIN, "ch11-camera-effects", "dof a", "d", "dof off");
}
