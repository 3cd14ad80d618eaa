//! Feed hold: a controlled stop along the path of the move in progress.
//!
//! When the operator stops a motion (Ctrl-C at the REPL or in `pmo run`), the
//! arm must not stop dead — at speed that is a jump in velocity no servo
//! follows, and the following error overflows — nor leave the path. The hold
//! keeps the planned joint trajectory and slows time down along it: with
//! τ(t) the planned time reached at time t, τ̇ falls linearly from 1 to 0, so
//! the joints retrace exactly the angles the plan would have passed through,
//! decelerating. Their velocity is θ′(τ)·τ̇ and their acceleration
//! θ″(τ)·τ̇² + θ′(τ)·τ̈: the stop takes long enough that the second term keeps
//! within what the first leaves of each joint's acceleration limit.
//!
//! The hold is computed from the program alone (its planned trajectory at
//! the DDA instants and its pulse counts), so the executor can hold any
//! program, also one read back from a file.

use crate::program::{AXES, PulseProgram, PulseTriple, Setting};
use crate::robot::MotionLimits;

/// A joint without an acceleration limit is held as if it had this one,
/// in multiples of its velocity limit per second (from vmax to rest in 0.25 s).
pub const UNLIMITED_DECELERATION_PER_VMAX: f64 = 4.0;

/// The longest hold, in DDA cycles (25 minutes at 15 ms): a stop that needs
/// more is not a stop.
const MAX_HOLD_CYCLES: usize = 100_000;

/// A controlled stop, ready to be sent instead of the rest of a move.
#[derive(Debug, Clone, PartialEq)]
pub struct Hold {
    /// The first cycle the hold replaces (cycles before it were sent as planned).
    pub from_cycle: u64,
    /// The pulses of the stop, one triple per DDA cycle.
    pub pulses: Vec<PulseTriple>,
    /// The planned joint angles at the end of each hold cycle.
    pub q: Vec<[f64; 3]>,
    /// How far along the move's planned time the arm got, in cycles from `from_cycle`.
    pub progress_cycles: f64,
    /// How far the stop had to go over a limit (0: none), relative: only when
    /// the plan itself left no room to brake at some instant.
    pub excess: f64,
}

impl Hold {
    /// Where the arm stands when the hold is done.
    pub fn end(&self) -> Option<[f64; 3]> {
        self.q.last().copied()
    }
}

/// Why no hold could be planned (the executor then stops at once).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HoldError {
    #[error("cycle {cycle} is not inside the program's {cycles} cycles")]
    OutOfProgram { cycle: u64, cycles: u64 },
    #[error("the program has no planned trajectory to stop along")]
    NoTrajectory,
    #[error("the stop takes more than {MAX_HOLD_CYCLES} cycles")]
    TooLong,
}

/// The joint limits in force at `cycle`: the header's robot, with the changes so far.
pub fn limits_at(program: &PulseProgram, cycle: u64) -> MotionLimits {
    let initial = program
        .header
        .robot
        .as_ref()
        .map(|r| r.limits)
        .unwrap_or_default();
    program
        .changes
        .iter()
        .take_while(|c| c.cycle <= cycle)
        .fold(initial, |l, c| match c.setting {
            Setting::Limits { limits } => limits,
            _ => l,
        })
}

