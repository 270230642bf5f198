//! The render loop allocates nothing per frame: after a warm-up frame, rendering a chapter
//! again does not touch the heap (a counting global allocator watches the render threads), so
//! memory stays flat however long the window runs.
//!
//! Rendered from inside the rayon pool, a frame makes no allocation at all (counted on the test
//! and render threads only, in steady state: see `sdf_tests::alloc`). Rendered from
//! outside (as the window's main thread does), rayon's job injector takes a new block once
//! every 63 frames and frees it again: a bounded, amortised cost with no growth, which the
//! second half checks.
//!
//! One test in this binary on purpose: the counter is global.

use sdf_tests::alloc::{count_this_thread, per_frame, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn parse<A: clap::Parser>(name: &str) -> A {
    A::parse_from([name, "--width", "160", "--height", "90"])
}

#[test]
fn chapters_render_without_allocating() {
    let mut report = Vec::new();
    macro_rules! check {
        ($name:literal, $krate:ident, $ty:ident, $frames:expr) => {{
            let args: $krate::Args = parse($name);
            let chapter = $krate::$ty::new(&args).unwrap();
            let (allocs, growth) = per_frame(chapter, $frames);
            report.push(format!("{}: {allocs} allocations, {growth} bytes", $name));
            ($name, allocs, growth)
        }};
    }
    // Counted: this thread and the render threads (not the test harness's own).
    count_this_thread();
    rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| count_this_thread())
        .build_global()
        .expect("the global pool is first built here");
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| count_this_thread())
        .build()
        .unwrap();
    let inside = pool.install(|| {
        [
            check!("ch02-3d", ch02_3d, BasicObjectsChapter, 1000),
            check!("ch03-lighting", ch03_lighting, Demo, 100),
            check!("ch04-shadows", ch04_shadows, Demo, 100),
            check!("ch05-reflections", ch05_reflections, Demo, 5),
            check!("ch06-booleans", ch06_booleans, Demo, 20),
            check!("ch07-terrain", ch07_terrain, Demo, 5),
        ]
    });
    for (name, allocs, growth) in inside {
        assert_eq!(allocs, 0, "{name} allocates per frame: {report:?}");
        assert!(growth <= 0, "{name} grows: {report:?}");
    }
    let (name, allocs, growth) = check!("ch02-3d", ch02_3d, BasicObjectsChapter, 1000);
    assert!(
        allocs <= 1000 / 50,
        "{name} from outside the pool: {report:?}"
    );
    assert!(growth <= 0, "{name} grows: {report:?}");
    println!("{report:#?}");
}
