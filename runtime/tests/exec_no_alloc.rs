//! The cycle loop allocates nothing: a counting global allocator (this test binary's own)
//! sees no allocation between the third cycle and the one before the last of a real-time run
//! on the emulated card's interrupt, with every per-cycle feature on (traces, a stop request,
//! a progress counter, an observer, the timing monitor).

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use pmo_runtime::driver::{Interrupts, IrqOptions, Pcl832, Pcl832Config, Pcl832Emulator};
use pmo_runtime::exec::{
    CycleControl, CycleObserver, ExecOptions, FaultKind, Pacing, StopRequest, execute,
};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};
use pmo_runtime::sim::{Pcl832Model, SimParams};

struct Counting;

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

// SAFETY: forwards to the system allocator, only counting.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: the caller's contract is passed on.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn the_cycle_loop_does_not_allocate() {
    assert_no_allocation_in_the_loop(None);
}

/// Traces thinned as recorded (as `pmo run` asks), 16 buckets for a
/// program of hundreds of cycles: the buckets merge in place.
#[test]
fn the_cycle_loop_does_not_allocate_with_thinned_traces() {
    assert_no_allocation_in_the_loop(Some(16));
}

fn assert_no_allocation_in_the_loop(trace_buckets: Option<usize>) {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.05, -0.05], 0.5, 1.0);
    let settle = 5;
    let last = program.cycles() + u64::from(settle);
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let emulator = Pcl832Emulator::new(0x240, model);
    let mut line = emulator.interrupt_line(IrqOptions::default()).unwrap();
    let cycles = Interrupts::new(line.device().unwrap()).unwrap();
    let mut card = Pcl832::new(emulator, Pcl832Config::emulated(), cycles);
    let at = Arc::new([AtomicU64::new(0), AtomicU64::new(0)]);
    let seen = at.clone();
    let options = ExecOptions {
        pacing: Pacing::RealTime,
        settle_cycles: settle,
        stop: Some(StopRequest::new()),
        progress: Some(Arc::new(AtomicU64::new(0))),
        observer: Some(CycleObserver(Arc::new(move |info| {
            if info.index == 3 {
                seen[0].store(ALLOCATIONS.load(Ordering::SeqCst), Ordering::SeqCst);
            }
            if info.index == last - 1 {
                seen[1].store(ALLOCATIONS.load(Ordering::SeqCst), Ordering::SeqCst);
            }
            CycleControl::Continue
        }))),
        trace_buckets,
        ..ExecOptions::default()
    };
    let report = execute(&mut card, &program, &options).unwrap();
    if !report.completed() {
        // A loaded machine may miss a 15 ms cycle; that is the monitor's business, not this test's.
        assert!(
            matches!(report.faults[0].kind, FaultKind::MissedCycle { .. }),
            "{}",
            report.summary()
        );
        println!("skipped: a cycle was missed on this loaded machine");
        return;
    }
    let [from, to] = [0, 1].map(|i| at[i].load(Ordering::SeqCst));
    assert!(
        from > 0 && to > 0,
        "the observer saw cycles 3 and {}",
        last - 1
    );
    assert_eq!(
        to - from,
        0,
        "allocations inside the cycle loop between cycles 3 and {}",
        last - 1
    );
}
