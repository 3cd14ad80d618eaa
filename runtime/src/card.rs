//! The `Card` trait: the operations the paper's DLL offered for the PCL-832, and their errors.
//!
//! The paper (§4) lists them: reset, set axis gain, set DDA time, enable the DDA cycle
//! generator, set pulse number, get error counter, get axis status, and the DDA-time and
//! counter-overflow interrupts. Both the real card ([`crate::driver::Pcl832`]) and the simulator
//! ([`crate::sim::SimCard`]) implement this trait, so one executor ([`crate::exec`]) drives both.
//!
//! # The DDA cycle protocol
//!
//! The card double-buffers: pulses written with [`Card::load_pulses`] and latched with
//! [`Card::enable_dda`] are output during the *next* DDA cycle. When the DDA is idle (after a
//! reset), `enable_dda` starts the first cycle at once. [`Card::wait_cycle`] returns at the end of
//! the running cycle (the DDA interrupt), when the latched pulses start to run and the buffer is
//! free for the following cycle. A cycle boundary that finds nothing latched stops the DDA (the
//! axes get no pulses): the host missed its deadline.

use serde::{Deserialize, Serialize};

/// Number of card axes.
pub const AXES: usize = pmo_stdlib::program::AXES;

// The card's limits are stdlib's (`pmo_stdlib::dda`), so the checks of a
// script and the card's own checks cannot disagree.

/// The PCL-832's DDA time base: period = divisor × this (public driver source), seconds.
pub const DDA_TICK_S: f64 = pmo_stdlib::dda::PCL832_TICK;

/// Largest pulse magnitude one axis accepts for one DDA cycle (12 bits).
pub const MAX_PULSES_PER_CYCLE: u32 = pmo_stdlib::dda::PCL832_MAX_PULSES;

/// Largest gain the card takes (6 bits).
pub const MAX_GAIN: u8 = pmo_stdlib::dda::PCL832_MAX_GAIN;

/// The error counter is 12-bit two's complement: it holds −2048..=2047; beyond ±2047 it overflows.
pub const ERROR_COUNTER_LIMIT: i32 = 2047;

/// Largest DDA divisor the public driver accepts (2000 ms / tick).
pub const MAX_DIVISOR: u16 = pmo_stdlib::dda::PCL832_MAX_DIVISOR as u16;

/// State of one axis as the card reports it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct AxisStatus {
    /// The error counter overflowed since the last host reset (the card reset itself).
    pub overflow: bool,
    /// The DDA cycle generator is running.
    pub dda_running: bool,
}

/// What can go wrong talking to a card.
#[derive(Debug, thiserror::Error)]
pub enum CardError {
    /// Port I/O failed (e.g. `/dev/port` read or write error).
    #[error("card I/O failed: {what}: {source}")]
    Io {
        /// The access that failed.
        what: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The host may not do port I/O at all.
    #[error("not permitted: {what} ({hint})")]
    NotPermitted {
        /// What was refused.
        what: String,
        /// What to do about it.
        hint: String,
    },
    /// An axis error counter overflowed (|error| > 2047 pulses): the card reset itself.
    #[error("error counter overflow on axis {axis} in DDA cycle {cycle}: the card reset itself")]
    Overflow {
        /// Card axis, 1–3.
        axis: u8,
        /// The DDA cycle it happened in, counted since the card's reset.
        cycle: u64,
    },
    /// An interrupt came mid-cycle on a card without a status register: the error counter
    /// overflow interrupt (the card reset itself; which axis cannot be read).
    #[error(
        "an interrupt {:.3} ms into DDA cycle {cycle}, before its end: the error counter overflow interrupt (the card reset itself)",
        after_s * 1e3
    )]
    EarlyInterrupt {
        /// The DDA cycle it came in, counted since the card's reset.
        cycle: u64,
        /// Time since the cycle's start, s.
        after_s: f64,
    },
    /// More pulses than the card can output in one cycle; nothing was written.
    #[error("axis {axis}: {pulses} pulses in one DDA cycle exceed the card maximum ±{max}")]
    PulsesOutOfRange {
        /// Card axis, 1–3.
        axis: u8,
        /// The pulse number asked for.
        pulses: i32,
        /// The card's largest |pulse number|.
        max: u32,
    },
    /// Gain outside 0–63.
    #[error("axis {axis}: gain {gain} outside 0–{MAX_GAIN}")]
    GainOutOfRange {
        /// Card axis, 1–3.
        axis: u8,
        /// The gain asked for.
        gain: u8,
    },
    /// DDA divisor outside 1–MAX_DIVISOR.
    #[error("DDA time word {divisor} outside 1–{MAX_DIVISOR}")]
    DivisorOutOfRange {
        /// The DDA time word asked for.
        divisor: u32,
    },
    /// Axis number outside 1–3.
    #[error("no card axis {axis} (the PCL-832 has axes 1–3)")]
    NoSuchAxis {
        /// The axis number asked for.
        axis: u8,
    },
    /// An operation needs a state the card is not in (e.g. enable before setting the DDA time).
    #[error("card not ready: {0}")]
    NotReady(String),
}

