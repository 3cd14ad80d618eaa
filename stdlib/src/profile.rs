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
pub mod retime;
pub mod timing;
mod topp;

use crate::dynamics::Puma560Dynamics;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::program::{DominanceSwitch, ProfileKind, SpeedBound};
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
    /// `cruise` with acceleration limits: the arc lengths (metres) where the
    /// start transient ends and the end transient begins. Joint accelerations
    /// are bounded before the first and after the second.
    pub transients: Option<(f64, f64)>,
    /// The velocity-limit curve and the acceleration-feasible bound, thinned.
    pub speed_bounds: Vec<SpeedBound>,
    shaping: Shaping,
    /// False once a local retiming failed and left `shaping` unusable.
    retimable: bool,
}

/// What turns the profile's caps into a time law, kept so that a move can be
/// retimed locally where its DDA samples exceed a limit.
#[derive(Debug, Clone, PartialEq)]
struct Shaping {
    law: Law,
    /// Per interval, the factor (≤ 1) on every joint's acceleration limit;
    /// empty until a stretch is retimed (1 everywhere), so that a move that
    /// needs no retiming holds no 8 bytes a sample for it.
    scale: Vec<f64>,
    /// The last time-optimal solution's controllable set, for a local
    /// re-solve (its x is the time law itself: [`Timing::into_nodes`]).
    controllable: Vec<f64>,
}

/// How a profile's time law is made, with the bound it keeps under (which a
/// retiming lowers).
#[derive(Debug, Clone, PartialEq)]
enum Law {
    /// No acceleration limits, cruise or time-optimal: eq (24), `speed` = λ̇
    /// on each interval.
    Formula { speed: Vec<f64> },
    /// No acceleration limits: follow `cap`, x = λ̇² at every node.
    Follow { cap: Vec<f64> },
    /// The paper's cruise with constant-acceleration transients, under
    /// `cap` (x at every node).
    Cruise { cap: Vec<f64> },
    /// The fastest motion under `cap` and the acceleration limits.
    TimeOptimal { cap: topp::Caps },
}

impl Law {
    /// A profile's own target `cap` (x at every node), followed where
    /// there are no acceleration limits and the fastest motion under it
    /// where there are.
    fn follow_or_optimal(path: &JointPath, accel: bool, cap: Vec<f64>) -> Law {
        if accel {
            Law::TimeOptimal {
                cap: topp::Caps::Given(topp::with_stops(path, cap)),
            }
        } else {
            Law::Follow { cap }
        }
    }
}

/// A bound broken at the DDA instants, found by [`retime::excesses`]: which,
/// by how much, and over which stretch of the path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Excess {
    pub bound: Bound,
    /// Observed over allowed (> 1).
    pub ratio: f64,
    /// The arc lengths (metres) of the first and last sample the finite difference used.
    pub lambda: (f64, f64),
    /// 1-based joint.
    pub joint: u8,
}

