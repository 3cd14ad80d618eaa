//! A counting global allocator: how many heap bytes the process holds now.
//!
//! Rhai can bound arrays, maps and strings itself, but it checks by walking
//! the whole value after every change (rhai 1.27 `calc_data_sizes`), which
//! makes `a.push(x)` O(n) and a loop of pushes quadratic (10⁶ pushes: minutes).
//! Counting bytes in the allocator instead costs two relaxed atomic adds per
//! allocation, and the sandbox's budget ([`super::budget`]) compares the count
//! with its limit at every operation.
//!
//! The allocator never refuses: a refused allocation aborts a Rust process, so
//! the limit is enforced by stopping the script, never by failing an
//! allocation. The `pmo` binary installs it; an embedder that wants the
//! memory limit installs it too (`#[global_allocator]`), otherwise the engine
//! falls back on Rhai's own size limits ([`counting`] tells which applies).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static LIVE: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: AtomicBool = AtomicBool::new(false);

/// The system allocator, counting the bytes it holds.
pub struct CountingAllocator;

// SAFETY: every method forwards to `System` with the caller's arguments and
// only adds bookkeeping on plain atomics.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
            INSTALLED.store(true, Ordering::Relaxed);
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            LIVE.fetch_add(layout.size(), Ordering::Relaxed);
            INSTALLED.store(true, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        // SAFETY: same contract as the caller's.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE.fetch_add(new_size, Ordering::Relaxed);
            LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        }
        p
    }
}

/// Heap bytes held by the whole process now (0 without the allocator).
pub(crate) fn live_bytes() -> usize {
    LIVE.load(Ordering::Relaxed)
}

/// Whether [`CountingAllocator`] is the process's allocator.
pub fn counting() -> bool {
    INSTALLED.load(Ordering::Relaxed)
}
