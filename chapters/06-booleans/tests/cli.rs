//! `ch06-booleans` as a user runs it: bad flags are clear errors; no reflection rays are cast;
//! the operator changes the work the march does.

use sdf_tests::cli::{assert_clear_errors, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch06-booleans");

fn small(flags: &[&str]) -> serde_json::Value {
    stats(
        BIN,
        &[&["--width", "160", "--height", "90"], flags].concat(),
    )
}

#[test]
fn stats_show_no_reflection_rays_and_every_option_renders() {
    for flags in [
        &[][..],
        &["--op", "subtract"][..],
        &["--op", "intersect", "--smooth", "root", "--k", "0.5"][..],
        &["--smooth", "chamfer", "--k", "2"][..],
        &["--smooth", "exponential", "--k", "0"][..],
    ] {
        let s = small(flags);
        assert_eq!(counter(&s, "reflection_rays"), 0, "{flags:?}");
        assert_eq!(counter(&s, "reflection_evals"), 0, "{flags:?}");
        assert!(counter(&s, "shadow_rays") > 0, "{flags:?}");
        assert_eq!(counter(&s, "nonfinite_pixels"), 0, "{flags:?}");
        assert_eq!(counter(&s, "other_outcomes"), 0, "{flags:?}");
    }
}

#[test]
fn smooth_with_k_zero_is_the_sharp_frame() {
    let sharp = small(&["--op", "subtract"]);
    let zero = small(&["--op", "subtract", "--smooth", "cubic", "--k", "0"]);
    for key in ["sdf_evals", "hits", "shadow_evals"] {
        assert_eq!(counter(&sharp, key), counter(&zero, key), "{key}");
    }
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--op", "xor"],
            &["--smooth", "soft"],
            &["--k", "-0.1"],
            &["--k", "2.5"],
            &["--k", "nan"],
            &["--k", "inf"],
        ],
    );
}

#[test]
fn textbook_flag_marches_the_plain_loop() {
    let fast = small(&[]);
    let plain = small(&["--textbook"]);
    assert_eq!(
        counter(&fast, "primary_rays"),
        counter(&plain, "primary_rays")
    );
    // The plain loop walks every grazing floor ray and the whole scene at each step.
    let (f, p) = (
        fast["steps_mean"].as_f64().unwrap(),
        plain["steps_mean"].as_f64().unwrap(),
    );
    assert!(p > 5.0 * f, "textbook {p} steps/px against {f}");
    assert!(counter(&plain, "sdf_evals") > 2 * counter(&fast, "sdf_evals"));
}
