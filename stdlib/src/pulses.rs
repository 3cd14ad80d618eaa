//! Pulse numbers per DDA cycle, eq (29), without drift.
//!
//! Eq (29) truncates every cycle's Δθ·z·R/2π on its own, which loses up to a
//! pulse per cycle (0.5–2 % of a whole motion). Here each axis keeps the
//! rounded absolute count of the planned angle, and a cycle's pulses are the
//! difference of two consecutive counts: the pulses of any stretch of cycles
//! sum exactly to its rounded displacement, and the commanded position is
//! never more than half a pulse from the plan.

use crate::program::{AXES, AxisHeader, PulseTriple};

/// Why pulses cannot be produced for the card.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PulseError {
    #[error(
        "axis {axis} would need {pulses} pulses in DDA cycle {cycle}, more than the card's {max} per cycle; slow the move down or use a shorter DDA period"
    )]
    TooManyPulses {
        axis: u8,
        cycle: u64,
        pulses: i64,
        max: u32,
    },
    #[error(
        "joint {joint} moves but no card axis drives it; add `axis N {{ joint {joint}; ... }}` to the card block"
    )]
    UnmappedJoint { joint: u8 },
    #[error(
        "a DDA period of {:.4} ms is impossible: the card counts whole ticks of {:.6} ms, from {:.4} ms to {:.1} ms",
        requested * 1e3, tick * 1e3, min * 1e3, max * 1e3
    )]
    BadPeriod {
        requested: f64,
        tick: f64,
        min: f64,
        max: f64,
    },
    #[error("card axis {axis} {problem}")]
    BadAxis { axis: u8, problem: String },
}

/// Turns planned joint angles into signed pulse numbers per card axis.
#[derive(Debug, Clone, PartialEq)]
pub struct PulseEncoder {
    /// (index into the triple, joint index 0-based, pulses per radian) per axis.
    axes: Vec<(usize, usize, f64)>,
    /// Joint angles at count zero (the start of the program).
    origin: [f64; 3],
    /// Rounded absolute count per card axis at the last sample.
    counts: [i64; AXES],
    max: u32,
}

/// A joint counts as moving when it leaves its start by more than this, radians
/// (far below one pulse of any real axis).
const STILL: f64 = 1e-9;

impl PulseEncoder {
    /// Checks the axes (1–3, joints 1–3, each joint once, positive gear and
    /// encoder) and starts counting at `origin`.
    pub fn new(axes: &[AxisHeader], origin: [f64; 3], max: u32) -> Result<Self, PulseError> {
        let mut mapped = Vec::with_capacity(axes.len());
        for a in axes {
            let bad = |problem: &str| PulseError::BadAxis {
                axis: a.axis,
                problem: problem.to_string(),
            };
            if !(1..=AXES as u8).contains(&a.axis) {
                return Err(bad("does not exist: the card has axes 1 to 3"));
            }
            if !(1..=3).contains(&a.joint) {
                return Err(bad("must drive one of the position joints 1, 2 or 3"));
            }
            if !(a.gear.is_finite() && a.gear > 0.0) {
                return Err(bad("needs a positive gear ratio"));
            }
            if a.encoder == 0 {
                return Err(bad("needs a positive encoder resolution"));
            }
            if mapped.iter().any(|&(i, _, _)| i == usize::from(a.axis - 1)) {
                return Err(bad("is configured twice"));
            }
            if mapped
                .iter()
                .any(|&(_, j, _)| j == usize::from(a.joint - 1))
            {
                return Err(bad("drives a joint that another axis drives already"));
            }
            mapped.push((
                usize::from(a.axis - 1),
                usize::from(a.joint - 1),
                a.pulses_per_rad(),
            ));
        }
        Ok(PulseEncoder {
            axes: mapped,
            origin,
            counts: [0; AXES],
            max,
        })
    }

    /// Fails if one of `moving` joints leaves its start along `samples` without an axis.
    pub fn check_mapped(&self, start: &[f64; 3], samples: &[[f64; 3]]) -> Result<(), PulseError> {
        for j in 0..3 {
            if self.axes.iter().any(|&(_, joint, _)| joint == j) {
                continue;
            }
            if samples.iter().any(|q| (q[j] - start[j]).abs() > STILL) {
                return Err(PulseError::UnmappedJoint { joint: j as u8 + 1 });
            }
        }
        Ok(())
    }

    /// The pulses that bring every axis from its last count to the count of
    /// `q`; `cycle` is only for the error message.
    pub fn next(&mut self, q: &[f64; 3], cycle: u64) -> Result<PulseTriple, PulseError> {
        let mut out = [0; AXES];
        for &(axis, joint, per_rad) in &self.axes {
            let count = ((q[joint] - self.origin[joint]) * per_rad).round() as i64;
            let pulses = count - self.counts[axis];
            if pulses.unsigned_abs() > u64::from(self.max) {
                return Err(PulseError::TooManyPulses {
                    axis: axis as u8 + 1,
                    cycle,
                    pulses,
                    max: self.max,
                });
            }
            out[axis] = pulses as i32;
            self.counts[axis] = count;
        }
        Ok(out)
    }

    /// A new cap on |pulses| per cycle, from the next sample on.
    pub fn set_max(&mut self, max: u32) {
        self.max = max;
    }

    /// Counts from here on are relative to these (a move cut short ends
    /// where its pulses, not its plan, took the axes).
    pub fn set_counts(&mut self, counts: [i64; AXES]) {
        self.counts = counts;
    }

    /// Rounded absolute count per card axis at the last sample.
    pub fn counts(&self) -> [i64; AXES] {
        self.counts
    }
}
