//! `sdf render` and `sdf view` on scene files, as a user runs them: good and bad files,
//! outputs that cannot be written, and the live reload under Xvfb (screenshot, save a change,
//! the window shows the new scene; save a broken file, the window keeps the last good scene
//! and names the error; fix it, the new scene shows).

use std::path::{Path, PathBuf};
use std::process::Output;
use std::time::{Duration, Instant};

use sdf_tests::golden::{compare, frame_image, Tolerance};
use sdf_tests::xwindow::{display_available, AppWindow};

const BIN: &str = env!("CARGO_BIN_EXE_sdf");
const SIZE: [&str; 4] = ["--width", "320", "--height", "180"];

fn run(args: &[&str]) -> Output {
    sdf_tests::cli::run(BIN, args)
}

fn scene(rel: &str) -> PathBuf {
    sdf_tests::workspace_root().join(rel)
}

fn render_png(file: &Path, png: &Path) -> image::RgbImage {
    let out = run(&[
        &[
            "render",
            file.to_str().unwrap(),
            "--png",
            png.to_str().unwrap(),
        ][..],
        &SIZE,
    ]
    .concat());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    image::open(png).unwrap().to_rgb8()
}

#[test]
fn render_writes_the_pixels_of_the_scene() {
    let dir = tempfile::tempdir().unwrap();
    let file = scene("chapters/06-booleans/scenes/booleans.ron");
    let png = dir.path().join("out.png");
    let img = render_png(&file, &png);
    // The same file rendered in-process, and the chapter's code scene: the same pixels.
    let loaded = sdf_scene::load(&file).unwrap();
    let mut frame = sdf_app::Frame::new(320, 180);
    sdf_app::render_scene(&mut frame, &loaded.scene, false);
    let cmp = compare(&img, &frame_image(&frame), &Tolerance::STRICT_RENDER);
    assert_eq!(
        cmp.max_levels, 0,
        "PNG differs from the in-process render: {cmp:?}"
    );
    let code = sdf_core::scenes::BooleansScene::scene(Default::default());
    sdf_app::render_scene(&mut frame, &code, false);
    let cmp = compare(&img, &frame_image(&frame), &Tolerance::STRICT_RENDER);
    assert!(
        cmp.within(&Tolerance::STRICT_RENDER),
        "PNG differs from the code scene: {cmp:?}"
    );
}

#[test]
fn render_with_stats_and_time_flags() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("room.png");
    let file = scene("chapters/05-reflections/scenes/mirror-room.ron");
    let out = run(&[
        "render",
        file.to_str().unwrap(),
        "--png",
        png.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "64",
        "--time",
        "1.5",
        "--threads",
        "2",
        "--stats",
        "-",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stats: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(stats["chapter"], "sdf-view", "{stats}");
    assert!(
        stats["reflection_rays"].as_u64().unwrap_or(0) > 0,
        "{stats}"
    );
    let heat = dir.path().join("heat.png");
    let out = run(&[
        "render",
        file.to_str().unwrap(),
        "--png",
        heat.to_str().unwrap(),
        "--width",
        "96",
        "--height",
        "64",
        "--heat",
    ]);
    assert!(out.status.success());
    let (a, b) = (
        image::open(&png).unwrap().to_rgb8(),
        image::open(&heat).unwrap().to_rgb8(),
    );
    assert!(
        compare(&a, &b, &Tolerance::STRICT_RENDER).mean_levels > 5.0,
        "--heat changed nothing"
    );
}

#[test]
fn the_files_resolution_applies_unless_the_flags_say_otherwise() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(scene("chapters/02-3d/scenes/basic-objects.ron"))
        .unwrap()
        .replace("    shapes: [", "    resolution: (64, 48),\n    shapes: [");
    let file = dir.path().join("small.ron");
    std::fs::write(&file, text).unwrap();
    let png = dir.path().join("small.png");
    let f = file.to_str().unwrap();
    assert!(run(&["render", f, "--png", png.to_str().unwrap()])
        .status
        .success());
    assert_eq!(image::open(&png).unwrap().to_rgb8().dimensions(), (64, 48));
    assert!(
        run(&["render", f, "--png", png.to_str().unwrap(), "--width", "80"])
            .status
            .success()
    );
    assert_eq!(image::open(&png).unwrap().to_rgb8().dimensions(), (80, 48));
}

#[test]
fn bad_files_exit_2_with_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("never.png");
    let cases: [(&str, &str); 4] = [
        (
            "(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)),\n shapes: [Sphere(radius: -1)])",
            "2:26: shapes[0].radius: must be > 0, got -1",
        ),
        (
            "(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)),\n shapes: [Sphere(radius: 1, colour: 2)])",
            "2:35: Unexpected field named `colour`",
        ),
        ("(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)), shapes: [Sphere(radius: 1)", "1:"),
        (
            "(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)),\n shapes: [Sphere(radius: 1, material: \"gold\")])",
            "no material named `gold`",
        ),
    ];
    for (text, want) in cases {
        let file = dir.path().join("bad.ron");
        std::fs::write(&file, text).unwrap();
        for cmd in ["render", "view"] {
            let out = run(&[cmd, file.to_str().unwrap(), "--png", png.to_str().unwrap()]);
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(out.status.code(), Some(2), "{text}: {err}");
            assert!(
                err.starts_with("error: ") && err.contains(want),
                "{text}: want {want}, got {err}"
            );
            assert!(
                err.contains("bad.ron:"),
                "the message names the file: {err}"
            );
            assert!(!err.contains("panicked"), "{err}");
        }
        assert!(!png.exists(), "no PNG for a bad file");
    }
    let missing = run(&[
        "render",
        "/nonexistent/scene.ron",
        "--png",
        png.to_str().unwrap(),
    ]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&missing.stderr).contains("cannot read"));
}

