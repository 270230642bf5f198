//! `ch10-antialiasing` as a user runs it: bad flags are clear errors; --png and --stats work;
//! each method's extra rays show in `aa_samples`.

use sdf_tests::cli::{assert_clear_errors, counter, run, stats, temp_path};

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
    let png = temp_path("ch10.png");
    let out = run(
        BIN,
        &[
            "--png",
            png.to_str().unwrap(),
            "--width",
            "64",
            "--height",
            "36",
            "--show-mask",
        ],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let img = image::open(&png).unwrap();
    assert_eq!((img.width(), img.height()), (64, 36));
    let _ = std::fs::remove_file(&png);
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
