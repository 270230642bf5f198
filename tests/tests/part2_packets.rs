//! Chapters 8-10's fast paths draw what their plain code draws, bit for bit.
//!
//! * The scenes' packet forms (every domain operator, the AO room, the AA scene) through the
//!   packet span path against the plain per-pixel loop: the same pixels and counters.
//! * Ambient occlusion estimated eight surface points at once (`occlusion::span_occlusion`)
//!   against the plain estimate per pixel, for several sample counts, with and without
//!   shadows.
//! * Adaptive and full supersampling with the extra samples marched in packets against the
//!   plain per-sample loop.

use glam::Vec3;
use sdf_app::{Counters, Frame};
use sdf_core::antialias::{
    adaptive_mask, adaptive_mask_into, AaMethod, Pattern, Refine, Supersample,
};
use sdf_core::occlusion::AmbientOcclusion;
use sdf_core::render::SceneShader;
use sdf_core::scene::{Fog, Scene, Shadows};
use sdf_core::scenes::{AntialiasScene, DomainMode, DomainScene, OcclusionScene};
use sdf_core::shading::PixelShader;
use sdf_core::Sdf;

const W: u32 = 240;
const H: u32 = 136;

fn render_plain<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_plain(shader, W, H)
}

fn render_packets<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_packets(shader, W, H)
}

fn assert_same(plain: &(Frame, Counters), fast: &(Frame, Counters), label: &str) {
    assert_eq!(plain.1, fast.1, "{label}: counters");
    let off = plain
        .0
        .pixels
        .iter()
        .zip(&fast.0.pixels)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(off, 0, "{label}: {off} pixels differ");
}

/// The scene's packet path (march-less off and on) against pixel by pixel.
fn assert_packets_equal_plain<S: Sdf>(scene: &Scene<S>, label: &str) {
    assert!(S::SIMD, "{label}: the scene has a packet form");
    for march_less in [false, true] {
        let shader = SceneShader::new(scene).with_march_less(march_less);
        let label = format!("{label} march_less={march_less}");
        assert_same(&render_plain(&shader), &render_packets(&shader), &label);
    }
}

#[test]
fn domain_packets_equal_the_plain_loop_in_every_mode() {
    for mode in DomainMode::ALL {
        for corrected in [true, false] {
            let sdf = DomainScene::new(mode, mode.default_strength(), corrected);
            let scene = DomainScene::scene(sdf);
            assert_packets_equal_plain(&scene, &format!("{mode:?} corrected={corrected}"));
        }
    }
}

#[test]
fn occlusion_packets_equal_the_plain_loop() {
    let mut variants = vec![None, Some(OcclusionScene::AO)];
    for samples in [1, 3, 12] {
        variants.push(Some(AmbientOcclusion {
            samples,
            ..OcclusionScene::AO
        }));
    }
    for ao in variants {
        for shadows in [Shadows::None, Shadows::Improved { k: 8.0 }] {
            let mut scene = OcclusionScene::scene(ao);
            scene.lights[0].shadows = shadows;
            let counted = render_packets(&SceneShader::new(&scene));
            if let Some(ao) = ao {
                assert!(counted.1.ao_points > 0, "{ao:?}: no AO counted");
            }
            assert_packets_equal_plain(&scene, &format!("{ao:?} {shadows:?}"));
        }
    }
}

#[test]
fn occlusion_with_fog_and_reflections_equals_the_plain_loop() {
    // Lanes that do not take the span's direct sum estimate their AO the plain way.
    let mut scene = OcclusionScene::scene(Some(OcclusionScene::AO));
    scene.effects.fog = Some(Fog::Exponential {
        density: 0.08,
        colour: Vec3::new(0.6, 0.65, 0.7),
    });
    assert_packets_equal_plain(&scene, "AO with fog");
    let mut scene = OcclusionScene::scene(Some(OcclusionScene::AO));
    scene.materials[OcclusionScene::SPHERE as usize].reflectivity = 0.5;
    scene.effects.reflections.bounces = 1;
    assert_packets_equal_plain(&scene, "AO with a reflection");
}

#[test]
fn antialias_scene_packets_equal_the_plain_loop() {
    assert_packets_equal_plain(&AntialiasScene::scene(), "AA scene");
}

/// Supersampling and adaptive refinement with their sub-sample rays in packets against the
/// plain per-sample loop.
#[test]
fn supersampling_in_packets_equals_the_plain_loop() {
    let scene = AntialiasScene::scene();
    let shader = SceneShader::new(&scene);
    for pattern in [Pattern::RotatedGrid, Pattern::Grid(2), Pattern::Grid(3)] {
        let ss = Supersample::new(&shader, pattern);
        assert_same(
            &render_plain(&ss),
            &render_packets(&ss),
            &format!("supersample {pattern:?}"),
        );
    }
    let AaMethod::Adaptive { pattern, threshold } = AaMethod::ALL[4] else {
        panic!("key 5 is adaptive");
    };
    let (first, _) = render_packets(&shader);
    let mask = adaptive_mask(&first.pixels, W, H, threshold);
    assert!(mask.iter().any(|&m| m), "some pixels are refined");
    // The mask with each neighbour pair compared once is the same mask.
    let mut fast = Vec::new();
    for t in [threshold, 0.01, 0.3, 1.0] {
        adaptive_mask_into(&first.pixels, W, H, t, &mut fast);
        assert_eq!(fast, adaptive_mask(&first.pixels, W, H, t), "threshold {t}");
    }
    let refine = Refine {
        inner: &shader,
        first: &first.pixels,
        mask: &mask,
        offsets: &pattern.offsets(),
    };
    assert_same(&render_plain(&refine), &render_packets(&refine), "adaptive");
}
