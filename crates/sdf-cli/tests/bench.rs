//! `sdf bench` as a tool reads it: a JSON list of rows with at least `scene` and `fps`.

use std::process::Command;

const BIN: &str = env!("CARGO_BIN_EXE_sdf");

#[test]
fn json_rows_name_the_scene_and_its_fps() {
    let out = Command::new(BIN)
        .args([
            "bench",
            "ch01-2d",
            "ch02-3d",
            "--frames",
            "2",
            "--width",
            "48",
            "--height",
            "27",
            "--json",
            "--threads",
            "1",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = rows.as_array().expect("a list");
    assert_eq!(rows.len(), 2);
    for (row, name) in rows.iter().zip(["ch01-2d", "ch02-3d"]) {
        assert_eq!(row["scene"], name);
        let fps = row["fps"].as_f64().unwrap();
        let ms = row["ms_median"].as_f64().unwrap();
        assert!(
            fps > 0.0 && (fps * ms - 1000.0).abs() < 1e-6,
            "fps = 1000 / ms: {row}"
        );
        assert_eq!(row["threads"], 1);
        assert_eq!(row["frames"], 2);
    }
    // 48 x 27 pixels, one primary ray each. The 3D chapter marches only the rays that meet
    // an object's box (the floor and the sky are met analytically), so fewer steps than
    // pixels, but some; and its counters see every hit's normal evaluated.
    let steps = rows[1]["steps_per_px"].as_f64().unwrap();
    assert!(steps > 0.0 && steps.is_finite(), "{}", rows[1]);
    assert!(
        rows[1]["evals_per_px"].as_f64().unwrap() >= 1.0,
        "{}",
        rows[1]
    );
}

#[test]
fn unknown_chapter_is_a_clear_error() {
    let out = Command::new(BIN)
        .args(["bench", "ch99-nothing"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown chapter") && err.contains("ch02-3d"),
        "{err}"
    );
}
