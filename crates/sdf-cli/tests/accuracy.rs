//! `sdf accuracy --quick`: the outputs exist and the numbers say what accuracy costs.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn sdf() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sdf"))
}

/// A fresh, unique folder under the system temp dir.
fn temp_dir(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    let dir =
        std::env::temp_dir().join(format!("sdf-accuracy-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

type CsvRow = HashMap<String, String>;

fn read_csv(path: &Path) -> Vec<CsvRow> {
    let text = std::fs::read_to_string(path).expect("accuracy.csv exists");
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .expect("header line")
        .split(',')
        .map(str::to_owned)
        .collect();
    assert_eq!(header[0], "scene");
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "row `{l}`");
            header
                .iter()
                .cloned()
                .zip(cells.iter().map(|c| (*c).to_owned()))
                .collect()
        })
        .collect()
}

fn num(r: &CsvRow, key: &str) -> f64 {
    r[key]
        .parse()
        .unwrap_or_else(|_| panic!("{key} = {}", r[key]))
}

/// Rows of `scene` and `method`, in increasing epsilon order (largest epsilon last).
fn rows<'a>(all: &'a [CsvRow], scene: &str, method: &str) -> Vec<&'a CsvRow> {
    let mut v: Vec<&CsvRow> = all
        .iter()
        .filter(|r| r["scene"] == scene && r["method"] == method)
        .collect();
    v.sort_by(|a, b| num(a, "epsilon").total_cmp(&num(b, "epsilon")));
    v
}

#[test]
fn accuracy_quick_sweep_writes_consistent_results() {
    let out = temp_dir("quick");
    let status = sdf()
        .args(["accuracy", "--quick", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    assert!(out.join("accuracy.md").is_file());
    let all = read_csv(&out.join("accuracy.csv"));
    // 2 scenes × (4 swept methods × 3 epsilons + footprint).
    assert_eq!(all.len(), 2 * (4 * 3 + 1));
    // The normal table belongs to basic-objects, which --quick does not sweep.
    assert!(!out.join("normals.csv").exists());

    for r in &all {
        for key in [
            "ms_per_frame",
            "evals_per_px_mean",
            "hit_mismatch_pct",
            "depth_rel_err_mean",
            "depth_rel_err_max",
            "normal_err_deg_mean",
            "normal_err_deg_max",
            "psnr_db",
        ] {
            let v = num(r, key);
            assert!(v.is_finite() && v >= 0.0, "{key} = {v} in {r:?}");
        }
        assert!(num(r, "hit_mismatch_pct") <= 100.0);
    }

    for scene in ["sphere-plane", "grazing-plane"] {
        let tb = rows(&all, scene, "textbook");
        assert_eq!(tb.len(), 3);
        // Error falls with epsilon (analytic reference).
        let (small, large) = (tb[0], tb[tb.len() - 1]);
        assert!(
            num(small, "depth_rel_err_mean") < num(large, "depth_rel_err_mean"),
            "{scene}: {small:?} vs {large:?}"
        );
        // Evaluations grow as epsilon shrinks.
        for w in tb.windows(2) {
            assert!(
                num(w[0], "evals_per_px_mean") >= num(w[1], "evals_per_px_mean"),
                "{scene}: {:?} vs {:?}",
                w[0],
                w[1]
            );
        }
    }

    // Over-relaxation saves evaluations on grazing rays at every epsilon.
    let tb = rows(&all, "grazing-plane", "textbook");
    let rx = rows(&all, "grazing-plane", "relaxed-1.6");
    for (t, r) in tb.iter().zip(&rx) {
        assert_eq!(t["epsilon"], r["epsilon"]);
        assert!(
            num(r, "evals_per_px_mean") < num(t, "evals_per_px_mean"),
            "relaxed {r:?} vs textbook {t:?}"
        );
    }
    let _ = std::fs::remove_dir_all(&out);
}

/// Rows of a CSV with a different first column (`normals.csv`).
fn read_normals(path: &Path) -> Vec<CsvRow> {
    let text = std::fs::read_to_string(path).expect("normals.csv exists");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header line").split(',').collect();
    assert_eq!(header[..3], ["scene", "normal_method", "h"]);
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells.len(), header.len(), "row `{l}`");
            header
                .iter()
                .map(|h| (*h).to_owned())
                .zip(cells.iter().map(|c| (*c).to_owned()))
                .collect()
        })
        .collect()
}

