//! A counting global allocator for the no-allocation tests: a test binary installs it with
//! `#[global_allocator] static GLOBAL: sdf_tests::alloc::Counting = sdf_tests::alloc::Counting;`
//! and [`per_frame`] reads how much a chapter allocates per frame. The counters are global, so
//! each such binary holds one test.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicU64, Ordering};

use sdf_app::{Chapter, Frame, FrameContext};

/// The system allocator, counting every allocation and the bytes alive.
pub struct Counting;

/// Allocations (and reallocations) so far.
pub static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);
/// Bytes allocated and not yet freed.
pub static LIVE_BYTES: AtomicU64 = AtomicU64::new(0);

// SAFETY: every call goes straight to `System`; the counters are atomics.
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

/// Allocations and live-byte growth over `frames` frames of a 160x90 frame after two warm-up
/// frames (only meaningful in a binary that installs [`Counting`]).
pub fn per_frame<C: Chapter>(mut chapter: C, frames: u32) -> (u64, i64) {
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
