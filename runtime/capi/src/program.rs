//! Pulse programs: their figures, their pulses into the caller's buffers, their JSON.

use std::ffi::{CString, c_char};

use pmo_runtime::sim::SimParams;
use pmo_stdlib::program::PulseProgram;

use crate::boundary::{Failure, PmoStatus, guard, out};
use crate::handles::{self, Kind};

/// A compiled pulse program (and the simulator settings its script gave).
pub struct PmoProgram {
    pub(crate) program: PulseProgram,
    pub(crate) sim: SimParams,
    json: Option<CString>,
}

impl PmoProgram {
    pub(crate) fn new(program: PulseProgram, sim: SimParams) -> Self {
        PmoProgram {
            program,
            sim,
            json: None,
        }
    }
}

fn program<'a>(p: *const PmoProgram) -> Result<&'a PmoProgram, Failure> {
    handles::get(p, Kind::Program)
}

/// Checks a caller's buffer of `len` elements against `needed`; sets `*needed`.
fn room(
    buffer_is_null: bool,
    len: usize,
    needed: usize,
    needed_out: *mut usize,
) -> Result<(), Failure> {
    if !needed_out.is_null() {
        *out(needed_out, "needed")? = needed;
    }
    if len < needed {
        return Err(Failure(
            PmoStatus::BufferTooSmall,
            format!("the buffer holds {len} elements, {needed} are needed"),
        ));
    }
    if buffer_is_null && needed > 0 {
        return Err(Failure::argument("the buffer is a null pointer"));
    }
    Ok(())
}

/// Frees a program (NULL is ignored).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_free(program: *mut PmoProgram) -> PmoStatus {
    guard(|| handles::free(program, Kind::Program))
}

/// The program's duration on the card, seconds (every cycle at its DDA period).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_duration(p: *const PmoProgram, seconds: *mut f64) -> PmoStatus {
    guard(|| {
        *out(seconds, "seconds")? = program(p)?.program.duration_s();
        Ok(())
    })
}

/// The number of DDA cycles.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_cycles(p: *const PmoProgram, cycles: *mut u64) -> PmoStatus {
    guard(|| {
        *out(cycles, "cycles")? = program(p)?.program.cycles();
        Ok(())
    })
}

/// The number of card axes the program drives (the columns of pmo_program_pulses()).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_axes(p: *const PmoProgram, axes: *mut u32) -> PmoStatus {
    guard(|| {
        *out(axes, "axes")? = program(p)?.program.header.axes.len() as u32;
        Ok(())
    })
}

/// Column `index` (0-based) of the pulse buffers: its card axis and the joint it drives (1-based).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_axis(
    p: *const PmoProgram,
    index: u32,
    axis: *mut u8,
    joint: *mut u8,
) -> PmoStatus {
    guard(|| {
        let axes = &program(p)?.program.header.axes;
        let a = axes.get(index as usize).ok_or_else(|| {
            Failure::argument(format!(
                "axis index {index}: the program has {} axes",
                axes.len()
            ))
        })?;
        *out(axis, "axis")? = a.axis;
        *out(joint, "joint")? = a.joint;
        Ok(())
    })
}

/// Writes the pulses of every cycle into `buffer`, cycle by cycle, one column
/// per program axis (cycles × axes int32 values). With a `len` too small it
/// writes nothing and returns PMO_STATUS_BUFFER_TOO_SMALL; `*needed` (if not NULL)
/// always receives the number of elements needed.
///
/// # Safety
/// `buffer` must point to `len` writable int32 values (or be NULL with `len` 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pmo_program_pulses(
    p: *const PmoProgram,
    buffer: *mut i32,
    len: usize,
    needed: *mut usize,
) -> PmoStatus {
    guard(|| {
        let prog = &program(p)?.program;
        let columns: Vec<usize> = prog
            .header
            .axes
            .iter()
            .map(|a| usize::from(a.axis - 1))
            .collect();
        let total = usize::try_from(prog.cycles())
            .ok()
            .and_then(|c| c.checked_mul(columns.len()))
            .ok_or_else(|| Failure::argument("the program is too long for this host's memory"))?;
        room(buffer.is_null(), len, total, needed)?;
        // SAFETY: the caller's buffer holds `len` ≥ `total` int32 values (checked above).
        let dst = unsafe { std::slice::from_raw_parts_mut(buffer, total) };
        for (row, pulses) in dst
            .chunks_exact_mut(columns.len().max(1))
            .zip(prog.pulses())
        {
            for (d, &c) in row.iter_mut().zip(&columns) {
                *d = pulses[c];
            }
        }
        Ok(())
    })
}

/// The run-length encoding: run i repeats `pulses[i·axes .. (i+1)·axes]` for
/// `repeats[i]` cycles. `len` is the number of runs both buffers hold.
///
/// # Safety
/// `pulses` must point to `len × axes` writable int32 values and `repeats` to
/// `len` uint32 values (or both be NULL with `len` 0).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn pmo_program_runs(
    p: *const PmoProgram,
    pulses: *mut i32,
    repeats: *mut u32,
    len: usize,
    needed: *mut usize,
) -> PmoStatus {
    guard(|| {
        let prog = &program(p)?.program;
        let runs = &prog.runs;
        room(
            pulses.is_null() || repeats.is_null(),
            len,
            runs.len(),
            needed,
        )?;
        let axes = prog.header.axes.len();
        // SAFETY: both buffers hold `len` ≥ runs.len() runs (checked above).
        let (dst, reps) = unsafe {
            (
                std::slice::from_raw_parts_mut(pulses, runs.len() * axes),
                std::slice::from_raw_parts_mut(repeats, runs.len()),
            )
        };
        for (i, run) in runs.iter().enumerate() {
            reps[i] = run.repeat;
            for (k, a) in prog.header.axes.iter().enumerate() {
                dst[i * axes + k] = run.pulses[usize::from(a.axis - 1)];
            }
        }
        Ok(())
    })
}

/// The program as pmo's JSON (docs/program-format.md); owned by the program.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_program_json(p: *mut PmoProgram) -> *const c_char {
    let mut json = std::ptr::null();
    guard(|| {
        let prog = handles::get_mut(p, Kind::Program)?;
        let text = prog
            .json
            .get_or_insert_with(|| CString::new(prog.program.to_json()).unwrap_or_default());
        json = text.as_ptr();
        Ok(())
    });
    json
}
