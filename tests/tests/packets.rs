//! The fast paths draw what the plain code draws.
//!
//! * Packets (eight rays per SIMD step) against the plain per-pixel loop: the same pixels and
//!   the same counters, bit for bit, for every shading model and shadow mode.
//! * Marching less (analytic floor, bounding box) against the plain loop given steps enough to
//!   converge: within `Tolerance::STRICT_RENDER`.

use sdf_app::{Counters, Frame};
use sdf_core::operators::{BoolOp, SmoothKind};
use sdf_core::render::SceneShader;
use sdf_core::scene::Scene;
use sdf_core::scene::{ShadingModel, Shadows};
use sdf_core::scenes::{BasicObjects, BooleansScene, MaterialsScene, PbrPlayground};
use sdf_core::shading::PixelShader;
use sdf_core::Sdf;
use sdf_tests::golden::{assert_frames_within, Tolerance};

const W: u32 = 320;
const H: u32 = 180;

fn render_plain<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_plain(shader, W, H)
}

fn render_packets<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_packets(shader, W, H)
}

fn all_modes() -> Vec<(ShadingModel, Shadows)> {
    let mut v = Vec::new();
    for shading in ShadingModel::ALL {
        for shadows in [
            Shadows::None,
            Shadows::Hard,
            Shadows::Soft { k: 8.0 },
            Shadows::Improved { k: 8.0 },
        ] {
            v.push((shading, shadows));
        }
    }
    v
}

/// Packets (march-less off, so both paths march the whole ray) against pixel by pixel.
fn assert_packets_equal_plain<S: Sdf>(scene: &Scene<S>, label: &str) {
    assert!(S::SIMD, "{label}: the scene has a packet form");
    for march_less in [false, true] {
        let shader = SceneShader::new(scene).with_march_less(march_less);
        let (plain, pc) = render_plain(&shader);
        let (fast, fc) = render_packets(&shader);
        assert_eq!(pc, fc, "{label} march_less={march_less}: counters");
        let off = plain
            .pixels
            .iter()
            .zip(&fast.pixels)
            .filter(|(a, b)| a != b)
            .count();
        assert_eq!(
            off, 0,
            "{label} march_less={march_less}: {off} pixels differ"
        );
    }
}

#[test]
fn scene_packets_equal_the_plain_loop_bit_for_bit() {
    for (shading, shadows) in all_modes() {
        let scene = BasicObjects::scene(shading, shadows);
        assert_packets_equal_plain(&scene, &format!("basic objects {shading:?} {shadows:?}"));
    }
    for shading in ShadingModel::ALL {
        let scene = PbrPlayground::scene(shading);
        assert_packets_equal_plain(&scene, &format!("PBR playground {shading:?}"));
    }
    for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
        let scene = BooleansScene::scene(BooleansScene::new(op, None, 0.2));
        assert_packets_equal_plain(&scene, &format!("booleans {op:?}"));
    }
    let smooth = BooleansScene::new(BoolOp::Union, Some(SmoothKind::Round), 0.3);
    assert_packets_equal_plain(&BooleansScene::scene(smooth), "booleans, round union");
    for (bump, angle) in [(true, 0.7), (false, 2.5)] {
        let scene = MaterialsScene::scene(MaterialsScene::KINDS, bump, angle);
        assert_packets_equal_plain(&scene, &format!("materials bump={bump} light {angle}"));
    }
}

#[test]
fn scene_march_less_equals_the_converged_plain_loop() {
    for (shading, shadows) in all_modes() {
        let scene = BasicObjects::scene(shading, shadows);
        assert!(SceneShader::new(&scene).march_less);
        // Marching less is the point: far fewer primary steps.
        assert_march_less_converges(scene, &format!("{shading:?} {shadows:?}"), 4);
    }
}

/// Marching less (the layout and its parts) against the plain loop given steps enough to
/// converge: within `STRICT_RENDER`, and fewer than `1 / fewer` of the primary steps.
fn assert_march_less_converges<S: Sdf>(mut scene: Scene<S>, label: &str, fewer: u64) {
    let fast = SceneShader::new(&scene);
    let (fast_img, fc) = render_packets(&fast);
    scene.march.max_steps = 4096;
    let plain = SceneShader::new(&scene).with_march_less(false);
    let (plain_img, pc) = render_packets(&plain);
    assert_frames_within(&fast_img, &plain_img, &Tolerance::STRICT_RENDER, label);
    assert!(
        fc.primary_steps * fewer < pc.primary_steps,
        "{label}: {} vs {} steps",
        fc.primary_steps,
        pc.primary_steps
    );
    assert_eq!(fc.nonfinite_pixels, 0);
}

#[test]
fn booleans_and_materials_march_less_equals_the_converged_plain_loop() {
    // The sharp operators march through the objects' boxes (`layout_parts`), the smooth
    // ones through the same boxes with the pairs' grown for the largest blend
    // (`SMOOTH_PARTS`); chapter 13's objects have a box each.
    for op in [BoolOp::Union, BoolOp::Subtract, BoolOp::Intersect] {
        let scene = BooleansScene::scene(BooleansScene::new(op, None, 0.2));
        assert_march_less_converges(scene, &format!("booleans {op:?}"), 2);
    }
    for (op, kind, k) in [
        (BoolOp::Union, SmoothKind::Round, 0.3),
        (
            BoolOp::Union,
            SmoothKind::Quadratic,
            BooleansScene::SMOOTH_PARTS_K,
        ),
        (BoolOp::Subtract, SmoothKind::Exponential, 0.5),
        (BoolOp::Intersect, SmoothKind::Chamfer, 1.0),
    ] {
        let scene = BooleansScene::scene(BooleansScene::new(op, Some(kind), k));
        assert_march_less_converges(scene, &format!("booleans {op:?} {kind:?} {k}"), 2);
    }
    for angle in [0.7, 2.5] {
        let scene = MaterialsScene::scene(MaterialsScene::KINDS, true, angle);
        assert_march_less_converges(scene, &format!("materials, light {angle}"), 2);
    }
}

#[test]
fn chapter_two_packets_equal_the_plain_loop() {
    let args = <ch02_3d::Args as clap::Parser>::parse_from(["ch02-3d", "--plain-march"]);
    for mode in [
        sdf_core::shading::SimpleMode::Light,
        sdf_core::shading::SimpleMode::Normals,
    ] {
        let mut chapter = ch02_3d::BasicObjectsChapter::new(&args).unwrap();
        chapter.shader.mode = mode;
        let (plain, pc) = render_plain(&chapter.shader);
        let (fast, fc) = render_packets(&chapter.shader);
        assert_eq!(pc, fc, "{mode:?}");
        assert!(plain.pixels == fast.pixels, "{mode:?}");
    }
}
