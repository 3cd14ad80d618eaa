//! Velocity profiles: how fast to go along a sampled joint path.
//!
//! Each profile turns a [`JointPath`] into a [`Timing`], rest to rest where
//! acceleration limits are given:
//!
//! - [`Profile::Cruise`]: the paper's method, eqs (24)–(26): on every interval
//!   the dominant joint runs at its velocity limit; with acceleration limits,
//!   constant path acceleration transients at both ends.
//! - [`Profile::TimeOptimal`]: the fastest time law under every velocity and
//!   acceleration limit (TOPP-RA, Pham & Pham 2018); without acceleration
//!   limits it is exactly the dominant-joint formula.
//! - [`Profile::ConstantEnergy`]: λ̇ = sqrt(2E / (q'ᵀ M(q) q')).
//! - [`Profile::Speed`]: λ̇ = f(λ) from a [`SpeedLaw`] (a script closure).
//!
//! Joint-space moves are planned by [`goto`].

mod dominance;
mod formula;
pub mod goto;
mod limits;
pub mod timing;
mod topp;

use crate::dynamics::Puma560Dynamics;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::program::{DominanceSwitch, ProfileKind};
use crate::robot::{MotionLimits, Robot};
pub use timing::{IntervalTiming, Timing};

/// λ̇ = f(λ): the path speed a `speed` profile asks for at each arc length.
///
/// A trait so that a script closure can be plugged in by the runtime; the
/// error string is shown to the user as the closure's failure.
pub trait SpeedLaw {
    /// Path speed at arc length `lambda` (both SI: m/s at m).
    fn speed_at(&mut self, lambda: f64) -> Result<f64, String>;
}

/// The trivial law: the same path speed everywhere.
#[derive(Debug, Clone, Copy)]
pub struct ConstantSpeed(pub f64);

impl SpeedLaw for ConstantSpeed {
    fn speed_at(&mut self, _lambda: f64) -> Result<f64, String> {
        Ok(self.0)
    }
}

/// The kinetic energy a `constant_energy` profile holds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EnergyLevel {
    Joules(f64),
    /// The largest energy the velocity limits allow everywhere on the path.
    Max,
}

/// A velocity profile for a path move.
pub enum Profile<'a> {
    Cruise,
    TimeOptimal,
    ConstantEnergy {
        energy: EnergyLevel,
        clamp: bool,
    },
    Speed {
        law: &'a mut dyn SpeedLaw,
        clamp: bool,
    },
}

impl Profile<'_> {
    pub fn kind(&self) -> ProfileKind {
        match self {
            Profile::Cruise => ProfileKind::Cruise,
            Profile::TimeOptimal => ProfileKind::TimeOptimal,
            Profile::ConstantEnergy { .. } => ProfileKind::ConstantEnergy,
            Profile::Speed { .. } => ProfileKind::Speed,
        }
    }
}

/// A planned path move.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedMove {
    pub timing: Timing,
    /// Where the dominant joint changes along the path.
    pub dominance_switches: Vec<DominanceSwitch>,
    /// The constant energy held, joules (`constant_energy` only).
    pub energy: Option<f64>,
}

