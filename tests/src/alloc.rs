//! A counting global allocator for the no-allocation tests: a test binary installs it with
//! `#[global_allocator] static GLOBAL: sdf_tests::alloc::Counting = sdf_tests::alloc::Counting;`
//! and [`per_frame`] reads how much a chapter allocates per frame. The counters are global, so
//! each such binary holds one test.
//!
//! Only threads that called [`count_this_thread`] are counted: the test's own thread and the
//! render threads (a pool's `start_handler`). The test harness's main thread allocates for its
//! own bookkeeping while a test runs (its table of running tests, its timeout queue, a channel
//! context); on a loaded machine it gets to that late, inside the measured frames, and those
//! allocations are not the renderer's.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

thread_local! {
    static COUNTED: Cell<bool> = const { Cell::new(false) };
}

/// Count this thread's allocations from now on (the test thread, and each render thread from
/// its pool's `start_handler`).
pub fn count_this_thread() {
    COUNTED.with(|c| c.set(true));
}

/// Whether the calling thread is counted (false while its thread-locals are being torn down).
#[inline]
fn counted() -> bool {
    COUNTED.try_with(Cell::get).unwrap_or(false)
}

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
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            LIVE_BYTES.fetch_add(layout.size() as u64, Ordering::Relaxed);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        if counted() {
            LIVE_BYTES.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        }
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if counted() {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
            LIVE_BYTES.fetch_add(new_size as u64, Ordering::Relaxed);
            LIVE_BYTES.fetch_sub(layout.size() as u64, Ordering::Relaxed);
        }
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations and live-byte growth over `frames` frames of a 160x90 frame after two warm-up
/// frames (only meaningful in a binary that installs [`Counting`]), in steady state.
///
/// A thread's first work steal registers it with crossbeam's epoch (one allocation of about
/// 2 KB, once per thread, never again); on a loaded machine a pool thread can get to that late,
/// inside the measured frames. So the frames are measured in up to three windows of `frames`
/// each and the first window without an allocation is returned (the last one if none is): an
/// allocation per frame, or every few frames, shows in every window.
pub fn per_frame<C: Chapter>(mut chapter: C, frames: u32) -> (u64, i64) {
    let mut frame = Frame::new(160, 90);
    let ctx = |i: u32| FrameContext {
        time: i as f32 * 0.016,
        heat_map: false,
        mouse: None,
    };
    let _ = chapter.render(&mut frame, &ctx(0));
    let _ = chapter.render(&mut frame, &ctx(1));
    let mut next = 2;
    let mut window = (0, 0);
    for _ in 0..3 {
        let (a0, b0) = (
            ALLOCATIONS.load(Ordering::SeqCst),
            LIVE_BYTES.load(Ordering::SeqCst),
        );
        for _ in 0..frames {
            let _ = chapter.render(&mut frame, &ctx(next));
            next += 1;
        }
        let (a1, b1) = (
            ALLOCATIONS.load(Ordering::SeqCst),
            LIVE_BYTES.load(Ordering::SeqCst),
        );
        window = (a1 - a0, b1 as i64 - b0 as i64);
        if window.0 == 0 {
            break;
        }
    }
    window
}

/// Run `f` counted (on this thread and in a fresh pool of two render threads, each marked
/// with [`count_this_thread`]) and assert that every chapter it measured with [`per_frame`]
/// made no allocation per frame and did not grow.
pub fn assert_chapters_allocate_nothing<const N: usize>(
    f: impl FnOnce() -> [(&'static str, (u64, i64)); N] + Send,
) {
    // Counted: this thread and the render threads (not the test harness's own).
    count_this_thread();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .start_handler(|_| count_this_thread())
        .build()
        .expect("a pool of two threads");
    for (name, (allocs, growth)) in pool.install(f) {
        assert_eq!(allocs, 0, "{name} allocates per frame ({growth} bytes)");
        assert!(growth <= 0, "{name} grows by {growth} bytes");
    }
}
