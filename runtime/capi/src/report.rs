//! Running a program on the simulator, with a host callback at every cycle.

use std::ffi::{CString, c_char, c_void};
use std::sync::Arc;

use pmo_runtime::exec::{
    CycleControl, CycleInfo, CycleObserver, ExecOptions, ExecutionReport, StopRequest, simulate,
};

use crate::boundary::{Failure, PmoStatus, guard, out};
use crate::handles::{self, Kind};
use crate::program::PmoProgram;

/// What the host's callback sees after each DDA cycle.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct PmoCycle {
    /// Cycles run so far, this one included.
    pub index: u64,
    /// The program cycle that ran (0-based), or −1 in a hold or while settling.
    pub program_cycle: i64,
    /// Pulses sent per card axis 1–3.
    pub pulses: [i32; 3],
    /// Error counters per card axis 1–3 at the end of the cycle.
    pub errors: [i32; 3],
    /// 1 while a controlled stop (feed hold) runs.
    pub holding: u8,
}

/// Called after every cycle with the host's `user` pointer; returns
/// PMO_CONTINUE, PMO_HOLD (a controlled stop along the path) or PMO_STOP (at once).
/// It runs on the thread that called pmo_program_simulate().
pub type PmoCycleCallback = Option<extern "C" fn(user: *mut c_void, cycle: *const PmoCycle) -> i32>;

/// A callback's answer: go on.
pub const PMO_CONTINUE: i32 = 0;
/// A callback's answer: stop along the path within the limits (feed hold).
pub const PMO_HOLD: i32 = 1;
/// A callback's answer: stop at once.
pub const PMO_STOP: i32 = 2;

/// An execution report.
pub struct PmoReport {
    report: ExecutionReport,
    json: Option<CString>,
}

/// The host's callback and its pointer, called only on the simulating thread.
struct HostCallback {
    f: extern "C" fn(*mut c_void, *const PmoCycle) -> i32,
    user: *mut c_void,
}

impl HostCallback {
    fn call(&self, cycle: &PmoCycle) -> i32 {
        (self.f)(self.user, cycle)
    }
}

// SAFETY: the executor calls the observer on the thread that called
// pmo_program_simulate(), which owns `user` for the call's duration.
unsafe impl Send for HostCallback {}
// SAFETY: as above: never called from two threads.
unsafe impl Sync for HostCallback {}

/// Runs the program on the simulator of card, servos and arm (as `pmo run`),
/// calling `callback` (may be NULL) after every cycle. The report is written
/// to `*report` also when the execution stopped; then the status is PMO_STATUS_FAULT.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_simulate(
    program: *const PmoProgram,
    callback: PmoCycleCallback,
    user: *mut c_void,
    report: *mut *mut PmoReport,
) -> PmoStatus {
    guard(|| {
        let p = handles::get(program, Kind::Program)?;
        let result = out(report, "the report out-pointer")?;
        *result = std::ptr::null_mut();
        let observer = callback.map(|f| {
            let host = HostCallback { f, user };
            CycleObserver(Arc::new(move |c: &CycleInfo| {
                let cycle = PmoCycle {
                    index: c.index,
                    program_cycle: c.program_cycle.map_or(-1, |k| k as i64),
                    pulses: c.pulses,
                    errors: c.error,
                    holding: u8::from(c.holding),
                };
                match host.call(&cycle) {
                    PMO_HOLD => CycleControl::Hold,
                    PMO_STOP => CycleControl::Stop,
                    _ => CycleControl::Continue,
                }
            }))
        });
        let options = ExecOptions {
            observer,
            stop: Some(StopRequest::new()),
            ..ExecOptions::default()
        };
        let executed = simulate(&p.program, p.sim.clone(), &options)
            .map_err(|e| Failure(PmoStatus::Fault, e.to_string()))?;
        let status = if executed.completed() {
            Ok(())
        } else {
            Err(Failure(PmoStatus::Fault, executed.summary()))
        };
        *result = handles::give(
            PmoReport {
                report: executed,
                json: None,
            },
            Kind::Report,
        );
        status
    })
}

/// Whether every cycle ran and every axis ended on target (1) or not (0).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_report_completed(report: *const PmoReport, completed: *mut u8) -> PmoStatus {
    guard(|| {
        *out(completed, "completed")? =
            u8::from(handles::get(report, Kind::Report)?.report.completed());
        Ok(())
    })
}

/// The report as JSON (outcome, cycles, per-axis following error, faults,
/// hold; without the per-cycle traces). Owned by the report.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_report_json(report: *mut PmoReport) -> *const c_char {
    let mut json = std::ptr::null();
    guard(|| {
        let r = handles::get_mut(report, Kind::Report)?;
        let text = r.json.get_or_insert_with(|| {
            let mut value = serde_json::to_value(&r.report).unwrap_or_default();
            if let Some(map) = value.as_object_mut() {
                map.remove("traces");
            }
            CString::new(value.to_string()).unwrap_or_default()
        });
        json = text.as_ptr();
        Ok(())
    });
    json
}

/// Frees a report (NULL is ignored).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_report_free(report: *mut PmoReport) -> PmoStatus {
    guard(|| handles::free(report, Kind::Report))
}