/// Why a profile cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    #[error(
        "at λ = {:.3} mm the profile asks joint {joint} for {asked:.4} rad/s but its limit is {allowed:.4} rad/s; slow the profile down there, or add `clamp` to limit it instead",
        lambda * 1e3
    )]
    TooFast {
        lambda: f64,
        joint: u8,
        asked: f64,
        allowed: f64,
    },
    #[error(
        "a kinetic energy of {energy:.4} J is more than the velocity limits allow: at most {max_energy:.4} J on this path (joint {joint} at λ = {:.3} mm); use `constant_energy max` or a smaller energy",
        lambda * 1e3
    )]
    EnergyTooHigh {
        energy: f64,
        max_energy: f64,
        lambda: f64,
        joint: u8,
    },
    #[error("at λ = {:.3} mm the speed law failed: {message}", lambda * 1e3)]
    SpeedLaw { lambda: f64, message: String },
    #[error(
        "at λ = {:.3} mm the speed law gives {speed} m/s; a path speed must be positive and finite",
        lambda * 1e3
    )]
    BadSpeed { lambda: f64, speed: f64 },
    #[error(
        "the energy of a constant_energy profile must be positive and finite, found {energy} J"
    )]
    BadEnergy { energy: f64 },
    #[error("the {what} limit of joint {joint} must be positive and finite, found {value}")]
    BadLimit {
        joint: u8,
        what: &'static str,
        value: f64,
    },
    #[error(
        "the path starts at ({:.3}, {:.3}, {:.3}) mm but the robot is at ({:.3}, {:.3}, {:.3}) mm, {:.3} mm away; add `goto <path>.start;` before the move",
        start[0] * 1e3, start[1] * 1e3, start[2] * 1e3, robot[0] * 1e3, robot[1] * 1e3, robot[2] * 1e3, distance * 1e3
    )]
    NotAtStart {
        robot: [f64; 3],
        start: [f64; 3],
        distance: f64,
    },
    #[error("a wait must last a finite, non-negative time, found {seconds} s")]
    BadWait { seconds: f64 },
    #[error(
        "the program would run {cycles:.0} DDA cycles ({seconds:.1} s), more than the limit of {limit} cycles"
    )]
    TooLong {
        /// Cycles the program would have with this move (a float: it may not fit any integer).
        cycles: f64,
        seconds: f64,
        limit: u64,
        /// The DDA period, seconds.
        period: f64,
    },
    #[error(
        "the motion cannot pass λ = {:.3} mm: no joint velocity is allowed there",
        lambda * 1e3
    )]
    Stuck { lambda: f64 },
}

/// Plans a path move with `profile` under the robot's limits.
pub fn plan(
    path: &JointPath,
    robot: &Robot,
    dynamics: &Puma560Dynamics,
    profile: Profile<'_>,
) -> Result<PlannedMove, Located> {
    let limits = &robot.limits;
    limits::validate(limits, robot.moving_joints())?;
    let bounds = limits::IntervalBounds::new(path, limits);
    let dominance_switches = dominance::switches(path, limits);
    let accel = limits.has_acceleration_limits();
    let mut energy = None;
    let timing = match profile {
        Profile::Cruise | Profile::TimeOptimal if !accel => formula::dominant_joint(path, &bounds),
        Profile::Cruise => {
            let x = formula::cruise_with_transients(path, &bounds, limits);
            node_timing(path, &x)
        }
        Profile::TimeOptimal => {
            let cap = limits::IntervalBounds::collocated_node_bounds(path, limits);
            let x = topp::time_optimal(path, cap, limits);
            node_timing(path, &x)
        }
        Profile::ConstantEnergy {
            energy: level,
            clamp,
        } => {
            let (target, e) = limits::energy_target(path, &bounds, dynamics, level, clamp)?;
            energy = Some(e);
            speeds_to_timing(path, target, limits, accel)
        }
        Profile::Speed { law, clamp } => {
            let target = limits::speed_target(path, &bounds, limits, law, clamp)?;
            speeds_to_timing(path, target, limits, accel)
        }
    }?;
    Ok(PlannedMove {
        timing,
        dominance_switches,
        energy,
    })
}

/// A target path speed squared at each node, followed exactly without
/// acceleration limits, or as closely as they allow (the fastest motion below it).
fn speeds_to_timing(
    path: &JointPath,
    target: Vec<f64>,
    limits: &MotionLimits,
    accel: bool,
) -> Result<Timing, Located> {
    let x = if accel {
        topp::time_optimal(path, target, limits)
    } else {
        target
    };
    node_timing(path, &x)
}

/// Timing from x = λ̇² at every node, constant path acceleration in between.
fn node_timing(path: &JointPath, x: &[f64]) -> Result<Timing, Located> {
    let speeds = x
        .windows(2)
        .map(|w| (w[0].max(0.0).sqrt(), w[1].max(0.0).sqrt()));
    let lengths = (0..path.intervals()).map(|k| path.interval_length(k));
    Timing::from_speeds(lengths, speeds).map_err(|k| stuck(path, k))
}

fn stuck(path: &JointPath, k: usize) -> Located {
    Located::at(
        ProfileError::Stuck {
            lambda: path.lambda[k],
        },
        path.segment[k],
        path.lambda[k],
    )
}
