//! Chapters 11 and 12's packet paths (lens rays in packets, the clouds' lockstep march with
//! its queue of dense samples) allocate nothing per frame: everything lives on the stack or in
//! the chapter's buffers. The counting allocator of `no_alloc.rs`, in a binary of its own
//! (the counter is global).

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
fn depth_of_field_and_cloud_packets_render_without_allocating() {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    let results = pool.install(|| {
        let ch11 = ch11_camera_effects::Demo::new(&parse("ch11-camera-effects")).unwrap();
        let ch12 = ch12_clouds::Demo::new(&parse("ch12-clouds")).unwrap();
        [
            ("ch11-camera-effects", per_frame(ch11, 10)),
            ("ch12-clouds", per_frame(ch12, 10)),
        ]
    });
    for (name, (allocs, growth)) in results {
        assert_eq!(allocs, 0, "{name} allocates per frame ({growth} bytes)");
        assert!(growth <= 0, "{name} grows by {growth} bytes");
    }
}
