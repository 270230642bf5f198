//! Criterion bench of chapter 2's frame: the basic-objects scene at 640x360, all cores.

use clap::Parser;
use criterion::{criterion_group, criterion_main, Criterion};
use sdf_app::{Chapter, Frame, FrameContext};

fn bench(c: &mut Criterion) {
    let args = ch02_3d::Args::parse_from(["ch02-3d"]);
    let mut chapter = ch02_3d::BasicObjectsChapter::new(&args).unwrap();
    let mut frame = Frame::new(640, 360);
    let ctx = FrameContext {
        time: 0.0,
        heat_map: false,
        mouse: None,
    };
    let counters = chapter.render(&mut frame, &ctx);
    println!(
        "basic-objects 640x360: {:.1} steps/px mean, {} max, {:.1} evals/px",
        counters.steps_mean(),
        counters.primary_steps_max,
        counters.sdf_evals as f64 / (640.0 * 360.0)
    );
    c.bench_function("ch02 basic-objects 640x360 frame", |b| {
        b.iter(|| chapter.render(&mut frame, &ctx));
    });
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20);
    targets = bench
}
criterion_main!(benches);
