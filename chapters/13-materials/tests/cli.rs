//! `ch13-materials` as a user runs it: bad flags are clear errors; procedural shading is
//! counted and costs no SDF evaluation or ray; --png writes the image.

use sdf_tests::cli::{
    assert_clear_errors, assert_no_display_hint, assert_writes_png, counter, stats,
};
use sdf_tests::xwindow::assert_key_changes_title;

const BIN: &str = env!("CARGO_BIN_EXE_ch13-materials");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn patterns_cost_shading_only() {
    let base = small(&[]);
    let flat = small(&["--no-bump"]);
    let wood = small(&["--all", "wood"]);
    assert!(counter(&base, "procedural_shades") > 0);
    assert!(
        counter(&base, "procedural_shades") <= counter(&base, "hits") + counter(&base, "near_hits")
    );
    // The same objects are hit whatever pattern is on them: the count does not change.
    for s in [&flat, &wood] {
        assert_eq!(
            counter(s, "procedural_shades"),
            counter(&base, "procedural_shades")
        );
        for key in ["primary_rays", "primary_rays", "hits", "misses"] {
            assert_eq!(counter(s, key), counter(&base, key), "{key}");
        }
    }
    // Bump mapping perturbs normals, not the geometry: the primary evaluations are equal.
    let primary = |s: &serde_json::Value| counter(s, "sdf_evals") - counter(s, "shadow_evals");
    assert_eq!(primary(&flat), primary(&base));
    for s in [&base, &flat, &wood] {
        assert_eq!(counter(s, "nonfinite_pixels"), 0);
        assert_eq!(counter(s, "reflection_rays"), 0);
        assert_eq!(counter(s, "volume_steps"), 0);
        assert_eq!(counter(s, "dof_samples"), 0);
    }
}

#[test]
fn png_is_written() {
    assert_writes_png(BIN, "ch13-cli.png", (96, 54), &[]);
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--cycle", "5"],
            &["--cycle", "-1"],
            &["--all", "velvet"],
            &["--light-angle", "nan"],
            &["--light-angle", "inf"],
            &["--light-angle", "1e9"],
        ],
    );
}

#[test]
fn without_a_display_it_says_how_to_render_headless() {
    assert_no_display_hint(BIN);
}

#[test]
fn window_opens_and_its_key_changes_the_title() {
    assert_key_changes_title(BIN, "ch13-materials", "bump on", "b", "bump off");
}
