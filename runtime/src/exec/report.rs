//! What an execution reports: plain data (serde) for the CLI summary, JSON and plots.

use serde::{Deserialize, Serialize};

pub use super::histogram::LatencyHistogram;
pub use super::realtime::RealtimeSetup;

/// How an execution ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Every program cycle and the settling phase ran.
    Completed,
    /// Stopped early by the first fault in [`ExecutionReport::faults`].
    Stopped,
    /// Every cycle ran, but an axis ended farther from its target than the
    /// tolerance ([`FaultKind::OffTarget`]): the servo could not follow.
    OffTarget,
    /// The user asked for a stop and the arm decelerated along the path to
    /// rest ([`ExecutionReport::hold`] says where).
    Held,
}

/// A feed hold that ran: where it began and where the arm stopped.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HoldReport {
    /// The first program cycle the hold replaced (0-based over the program).
    pub from_cycle: u64,
    /// DDA cycles the stop took.
    pub cycles: u64,
    /// How far along the move's plan the arm got during the stop, in cycles of the plan.
    pub progress_cycles: f64,
    /// Relative excess over a joint limit the stop needed (0: none).
    pub excess: f64,
    /// Planned joint angles where the arm stopped, rad.
    pub end_q: Option<[f64; 3]>,
    /// The pulses the stop sent, one triple per cycle.
    #[serde(skip)]
    pub pulses: Vec<[i32; 3]>,
    /// The planned joint angles at the end of each of its cycles, rad.
    #[serde(skip)]
    pub q: Vec<[f64; 3]>,
}

/// Something that stopped (or would have stopped) the motion.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "kind")]
pub enum FaultKind {
    /// |error counter| above the executor's following-error limit.
    FollowingError {
        /// Card axis, 1–3.
        axis: u8,
        /// The error counter, pulses.
        error: i32,
        /// [`ExecOptions::following_error_limit`](crate::exec::ExecOptions::following_error_limit), pulses.
        limit: u32,
    },
    /// The card's error counter overflowed (> ±2047); the card reset itself.
    Overflow {
        /// Card axis, 1–3.
        axis: u8,
    },
    /// Real-time mode: the next cycle's pulses were not loaded before the cycle boundary
    /// (or a whole boundary passed unseen).
    MissedCycle {
        /// How late the host was, s.
        late_s: f64,
    },
    /// The PC clock paced the card, and the worst drift its crystal may have against the
    /// card's (the tolerance) could now exceed the slack: stopped before it costs a cycle.
    ClockDrift {
        /// Time since the DDA started, s.
        elapsed_s: f64,
        /// The assumed bound on the drift, ppm (`--clock-tolerance`).
        tolerance_ppm: f64,
        /// Half a period less the worst wake-up: what drift may take, s.
        budget_s: f64,
    },
    /// An interrupt mid-cycle on a card without a status register: the error counter overflow
    /// interrupt (the card reset itself; the axis is not known).
    OverflowInterrupt {
        /// Time since the cycle started, s.
        after_s: f64,
    },
    /// The user asked to stop.
    Interrupted,
    /// Any other card error (I/O, not ready…), with its message.
    Card {
        /// The card error's text.
        message: String,
    },
    /// After settling, the error counter of `axis` is above the position tolerance.
    OffTarget {
        /// Card axis, 1–3.
        axis: u8,
        /// The error counter after settling, pulses.
        error: i32,
        /// [`ExecOptions::position_tolerance`](crate::exec::ExecOptions::position_tolerance), pulses.
        tolerance: u32,
    },
}

/// A fault and the DDA cycle (0-based) in which it happened.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Fault {
    /// The DDA cycle, 0-based over the program (settling cycles follow its last).
    pub cycle: u64,
    /// What happened.
    #[serde(flatten)]
    pub kind: FaultKind,
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let c = self.cycle;
        match &self.kind {
            FaultKind::FollowingError { axis, error, limit } => write!(
                f,
                "cycle {c}: following error {error} pulses on axis {axis} exceeds the limit {limit}"
            ),
            FaultKind::Overflow { axis } => write!(
                f,
                "cycle {c}: error counter overflow on axis {axis} (beyond ±2047 pulses): the card reset itself"
            ),
            FaultKind::MissedCycle { late_s } => write!(
                f,
                "cycle {c}: missed the DDA deadline by {:.3} ms",
                late_s * 1e3
            ),
            FaultKind::ClockDrift {
                elapsed_s,
                tolerance_ppm,
                budget_s,
            } => write!(
                f,
                "cycle {c}: paced by the PC clock for {elapsed_s:.1} s, drift of up to {tolerance_ppm} ppm may now exceed the {:.3} ms a load may slip: stopped before it costs a cycle (use the card's interrupt, docs/hardware.md, or a measured `--clock-tolerance`)",
                budget_s * 1e3
            ),
            FaultKind::OverflowInterrupt { after_s } => write!(
                f,
                "cycle {c}: an interrupt {:.3} ms into the cycle, before its end: the error counter overflow interrupt (the card reset itself)",
                after_s * 1e3
            ),
            FaultKind::Interrupted => write!(f, "cycle {c}: interrupted by the user"),
            FaultKind::Card { message } => write!(f, "cycle {c}: card error: {message}"),
            FaultKind::OffTarget {
                axis,
                error,
                tolerance,
            } => write!(
                f,
                "cycle {c}: axis {axis} ended {error} pulses from its target after settling, more than the tolerance of {tolerance} (`--position-tolerance`): the servo could not follow (check the drive settings: peak current, gains)"
            ),
        }
    }
}