impl CardError {
    /// The [`CardError::Io`] of a failed port access described by `what`.
    pub fn io(what: impl Into<String>, source: std::io::Error) -> Self {
        CardError::Io {
            what: what.into(),
            source,
        }
    }
}

/// Checks a 1-based card axis number.
pub fn check_axis(axis: u8) -> Result<usize, CardError> {
    if (1..=AXES as u8).contains(&axis) {
        Ok(usize::from(axis - 1))
    } else {
        Err(CardError::NoSuchAxis { axis })
    }
}

/// Checks a pulse number against the card maximum.
pub fn check_pulses(axis: u8, pulses: i32) -> Result<(), CardError> {
    if pulses.unsigned_abs() > MAX_PULSES_PER_CYCLE {
        Err(CardError::PulsesOutOfRange {
            axis,
            pulses,
            max: MAX_PULSES_PER_CYCLE,
        })
    } else {
        Ok(())
    }
}

/// The DDA period for a divisor word, seconds.
pub fn period_for_divisor(divisor: u16) -> f64 {
    f64::from(divisor) * DDA_TICK_S
}

/// A DDA servo card, as the executor sees it. Axes are 1-based card axes.
pub trait Card {
    /// Resets the card: DDA stopped, buffers and error counters cleared, overflow flags cleared.
    fn reset(&mut self) -> Result<(), CardError>;
    /// Sets the position-loop gain Kp of an axis, 0–63.
    fn set_gain(&mut self, axis: u8, gain: u8) -> Result<(), CardError>;
    /// Sets the DDA time word: period = divisor × 0.511875 ms.
    fn set_dda_time(&mut self, divisor: u16) -> Result<(), CardError>;
    /// The DDA period currently set, seconds.
    fn period_s(&self) -> f64;
    /// Writes the pulses of one axis for the next DDA cycle (signed; |pulses| ≤ 4095).
    fn load_pulses(&mut self, axis: u8, pulses: i32) -> Result<(), CardError>;
    /// Latches the loaded pulses for the next cycle (starts the DDA when idle).
    fn enable_dda(&mut self) -> Result<(), CardError>;
    /// Reads an axis's error counter (command − encoder pulses), −2048..=2047.
    fn read_error_counter(&mut self, axis: u8) -> Result<i32, CardError>;
    /// Reads an axis's status.
    fn axis_status(&mut self, axis: u8) -> Result<AxisStatus, CardError>;
    /// Blocks until the end of the running DDA cycle (the DDA interrupt) and returns the index
    /// of the cycle that ended (0-based since the DDA started). On the simulator it advances
    /// simulated time by one DDA period. An overflow interrupt during the cycle is returned as
    /// [`CardError::Overflow`].
    fn wait_cycle(&mut self) -> Result<u64, CardError>;
    /// When and how the last [`Card::wait_cycle`] saw its boundary, for the real-time
    /// report; `None` for a card without real time (the simulator).
    fn last_boundary(&self) -> Option<crate::driver::Boundary> {
        None
    }
    /// Actual joint angles θ1–θ3 (radians, the paper's frames), when the card can know them
    /// (the simulator can; a real card cannot).
    fn joint_angles(&self) -> Option<[f64; 3]> {
        None
    }
    /// True when `wait_cycle` does not wait for real time (simulator, emulator): the executor
    /// may then run as fast as it can.
    fn is_simulated(&self) -> bool {
        false
    }
}

impl<C: Card + ?Sized> Card for &mut C {
    fn reset(&mut self) -> Result<(), CardError> {
        (**self).reset()
    }
    fn set_gain(&mut self, axis: u8, gain: u8) -> Result<(), CardError> {
        (**self).set_gain(axis, gain)
    }
    fn set_dda_time(&mut self, divisor: u16) -> Result<(), CardError> {
        (**self).set_dda_time(divisor)
    }
    fn period_s(&self) -> f64 {
        (**self).period_s()
    }
    fn load_pulses(&mut self, axis: u8, pulses: i32) -> Result<(), CardError> {
        (**self).load_pulses(axis, pulses)
    }
    fn enable_dda(&mut self) -> Result<(), CardError> {
        (**self).enable_dda()
    }
    fn read_error_counter(&mut self, axis: u8) -> Result<i32, CardError> {
        (**self).read_error_counter(axis)
    }
    fn axis_status(&mut self, axis: u8) -> Result<AxisStatus, CardError> {
        (**self).axis_status(axis)
    }
    fn wait_cycle(&mut self) -> Result<u64, CardError> {
        (**self).wait_cycle()
    }
    fn last_boundary(&self) -> Option<crate::driver::Boundary> {
        (**self).last_boundary()
    }
    fn joint_angles(&self) -> Option<[f64; 3]> {
        (**self).joint_angles()
    }
    fn is_simulated(&self) -> bool {
        (**self).is_simulated()
    }
}
