//! `pmo latency`: the executor's own real-time loop against the emulated PCL-832 for a while,
//! and whether this PC can drive the card at that DDA cycle with margin: pmo's counterpart of
//! LinuxCNC's latency test, to run before trusting a machine with the arm.
//!
//! The program holds the arm at rest (zero pulses), so the loop does all a run does (loads,
//! latches, waits, reads the counters, checks) without a motion. The emulated card's clock runs
//! on its own thread and interrupts through the same reader as the real card's UIO device, or
//! the PC clock paces it, as the real card would be paced without its interrupt.

use serde::Serialize;

use crate::card::DDA_TICK_S;
use crate::driver::{IrqOptions, PcClock, Pcl832, Pcl832Config, Pcl832Emulator};
use crate::exec::{self, ExecOptions, ExecutionReport, Pacing, RealtimeOptions, TimingSource};
use crate::sim::demo::{FIG3_START, constant_pulses_program, fig3_header};
use crate::sim::{Pcl832Model, SimParams};

/// What paces the emulated card in a latency test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum LatencySource {
    /// The emulated card's DDA interrupt, read as the real card's UIO device is.
    Interrupt,
    /// The PC clock's deadlines, as the fallback paces the real card.
    PcClock,
}

/// A latency test's settings.
#[derive(Debug, Clone)]
pub struct LatencyTest {
    /// The DDA period asked for, s (the card runs the nearest multiple of its tick).
    pub period_s: f64,
    /// How long to run, s.
    pub duration_s: f64,
    /// What paces the cycles.
    pub source: LatencySource,
    /// Scheduling, memory locking, pinning of the loop.
    pub realtime: RealtimeOptions,
}

/// How well this PC can drive the card.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// The worst cycle used at most a tenth of what it may.
    WithMargin,
    /// Every cycle in time, but the worst one used more than a tenth.
    Marginal,
    /// A cycle was missed, or the worst one used more than half.
    No,
}

/// A latency test's result.
#[derive(Debug, Clone, Serialize)]
pub struct LatencyResult {
    /// The DDA time word the card ran.
    pub divisor: u16,
    /// The DDA period the card ran, s.
    pub period_s: f64,
    /// What paced the cycles.
    pub source: LatencySource,
    /// Time from a boundary to the next cycle's load done, worst case, s.
    pub worst_used_s: f64,
    /// What a cycle may use on the real card with this source, s: a whole period after the
    /// interrupt; half of one with the PC clock (the loads are aimed mid-cycle).
    pub budget_s: f64,
    /// The verdict.
    pub verdict: Verdict,
    /// The run itself.
    pub execution: ExecutionReport,
}

/// Runs the test; an error says what could not be set up.
pub fn run(test: &LatencyTest) -> Result<LatencyResult, String> {
    let divisor = divisor_for(test.period_s)?;
    let period_s = f64::from(divisor) * DDA_TICK_S;
    if !(test.duration_s.is_finite() && test.duration_s > 0.0) {
        return Err(format!(
            "the duration {} s is not a positive time",
            test.duration_s
        ));
    }
    let cycles = (test.duration_s / period_s).ceil().max(1.0) as u64;
    let mut header = fig3_header(8);
    header.divisor = u32::from(divisor);
    header.period_s = period_s;
    header.requested_period_s = test.period_s;
    let program = constant_pulses_program(header, FIG3_START, 0, cycles);
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let emulator = Pcl832Emulator::new(0x240, model);
    let options = ExecOptions {
        pacing: Pacing::RealTime,
        realtime: test.realtime.clone(),
        settle_cycles: 0,
        record_traces: false,
        // The arm is at rest: a late cycle costs nothing, and the test must see them all.
        stop_on_missed_cycle: false,
        ..ExecOptions::default()
    };
    // The line (and its thread) must outlive the run.
    let mut line = None;
    let execution = match test.source {
        LatencySource::Interrupt => {
            let irq = line.insert(
                emulator
                    .interrupt_line(IrqOptions {
                        drift_ppm: 0.0,
                        // The card is hardware: its clock preempts the loop, not the reverse.
                        priority: test.realtime.priority.map(|p| (p + 1).min(99)),
                    })
                    .map_err(|e| format!("cannot start the emulated interrupt: {e}"))?,
            );
            let device = irq.device().map_err(|e| e.to_string())?;
            let cycles = crate::driver::Interrupts::new(device).map_err(|e| e.to_string())?;
            let mut card = Pcl832::new(emulator, Pcl832Config::emulated(), cycles);
            exec::execute(&mut card, &program, &options)
        }
        LatencySource::PcClock => {
            let cycles = PcClock::driving(Box::new(emulator.stepped_cycles()));
            let mut card = Pcl832::new(emulator, Pcl832Config::emulated(), cycles);
            exec::execute(&mut card, &program, &options)
        }
    }
    .map_err(|e| e.to_string())?;
    drop(line);
    let l = &execution.lateness;
    let worst_used_s = (period_s - l.min_margin_s).max(0.0);
    let budget_s = match l.source {
        TimingSource::PcClock => period_s / 2.0,
        _ => period_s,
    };
    let verdict = if !execution.completed() || l.late_count > 0 || worst_used_s > budget_s / 2.0 {
        Verdict::No
    } else if worst_used_s > budget_s / 10.0 {
        Verdict::Marginal
    } else {
        Verdict::WithMargin
    };
    Ok(LatencyResult {
        divisor,
        period_s,
        source: test.source,
        worst_used_s,
        budget_s,
        verdict,
        execution,
    })
}

/// The card's DDA word nearest to `period_s`.
fn divisor_for(period_s: f64) -> Result<u16, String> {
    pmo_stdlib::dda::DdaClock::new(DDA_TICK_S, period_s)
        .map(|c| c.divisor as u16)
        .map_err(|e| e.to_string())
}
