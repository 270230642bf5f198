//! `ch03-lighting` as a user runs it: flags, stats, errors.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_ch03-lighting");

fn run(args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .env_remove("DISPLAY")
        .output()
        .expect("binary runs")
}

fn stats(args: &[&str]) -> String {
    let png = std::env::temp_dir().join(format!(
        "ch03-{}-{}.png",
        std::process::id(),
        args.join("_")
    ));
    let mut all = vec![
        "--png",
        png.to_str().unwrap(),
        "--stats",
        "-",
        "--width",
        "160",
        "--height",
        "90",
    ];
    all.extend_from_slice(args);
    let out = run(&all);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn flat_shading_casts_no_shadow_rays_and_lit_modes_do() {
    let flat = stats(&["--shading", "flat"]);
    assert!(flat.contains("\"shadow_rays\": 0,"), "{flat}");
    let pbr = stats(&["--shading", "pbr"]);
    assert!(!pbr.contains("\"shadow_rays\": 0,"), "{pbr}");
    assert!(
        pbr.contains("\"reflection_rays\": 0,"),
        "no material reflects: {pbr}"
    );
}

#[test]
fn bad_flags_are_clear_errors() {
    for args in [&["--shading", "phong"][..], &["--scene", "teapot"]] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let err = String::from_utf8_lossy(&run(&[]).stderr).to_string();
    assert!(err.contains("no display") && err.contains("--png"), "{err}");
}
