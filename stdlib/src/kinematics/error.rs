//! What can go wrong solving the PUMA 560's kinematics, in words a user at the
//! robot understands: millimetres and degrees, whole sentences.

use super::{Arm, Elbow, ElbowSide};
use std::fmt;

/// A kinematics failure. Fields are SI (metres, radians); the message
/// converts to mm and degrees.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum KinematicsError {
    /// No configuration places the wrist centre at `point` (base frame, m):
    /// `distance` is R of eq (6), the wrist centre's distance from the
    /// shoulder in the arm plane; `min_reach..max_reach` is
    /// [`Puma560::reach`](super::Puma560::reach). If `distance` is inside that
    /// span the point is closer to the axis of joint 1 than the shoulder
    /// offset d2 allows (eq (7) has no real root).
    OutOfReach {
        point: [f64; 3],
        distance: f64,
        min_reach: f64,
        max_reach: f64,
    },
    /// Joint `joint` (1-based) would have to be at `angle` (the representative
    /// modulo 2π nearest to its range), outside `min..max`.
    /// `other_configuration`: a configuration (ARM, ELBOW) in which all of
    /// joints 1–3 fit, if one does.
    JointLimit {
        joint: u8,
        angle: f64,
        min: f64,
        max: f64,
        other_configuration: Option<(Arm, Elbow)>,
    },
    /// The closed form has no unique answer for joint `joint`: the wrist
    /// centre on the line r = 0 of eq (7) (joint 1), or a straight wrist θ5 = 0.
    Singular { joint: u8, reason: &'static str },
    /// A coordinate, angle or rotation entry is NaN or infinite.
    NonFinite,
}

impl fmt::Display for KinematicsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            KinematicsError::OutOfReach {
                point: [x, y, z],
                distance,
                min_reach,
                max_reach,
            } => {
                write!(
                    f,
                    "point ({:.1}, {:.1}, {:.1}) mm is out of reach: ",
                    mm(x),
                    mm(y),
                    mm(z)
                )?;
                let inside_reach = distance >= min_reach && distance <= max_reach;
                if inside_reach || distance == 0.0 {
                    write!(
                        f,
                        "it is {:.1} mm from the axis of joint 1, and the shoulder offset d2 \
                         keeps the wrist centre farther than that from the axis",
                        mm(x.hypot(y))
                    )
                } else {
                    write!(
                        f,
                        "it is {:.1} mm from the shoulder, the arm reaches {:.1}–{:.1} mm",
                        mm(distance),
                        mm(min_reach),
                        mm(max_reach)
                    )
                }
            }
            KinematicsError::JointLimit {
                joint,
                angle,
                min,
                max,
                other_configuration,
            } => {
                let excess = if angle > max {
                    angle - max
                } else {
                    min - angle
                };
                write!(
                    f,
                    "joint {joint} would have to be at {:.1}°, {} beyond its range {:.1}° to {:.1}°",
                    angle.to_degrees(),
                    degrees_excess(excess),
                    min.to_degrees(),
                    max.to_degrees()
                )?;
                if let Some((arm, elbow)) = other_configuration {
                    write!(
                        f,
                        "; the {} configuration (ARM = {:+}, ELBOW = {:+}; elbow {} in the plane) would fit",
                        configuration_words(arm, elbow),
                        arm.sign(),
                        elbow.sign(),
                        match ElbowSide::of(arm, elbow) {
                            ElbowSide::Up => "up",
                            ElbowSide::Down => "down",
                        }
                    )?;
                }
                Ok(())
            }
            KinematicsError::Singular { joint, reason } => {
                write!(f, "joint {joint} has no unique angle here: {reason}")
            }
            KinematicsError::NonFinite => write!(
                f,
                "a coordinate or joint angle is not a finite number (NaN or infinity)"
            ),
        }
    }
}

fn mm(metres: f64) -> f64 {
    metres * 1e3
}

/// An excess over a limit with enough digits that it never reads as 0.0°.
fn degrees_excess(radians: f64) -> String {
    let deg = radians.to_degrees();
    if deg >= 0.05 {
        format!("{deg:.1}°")
    } else if deg >= 0.000_05 {
        format!("{deg:.4}°")
    } else {
        "less than 0.0001°".to_string()
    }
}

fn configuration_words(arm: Arm, elbow: Elbow) -> &'static str {
    match (arm, elbow) {
        (Arm::Right, Elbow::Upper) => "right-arm, upper-elbow",
        (Arm::Right, Elbow::Lower) => "right-arm, lower-elbow",
        (Arm::Left, Elbow::Upper) => "left-arm, upper-elbow",
        (Arm::Left, Elbow::Lower) => "left-arm, lower-elbow",
    }
}
