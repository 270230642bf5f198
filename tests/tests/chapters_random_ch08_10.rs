//! Chapters 8-10, from random camera positions (mouse drags), at random times, in every mode,
//! render frames with no NaN or infinite value and no panic (proptest), like
//! `chapters_random.rs` does for chapters 1-7.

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

fn check(name: &str, c: &Counters) -> Result<(), TestCaseError> {
    prop_assert_eq!(c.nonfinite_pixels, 0, "{}: {:?}", name, c);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn part2_chapters_render_finite_frames(
        dx in -2000.0f32..2000.0,
        dy in -2000.0f32..2000.0,
        time in -100.0f32..1000.0,
        heat in any::<bool>(),
        strength in 0.0f32..4.0,
    ) {
        for mode in ["repeat", "repeat-limited", "mirror", "fold", "polar", "twist", "bend"] {
            let s = strength.to_string();
            for extra in [&[][..], &["--uncorrected"][..]] {
                let argv = [&["ch08-domain", "--mode", mode, "--strength", &s][..], extra].concat();
                let args = ch08_domain::Args::parse_from(argv);
                check("ch08", &render(ch08_domain::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
            }
        }
        for flags in [&[][..], &["--no-ao"][..], &["--ao-only", "--samples", "16"][..]] {
            let args = ch09_occlusion::Args::parse_from([&["ch09-occlusion"][..], flags].concat());
            check("ch09", &render(ch09_occlusion::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
        for aa in ["none", "grid2", "rgss", "adaptive", "cone"] {
            let args = ch10_antialiasing::Args::parse_from(["ch10-antialiasing", "--aa", aa, "--show-mask"]);
            check("ch10", &render(ch10_antialiasing::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
    }
}
