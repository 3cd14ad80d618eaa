//! The executor: one loop for the real card and the simulator (generic over [`Card`]).
//!
//! configure (reset, gains, DDA time) → prime cycle 0 → for every cycle k: load and latch the
//! pulses of cycle k + 1 while k runs, wait for the end of k, read the error counters (and the
//! joint angles when the card knows them), check the limits → settling cycles with zero pulses →
//! the final position error. Any stop leaves the card safe: zero pulses loaded, then reset (DDA
//! stopped).
//!
//! In [`Pacing::RealTime`] the loop keeps absolute deadlines `t0 + (k+1)·T` from the instant the
//! DDA started (no drift), records how late it woke after each boundary, and stops with
//! [`FaultKind::MissedCycle`] when the next cycle's pulses were not latched in time.

// Per-axis arrays indexed side by side read clearer with indices.
#![allow(clippy::needless_range_loop)]

pub mod report;

pub use report::{AxisReport, ExecutionReport, Fault, FaultKind, Lateness, Outcome, Traces};

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use pmo_stdlib::program::{PulseProgram, PulseTriple};
use serde::{Deserialize, Serialize};

use crate::card::{AXES, Card, CardError, MAX_DIVISOR, MAX_GAIN, MAX_PULSES_PER_CYCLE};
use crate::driver::port::sleep_until;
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
    /// One cycle per DDA period of wall-clock time, absolute deadlines.
    RealTime,
}

/// Executor settings.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(default)]
pub struct ExecOptions {
    pub pacing: Pacing,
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
    /// Set to `true` from elsewhere (Ctrl-C handler, REPL) to stop at the next cycle.
    #[serde(skip)]
    pub interrupt: Option<Arc<AtomicBool>>,
    /// Cycles done so far, for a progress display on another thread.
    #[serde(skip)]
    pub progress: Option<Arc<AtomicU64>>,
}

impl Default for ExecOptions {
    fn default() -> Self {
        ExecOptions {
            pacing: Pacing::Fast,
            following_error_limit: Some(1500),
            settle_cycles: 40,
            position_tolerance: Some(DEFAULT_POSITION_TOLERANCE),
            record_traces: true,
            interrupt: None,
            progress: None,
        }
    }
}

