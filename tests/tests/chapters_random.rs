//! Every chapter, from random camera positions (mouse drags) and at random times, renders a
//! frame with no NaN or infinite value and no panic (proptest).
//!
//! The frame is small (48 x 27) so each case is cheap; the property is about values, not
//! pictures. `nonfinite_pixels` counts every colour that was NaN or infinite before it was
//! packed (the runtime replaces it with black), so 0 means no NaN reached a pixel.

use clap::Parser;
use proptest::prelude::*;
use sdf_app::{Chapter, Counters, Frame, FrameContext};

/// Drag the camera by `(dx, dy)` pixels (the window's orbit), then render at `time`.
fn render<C: Chapter>(mut chapter: C, dx: f32, dy: f32, time: f32, heat: bool) -> Counters {
    chapter.drag(dx, dy);
    let mut frame = Frame::new(48, 27);
    let ctx = FrameContext {
        time,
        heat_map: heat,
        mouse: Some((dx.abs() % 48.0, dy.abs() % 27.0)),
    };
    chapter.render(&mut frame, &ctx)
}

fn check(name: &str, c: &Counters) -> Result<(), TestCaseError> {
    prop_assert_eq!(c.nonfinite_pixels, 0, "{}: {:?}", name, c);
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn every_chapter_renders_finite_frames(
        dx in -2000.0f32..2000.0,
        dy in -2000.0f32..2000.0,
        time in -100.0f32..1000.0,
        heat in any::<bool>(),
    ) {
        let c = render(ch01_2d::Basics2d::new(&ch01_2d::Args::parse_from(["ch01-2d"])).unwrap(), dx, dy, time, heat);
        check("ch01", &c)?;
        let c = render(ch02_3d::BasicObjectsChapter::new(&ch02_3d::Args::parse_from(["ch02-3d"])).unwrap(), dx, dy, time, heat);
        check("ch02", &c)?;
        for shading in ["flat", "lambert", "blinn-phong", "pbr"] {
            let args = ch03_lighting::Args::parse_from(["ch03-lighting", "--shading", shading, "--fog", "height"]);
            check("ch03", &render(ch03_lighting::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
        for shadows in ["hard", "soft", "improved"] {
            let args = ch04_shadows::Args::parse_from(["ch04-shadows", "--shadows", shadows]);
            check("ch04", &render(ch04_shadows::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
        let args = ch05_reflections::Args::parse_from(["ch05-reflections", "--bounces", "3", "--fresnel"]);
        check("ch05", &render(ch05_reflections::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        for smooth in ["none", "exponential", "root", "chamfer"] {
            let args = ch06_booleans::Args::parse_from(["ch06-booleans", "--smooth", smooth, "--op", "subtract"]);
            check("ch06", &render(ch06_booleans::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
        for source in ["fbm", "texture"] {
            let args = ch07_terrain::Args::parse_from(["ch07-terrain", "--source", source]);
            check("ch07", &render(ch07_terrain::Demo::new(&args).unwrap(), dx, dy, time, heat))?;
        }
    }
}
