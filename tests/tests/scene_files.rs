//! The chapters' scene files (`chapters/*/scenes/*.ron`) render the same pictures as the
//! chapters' code-built scenes, so the files and the code cannot drift apart.
//!
//! Tolerance: [`FILE_VS_CODE`]. The files compile to the same primitive calls on the same
//! f32 values as the code (the constants are written with enough digits to round-trip), so
//! the images are expected to be identical; the tolerance leaves room only for a pixel
//! whose nearest-surface tie is broken the other way (the playground lists its 25 spheres
//! where the code rounds to the nearest grid cell).

use clap::Parser;
use glam::Vec3;
use sdf_app::{render_once, render_scene, render_shader, Frame};
use sdf_core::shading::{SimpleMode, SimpleShader};
use sdf_scene::SceneFile;
use sdf_tests::golden::{compare, frame_image, Tolerance};

/// At most 0.05 % of pixels may differ by more than 2 levels; mean difference under 0.05.
const FILE_VS_CODE: Tolerance = Tolerance {
    channel_levels: 2,
    max_off_fraction: 0.0005,
    max_mean_levels: 0.05,
};

const W: u32 = 320;
const H: u32 = 180;
const SIZE: [&str; 4] = ["--width", "320", "--height", "180"];

fn load(rel: &str) -> SceneFile {
    let path = sdf_tests::workspace_root().join(rel);
    sdf_scene::load(&path).unwrap_or_else(|e| panic!("{e}"))
}

fn render_file(rel: &str, time: f32) -> Frame {
    let mut file = load(rel);
    file.scene.sdf.set_time(time);
    let mut frame = Frame::new(W, H);
    let c = render_scene(&mut frame, &file.scene, false);
    assert_eq!(c.nonfinite_pixels, 0, "{rel}: NaN pixels");
    frame
}

fn assert_same(rel: &str, file: &Frame, code: &Frame) {
    let (a, b) = (frame_image(file), frame_image(code));
    let cmp = compare(&a, &b, &FILE_VS_CODE);
    eprintln!(
        "{rel}: {:.4} % of pixels off by > {} levels, mean {:.4} levels, max {}",
        cmp.off_fraction * 100.0,
        FILE_VS_CODE.channel_levels,
        cmp.mean_levels,
        cmp.max_levels
    );
    if !cmp.within(&FILE_VS_CODE) {
        let dir = sdf_tests::workspace_root()
            .join("target")
            .join("scene-file-failures");
        std::fs::create_dir_all(&dir).unwrap();
        let name = rel.replace('/', "_");
        a.save(dir.join(format!("{name}.file.png"))).unwrap();
        b.save(dir.join(format!("{name}.code.png"))).unwrap();
        panic!(
            "{rel} differs from the code scene: {cmp:?} (images in {})",
            dir.display()
        );
    }
}

/// The file scenes have no layout or packet form yet (their evaluator is an interpreter):
/// compare them with the code scenes on the plain paths, where both march every ray
/// through the whole scene. (The fast paths are held equal to the plain ones by
/// `tests/tests/packets.rs`.)
fn plain_paths() {
    sdf_core::accel::set_textbook(true);
}

#[test]
fn basic_objects_file_matches_the_lit_code_scene() {
    plain_paths();
    let rel = "chapters/02-3d/scenes/basic-objects.ron";
    let scene = sdf_core::scenes::BasicObjects::scene(
        sdf_core::scene::ShadingModel::BlinnPhong,
        sdf_core::scene::Shadows::Hard,
    );
    let mut code = Frame::new(W, H);
    render_scene(&mut code, &scene, false);
    assert_same(rel, &render_file(rel, 0.0), &code);
}

