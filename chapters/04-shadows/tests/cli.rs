//! `ch04-shadows` as a user runs it: each mode's cost shows in the stats; errors are clear.

use sdf_tests::cli::{assert_clear_errors, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch04-shadows");

fn small(mode: &str) -> serde_json::Value {
    stats(
        BIN,
        &["--width", "160", "--height", "90", "--shadows", mode],
    )
}

#[test]
fn switching_shadows_off_removes_exactly_their_cost() {
    let none = small("none");
    assert_eq!(counter(&none, "shadow_rays"), 0);
    assert_eq!(counter(&none, "shadow_evals"), 0);
    for mode in ["hard", "soft", "improved"] {
        let s = small(mode);
        assert!(counter(&s, "shadow_rays") > 0, "{mode}");
        assert_eq!(counter(&s, "primary_rays"), counter(&none, "primary_rays"));
        assert_eq!(
            counter(&s, "sdf_evals") - counter(&s, "shadow_evals"),
            counter(&none, "sdf_evals"),
            "{mode}: the shadows' evaluations are exactly the difference"
        );
    }
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[&["--shadows", "fuzzy"], &["--k", "0"], &["--k", "nan"]],
    );
}
