//! `sdf trace` against answers known in closed form.

use std::process::Command;

use serde_json::Value;

const BIN: &str = env!("CARGO_BIN_EXE_sdf");

fn trace_json(args: &[&str]) -> Value {
    let mut all = vec!["trace", "--json"];
    all.extend_from_slice(args);
    let out = Command::new(BIN).args(&all).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap()
}

#[test]
fn sphere_head_on_hits_at_four_in_two_steps() {
    let j = trace_json(&["--scene", "sphere", "--origin", "0,0,-5", "--dir", "0,0,1"]);
    assert_eq!(j["outcome"], "hit");
    assert!((f(&j["t"]) - 4.0).abs() < 1e-3);
    // Exact SDF, step factor 1: the first step lands on the surface.
    assert_eq!(j["steps"], 2);
    assert_eq!(j["trace"].as_array().unwrap().len(), 2);
    let n = j["normal"].as_array().unwrap();
    assert!((f(&n[2]) + 1.0).abs() < 1e-3, "normal {n:?}");
    let p = j["point"].as_array().unwrap();
    assert!((f(&p[2]) + 1.0).abs() < 1e-3);
}

#[test]
fn plane_at_45_degrees_hits_at_sqrt2_and_direction_is_normalised() {
    let j = trace_json(&["--scene", "plane", "--origin", "0,1,0", "--dir", "0,-3,3"]);
    assert_eq!(j["outcome"], "hit");
    let eps = 1e-3;
    // t within epsilon / |n·d| of the analytic sqrt(2).
    assert!(
        (f(&j["t"]) - 2f64.sqrt()).abs() <= eps / 0.5f64.sqrt() + 1e-6,
        "t = {}",
        j["t"]
    );
    let d = j["dir"].as_array().unwrap();
    assert!((f(&d[1]) + 0.5f64.sqrt()).abs() < 1e-6);
    // Each step shrinks the distance by (1 - sin 45°): d_k = (1 - 0.7071)^k.
    let trace = j["trace"].as_array().unwrap();
    for (k, step) in trace.iter().enumerate() {
        let expected = (1.0 - 0.5f64.sqrt()).powi(k as i32);
        assert!((f(&step[1]) - expected).abs() < 1e-5, "step {k}: {step:?}");
    }
}

#[test]
fn miss_step_limit_and_inside_are_reported() {
    let j = trace_json(&["--scene", "sphere", "--origin", "0,2,-5", "--dir", "0,0,1"]);
    assert_eq!(j["outcome"], "miss");
    assert!(j["normal"].is_null());
    let j = trace_json(&[
        "--scene",
        "plane",
        "--origin",
        "0,1,0",
        "--dir",
        "0,-0.01,1",
        "--max-steps",
        "10",
    ]);
    assert_eq!(j["outcome"], "step_limit");
    assert_eq!(j["steps"], 10);
    let j = trace_json(&["--scene", "box", "--origin", "0,0,0", "--dir", "1,0,0"]);
    assert_eq!(j["outcome"], "inside");
    assert!((f(&j["distance"]) + 1.0).abs() < 1e-6);
}

#[test]
fn torus_and_cylinder_known_hits() {
    // Down the y axis onto the torus tube at x = 1: top of the tube at y = 0.25.
    let j = trace_json(&["--scene", "torus", "--origin", "1,3,0", "--dir", "0,-1,0"]);
    assert_eq!(j["outcome"], "hit");
    assert!((f(&j["t"]) - 2.75).abs() < 1e-3);
    let j = trace_json(&[
        "--scene", "cylinder", "--origin", "-4,7,0", "--dir", "1,0,0",
    ]);
    assert!((f(&j["t"]) - 3.0).abs() < 1e-3);
    let j = trace_json(&[
        "--scene",
        "basic-objects",
        "--origin",
        "-2.3,5,0.6",
        "--dir",
        "0,-1,0",
    ]);
    assert_eq!(j["outcome"], "hit");
    assert_eq!(j["material"], 2, "the sphere's material");
    assert!((f(&j["t"]) - 3.0).abs() < 1e-3);
}

