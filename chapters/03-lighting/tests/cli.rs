//! `ch03-lighting` as a user runs it: flags, stats, errors.

use sdf_tests::cli::{assert_clear_errors, assert_no_display_hint, counter, stats};

const BIN: &str = env!("CARGO_BIN_EXE_ch03-lighting");
const SMALL: [&str; 4] = ["--width", "160", "--height", "90"];

#[test]
fn flat_shading_casts_no_shadow_rays_and_lit_modes_do() {
    let flat = stats(BIN, &[&SMALL[..], &["--shading", "flat"]].concat());
    assert_eq!(counter(&flat, "shadow_rays"), 0);
    let pbr = stats(BIN, &[&SMALL[..], &["--shading", "pbr"]].concat());
    assert!(counter(&pbr, "shadow_rays") > 0);
    assert_eq!(counter(&pbr, "reflection_rays"), 0, "no material reflects");
}

#[test]
fn fog_costs_no_evaluations() {
    let none = stats(BIN, &SMALL);
    for fog in ["exponential", "height"] {
        let fogged = stats(BIN, &[&SMALL[..], &["--fog", fog]].concat());
        assert_eq!(
            counter(&fogged, "sdf_evals"),
            counter(&none, "sdf_evals"),
            "{fog}"
        );
    }
}

#[test]
fn bad_flags_are_clear_errors() {
    assert_clear_errors(
        BIN,
        &[
            &["--shading", "phong"],
            &["--scene", "teapot"],
            &["--fog", "thick"],
        ],
    );
    assert_no_display_hint(BIN);
}