#[test]
fn basic_objects_file_matches_chapter_2_simple_shading() {
    plain_paths();
    // Chapter 2 shades with its own simple shader; the file's distance function and palette
    // (its materials' albedos) under that shader give chapter 2's picture.
    let rel = "chapters/02-3d/scenes/basic-objects.ron";
    let file = load(rel);
    let args = ch02_3d::Args::parse_from([&["ch02-3d"][..], &SIZE].concat());
    let mut chapter = ch02_3d::BasicObjectsChapter::new(&args).unwrap();
    let code = render_once(&mut chapter, &args.common).0;
    let shader = SimpleShader {
        sdf: file.scene.sdf.clone(),
        camera: file.scene.camera,
        march: file.scene.march,
        normals: file.scene.normals,
        mode: SimpleMode::Light,
        light_dir: ch02_3d::light_dir(0.0),
        palette: file.scene.materials.iter().map(|m| m.albedo).collect(),
        march_less: false,
    };
    let mut frame = Frame::new(W, H);
    render_shader(&mut frame, &shader, false);
    assert_same(rel, &frame, &code);
}

#[test]
fn pbr_playground_file_matches_chapter_3() {
    plain_paths();
    let rel = "chapters/03-lighting/scenes/pbr-playground.ron";
    let args = ch03_lighting::Args::parse_from([&["ch03-lighting"][..], &SIZE].concat());
    let mut demo = ch03_lighting::Demo::new(&args).unwrap();
    let code = render_once(&mut demo, &args.common).0;
    assert_same(rel, &render_file(rel, 0.0), &code);
}

#[test]
fn shadow_files_match_chapter_4() {
    plain_paths();
    for mode in ["hard", "soft", "improved"] {
        let rel = format!("chapters/04-shadows/scenes/{mode}.ron");
        let args = ch04_shadows::Args::parse_from(
            [&["ch04-shadows", "--shadows", mode, "--k", "8"][..], &SIZE].concat(),
        );
        let mut demo = ch04_shadows::Demo::new(&args).unwrap();
        let code = render_once(&mut demo, &args.common).0;
        assert_same(&rel, &render_file(&rel, 0.0), &code);
    }
}

#[test]
fn mirror_room_file_matches_chapter_5_at_several_times() {
    plain_paths();
    let rel = "chapters/05-reflections/scenes/mirror-room.ron";
    for time in ["0", "1.7"] {
        let args = ch05_reflections::Args::parse_from(
            [&["ch05-reflections", "--time", time][..], &SIZE].concat(),
        );
        let mut demo = ch05_reflections::Demo::new(&args).unwrap();
        let code = render_once(&mut demo, &args.common).0;
        assert_same(rel, &render_file(rel, time.parse().unwrap()), &code);
    }
}

#[test]
fn booleans_file_matches_chapter_6() {
    plain_paths();
    let rel = "chapters/06-booleans/scenes/booleans.ron";
    let args = ch06_booleans::Args::parse_from([&["ch06-booleans"][..], &SIZE].concat());
    let mut demo = ch06_booleans::Demo::new(&args).unwrap();
    let code = render_once(&mut demo, &args.common).0;
    assert_same(rel, &render_file(rel, 0.0), &code);
}

#[test]
fn the_files_distance_functions_equal_the_code_scenes_pointwise() {
    plain_paths();
    // Stronger than the images: at many points the distance is the same f32.
    use sdf_core::Sdf;
    let basic = load("chapters/02-3d/scenes/basic-objects.ron");
    let room = load("chapters/05-reflections/scenes/mirror-room.ron");
    let bools = load("chapters/06-booleans/scenes/booleans.ron");
    let play = load("chapters/03-lighting/scenes/pbr-playground.ron");
    let room_code = sdf_core::scenes::MirrorRoom { time: 0.0 };
    let bools_code = sdf_core::scenes::BooleansScene::default();
    for i in 0..20_000 {
        let t = i as f32 * 0.013;
        let p = Vec3::new(
            5.0 * (1.3 * t).sin(),
            2.0 + 3.0 * (0.7 * t).cos(),
            4.0 * (0.9 * t).sin(),
        );
        assert_eq!(
            basic.scene.sdf.distance(p),
            sdf_core::scenes::BasicObjects.distance(p),
            "{p}"
        );
        assert_eq!(room.scene.sdf.distance(p), room_code.distance(p), "{p}");
        assert_eq!(bools.scene.sdf.distance(p), bools_code.distance(p), "{p}");
        assert_eq!(
            play.scene.sdf.distance(p),
            sdf_core::scenes::PbrPlayground.distance(p),
            "{p}"
        );
    }
}
