//! The exercises' own tests.
//!
//! For participants: one test per exercise, named like `ch03_blinn_phong`
//! (`cargo test --release -p exercises ch03_blinn_phong`). While the starting point is
//! untouched (its fingerprint matches `pristine-hashes.txt`) the test checks that the check
//! *fails* on it and passes, printing a note; once you edit the file the test runs the check
//! on your code and fails with the check's message until it is right. So a solved exercise
//! never breaks `cargo test --workspace`, an untouched one never does either, and a started but
//! unfinished one does, saying what is off.
//!
//! For CI: every reference solution must pass every check, and every untouched starting point
//! must fail its check (edited ones are skipped with a note). A maintainer who changes a
//! starting point regenerates the manifest with
//! `UPDATE_EXERCISE_HASHES=1 cargo test --release -p exercises --test exercises`.

use std::process::Command;

use exercises::check::{guarded, Report, Verdict};
use exercises::{find, manifest, pristine_hash, Variant, EXERCISES};

fn participant(id: &str) {
    let e = find(id).expect("exercise id");
    let report = e.run(Variant::Starter);
    if e.is_pristine() {
        assert!(
            !report.passed(),
            "{id}: the untouched starting point {} passes its check, so the check proves \
             nothing:\n{}",
            e.file,
            report.message
        );
        println!(
            "{id}: {} is the untouched starting point; its check fails as it should. Edit it, \
             then run this test again (or `cargo run --release -p exercises -- check {id}`).",
            e.file
        );
    } else {
        assert!(
            report.passed(),
            "{id} ({}): {:?}\n{}\n(the reference solution is in {})",
            e.file,
            report.verdict,
            report.message,
            e.solution
        );
    }
}

macro_rules! participant_tests {
    ($($name:ident => $id:literal),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                participant($id);
            }
        )*
        const PARTICIPANT_TESTS: &[(&str, &str)] = &[$((stringify!($name), $id)),*];
    };
}

participant_tests! {
    ch01_shapes => "ch01-1",
    ch01_march => "ch01-2",
    ch02_torus => "ch02-1",
    ch02_normal => "ch02-2",
    ch03_lambert => "ch03-1",
    ch03_blinn_phong => "ch03-2",
    ch04_hard_shadow => "ch04-1",
    ch04_soft_shadow => "ch04-2",
    ch05_reflect => "ch05-1",
    ch05_fresnel => "ch05-2",
    ch06_smooth_union => "ch06-1",
    ch06_subtract => "ch06-2",
    ch07_fbm_octaves => "ch07-1",
    ch07_terrain_normal => "ch07-2",
}

#[test]
fn every_exercise_has_its_participant_test_and_each_chapter_two_exercises() {
    let listed: Vec<(&str, &str)> = EXERCISES.iter().map(|e| (e.test_name, e.id)).collect();
    assert_eq!(
        listed, PARTICIPANT_TESTS,
        "the test list and EXERCISES differ"
    );
    for chapter in 1..=7u8 {
        let n = EXERCISES.iter().filter(|e| e.chapter == chapter).count();
        assert!(
            n >= 2,
            "chapter {chapter} has {n} exercises, want at least 2"
        );
    }
    for e in EXERCISES {
        assert!(
            e.id.starts_with(&format!("ch{:02}-", e.chapter)),
            "{} is not in chapter {}",
            e.id,
            e.chapter
        );
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../");
        for f in [e.file, e.solution] {
            assert!(
                std::path::Path::new(root).join(f).is_file(),
                "{}: {f} does not exist",
                e.id
            );
        }
    }
}

#[test]
fn every_reference_solution_passes_its_check() {
    let failed: Vec<String> = EXERCISES
        .iter()
        .filter_map(|e| {
            let r = e.run(Variant::Solution);
            (!r.passed())
                .then(|| format!("{} ({}): {:?}\n{}", e.id, e.solution, r.verdict, r.message))
        })
        .collect();
    assert!(
        failed.is_empty(),
        "reference solutions that fail:\n{}",
        failed.join("\n")
    );
}

