//! The executor: one loop for the real card and the simulator (generic over [`Card`]).
//!
//! configure (reset, gains, DDA time) → prime cycle 0 → for every cycle k: load and latch the
//! pulses of cycle k + 1 while k runs, wait for the end of k, read the error counters (and the
//! joint angles when the card knows them), check the limits → settling cycles with zero pulses →
//! the final position error. Any stop leaves the card safe: zero pulses loaded, then reset (DDA
//! stopped).
//!
//! A setting change recorded in the program (a gain, a new DDA period) is a boundary: the DDA
//! runs out at the end of the cycle before it, the executor writes the new setting, and starts
//! the DDA again. Changes fall between moves, where the arm is at rest.
//!
//! An [`Executor`] keeps its card between runs, so a REPL runs each statement's new cycles on a
//! card that still holds its gains, error counters and (simulated) arm; [`execute`] is one run
//! from a reset to a reset.
//!
//! In [`Pacing::RealTime`] the card's cycle source (its interrupt, or PC-clock deadlines; see
//! [`crate::driver::cycle`]) blocks until each boundary; the loop runs with the real-time setup
//! of [`realtime`] (SCHED_FIFO, memory locked, stack touched), records how late it woke and how
//! much slack each load left ([`Lateness`]), and stops with [`FaultKind::MissedCycle`] when the
//! next cycle's pulses were not latched in time or a boundary was missed, and with
//! [`FaultKind::ClockDrift`] before the PC clock's drift could cost a cycle. Inside the loop
//! there is no allocation, lock or system call besides the port accesses and the wait
//! (`runtime/tests/exec_no_alloc.rs`).

// Per-axis arrays indexed side by side read clearer with indices.
#![allow(clippy::needless_range_loop)]

mod executor;
mod feed;
pub mod histogram;
pub mod realtime;
pub mod report;
mod stop;
mod timing;
mod trace_record;

pub use executor::{CycleControl, CycleInfo, CycleObserver, Executor};
pub use realtime::RealtimeOptions;
pub use report::{
    AxisReport, ExecutionReport, Fault, FaultKind, HoldReport, LatencyHistogram, Lateness, Outcome,
    TimingSource, Traces,
};
pub use stop::{StopLevel, StopRequest};
pub use timing::DEFAULT_CLOCK_TOLERANCE_PPM;

use std::sync::Arc;
use std::sync::atomic::AtomicU64;

use pmo_stdlib::program::PulseProgram;
use serde::{Deserialize, Serialize};

use crate::card::{AXES, Card, CardError, MAX_DIVISOR, MAX_GAIN, MAX_PULSES_PER_CYCLE};
use crate::sim::{SimCard, SimParams};

/// Pulses an axis may end from its target after settling. A tuned servo ends
/// at 0–2 pulses (fig3: 0); 20 pulses of joint 2 are about 1.5 mrad.
pub const DEFAULT_POSITION_TOLERANCE: u32 = 20;

/// How the executor keeps time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Pacing {
    /// As fast as the card lets it (simulator, emulator): no sleeping.
    #[default]
    Fast,
    /// One cycle per DDA period of real time, as the card's cycle source tells it, monitored.
    RealTime,
}

/// Executor settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default)]
pub struct ExecOptions {
    /// Fast (simulator) or one DDA period per cycle (real card).
    pub pacing: Pacing,
    /// Real time: scheduling, memory locking and pinning of the loop's thread.
    pub realtime: RealtimeOptions,
    /// Real time on the PC clock: the bound assumed on its drift against the card's crystal,
    /// ppm; the run stops before that much drift could cost a cycle.
    pub clock_tolerance_ppm: f64,
    /// Real time: a missed cycle stops the run (the default: a motion must not go on with a
    /// cycle lost). `false` counts it and goes on, for a latency test whose arm is at rest.
    pub stop_on_missed_cycle: bool,
    /// Stop when |error counter| exceeds this (pulses); `None`: only the card's overflow stops.
    /// Default 1500, below the counter's ±2047 so the executor stops before the card faults.
    pub following_error_limit: Option<u32>,
    /// Cycles of zero pulses after the program, to let the servo settle. Default 40 (≈ 0.6 s at
    /// 14.844 ms).
    pub settle_cycles: u32,
    /// After settling, an axis whose |error counter| is above this (pulses) ended off target:
    /// a fault ([`FaultKind::OffTarget`]). `None`: not checked. Default
    /// [`DEFAULT_POSITION_TOLERANCE`]; `pmo run --position-tolerance N` sets it.
    pub position_tolerance: Option<u32>,
    /// Record per-cycle traces (error counters, joint angles).
    pub record_traces: bool,
    /// Thin the traces as they are recorded to about this many buckets of
    /// cycles, keeping each bucket's first, last, lowest and highest
    /// samples ([`crate::thinning`]): bounded memory for runs of any length.
    /// `None` (the default): every cycle. `pmo run` thins.
    pub trace_buckets: Option<usize>,
    /// Pressed from elsewhere (Ctrl-C handler, REPL, host): a feed hold, then
    /// a stop at once ([`StopRequest`]).
    #[serde(skip)]
    pub stop: Option<StopRequest>,
    /// Called after every cycle; may ask for a hold or a stop.
    #[serde(skip)]
    pub observer: Option<CycleObserver>,
    /// Cycles done so far, for a progress display on another thread.
    #[serde(skip)]
    pub progress: Option<Arc<AtomicU64>>,
}