#[test]
fn accuracy_chapter_scenes_terrain_and_normal_table() {
    let out = temp_dir("chapters");
    let status = sdf()
        .args([
            "accuracy",
            "--quick",
            "--scenes",
            "basic-objects,lighting,mirror-room,terrain",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(
        status.status.success(),
        "stderr: {}",
        String::from_utf8_lossy(&status.stderr)
    );
    let all = read_csv(&out.join("accuracy.csv"));
    // 3 generic scenes × (4 swept methods × 3 epsilons + footprint) + terrain 2 × 3.
    assert_eq!(all.len(), 3 * (4 * 3 + 1) + 2 * 3);
    for r in &all {
        for key in ["evals_per_px_mean", "depth_rel_err_mean", "psnr_db"] {
            let v = num(r, key);
            assert!(v.is_finite() && v >= 0.0, "{key} = {v} in {r:?}");
        }
    }
    for scene in ["lighting", "mirror-room"] {
        let tb = rows(&all, scene, "textbook");
        assert_eq!(tb.len(), 3, "{scene}");
        // A tighter epsilon is closer to the fine-march reference.
        assert!(
            num(tb[0], "depth_rel_err_mean") < num(tb[2], "depth_rel_err_mean"),
            "{scene}: {:?} vs {:?}",
            tb[0],
            tb[2]
        );
        assert_eq!(rows(&all, scene, "footprint").len(), 1);
    }

    // Terrain: only the terrain marches; bisection needs fewer evaluations than the bounded
    // step at every epsilon, and the bounded march converges to the reference.
    let bounded = rows(&all, "terrain", "terrain-bounded");
    let bisection = rows(&all, "terrain", "terrain-bisection");
    assert_eq!((bounded.len(), bisection.len()), (3, 3));
    assert_eq!(all.iter().filter(|r| r["scene"] == "terrain").count(), 6);
    for (b, s) in bounded.iter().zip(&bisection) {
        assert_eq!(b["epsilon"], s["epsilon"]);
        assert!(
            num(s, "evals_per_px_mean") < num(b, "evals_per_px_mean"),
            "bisection {s:?} vs bounded {b:?}"
        );
    }
    assert!(num(bounded[0], "depth_rel_err_mean") < num(bounded[2], "depth_rel_err_mean"));

    // The normal-method table.
    let md = std::fs::read_to_string(out.join("accuracy.md")).unwrap();
    assert!(md.contains("## normal estimation (basic-objects)"), "{md}");
    let normals = read_normals(&out.join("normals.csv"));
    assert_eq!(normals.len(), 3 * 3);
    let get = |method: &str, h: &str| {
        normals
            .iter()
            .find(|r| r["normal_method"] == method && r["h"] == h)
            .unwrap_or_else(|| panic!("{method} h={h} in {normals:?}"))
    };
    let (forward, central) = (get("forward", "1e-3"), get("central", "1e-3"));
    assert!(
        num(central, "normal_err_deg_mean") < num(forward, "normal_err_deg_mean"),
        "central {central:?} vs forward {forward:?}"
    );
    // Central costs 6 evaluations per hit, forward and tetrahedron 4.
    assert!(num(central, "evals_per_px_mean") > num(forward, "evals_per_px_mean"));
    assert_eq!(
        forward["evals_per_px_mean"],
        get("tetrahedron", "1e-3")["evals_per_px_mean"]
    );
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn accuracy_unwritable_out_is_a_clear_error() {
    let dir = temp_dir("unwritable");
    let file = dir.join("a-file");
    std::fs::write(&file, b"not a folder").unwrap();
    let out = sdf()
        .args(["accuracy", "--quick", "--out"])
        .arg(file.join("sub"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("cannot create output folder"),
        "stderr: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn accuracy_unknown_scene_is_a_clear_error() {
    let dir = temp_dir("badscene");
    let out = sdf()
        .args([
            "accuracy",
            "--quick",
            "--scenes",
            "sphere-plane,nope",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("unknown accuracy scene `nope`")
            && stderr.contains("thin-torus")
            && stderr.contains("terrain"),
        "stderr: {stderr}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