/// Why a program was not run at all (nothing unsafe was sent to the card).
#[derive(Debug, thiserror::Error)]
pub enum ExecError {
    #[error("program rejected before execution: {0}")]
    Program(String),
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
    for a in &h.axes {
        if !(1..=AXES as u8).contains(&a.axis) {
            return Err(ExecError::Program(format!("no card axis {}", a.axis)));
        }
        if a.gain > MAX_GAIN {
            return Err(ExecError::Program(format!(
                "axis {}: gain {} above {MAX_GAIN}",
                a.axis, a.gain
            )));
        }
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
pub fn simulate(
    program: &PulseProgram,
    params: SimParams,
    options: &ExecOptions,
) -> Result<ExecutionReport, ExecError> {
    let mut card = SimCard::for_program(program, params);
    execute(&mut card, program, options)
}

/// Runs `program` on the real PCL-832 through `/dev/port`, in real time.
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

/// Running statistics of the error counters.
struct Stats {
    max: [u32; AXES],
    sum_sq: [f64; AXES],
    n: u64,
    last: [i32; AXES],
}

/// Runs `program` on `card`.
pub fn execute<C: Card>(
    card: &mut C,
    program: &PulseProgram,
    options: &ExecOptions,
) -> Result<ExecutionReport, ExecError> {
    check_program(program)?;
    let axes: Vec<u8> = program.header.axes.iter().map(|a| a.axis).collect();

    // Configure.
    card.reset()?;
    for a in &program.header.axes {
        card.set_gain(a.axis, a.gain)?;
    }
    card.set_dda_time(program.header.divisor as u16)?;
    let period = card.period_s();

    let n_program = program.cycles();
    let total = n_program + u64::from(options.settle_cycles);
    let mut feed = program.pulses().chain(std::iter::repeat_n(
        [0; AXES],
        options.settle_cycles as usize,
    ));

    let mut stats = Stats {
        max: [0; AXES],
        sum_sq: [0.0; AXES],
        n: 0,
        last: [0; AXES],
    };
    let mut traces = Traces::default();
    let mut lateness = Lateness {
        min_margin_s: f64::INFINITY,
        ..Lateness::default()
    };
    let mut wake_sum = 0.0;
    let mut faults = Vec::new();
    let mut cycles_done = 0u64;

    let load = |card: &mut C, p: &PulseTriple| -> Result<(), CardError> {
        for &a in &axes {
            card.load_pulses(a, p[usize::from(a - 1)])?;
        }
        card.enable_dda()
    };

    let mut run = || -> Result<(), Fault> {
        if total == 0 {
            return Ok(());
        }
        let first = feed.next().unwrap_or([0; AXES]);
        load(card, &first).map_err(|e| card_fault(0, e))?;
        let t0 = Instant::now();
        let tick = Duration::from_secs_f64(period);
        for k in 0..total {
            if k + 1 < total {
                let next = feed.next().unwrap_or([0; AXES]);
                load(card, &next).map_err(|e| card_fault(k, e))?;
            } else {
                // Last cycle: zero the registers, latch nothing: the DDA stops at its end.
                for &a in &axes {
                    card.load_pulses(a, 0).map_err(|e| card_fault(k, e))?;
                }
            }
            if options.pacing == Pacing::RealTime {
                let deadline = t0 + tick * u32::try_from(k + 1).unwrap_or(u32::MAX);
                let now = Instant::now();
                let margin = deadline.saturating_duration_since(now).as_secs_f64()
                    - now.saturating_duration_since(deadline).as_secs_f64();
                lateness.min_margin_s = lateness.min_margin_s.min(margin);
                if margin < 0.0 && k > 0 {
                    lateness.late_count += 1;
                    return Err(Fault {
                        cycle: k,
                        kind: FaultKind::MissedCycle { late_s: -margin },
                    });
                }
                sleep_until(deadline);
                let wake = Instant::now()
                    .saturating_duration_since(deadline)
                    .as_secs_f64();
                lateness.cycles += 1;
                lateness.max_s = lateness.max_s.max(wake);
                wake_sum += wake;
            }
            if let Some(flag) = &options.interrupt
                && flag.load(Ordering::Relaxed)
            {
                return Err(Fault {
                    cycle: k,
                    kind: FaultKind::Interrupted,
                });
            }
            card.wait_cycle().map_err(|e| card_fault(k, e))?;
            cycles_done = k + 1;
            if let Some(p) = &options.progress {
                p.store(cycles_done, Ordering::Relaxed);
            }
            let mut e = [0i32; AXES];
            for &a in &axes {
                e[usize::from(a - 1)] = card.read_error_counter(a).map_err(|e| card_fault(k, e))?;
            }
            stats.n += 1;
            stats.last = e;
            for i in 0..AXES {
                stats.max[i] = stats.max[i].max(e[i].unsigned_abs());
                stats.sum_sq[i] += f64::from(e[i]) * f64::from(e[i]);
            }
            if options.record_traces {
                traces.error.push(e);
                if let Some(q) = card.joint_angles() {
                    traces.joint_angles.push(q);
                }
            }
            if let Some(limit) = options.following_error_limit
                && let Some(i) = (0..AXES).find(|&i| e[i].unsigned_abs() > limit)
            {
                return Err(Fault {
                    cycle: k,
                    kind: FaultKind::FollowingError {
                        axis: i as u8 + 1,
                        error: e[i],
                        limit,
                    },
                });
            }
        }
        Ok(())
    };
    let result = run();
    if let Err(f) = result {
        faults.push(f);
    }
    let off_target = faults.is_empty() && total > 0;
    if off_target
        && let Some(tolerance) = options.position_tolerance
        && let Some(i) = (0..AXES).find(|&i| stats.last[i].unsigned_abs() > tolerance)
    {
        faults.push(Fault {
            cycle: cycles_done.saturating_sub(1),
            kind: FaultKind::OffTarget {
                axis: i as u8 + 1,
                error: stats.last[i],
                tolerance,
            },
        });
    }

    // Leave the card safe whatever happened.
    let mut safe = true;
    for &a in &program
        .header
        .axes
        .iter()
        .map(|a| a.axis)
        .collect::<Vec<_>>()
    {
        safe &= card.load_pulses(a, 0).is_ok();
    }
    safe &= card.reset().is_ok();

    if lateness.cycles > 0 {
        lateness.mean_s = wake_sum / lateness.cycles as f64;
    }
    if !lateness.min_margin_s.is_finite() {
        lateness.min_margin_s = 0.0;
    }
    let cycles_run = cycles_done.min(n_program);
    let final_joint_error_rad = match (card.joint_angles(), program.trajectory.last()) {
        (Some(q), Some(plan)) => Some(std::array::from_fn(|j| q[j] - plan.q[j])),
        _ => None,
    };
    let axes_report = program
        .header
        .axes
        .iter()
        .map(|a| {
            let i = usize::from(a.axis - 1);
            AxisReport {
                axis: a.axis,
                joint: a.joint,
                max_abs_error: stats.max[i],
                rms_error: if stats.n > 0 {
                    (stats.sum_sq[i] / stats.n as f64).sqrt()
                } else {
                    0.0
                },
                final_error: stats.last[i],
            }
        })
        .collect();
    Ok(ExecutionReport {
        outcome: match faults.first().map(|f| &f.kind) {
            None => Outcome::Completed,
            Some(FaultKind::OffTarget { .. }) => Outcome::OffTarget,
            Some(_) => Outcome::Stopped,
        },
        period_s: period,
        program_cycles: n_program,
        cycles_run,
        executed_time_s: cycles_run as f64 * period,
        settle_cycles_run: cycles_done.saturating_sub(n_program),
        axes: axes_report,
        faults,
        lateness,
        final_joint_error_rad,
        card_left_safe: safe,
        traces,
    })
}

fn card_fault(cycle: u64, e: CardError) -> Fault {
    match e {
        CardError::Overflow { axis, cycle } => Fault {
            cycle,
            kind: FaultKind::Overflow { axis },
        },
        other => Fault {
            cycle,
            kind: FaultKind::Card {
                message: other.to_string(),
            },
        },
    }
}
