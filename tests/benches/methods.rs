//! Criterion benches: each 3D chapter's default scene with each march method (textbook,
//! over-relaxed 1.6, pixel footprint), 320x180 on all cores. `cargo bench -p sdf-tests`.

use clap::Parser;
use criterion::{criterion_group, criterion_main, Criterion};
use sdf_app::{Chapter, Frame, FrameContext};

const W: u32 = 320;
const H: u32 = 180;

/// Bench `chapter` under each method, named `NAME/METHOD`.
fn methods<C: Chapter>(c: &mut Criterion, name: &str, mut chapter: C) {
    let mut frame = Frame::new(W, H);
    let ctx = FrameContext {
        time: 0.0,
        heat_map: false,
        mouse: None,
    };
    let base = *chapter
        .march_settings()
        .expect("a 3D chapter has march settings");
    for (method, relaxation, relative) in [
        ("textbook", 1.0, 0.0),
        ("relaxed-1.6", 1.6, 0.0),
        ("footprint", 1.0, 1.0 / H as f32),
    ] {
        if let Some(m) = chapter.march_settings() {
            *m = sdf_core::MarchSettings {
                relaxation,
                relative_epsilon: relative,
                ..base
            };
        }
        c.bench_function(&format!("{name}/{method}"), |b| {
            b.iter(|| chapter.render(&mut frame, &ctx))
        });
    }
}

fn size() -> [&'static str; 4] {
    ["--width", "320", "--height", "180"]
}

fn bench(c: &mut Criterion) {
    let a = ch02_3d::Args::parse_from([&["ch02-3d"][..], &size()].concat());
    methods(c, "ch02-3d", ch02_3d::BasicObjectsChapter::new(&a).unwrap());
    let a = ch03_lighting::Args::parse_from([&["ch03-lighting"][..], &size()].concat());
    methods(c, "ch03-lighting", ch03_lighting::Demo::new(&a).unwrap());
    let a = ch04_shadows::Args::parse_from([&["ch04-shadows"][..], &size()].concat());
    methods(c, "ch04-shadows", ch04_shadows::Demo::new(&a).unwrap());
    let a = ch05_reflections::Args::parse_from([&["ch05-reflections"][..], &size()].concat());
    methods(
        c,
        "ch05-reflections",
        ch05_reflections::Demo::new(&a).unwrap(),
    );
    let a = ch06_booleans::Args::parse_from([&["ch06-booleans"][..], &size()].concat());
    methods(c, "ch06-booleans", ch06_booleans::Demo::new(&a).unwrap());
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(std::time::Duration::from_millis(500));
    targets = bench
}
criterion_main!(benches);