#[test]
fn every_untouched_starting_point_fails_its_check() {
    let mut checked = 0;
    for e in EXERCISES {
        if !e.is_pristine() {
            println!(
                "note: {} ({}) has been edited; skipping the starter-fails check",
                e.id, e.file
            );
            continue;
        }
        let r = e.run(Variant::Starter);
        assert!(
            !r.passed(),
            "{}: the untouched starting point {} passes its check:\n{}",
            e.id,
            e.file,
            r.message
        );
        // A check that fails must say what is off: an expected value or a pixel.
        assert!(
            r.message.contains("expected"),
            "{}: the failing check does not say what was expected:\n{}",
            e.id,
            r.message
        );
        checked += 1;
    }
    println!(
        "{checked} of {} starting points untouched and failing",
        EXERCISES.len()
    );
}

#[test]
fn the_manifest_lists_every_exercise_and_update_rewrites_it() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/pristine-hashes.txt");
    if std::env::var_os("UPDATE_EXERCISE_HASHES").is_some() {
        std::fs::write(path, manifest()).expect("write pristine-hashes.txt");
        println!("wrote {path}");
        return;
    }
    for e in EXERCISES {
        assert!(
            pristine_hash(e.id).is_some(),
            "{} is missing from pristine-hashes.txt; run UPDATE_EXERCISE_HASHES=1 cargo test \
             --release -p exercises --test exercises",
            e.id
        );
    }
    let ids: Vec<&str> = exercises::PRISTINE_HASHES
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty())
        .filter_map(|l| l.split_whitespace().next())
        .collect();
    let known: Vec<&str> = EXERCISES.iter().map(|e| e.id).collect();
    assert_eq!(
        ids, known,
        "pristine-hashes.txt lists other exercises than EXERCISES"
    );
}

#[test]
fn a_panic_is_reported_as_not_implemented_yet() {
    let r = guarded(|| -> Report { todo!() });
    assert_eq!(r.verdict, Verdict::NotImplemented);
    assert!(r.message.contains("not implemented yet"), "{}", r.message);
    assert!(!r.passed());
}

fn exercises_bin(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_exercises"))
        .args(args)
        .output()
        .expect("run exercises");
    (
        out.status.code().expect("exit code"),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn cli_lists_and_rejects_unknown_ids_with_the_list() {
    let (code, out, _) = exercises_bin(&["list"]);
    assert_eq!(code, 0);
    let (bad, _, err) = exercises_bin(&["check", "ch09-1"]);
    assert_eq!(bad, 2, "{err}");
    assert!(err.contains("unknown exercise id `ch09-1`"), "{err}");
    for e in EXERCISES {
        assert!(
            out.contains(e.id) && out.contains(e.test_name),
            "list lacks {}",
            e.id
        );
        assert!(err.contains(e.id), "the unknown-id error lacks {}", e.id);
    }
    for args in [
        &["check"][..],
        &["check", "ch01-1", "--bogus"],
        &["frobnicate"],
        &["check", "ch01-1", "--png"],
    ] {
        let (code, _, err) = exercises_bin(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains("usage"), "{args:?}: {err}");
    }
}

#[test]
fn cli_checks_the_solutions_and_the_untouched_starters() {
    let (code, out, err) = exercises_bin(&["check", "all", "--solution"]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains(&format!("{n} of {n} exercises right", n = EXERCISES.len())),
        "{out}"
    );
    for e in EXERCISES.iter().filter(|e| e.is_pristine()) {
        let (code, out, _) = exercises_bin(&["check", e.id]);
        assert_eq!(code, 1, "{}: {out}", e.id);
        assert!(
            out.contains("WRONG") || out.contains("NOT IMPLEMENTED"),
            "{out}"
        );
    }
}

#[test]
fn cli_writes_yours_and_the_reference_picture() {
    let dir = tempfile::tempdir().expect("temp dir");
    let png = dir.path().join("cut.png");
    let (code, out, err) = exercises_bin(&[
        "check",
        "ch06-2",
        "--solution",
        "--png",
        png.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let yours = image::open(&png).expect("your picture").to_rgb8();
    let reference = image::open(dir.path().join("cut-reference.png"))
        .expect("reference")
        .to_rgb8();
    assert_eq!(yours.dimensions(), (96, 64));
    assert_eq!(
        yours, reference,
        "the solution's picture is the reference picture"
    );
    // A folder that does not exist: a clear error, exit 2, before any work.
    let missing = dir.path().join("nope/out.png");
    let (code, _, err) = exercises_bin(&["check", "ch06-2", "--png", missing.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("does not exist"), "{err}");
}
