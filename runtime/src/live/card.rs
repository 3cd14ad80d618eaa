//! The card a live session drives, behind one object-safe face so that the
//! simulator, the real PCL-832 and a test's emulator serve the same session.

use pmo_stdlib::program::PulseProgram;
use serde::Serialize;

use crate::card::{AXES, AxisStatus, Card};
use crate::exec::{ExecError, ExecOptions, ExecutionReport, Executor};

/// What `:status` shows of the card.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct CardStatus {
    /// Error counter per card axis in use (axis, pulses).
    pub error_counters: Vec<(u8, i32)>,
    /// Status per card axis in use.
    pub axes: Vec<(u8, AxisStatus)>,
    /// Actual joint angles θ1–θ3 (the simulator knows them), rad.
    pub joint_angles: Option<[f64; 3]>,
    /// The DDA period set on the card, s (0 before it is configured).
    pub period_s: f64,
    /// The card has its gains and DDA time since the last reset.
    pub configured: bool,
}

/// An executor with its card, as a live session uses it.
pub trait LiveCard: Send {
    /// Runs program cycles `range` (and the settling cycles) on the card as it is.
    fn run(
        &mut self,
        program: &PulseProgram,
        range: std::ops::Range<u64>,
        options: &ExecOptions,
    ) -> Result<ExecutionReport, ExecError>;
    /// Zero pulses and a reset; the next run configures the card again.
    fn make_safe(&mut self) -> bool;
    /// What the card reports for card axes `axes`.
    fn status(&mut self, axes: &[u8]) -> CardStatus;
}

impl<C: Card + Send> LiveCard for Executor<C> {
    fn run(
        &mut self,
        program: &PulseProgram,
        range: std::ops::Range<u64>,
        options: &ExecOptions,
    ) -> Result<ExecutionReport, ExecError> {
        Executor::run(self, program, range, options)
    }

    fn make_safe(&mut self) -> bool {
        Executor::make_safe(self)
    }

    fn status(&mut self, axes: &[u8]) -> CardStatus {
        let configured = self.configured();
        let card = self.card_mut();
        let mut s = CardStatus {
            joint_angles: card.joint_angles(),
            period_s: if configured { card.period_s() } else { 0.0 },
            configured,
            ..CardStatus::default()
        };
        for &a in axes.iter().filter(|&&a| usize::from(a) <= AXES) {
            if let Ok(e) = card.read_error_counter(a) {
                s.error_counters.push((a, e));
            }
            if let Ok(st) = card.axis_status(a) {
                s.axes.push((a, st));
            }
        }
        s
    }
}