impl Default for ExecOptions {
    fn default() -> Self {
        ExecOptions {
            pacing: Pacing::Fast,
            realtime: RealtimeOptions::default(),
            clock_tolerance_ppm: DEFAULT_CLOCK_TOLERANCE_PPM,
            stop_on_missed_cycle: true,
            following_error_limit: Some(1500),
            settle_cycles: 40,
            position_tolerance: Some(DEFAULT_POSITION_TOLERANCE),
            record_traces: true,
            trace_buckets: None,
            stop: None,
            observer: None,
            progress: None,
        }
    }
}

/// Why a program was not run at all (nothing unsafe was sent to the card).
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    /// The program breaks a card limit (DDA word, axis, gain, pulses per cycle).
    #[error("program rejected before execution: {0}")]
    Program(String),
    /// The card refused its configuration (reset, gain, DDA time).
    #[error("configuring the card failed: {0}")]
    Configure(#[from] CardError),
}

/// Checks a program against the card before anything is sent.
pub fn check_program(program: &PulseProgram) -> Result<(), ExecError> {
    let h = &program.header;
    if h.divisor == 0 || h.divisor > u32::from(MAX_DIVISOR) {
        return Err(ExecError::Program(format!(
            "DDA time word {} outside 1–{MAX_DIVISOR}",
            h.divisor
        )));
    }
    if let Some(d) = program
        .divisors()
        .find(|&d| d == 0 || d > u32::from(MAX_DIVISOR))
    {
        return Err(ExecError::Program(format!(
            "DDA time word {d} outside 1–{MAX_DIVISOR}"
        )));
    }
    for a in &h.axes {
        if !(1..=AXES as u8).contains(&a.axis) {
            return Err(ExecError::Program(format!("no card axis {}", a.axis)));
        }
    }
    for (axis, gain) in program.gains() {
        if !h.axes.iter().any(|a| a.axis == axis) {
            return Err(ExecError::Program(format!(
                "a gain for axis {axis}, which the program does not use"
            )));
        }
        if gain > MAX_GAIN {
            return Err(ExecError::Program(format!(
                "axis {axis}: gain {gain} above {MAX_GAIN}"
            )));
        }
    }
    if program.changes.windows(2).any(|w| w[0].cycle > w[1].cycle)
        || program
            .changes
            .last()
            .is_some_and(|c| c.cycle > program.cycles())
    {
        return Err(ExecError::Program(
            "setting changes out of cycle order or past the end".into(),
        ));
    }
    for (i, p) in program.peak_pulses_per_cycle().iter().enumerate() {
        if *p > MAX_PULSES_PER_CYCLE {
            return Err(ExecError::Program(format!(
                "axis {}: {p} pulses in one cycle exceed the card maximum {MAX_PULSES_PER_CYCLE}",
                i + 1
            )));
        }
    }
    Ok(())
}

/// Runs `program` on the simulator with `params`, fast.
///
/// The simulator's card is wired as the program's header says and its arm
/// starts at the program's first pose ([`SimCard::for_program`]).
///
/// ```rust
/// use pmo_runtime::compile::{CompileOptions, compile};
/// use pmo_runtime::exec::{ExecOptions, Outcome, simulate};
///
/// let compiled = compile("goto (300 mm, 300 mm);", &CompileOptions::default()).unwrap();
/// let report = simulate(&compiled.program, compiled.sim.clone(), &ExecOptions::default()).unwrap();
/// assert_eq!(report.outcome, Outcome::Completed);
/// assert_eq!(report.cycles_run, compiled.program.cycles());
/// ```
pub fn simulate(
    program: &PulseProgram,
    params: SimParams,
    options: &ExecOptions,
) -> Result<ExecutionReport, ExecError> {
    let mut card = SimCard::for_program(program, params);
    execute(&mut card, program, options)
}

/// Runs `program` on the real PCL-832 (ports and cycle source as `config` says), in real time.
pub fn run_on_pcl832(
    program: &PulseProgram,
    config: crate::driver::Pcl832Config,
    options: &ExecOptions,
) -> Result<ExecutionReport, ExecError> {
    check_program(program)?;
    let mut card = crate::driver::Pcl832::open(config)?;
    let options = ExecOptions {
        pacing: Pacing::RealTime,
        ..options.clone()
    };
    execute(&mut card, program, &options)
}

/// Runs `program` on `card`: configure, every cycle, settle, and leave the
/// card safe (zero pulses, reset) whatever happened.
///
/// `card` is any [`Card`]: the real PCL-832 ([`crate::driver::Pcl832`]),
/// the simulator, or a host's own implementation.
///
/// ```rust
/// use pmo_runtime::compile::{CompileOptions, compile};
/// use pmo_runtime::exec::{ExecOptions, execute};
/// use pmo_runtime::sim::SimCard;
///
/// let compiled = compile("goto (300 mm, 300 mm);", &CompileOptions::default()).unwrap();
/// let mut card = SimCard::for_program(&compiled.program, compiled.sim.clone());
/// let report = execute(&mut card, &compiled.program, &ExecOptions::default()).unwrap();
/// assert!(report.completed(), "{}", report.summary());
/// assert!(report.card_left_safe);
/// ```
pub fn execute<C: Card>(
    card: &mut C,
    program: &PulseProgram,
    options: &ExecOptions,
) -> Result<ExecutionReport, ExecError> {
    check_program(program)?;
    let mut executor = Executor::new(card);
    executor.configure(program, 0)?;
    let mut report = executor.run(program, 0..program.cycles(), options)?;
    report.card_left_safe = executor.make_safe();
    Ok(report)
}
