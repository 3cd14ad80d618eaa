//! The robot as a `robot` block describes it: kinematics, where the wrist
//! centre may move, which configuration to use, and the joint limits that the
//! planner must respect.

use crate::kinematics::{Arm, Elbow, ElbowSide, Puma560};
use serde::{Deserialize, Serialize};

/// Velocity and acceleration limits of the position joints 1–3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MotionLimits {
    /// Largest |θ̇| per joint, rad/s.
    pub vmax: [f64; 3],
    /// Largest |θ̈| per joint, rad/s²; `None`: the joint is velocity-limited
    /// only (the paper's cruise assumption), its velocity may jump.
    pub amax: [Option<f64>; 3],
}

impl MotionLimits {
    /// Whether any joint has an acceleration limit (then moves start and end at rest).
    pub fn has_acceleration_limits(&self) -> bool {
        self.amax.iter().any(Option::is_some)
    }
}

impl Default for MotionLimits {
    /// The paper's experiment: 0.5 rad/s on every joint, no acceleration limit.
    fn default() -> Self {
        MotionLimits {
            vmax: [0.5; 3],
            amax: [None; 3],
        }
    }
}

/// Where the wrist centre moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Workspace {
    /// Joint 1 fixed at 90°: the wrist centre moves in the plane x = −d2 and
    /// points are (y, z) (the paper's experiment).
    Plane,
    /// Joints 1–3 all move: points are (x, y, z).
    Space,
}

/// A configuration choice as the script states it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Choice<T> {
    Fixed(T),
    /// Keep the solution continuous with the previous point and inside the
    /// joint limits ("the program takes a decision itself").
    Auto,
}

/// The whole robot setting a script gives.
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    pub kinematics: Puma560,
    pub workspace: Workspace,
    /// Elbow side, geometric (DESIGN.md §2): the elbow on the counter-clockwise
    /// side of the shoulder–wrist line; with ARM it fixes FGL's ELBOW indicator.
    pub elbow: Choice<ElbowSide>,
    /// ARM indicator in space mode (the plane fixes it from the sign of y).
    pub arm: Choice<Arm>,
    pub limits: MotionLimits,
    /// Sampling step along paths, metres.
    pub resolution: f64,
    /// Joint angles θ1–θ3 the robot starts at, radians.
    pub home: [f64; 3],
    /// Corner-blending tolerance of every move, metres: how far the wrist
    /// centre may leave the path to pass a corner without stopping. 0: exact
    /// stops (see [`crate::geometry::blend`]).
    pub blend: f64,
}

/// Default sampling step: 0.5 mm keeps the chord error on a 50 mm arc below 1 µm
/// and the planner's grid fine enough to be within 0.1 % of the continuous optimum.
pub const DEFAULT_RESOLUTION: f64 = 0.5e-3;

/// Default home pose: upper arm vertical, forearm horizontal and forward
/// (θ1 = 90°, θ2 = −90°, θ3 = 180°): inside every limit, far from singularities,
/// elbow up, and in the plane x = −d2.
pub const DEFAULT_HOME: [f64; 3] = [
    std::f64::consts::FRAC_PI_2,
    -std::f64::consts::FRAC_PI_2,
    std::f64::consts::PI,
];

impl Default for Robot {
    fn default() -> Self {
        Robot {
            kinematics: Puma560::default(),
            workspace: Workspace::Plane,
            elbow: Choice::Fixed(ElbowSide::Up),
            arm: Choice::Auto,
            limits: MotionLimits::default(),
            resolution: DEFAULT_RESOLUTION,
            home: DEFAULT_HOME,
            blend: 0.0,
        }
    }
}

impl Robot {
    /// Joints the planner moves: 2 and 3 in the plane, 1–3 in space.
    pub fn moving_joints(&self) -> [bool; 3] {
        match self.workspace {
            Workspace::Plane => [false, true, true],
            Workspace::Space => [true, true, true],
        }
    }

    /// The FGL indicators for space mode when both are fixed.
    pub(crate) fn fixed_space_indicators(&self) -> Option<(Arm, Elbow)> {
        match (self.arm, self.elbow) {
            // ElbowSide::of: the side is Up exactly when ARM · ELBOW < 0.
            (Choice::Fixed(arm), Choice::Fixed(side)) => {
                let elbow = [Elbow::Upper, Elbow::Lower]
                    .into_iter()
                    .find(|&e| ElbowSide::of(arm, e) == side)
                    .expect("one elbow indicator gives each side");
                Some((arm, elbow))
            }
            _ => None,
        }
    }
}