#[test]
fn unwritable_output_and_missing_png_are_clear_errors() {
    let file = scene("chapters/02-3d/scenes/basic-objects.ron");
    let f = file.to_str().unwrap();
    for args in [
        &["render", f, "--png", "/nonexistent-dir/out.png"][..],
        &["render", f],
        &["render", f, "--png", "/tmp/x.png", "--width", "0"],
        &[
            "render",
            f,
            "--png",
            "/tmp/x.png",
            "--width",
            "16384",
            "--height",
            "16384",
        ],
        &["render", f, "--png", "/tmp/x.png", "--time", "nan"],
    ] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(
            err.contains("error") && !err.contains("panicked"),
            "{args:?}: {err}"
        );
    }
    let out = run(&["render", f]);
    assert!(String::from_utf8_lossy(&out.stderr).contains("--png"));
}

#[test]
fn view_without_display_says_how_to_render_headless() {
    let file = scene("chapters/02-3d/scenes/basic-objects.ron");
    let out = run(&["view", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("no display") && err.contains("--png"), "{err}");
}

/// Write `text` as an editor does: a new file renamed over the old one.
fn save(path: &Path, text: &str) {
    let tmp = path.with_extension("ron.swp");
    std::fs::write(&tmp, text).unwrap();
    std::fs::rename(&tmp, path).unwrap();
}

/// Poll screenshots until `done` holds (at most `timeout`); returns the shot and how long it took.
fn wait_for(
    w: &AppWindow,
    timeout: Duration,
    what: &str,
    done: impl Fn(&image::RgbImage, &str) -> bool,
) -> (image::RgbImage, Duration) {
    let start = Instant::now();
    loop {
        let shot = w.screenshot();
        if done(&shot, &w.title()) {
            return (shot, start.elapsed());
        }
        assert!(
            start.elapsed() < timeout,
            "{what} within {timeout:?}; title: {}",
            w.title()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn view_reloads_on_save_keeps_the_last_good_scene_on_errors() {
    if !display_available() {
        return;
    }
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("basic.ron");
    let original =
        std::fs::read_to_string(scene("chapters/02-3d/scenes/basic-objects.ron")).unwrap();
    std::fs::write(&file, &original).unwrap();
    let reference = render_png(&file, &dir.path().join("ref.png"));

    let f = file.to_str().unwrap();
    let w = AppWindow::open(
        Path::new(BIN),
        &[&["view", f, "--paused"][..], &SIZE].concat(),
        "sdf-view",
    );
    let first = w.screenshot();
    let cmp = compare(&first, &reference, &Tolerance::SCREENSHOT);
    assert!(
        cmp.within(&Tolerance::SCREENSHOT),
        "window differs from sdf render: {cmp:?}"
    );
    assert!(w.title().contains("basic.ron"), "{}", w.title());

    // A new colour for the sphere: the window shows the new file's picture.
    let yellow = original.replace("albedo: (0.80, 0.18, 0.12)", "albedo: (0.90, 0.80, 0.10)");
    assert_ne!(yellow, original);
    let expected = {
        let next = dir.path().join("next.ron");
        std::fs::write(&next, &yellow).unwrap();
        render_png(&next, &dir.path().join("next.png"))
    };
    save(&file, &yellow);
    let (shot, latency) = wait_for(
        &w,
        Duration::from_secs(10),
        "the new colour shows",
        |s, _| compare(s, &expected, &Tolerance::SCREENSHOT).within(&Tolerance::SCREENSHOT),
    );
    eprintln!(
        "reload latency (save to screenshot showing it): {} ms",
        latency.as_millis()
    );
    assert!(!compare(&shot, &first, &Tolerance::SCREENSHOT).within(&Tolerance::SCREENSHOT));

    // A broken file: the window stays, the title names the error with line and column, the
    // last good picture stays on screen.
    let broken = yellow.replace("radius: 1.0,", "radius: -2.0,");
    assert_ne!(broken, yellow);
    save(&file, &broken);
    let (shot, _) = wait_for(
        &w,
        Duration::from_secs(10),
        "the error in the title",
        |_, t| t.contains("ERROR"),
    );
    let title = w.title();
    assert!(
        title.contains("shapes[1].radius: must be > 0, got -2"),
        "{title}"
    );
    let line = broken
        .lines()
        .position(|l| l.contains("radius: -2.0"))
        .unwrap()
        + 1;
    assert!(
        title.contains(&format!("basic.ron:{line}:")),
        "line {line} in {title}"
    );
    let cmp = compare(&shot, &expected, &Tolerance::SCREENSHOT);
    assert!(
        cmp.within(&Tolerance::SCREENSHOT),
        "the last good scene stays: {cmp:?}"
    );

    // Fixed: the original again.
    save(&file, &original);
    wait_for(
        &w,
        Duration::from_secs(10),
        "the fixed file shows",
        |s, t| {
            !t.contains("ERROR")
                && compare(s, &reference, &Tolerance::SCREENSHOT).within(&Tolerance::SCREENSHOT)
        },
    );

    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "exit {status}: {err}");
    assert!(!err.contains("panicked"), "{err}");
    let latencies: Vec<&str> = err.lines().filter(|l| l.contains("new frame")).collect();
    eprintln!("{}", latencies.join("\n"));
    assert_eq!(latencies.len(), 2, "two good reloads logged: {err}");
    assert!(err.contains("keeping the last good scene"), "{err}");
}