/// Plans a hold that replaces the program from `from_cycle` on (the cycles
/// before it have been sent). The stop ends at the latest where the move in
/// progress ends; a program between moves (at rest) holds in zero cycles.
pub fn plan(program: &PulseProgram, from_cycle: u64) -> Result<Hold, HoldError> {
    let cycles = program.cycles();
    if from_cycle > cycles {
        return Err(HoldError::OutOfProgram {
            cycle: from_cycle,
            cycles,
        });
    }
    let traj = &program.trajectory;
    if traj.len() as u64 != cycles + 1 {
        return Err(HoldError::NoTrajectory);
    }
    let c = from_cycle as usize;
    // The move in progress: the hold never runs into the next one.
    let end = program
        .moves
        .iter()
        .find(|m| m.start_cycle <= from_cycle && from_cycle < m.start_cycle + m.cycles)
        .map_or(c, |m| (m.start_cycle + m.cycles) as usize);
    let period = program.period_at(from_cycle);
    let limits = limits_at(program, from_cycle);
    let amax: [f64; 3] = std::array::from_fn(|j| {
        limits.amax[j].unwrap_or(limits.vmax[j] * UNLIMITED_DECELERATION_PER_VMAX)
    });
    let before = if c > 0 { traj[c - 1].q } else { traj[c].q };
    let at = |tau: f64| -> [f64; 3] {
        let tau = tau.clamp(c as f64, end as f64);
        let i = (tau.floor() as usize).min(end.saturating_sub(1)).max(c);
        let f = tau - i as f64;
        let (a, b) = (traj[i].q, traj[(i + 1).min(end)].q);
        std::array::from_fn(|j| a[j] + f * (b[j] - a[j]))
    };
    // How far a sample q2 after (q0, q1) goes over a limit: the largest of
    // |θ̇|/vmax and |θ̈|/amax at the DDA instants, minus one.
    let over = |q0: &[f64; 3], q1: &[f64; 3], q2: &[f64; 3]| -> f64 {
        (0..3)
            .map(|j| {
                let v = (q2[j] - q1[j]) / period;
                let a = (q2[j] - 2.0 * q1[j] + q0[j]) / (period * period);
                f64::max(v.abs() / limits.vmax[j], a.abs() / amax[j])
            })
            .fold(0.0, f64::max)
            - 1.0
    };
    let (mut q0, mut q1) = (before, traj[c].q);
    let mut tau = c as f64;
    let mut sigma = 1.0;
    let mut q = Vec::new();
    let mut worst: f64 = 0.0;
    // Brake as hard as the limits allow, cycle by cycle, until standing
    // still is within them (or the move ends, at rest by its own plan).
    while over(&q0, &q1, &q1) > LIMIT_TOLERANCE && tau < end as f64 {
        if q.len() >= MAX_HOLD_CYCLES {
            return Err(HoldError::TooLong);
        }
        let (step, excess) = slowest_step(sigma, |s| over(&q0, &q1, &at(tau + s)));
        worst = worst.max(excess);
        sigma = step;
        tau = (tau + sigma).min(end as f64);
        let q2 = at(tau);
        q.push(q2);
        (q0, q1) = (q1, q2);
    }
    Ok(Hold {
        from_cycle,
        pulses: pulses_along(program, c, &q),
        progress_cycles: tau - c as f64,
        excess: worst,
        q,
    })
}

/// A limit counts as kept up to this relative excess (rounding).
const LIMIT_TOLERANCE: f64 = 1e-6;

/// The smallest step σ ≤ `previous` (planned cycles per cycle) whose sample
/// keeps the limits, `over(σ)` being its relative excess; when none does,
/// the step with the least excess. Returns the step and its excess (≥ 0).
fn slowest_step(previous: f64, over: impl Fn(f64) -> f64) -> (f64, f64) {
    const GRID: usize = 64;
    let grid = (0..=GRID).map(|i| previous * i as f64 / GRID as f64);
    let Some(mut hi) = grid.clone().find(|&s| over(s) <= LIMIT_TOLERANCE) else {
        let best = grid
            .min_by(|&a, &b| over(a).total_cmp(&over(b)))
            .unwrap_or(previous);
        return (best, over(best).max(0.0));
    };
    // Refine between the last grid step that breaks a limit and the first that keeps them.
    let mut lo = (hi - previous / GRID as f64).max(0.0);
    if over(lo) <= LIMIT_TOLERANCE {
        return (lo, 0.0);
    }
    for _ in 0..30 {
        let mid = 0.5 * (lo + hi);
        if over(mid) <= LIMIT_TOLERANCE {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    (hi, 0.0)
}

/// The pulses that take every axis from its count after `from` cycles through
/// the counts of `q`, rounded as the compiler rounds (absolute counts).
fn pulses_along(program: &PulseProgram, from: usize, q: &[[f64; 3]]) -> Vec<PulseTriple> {
    let origin = program.trajectory[0].q;
    let mut counts = [0i64; AXES];
    for p in program.pulses().take(from) {
        for a in 0..AXES {
            counts[a] += i64::from(p[a]);
        }
    }
    q.iter()
        .map(|q| {
            let mut out = [0; AXES];
            for axis in &program.header.axes {
                let a = usize::from(axis.axis - 1);
                let j = usize::from(axis.joint - 1);
                let count = ((q[j] - origin[j]) * axis.pulses_per_rad()).round() as i64;
                out[a] = (count - counts[a]) as i32;
                counts[a] = count;
            }
            out
        })
        .collect()
}