/// Per-axis tracking figures, over program and settling cycles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisReport {
    /// Card axis, 1-based.
    pub axis: u8,
    /// Joint it drives, 1-based.
    pub joint: u8,
    /// Largest |error counter| seen, pulses.
    pub max_abs_error: u32,
    /// RMS of the error counter over the recorded cycles, pulses.
    pub rms_error: f64,
    /// Error counter at the end (after settling when it completed), pulses.
    pub final_error: i32,
}

/// What told the real-time executor that a cycle ended.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TimingSource {
    /// Nothing (fast mode, simulated time).
    #[default]
    None,
    /// PC-clock deadlines.
    PcClock,
    /// The card's DDA interrupt.
    Interrupt,
}

/// Real-time mode timing. All zero in fast mode.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Lateness {
    /// Cycles timed.
    pub cycles: u64,
    /// Largest wake-up delay after a cycle boundary, s.
    pub max_s: f64,
    /// Mean wake-up delay after a cycle boundary, s.
    pub mean_s: f64,
    /// Cycles whose next pulses were loaded after the boundary (each one stops the motion).
    pub late_count: u64,
    /// Smallest slack between loading the next cycle and the boundary, s.
    pub min_margin_s: f64,
    /// What timed the cycles.
    pub source: TimingSource,
    /// Wake-up lateness after each boundary (from the deadline, or from the interrupt's
    /// estimated instant).
    pub wake: LatencyHistogram,
    /// Slack: time left between loading cycle k + 1 and the end of cycle k.
    pub slack: LatencyHistogram,
    /// The card's clock against the PC's, ppm (positive: the card is slower), measured from
    /// its interrupts; `None` with the PC clock (nothing to measure against).
    pub drift_ppm: Option<f64>,
    /// That drift accumulated over the time it was fitted: the last DDA span (the whole run
    /// unless a setting change restarted the DDA), since the last counted missed cycle, s.
    pub drift_s: Option<f64>,
    /// PC clock on a real card: the drift the run could absorb, s (half a period less the
    /// worst wake-up).
    pub drift_budget_s: Option<f64>,
    /// Scheduling, memory locking and pinning in force, and what was refused.
    pub realtime: RealtimeSetup,
}

/// Per-cycle traces: sample k at the end of DDA cycle k, or, thinned as
/// they were recorded ([`ExecOptions::trace_buckets`](crate::exec::ExecOptions::trace_buckets)),
/// the samples of the cycles in `cycles`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Traces {
    /// Error counter per card axis (axis − 1), pulses.
    pub error: Vec<[i32; 3]>,
    /// Actual joint angles θ1–θ3, rad (empty when the card cannot report them).
    pub joint_angles: Vec<[f64; 3]>,
    /// Thinned: the cycle (0-based, settling cycles after the program's) of
    /// each sample. Empty when every cycle was kept.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cycles: Vec<u64>,
    /// Thinned, with angles: the executed joint velocity and acceleration
    /// (rad/s, rad/s²) of each sample, backward differences over the
    /// consecutive cycles as they ran (NaN in the first cycles).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub joint_rates: Vec<[[f64; 3]; 2]>,
}

impl Traces {
    /// The cycle sample `i` belongs to.
    pub fn cycle(&self, i: usize) -> u64 {
        self.cycles.get(i).copied().unwrap_or(i as u64)
    }
}

/// The result of running a pulse program on a card or the simulator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExecutionReport {
    /// How the execution ended.
    pub outcome: Outcome,
    /// Real DDA period, s.
    pub period_s: f64,
    /// Cycles in the program.
    pub program_cycles: u64,
    /// Program cycles run.
    pub cycles_run: u64,
    /// Time of the program and hold cycles run (each at its DDA period), s.
    pub executed_time_s: f64,
    /// Settling cycles run after the program (zero pulses).
    pub settle_cycles_run: u64,
    /// Per card axis: error counter statistics and the final error.
    pub axes: Vec<AxisReport>,
    /// Faults, in order; the first one stopped the motion.
    pub faults: Vec<Fault>,
    /// How late the host woke after the cycle boundaries (real time).
    pub lateness: Lateness,
    /// Final joint angles minus the planned final angles, rad (simulator only).
    pub final_joint_error_rad: Option<[f64; 3]>,
    /// The card was left with zero pulses loaded and the DDA stopped (reset).
    pub card_left_safe: bool,
    /// The feed hold, when the user stopped the motion.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hold: Option<HoldReport>,
    /// Per-cycle error counters and joint angles, when recorded.
    pub traces: Traces,
}

impl ExecutionReport {
    /// Every cycle ran and every axis ended on target.
    pub fn completed(&self) -> bool {
        self.outcome == Outcome::Completed
    }

    /// The arm is at rest where the plan says (completed, or held to a stop).
    pub fn at_rest(&self) -> bool {
        matches!(self.outcome, Outcome::Completed | Outcome::Held)
    }

    /// Largest |following error| over all axes, pulses.
    pub fn max_following_error(&self) -> u32 {
        self.axes.iter().map(|a| a.max_abs_error).max().unwrap_or(0)
    }

    /// A one-line summary, as the REPL prints it.
    pub fn summary(&self) -> String {
        let head = match (&self.outcome, self.faults.first()) {
            (Outcome::Completed, _) => "ok".to_string(),
            (Outcome::Stopped, Some(f)) => format!("stopped: {f}"),
            (Outcome::Stopped, None) => "stopped".to_string(),
            (Outcome::OffTarget, Some(f)) => format!("off target: {f}"),
            (Outcome::OffTarget, None) => "off target".to_string(),
            (Outcome::Held, _) => "held".to_string(),
        };
        format!(
            "{head}  {:.2} s  {} cycles  max following error {} pulses",
            self.executed_time_s,
            self.cycles_run,
            self.max_following_error()
        )
    }
}
