//! The render loop allocates nothing per frame: after a warm-up frame, rendering a chapter
//! again does not touch the heap (a counting global allocator watches every thread), so
//! memory stays flat however long the window runs.
//!
//! Rendered from inside the rayon pool, a frame makes no allocation at all. Rendered from
//! outside (as the window's main thread does), rayon's job injector takes a new block once
//! every 63 frames and frees it again: a bounded, amortised cost with no growth, which the
//! second half checks.
//!
//! One test in this binary on purpose: the counter is global.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use sdf_app::{Chapter, Frame, FrameContext};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
static LIVE_BYTES: AtomicU64 = AtomicU64::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        LIVE_BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE_BYTES.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        LIVE_BYTES.fetch_add(new_size as u64, Ordering::Relaxed);
        LIVE_BYTES.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations and live-byte growth over `frames` frames after two warm-up frames.
fn per_frame<C: Chapter>(mut chapter: C, frames: u32) -> (u64, i64) {
    let mut frame = Frame::new(160, 90);
    let ctx = |i: u32| FrameContext {
        time: i as f32 * 0.016,
        heat_map: false,
        mouse: None,
    };
    let _ = chapter.render(&mut frame, &ctx(0));
    let _ = chapter.render(&mut frame, &ctx(1));
    let (a0, b0) = (
        ALLOCATIONS.load(Ordering::SeqCst),
        LIVE_BYTES.load(Ordering::SeqCst),
    );
    for i in 0..frames {
        let _ = chapter.render(&mut frame, &ctx(2 + i));
    }
    let (a1, b1) = (
        ALLOCATIONS.load(Ordering::SeqCst),
        LIVE_BYTES.load(Ordering::SeqCst),
    );
    (a1 - a0, b1 as i64 - b0 as i64)
}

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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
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
