//! `sdf accuracy --sweeps occlusion,antialias`: the part 2 sweeps write their outputs, and
//! the numbers behave as the techniques say they must.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn sdf() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sdf"))
}

fn temp_dir(tag: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    let dir = std::env::temp_dir().join(format!("sdf-acc2-{tag}-{}-{nanos}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn read_csv(path: &Path) -> Vec<HashMap<String, f64>> {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    lines
        .map(|l| {
            header
                .iter()
                .zip(l.split(','))
                .filter_map(|(h, c)| c.parse::<f64>().ok().map(|v| ((*h).to_owned(), v)))
                .collect()
        })
        .collect()
}

fn methods(path: &Path) -> Vec<String> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_owned())
        .collect()
}

#[test]
fn part2_sweeps_write_consistent_results() {
    let out = temp_dir("sweeps");
    let o = sdf()
        .args([
            "accuracy",
            "--sweeps",
            "occlusion,antialias",
            "--width",
            "96",
            "--height",
            "54",
        ])
        .args(["--repeats", "1", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "occlusion.md",
        "occlusion-error-vs-samples.png",
        "occlusion-time-vs-samples.png",
        "antialias.md",
        "antialias-error-vs-time.png",
        "antialias-error-vs-rays.png",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    assert!(
        !out.join("accuracy.csv").exists(),
        "the march sweep was not asked for"
    );

    // AO: 16 rows; every extra sample only adds to the partial sum of shortfalls, so the error
    // against 64 samples never grows, and the evaluations are exactly the sample count.
    let ao = read_csv(&out.join("occlusion.csv"));
    assert_eq!(ao.len(), 16);
    for (i, r) in ao.iter().enumerate() {
        assert_eq!(r["samples"], (i + 1) as f64);
        assert!(r["ao_evals_per_px"] <= r["samples"] && r["ao_evals_per_px"] > 0.0);
        if i > 0 {
            assert!(
                r["ao_err_mean"] <= ao[i - 1]["ao_err_mean"] + 1e-6,
                "{i}: {ao:?}"
            );
        }
    }
    assert!(ao[15]["ao_err_mean"] < 0.1 * ao[0]["ao_err_mean"]);

    // AA: supersampling beats one ray per pixel on edges; adaptive is near it with fewer rays.
    let names = methods(&out.join("antialias.csv"));
    let aa: HashMap<String, HashMap<String, f64>> = names
        .into_iter()
        .zip(read_csv(&out.join("antialias.csv")))
        .collect();
    let e = |m: &str| aa[m]["edge_err_levels"];
    let rays = |m: &str| aa[m]["rays_per_px"];
    assert_eq!(rays("none"), 1.0);
    assert_eq!(rays("cone"), 1.0);
    assert_eq!(rays("grid4"), 16.0);
    assert_eq!(rays("rgss"), 4.0);
    assert!(e("rgss") < 0.6 * e("none"), "{aa:?}");
    assert!(e("grid4") < e("grid2"), "{aa:?}");
    assert!(e("adaptive-rgss") < 0.7 * e("none"), "{aa:?}");
    assert!(rays("adaptive-rgss") < 0.6 * rays("rgss"), "{aa:?}");
    assert!(e("cone") < e("none"), "{aa:?}");
    let _ = std::fs::remove_dir_all(&out);
}

#[test]
fn unknown_sweep_is_a_clear_error() {
    let out = temp_dir("bad");
    let o = sdf()
        .args(["accuracy", "--sweeps", "bloom", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("unknown sweep `bloom`") && !err.contains("panicked"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&out);
}
