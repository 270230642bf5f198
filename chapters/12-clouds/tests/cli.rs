//! `ch12-clouds` as a user runs it: bad flags are clear errors; the volume's work is counted,
//! zero without clouds, and the solids cost the same with and without them.

use sdf_tests::cli::{
    assert_clear_errors, assert_no_display_hint, assert_writes_png, counter, stats,
};
use sdf_tests::xwindow::assert_key_changes_title;

const BIN: &str = env!("CARGO_BIN_EXE_ch12-clouds");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn volume_work_is_counted_and_zero_without_clouds() {
    let clouds = small(&[]);
    let fixed = small(&["--fixed"]);
    let dark = small(&["--no-light-march"]);
    let none = small(&["--no-clouds"]);
    assert!(counter(&clouds, "volume_steps") > 0);
    assert!(counter(&clouds, "volume_light_steps") > 0);
    assert!(counter(&fixed, "volume_steps") > counter(&clouds, "volume_steps"));
    assert_eq!(counter(&dark, "volume_light_steps"), 0);
    assert_eq!(
        counter(&dark, "volume_steps"),
        counter(&clouds, "volume_steps")
    );
    assert_eq!(counter(&none, "volume_steps"), 0);
    assert_eq!(counter(&none, "volume_light_steps"), 0);
    // The volume evaluates no SDF: the solids' work is the same with or without clouds.
    for key in ["primary_rays", "sdf_evals", "shadow_rays", "hits", "misses"] {
        assert_eq!(counter(&clouds, key), counter(&none, key), "{key}");
    }
    for s in [&clouds, &fixed, &dark, &none] {
        assert_eq!(counter(s, "nonfinite_pixels"), 0);
        assert_eq!(counter(s, "reflection_rays"), 0);
    }
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch12-cli.png", (96, 54), &["--time", "3"]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--step", "0"],
            &["--step", "-1"],
            &["--step", "nan"],
            &["--step", "3"],
            &["--density", "-0.5"],
            &["--density", "inf"],
            &["--density", "100"],
            &["--fixed", "yes"],
        ],
    );
}

#[test]
fn without_a_display_it_says_how_to_render_headless() {
    assert_no_display_hint(BIN);
}

#[test]
fn window_opens_and_its_key_changes_the_title() {
    assert_key_changes_title(BIN, "ch12-clouds", "light march on", "l", "light march off");
}