/// Which limit an [`Excess`] breaks.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Velocity,
    Acceleration,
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
        "the move plans {samples} path samples, about {} MB, more than the memory limit of {} MB",
        bytes.div_ceil(1 << 20), budget >> 20
    )]
    TooLarge {
        samples: usize,
        /// Bytes its planning would hold at peak (estimated).
        bytes: usize,
        /// Bytes a move may hold.
        budget: usize,
    },
    #[error(
        "at λ = {:.3} mm joint {joint} would exceed its limit {ratio:.6}× on the DDA cycles even after retiming",
        lambda * 1e3
    )]
    LimitNotKept { lambda: f64, joint: u8, ratio: f64 },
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
    // eq (24) per interval, for the profiles that read it (not time_optimal with accelerations).
    let bounds = || limits::IntervalBounds::new(path, limits);
    let dominance_switches = dominance::switches(path, limits);
    let accel = limits.has_acceleration_limits();
    let collocated = || limits::IntervalBounds::collocated_node_bounds(path, limits);
    let profile_kind = profile.kind();
    let mut energy = None;
    let velocity_limits = || topp::Caps::VelocityLimits {
        lowered: Vec::new(),
    };
    let law = match profile {
        Profile::Cruise | Profile::TimeOptimal if !accel => Law::Formula {
            speed: bounds().speed,
        },
        Profile::Cruise => Law::Cruise {
            cap: bounds().node_bounds(),
        },
        Profile::TimeOptimal => Law::TimeOptimal {
            cap: velocity_limits(),
        },
        Profile::ConstantEnergy {
            energy: level,
            clamp,
        } => {
            let (target, e) =
                limits::energy_target(path, limits, &collocated(), dynamics, level, clamp)?;
            energy = Some(e);
            Law::follow_or_optimal(path, accel, target)
        }
        Profile::Speed { law, clamp } => {
            let target = limits::speed_target(path, &bounds(), limits, law, clamp)?;
            Law::follow_or_optimal(path, accel, target)
        }
    };
    // Its caps are the velocity limits themselves: its controllable set
    // is the feasible bound below.
    let plain_time_optimal = matches!(profile_kind, ProfileKind::TimeOptimal) && accel;
    let mut shaping = Shaping {
        law,
        scale: Vec::new(),
        controllable: Vec::new(),
    };
    let shaped = shaping.shape(path, limits)?;
    // The acceleration-feasible bound under the velocity limits: the
    // time-optimal plan's own controllable set, or one more backward pass.
    let own;
    let feasible = match accel {
        false => None,
        _ if plain_time_optimal => Some(shaping.controllable.as_slice()),
        true => {
            own = topp::controllable(path, &velocity_limits(), limits, &shaping.scale);
            Some(own.as_slice())
        }
    };
    let lowest_caps = shaped.lowest_caps.unwrap_or_else(|| {
        retime::LowestCaps::computed(path.lambda.len(), |i| {
            limits::IntervalBounds::collocated_node_bound(path, limits, i)
        })
    });
    let speed_bounds = retime::speed_bounds(path, &lowest_caps, feasible);
    Ok(PlannedMove {
        timing: shaped.timing,
        dominance_switches,
        energy,
        transients: shaped.transients,
        speed_bounds,
        shaping,
        retimable: true,
    })
}

/// A time law from [`Shaping::shape`].
struct Shaped {
    timing: Timing,
    /// The cruise's transients, as in [`PlannedMove::transients`].
    transients: Option<(f64, f64)>,
    /// The lowest velocity caps, where a time-optimal solve gathered them.
    lowest_caps: Option<retime::LowestCaps>,
}

impl Shaping {
    /// The time law from the caps and scales.
    fn shape(&mut self, path: &JointPath, limits: &MotionLimits) -> Result<Shaped, Located> {
        let plain = |timing| Shaped {
            timing,
            transients: None,
            lowest_caps: None,
        };
        match &self.law {
            Law::Formula { speed } => Ok(plain(formula::dominant_joint(path, speed)?)),
            Law::Follow { cap } => Ok(plain(node_timing(path, cap.clone())?)),
            Law::TimeOptimal { cap } => {
                let solved = topp::time_optimal(path, cap, limits, &self.scale);
                self.controllable = solved.controllable;
                Ok(Shaped {
                    lowest_caps: solved.lowest_caps,
                    ..plain(node_timing(path, solved.x)?)
                })
            }
            Law::Cruise { cap } => {
                let c = formula::cruise_with_transients(path, cap, limits, &self.scale);
                Ok(Shaped {
                    transients: Some((c.start_ramp_end, c.end_ramp_start)),
                    ..plain(node_timing(path, c.x)?)
                })
            }
        }
    }

