//! Chapter 5's mirror room on the packet path draws what the plain code draws.
//!
//! The room has a packet form (`MirrorRoom::distance_x8`, with the wobbling sphere skipped
//! where its bounding sphere says it cannot be the nearest surface), and its reflection rays
//! march eight at once (`render/reflect.rs`). Both repeat the plain operations in the same
//! order, so the pixels and the counters equal the plain per-pixel loop bit for bit, for
//! every number of bounces, with and without Fresnel, at several times (the sphere moves).
//!
//! Its shadow rays skip the empty middle (`MirrorRoom::empty_middle`,
//! `sdf_core::accel::EmptySpace`): that frame equals the one whose shadow rays march the whole
//! way within `Tolerance::STRICT_RENDER`, with the same camera and reflection rays.

use sdf_app::{Counters, Frame};
use sdf_core::accel::set_textbook;
use sdf_core::render::{RenderPlan, SceneShader};
use sdf_core::scene::Scene;
use sdf_core::scenes::MirrorRoom;
use sdf_core::shading::PixelShader;
use sdf_core::Sdf;
use sdf_tests::golden::{assert_frames_within, Tolerance};

/// `set_textbook` switches the fast paths off for the whole process: the tests of this file
/// take turns, so that one test's textbook frame does not change another's render.
fn serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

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
    let _turn = serial();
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

/// The render loop hands a row's spans two at a time (`PixelShader::shade_spans2`), and the
/// mirror room marches both spans' camera and reflection rays two packets at once. Rows
/// whose last pair is short (8 + 5 pixels) or whose last span is alone (6 pixels) still
/// shade every pixel as the plain loop does.
#[test]
fn two_spans_at_once_equal_the_plain_loop_on_rows_with_a_short_end() {
    let _turn = serial();
    for (w, h) in [(157, 23), (150, 17), (7, 5)] {
        for bounces in [1, 2] {
            let scene = MirrorRoom::scene(2.7, bounces);
            let shader = SceneShader::new(&scene);
            let (plain, pc) = sdf_tests::render::render_plain(&shader, w, h);
            let (fast, fc) = sdf_tests::render::render_packets(&shader, w, h);
            let label = format!("{w}x{h}, {bounces} bounces");
            assert_eq!(pc, fc, "{label}: counters");
            assert!(fc.reflection_rays > 0, "{label}: reflections were traced");
            let off = plain
                .pixels
                .iter()
                .zip(&fast.pixels)
                .filter(|(a, b)| a != b);
            assert_eq!(off.count(), 0, "{label}: pixels differ");
        }
    }
}

#[test]
fn mirror_room_packets_equal_the_plain_loop_on_a_short_step_budget() {
    let _turn = serial();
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
    let _turn = serial();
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

/// Shadow rays skipping the room's empty middle (`Sdf::empty_space` through the layout)
/// against shadow rays marched all the way: the same camera and reflection rays, fewer shadow
/// evaluations, the same image within the golden tolerance (a shadow ray's answer changes only
/// where it grazes a surface within the epsilon).
fn assert_skipping_shadows_equals_marching_them(scene: &Scene<MirrorRoom>, label: &str) {
    let fast = SceneShader::new(scene);
    assert!(fast.march_less && scene.sdf.empty_space().is_some());
    let (fast_img, fc) = render_packets(&fast);
    let plain = SceneShader::new(scene).with_march_less(false);
    let (plain_img, pc) = render_packets(&plain);
    assert_frames_within(&fast_img, &plain_img, &Tolerance::STRICT_RENDER, label);
    assert_eq!(fc.nonfinite_pixels, 0, "{label}");
    assert_eq!(
        (
            fc.primary_steps,
            fc.reflection_rays,
            fc.reflection_evals,
            fc.shadow_rays
        ),
        (
            pc.primary_steps,
            pc.reflection_rays,
            pc.reflection_evals,
            pc.shadow_rays
        ),
        "{label}: only the shadow rays march less"
    );
    assert!(
        fc.shadow_evals * 3 < pc.shadow_evals * 2,
        "{label}: {fc:?} {pc:?}"
    );
}

#[test]
fn mirror_room_shadows_skip_the_empty_middle() {
    let _turn = serial();
    for time in [0.0, 1.0, 4.3] {
        for bounces in [0, 2, 3] {
            let scene = MirrorRoom::scene(time, bounces);
            assert_skipping_shadows_equals_marching_them(
                &scene,
                &format!("t={time} bounces={bounces}"),
            );
        }
    }
    // From outside the room (the orbit camera can be zoomed out): the solid walls, as the
    // plain loop sees them.
    let mut outside = MirrorRoom::scene(1.0, 2);
    outside.camera = sdf_core::camera::OrbitCamera::from_eye(
        glam::Vec3::new(0.0, 0.6, -9.0),
        glam::Vec3::ZERO,
        1.2,
    )
    .camera()
    .unwrap();
    let shader = SceneShader::new(&outside);
    let (fast, _) = render_packets(&shader);
    set_textbook(true);
    let (book, _) = render_packets(&shader);
    set_textbook(false);
    assert!(fast.pixels == book.pixels, "camera outside the room");
}

#[test]
fn chapter_five_default_frame_on_both_paths() {
    let _turn = serial();
    // The chapter's own scene (2 bounces at its default time), and the textbook switch: with
    // every fast path off (no packets, shadow rays marched through the whole room) the frame is
    // the same within the golden tolerance, and costs more evaluations.
    let args = <ch05_reflections::Args as clap::Parser>::parse_from(["ch05-reflections"]);
    let demo = ch05_reflections::Demo::new(&args).unwrap();
    let shader = SceneShader::new(&demo.scene);
    let (fast, fc) = render_packets(&shader);
    set_textbook(true);
    let (book, bc) = render_packets(&shader);
    set_textbook(false);
    assert_frames_within(&fast, &book, &Tolerance::STRICT_RENDER, "textbook");
    assert!(
        fc.sdf_evals < bc.sdf_evals,
        "{} vs {}",
        fc.sdf_evals,
        bc.sdf_evals
    );
}
