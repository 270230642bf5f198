//! Chapters 11-13, from random camera positions (mouse drags) and at random times, render a
//! frame with no NaN or infinite value and no panic (proptest), as `chapters_random.rs` checks
//! for chapters 1-7.

use clap::Parser;
use proptest::prelude::*;
use sdf_app::{Chapter, Counters, Frame, FrameContext};

fn render<C: Chapter>(mut chapter: C, dx: f32, dy: f32, time: f32, heat: bool) -> Counters {
    chapter.drag(dx, dy);
    let mut frame = Frame::new(48, 27);
    let ctx = FrameContext {
        time,
        heat_map: heat,
        mouse: None,
    };
    chapter.render(&mut frame, &ctx)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn part2_chapters_render_finite_frames(
        dx in -2000.0f32..2000.0,
        dy in -2000.0f32..2000.0,
        time in -100.0f32..1000.0,
        heat in any::<bool>(),
        aperture in 0.0f32..2.0,
        focus in 0.1f32..50.0,
    ) {
        let (a, f) = (aperture.to_string(), focus.to_string());
        let args = ch11_camera_effects::Args::parse_from(["ch11-camera-effects", "--aperture", &a, "--focus", &f, "--dof-samples", "3", "--threshold", "0.5"]);
        let c = render(ch11_camera_effects::Demo::new(&args).unwrap(), dx, dy, time, heat);
        prop_assert_eq!(c.nonfinite_pixels, 0, "ch11: {:?}", c);
        for flags in [&[][..], &["--fixed", "--density", "50"][..], &["--no-light-march", "--step", "0.02"][..]] {
            let args = ch12_clouds::Args::parse_from([&["ch12-clouds"][..], flags].concat());
            let c = render(ch12_clouds::Demo::new(&args).unwrap(), dx, dy, time, heat);
            prop_assert_eq!(c.nonfinite_pixels, 0, "ch12 {:?}: {:?}", flags, c);
        }
        for kind in ["wood", "marble", "brushed-metal", "plastic", "leather"] {
            let args = ch13_materials::Args::parse_from(["ch13-materials", "--all", kind]);
            let c = render(ch13_materials::Demo::new(&args).unwrap(), dx, dy, time, heat);
            prop_assert_eq!(c.nonfinite_pixels, 0, "ch13 {}: {:?}", kind, c);
        }
    }
}
