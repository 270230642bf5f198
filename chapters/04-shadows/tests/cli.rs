//! `ch04-shadows` as a user runs it: each mode's cost shows in the stats; errors are clear.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_ch04-shadows");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .env_remove("DISPLAY")
        .output()
        .expect("binary runs")
}

fn field(json: &str, key: &str) -> u64 {
    let at = json
        .find(&format!("\"{key}\": "))
        .unwrap_or_else(|| panic!("{key} missing: {json}"));
    json[at + key.len() + 4..]
        .split(|c: char| !c.is_ascii_digit())
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

fn stats(mode: &str) -> String {
    let png = std::env::temp_dir().join(format!("ch04-{}-{mode}.png", std::process::id()));
    let out = run(&[
        "--png",
        png.to_str().unwrap(),
        "--stats",
        "-",
        "--width",
        "160",
        "--height",
        "90",
        "--shadows",
        mode,
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn switching_shadows_off_removes_exactly_their_cost() {
    let none = stats("none");
    assert_eq!(field(&none, "shadow_rays"), 0);
    assert_eq!(field(&none, "shadow_evals"), 0);
    for mode in ["hard", "soft", "improved"] {
        let s = stats(mode);
        assert!(field(&s, "shadow_rays") > 0, "{mode}");
        assert_eq!(field(&s, "primary_rays"), field(&none, "primary_rays"));
        assert_eq!(
            field(&s, "sdf_evals") - field(&s, "shadow_evals"),
            field(&none, "sdf_evals"),
            "{mode}: the shadows' evaluations are exactly the difference"
        );
    }
}

#[test]
fn bad_flags_are_clear_errors() {
    for args in [&["--shadows", "fuzzy"][..], &["--k", "0"], &["--k", "nan"]] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}
