//! Chapter 5's mirror room on the packet path draws what the plain code draws.
//!
//! The room has a packet form (`MirrorRoom::distance_x8`, with the wobbling sphere skipped
//! where its bounding sphere says it cannot be the nearest surface), and its reflection rays
//! march eight at once (`render/reflect.rs`). Both repeat the plain operations in the same
//! order, so the pixels and the counters equal the plain per-pixel loop bit for bit, for
//! every number of bounces, with and without Fresnel, at several times (the sphere moves).

use sdf_app::{Counters, Frame};
use sdf_core::accel::set_textbook;
use sdf_core::render::{RenderPlan, SceneShader};
use sdf_core::scene::Scene;
use sdf_core::scenes::MirrorRoom;
use sdf_core::shading::PixelShader;
use sdf_core::Sdf;

const W: u32 = 160;
const H: u32 = 90;

fn render_plain<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_plain(shader, W, H)
}

fn render_packets<S: PixelShader>(shader: &S) -> (Frame, Counters) {
    sdf_tests::render::render_packets(shader, W, H)
}

fn assert_packets_equal_plain<S: Sdf>(scene: &Scene<S>, label: &str) {
    assert!(S::SIMD, "{label}: the scene has a packet form");
    let shader = SceneShader::new(scene);
    let (plain, pc) = render_plain(&shader);
    let (fast, fc) = render_packets(&shader);
    assert_eq!(pc, fc, "{label}: counters");
    let off = plain
        .pixels
        .iter()
        .zip(&fast.pixels)
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(off, 0, "{label}: {off} pixels differ");
    assert_eq!(fc.nonfinite_pixels, 0, "{label}");
    if RenderPlan::of(scene).bounces > 0 {
        assert!(fc.reflection_rays > 0, "{label}: reflections were traced");
    }
}

#[test]
fn mirror_room_packets_equal_the_plain_loop_bit_for_bit() {
    for time in [0.0, 1.0, 4.3] {
        for bounces in [0, 1, 2, 3] {
            let scene = MirrorRoom::scene(time, bounces);
            assert_packets_equal_plain(&scene, &format!("t={time} bounces={bounces}"));
        }
        let mut fresnel = MirrorRoom::scene(time, 3);
        fresnel.effects.reflections.fresnel = true;
        assert_packets_equal_plain(&fresnel, &format!("t={time} 3 bounces, Fresnel"));
    }
}

#[test]
fn mirror_room_packets_equal_the_plain_loop_on_a_short_step_budget() {
    // Many rays of every kind run out of steps: the stream march's budget per lane.
    for (steps, relative) in [(12, 0.0), (40, 1e-3)] {
        let mut scene = MirrorRoom::scene(1.0, 2);
        scene.march.max_steps = steps;
        scene.march.relative_epsilon = relative;
        assert_packets_equal_plain(&scene, &format!("{steps} steps, relative {relative}"));
    }
}

#[test]
fn mirror_room_with_fog_and_soft_shadows_equals_the_plain_loop() {
    use sdf_core::scene::{Fog, Shadows};
    let mut scene = MirrorRoom::scene(1.0, 2);
    scene.effects.fog = Some(Fog::Exponential {
        density: 0.05,
        colour: glam::Vec3::new(0.3, 0.3, 0.35),
    });
    scene.lights[1].shadows = Shadows::Soft { k: 8.0 };
    scene.lights[2].shadows = Shadows::Improved { k: 8.0 };
    assert_packets_equal_plain(&scene, "fog, soft and improved shadows");
}

#[test]
fn chapter_five_default_frame_on_both_paths() {
    // The chapter's own scene (2 bounces at its default time), and the textbook switch: with
    // every fast path off the frame is the same, and so are its counters.
    let args = <ch05_reflections::Args as clap::Parser>::parse_from(["ch05-reflections"]);
    let demo = ch05_reflections::Demo::new(&args).unwrap();
    let shader = SceneShader::new(&demo.scene);
    let (fast, fc) = render_packets(&shader);
    set_textbook(true);
    let (book, bc) = render_packets(&shader);
    set_textbook(false);
    assert_eq!(fc, bc);
    assert!(fast.pixels == book.pixels);
}