#[test]
fn bad_input_is_a_clear_error() {
    for args in [
        &["--scene", "sphere", "--origin", "0,0,-5", "--dir", "0,0,0"][..],
        &[
            "--scene", "sphere", "--origin", "0,0,-5", "--dir", "0,nan,1",
        ],
        &[
            "--scene", "sphere", "--origin", "inf,0,-5", "--dir", "0,0,1",
        ],
        &["--scene", "sphere", "--origin", "0,0", "--dir", "0,0,1"],
        &["--scene", "teapot", "--origin", "0,0,-5", "--dir", "0,0,1"],
        &[
            "--scene",
            "sphere",
            "--origin",
            "0,0,-5",
            "--dir",
            "0,0,1",
            "--epsilon",
            "0",
        ],
    ] {
        let mut all = vec!["trace"];
        all.extend_from_slice(args);
        let out = Command::new(BIN).args(&all).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
}

#[test]
fn table_lists_every_step() {
    let out = Command::new(BIN)
        .args([
            "trace", "--scene", "sphere", "--origin", "0,0,-5", "--dir", "0,0.1,1",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("step") && text.contains("distance"));
    assert!(text.lines().any(|l| l.starts_with("hit after")), "{text}");
}

#[test]
fn chapter_scenes_are_known_by_name() {
    // The playground's lower-left sphere at (-2, 0.6, 0), radius 0.42, seen from the front.
    let j = trace_json(&[
        "--scene",
        "lighting",
        "--origin",
        "-2,0.6,-5",
        "--dir",
        "0,0,1",
    ]);
    assert_eq!(j["outcome"], "hit");
    assert!((f(&j["t"]) - (5.0 - 0.42)).abs() < 1e-3, "t = {}", j["t"]);
    assert_eq!(j["material"], 2);
    let j = trace_json(&[
        "--scene", "shadows", "--origin", "0,5,-4", "--dir", "0,-1,0",
    ]);
    assert_eq!(j["material"], 1, "the floor");
    assert!((f(&j["t"]) - 5.0).abs() < 1e-3);
    // In the mirror room, straight ahead is the wobbling sphere (material 3); its distance is
    // a bound, so it takes more steps than an exact sphere would.
    let j = trace_json(&[
        "--scene",
        "mirror-room",
        "--origin",
        "0,0,-4.6",
        "--dir",
        "0,0,1",
    ]);
    assert_eq!(j["outcome"], "hit");
    assert_eq!(j["material"], 3);
    let t = f(&j["t"]);
    assert!(
        (t - (4.6 - 1.7)).abs() < 0.15,
        "within the wobble amplitude: t = {t}"
    );
    // Straight up from beside the sphere: the cube centred on the ceiling at (3, 4, 0)
    // (half size 0.36) hangs down to y = 3.64; between cubes the ray reaches the wall itself.
    let j = trace_json(&[
        "--scene",
        "mirror-room",
        "--origin",
        "3,0,0",
        "--dir",
        "0,1,0",
    ]);
    assert_eq!(j["material"], 2);
    assert!((f(&j["t"]) - 3.64).abs() < 2e-3, "t = {}", j["t"]);
    let j = trace_json(&[
        "--scene",
        "mirror-room",
        "--origin",
        "3.5,0,0.5",
        "--dir",
        "0,1,0",
    ]);
    assert_eq!(j["material"], 1);
    assert!((f(&j["t"]) - 4.0).abs() < 2e-3, "t = {}", j["t"]);
}

#[test]
fn booleans_scene_cuts_where_the_operators_say() {
    // Through the frame's top beam (the rounded cube minus three bars): its front face at
    // z = -0.95, material 2.
    let j = trace_json(&[
        "--scene",
        "booleans",
        "--origin",
        "0,1.75,-6",
        "--dir",
        "0,0,1",
    ]);
    assert_eq!(j["outcome"], "hit");
    assert_eq!(j["material"], 2);
    assert!((f(&j["t"]) - 5.05).abs() < 1e-3, "t = {}", j["t"]);
    // Through the middle of the cube minus the cross: the bar along z removed the centre, so
    // the ray passes clean through the cube without hitting it.
    let j = trace_json(&[
        "--scene",
        "booleans",
        "--origin",
        "-2.7,0.8,-6",
        "--dir",
        "0,0,1",
    ]);
    assert_ne!(
        j["material"], 3,
        "the cross's hole is empty: {}",
        j["outcome"]
    );
}

#[test]
fn terrain_rays_from_above_land_on_the_height_field_or_the_lake() {
    use sdf_core::scenes::TerrainScene;
    use sdf_core::terrain::HeightField;
    let scene = TerrainScene::with_octaves(TerrainScene::DEFAULT_OCTAVES);
    for (x, z) in [(0.0f32, 0.0f32), (3.7, -2.1), (-11.0, 8.5), (25.0, 40.0)] {
        let origin = format!("{x},60,{z}");
        let j = trace_json(&[
            "--scene",
            "terrain",
            "--origin",
            &origin,
            "--dir",
            "0,-1,0",
            "--max-steps",
            "2000",
        ]);
        assert_eq!(j["outcome"], "hit", "at ({x}, {z})");
        // Straight down, the surface is the higher of the ground and the water.
        let surface = scene.terrain.height(x, z).max(scene.water_level);
        let y = f(&j["point"][1]);
        assert!(
            (y - f64::from(surface)).abs() < 2e-3,
            "at ({x}, {z}): landed at y = {y}, surface at {surface}"
        );
    }
}
