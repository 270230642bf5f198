//! `ch07-terrain` as a user runs it: PNGs for both sources, honest counters, clear errors.

use sdf_tests::cli::{assert_clear_errors, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch07-terrain");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90", "--time", "2"], flags].concat(),
    )
}

#[test]
fn both_sources_render_with_sky_ground_and_shadows() {
    for source in ["fbm", "texture"] {
        let s = small(&["--source", source]);
        assert_eq!(counter(&s, "primary_rays"), 160 * 90, "{source}");
        assert!(counter(&s, "hits") > 160 * 90 / 3, "{source}: ground");
        assert!(counter(&s, "misses") > 160 * 90 / 10, "{source}: sky");
        assert!(counter(&s, "shadow_rays") > 0, "{source}");
        assert_eq!(counter(&s, "nonfinite_pixels"), 0, "{source}");
    }
}

#[test]
fn every_march_renders_and_the_local_bounds_take_the_fewest_steps() {
    // The bounded march with the local bounds (the packet path) steps fewer times than
    // bisection's long steps and the talk's overshooting ones (13.2, 23.8, 16.3 per pixel).
    let bounded = small(&["--march", "bounded"]);
    let bisection = small(&["--march", "bisection"]);
    let talk = small(&["--march", "talk"]);
    let mean = |s: &serde_json::Value| s["steps_mean"].as_f64().unwrap();
    assert!(mean(&bounded) < mean(&bisection));
    assert!(mean(&bounded) < mean(&talk));
    assert_eq!(counter(&bounded, "step_limits"), 0);
    assert_eq!(counter(&bounded, "nonfinite_pixels"), 0);
}

#[test]
fn more_octaves_cost_more_steps() {
    let few = small(&["--octaves", "2"]);
    let many = small(&["--octaves", "10"]);
    assert!(many["steps_mean"].as_f64().unwrap() > few["steps_mean"].as_f64().unwrap());
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--source", "lidar"],
            &["--octaves", "0"],
            &["--octaves", "13"],
            &["--octaves", "many"],
            &["--march", "fast"],
        ],
    );
}