    /// The time law again after the caps or scales of the stretches of
    /// intervals `changed` (disjoint, in order) changed, from the law
    /// `previous` planned before. A time-optimal law is re-solved on those
    /// stretches only, in place. Where the new law cannot pass somewhere,
    /// the error is `previous` as it was.
    fn reshape(
        &mut self,
        path: &JointPath,
        limits: &MotionLimits,
        changed: &[(usize, usize)],
        previous: Timing,
    ) -> Result<Shaped, Timing> {
        let Law::TimeOptimal { cap } = &self.law else {
            return self.shape(path, limits).map_err(|_| previous);
        };
        let x = previous
            .into_nodes()
            .expect("a time-optimal law is made of node values");
        let mut solved = topp::TimeOptimal {
            x,
            controllable: std::mem::take(&mut self.controllable),
            lowest_caps: None,
        };
        // Each re-solve runs on until the solution is as it was, so one
        // after another they give the whole solve.
        let undo: Vec<_> = changed
            .iter()
            .map(|&range| solved.resolve(path, cap, limits, &self.scale, range))
            .collect();
        self.controllable = solved.controllable;
        match Timing::from_nodes(path, solved.x) {
            Ok(timing) => Ok(Shaped {
                timing,
                transients: None,
                lowest_caps: None,
            }),
            Err((_, mut x)) => {
                for overwritten in undo.iter().rev() {
                    overwritten.restore(&mut x);
                }
                Err(Timing::from_nodes(path, x).expect("the law before the re-solve passed"))
            }
        }
    }
}

impl PlannedMove {
    /// Slows the move where its DDA samples break a bound (`excess`): lowers
    /// the cap (velocity) or the acceleration scale (acceleration) on the
    /// intervals the finite difference spans and their neighbours, by the
    /// excess ratio and a margin, and plans again. The rest of the move keeps
    /// its time law, except that a time-optimal plan may need to brake
    /// earlier for a stretch that became slower. Returns false, leaving the
    /// time law as it was, when the slowed plan could not pass somewhere (a
    /// stretch slowed towards standstill); the caller then stretches the
    /// whole move instead, and every later call returns false too (the
    /// plan's caps are left half-changed rather than copied beforehand:
    /// a copy of a long move's plan would cost more than the retiming).
    pub fn retime(&mut self, path: &JointPath, limits: &MotionLimits, excess: &[Excess]) -> bool {
        if !self.retimable {
            return false;
        }
        let s = &mut self.shaping;
        // Each excess's stretch is re-solved on its own: one hull of two
        // excesses 28 m apart on a blended sawtooth re-solved half the path.
        let mut changed: Vec<(usize, usize)> = Vec::with_capacity(excess.len());
        for e in excess {
            let (first, last) = retime::intervals_spanning(path, e.lambda);
            changed.push((first, last));
            let f = (retime::VELOCITY_MARGIN / e.ratio).powi(2);
            match (e.bound, &mut s.law) {
                (Bound::Velocity, Law::Formula { speed }) => {
                    for v in &mut speed[first..=last] {
                        *v *= retime::VELOCITY_MARGIN / e.ratio;
                    }
                }
                (Bound::Velocity, Law::TimeOptimal { cap }) => cap.lower(path, first..=last + 1, f),
                (Bound::Velocity, Law::Follow { cap } | Law::Cruise { cap }) => {
                    for x in &mut cap[first..=last + 1] {
                        *x *= f;
                    }
                }
                (Bound::Acceleration, _) => {
                    if s.scale.is_empty() {
                        s.scale = vec![1.0; path.intervals()];
                    }
                    for k in &mut s.scale[first..=last] {
                        *k *= retime::ACCELERATION_MARGIN / e.ratio;
                    }
                }
            }
        }
        changed.sort_unstable();
        changed.dedup_by(|next, kept| {
            let overlaps = next.0 <= kept.1 + 1;
            if overlaps {
                kept.1 = kept.1.max(next.1);
            }
            overlaps
        });
        let previous = std::mem::take(&mut self.timing);
        match s.reshape(path, limits, &changed, previous) {
            Ok(shaped) => {
                self.timing = shaped.timing;
                self.transients = shaped.transients;
                true
            }
            Err(previous) => {
                self.timing = previous;
                self.retimable = false;
                false
            }
        }
    }
}

/// Timing from x = λ̇² at every node, constant path acceleration in between.
fn node_timing(path: &JointPath, x: Vec<f64>) -> Result<Timing, Located> {
    Timing::from_nodes(path, x).map_err(|(k, _)| stuck(path, k))
}

fn stuck(path: &JointPath, k: usize) -> Located {
    Located::at(
        ProfileError::Stuck {
            lambda: path.lambda[k],
        },
        path.segment_of(k),
        path.lambda[k],
    )
}
