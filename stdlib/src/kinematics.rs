//! PUMA 560 kinematics in the frames of Fu, Gonzalez & Lee (FGL), as the paper
//! uses them (section 5.2, eqs (3)–(23), Table 1).
//!
//! - [`Puma560::forward`]: the product of the six DH matrices
//!   `A_i = Rot(z, θ_i) · Trans(z, d_i) · Trans(x, a_i) · Rot(x, α_i)` (FGL's
//!   convention) with the lengths and twists of Table 1.
//! - [`Puma560::wrist_centre`]: eq (3), the origin of frame 4 (where the last
//!   three joint axes meet) as a function of θ1..θ3.
//! - [`Puma560::inverse_position`]: the closed form of eqs (4)–(22) for θ1..θ3,
//!   one of four solutions picked by the configuration indicators ARM and ELBOW.
//! - [`Puma560::inverse_orientation`]: FGL's θ4..θ6, picked by WRIST and FLIP.
//! - [`Puma560::inverse_planar`]: the paper's experiment: θ1 = π/2, the wrist
//!   centre in the plane x = −d2, elbow chosen geometrically ([`ElbowSide`]).
//! - `auto`: [`Puma560::inverse_auto`] / [`Puma560::inverse_planar_auto`] pick
//!   the configuration continuous with the previous point that fits the limits
//!   ("the program takes a decision itself").
//!
//! Every angle the equations give is taken modulo 2π into its joint's range
//! where it fits (eq (20) gives θ3 = −139.5° at the fig3 start; the joint reads
//! 220.5°). Nothing here panics: bad input is a [`KinematicsError`].
//!
//! Units are SI: metres and radians.

mod error;
mod limits;
mod orientation;
mod position;

pub use error::KinematicsError;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// A base-frame position (frame 0 of Table 1), metres.
pub type Point = Vector3<f64>;

/// Joint angles θ1..θ6, radians, in the paper's (FGL) frames.
pub type Joints = [f64; 6];

/// One row of the Denavit–Hartenberg table (Table 1): link length `a`, twist
/// `alpha`, offset `d` (θ is the joint variable). Metres, radians.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DhRow {
    pub a: f64,
    pub alpha: f64,
    pub d: f64,
}

impl DhRow {
    /// FGL's link transform `A_i = Rot(z, θ) · Trans(z, d) · Trans(x, a) · Rot(x, α)`:
    /// the pose of frame i in frame i−1.
    pub fn transform(&self, theta: f64) -> Isometry3<f64> {
        let (rotation, translation) = self.parts(theta);
        isometry(&rotation, &translation)
    }

    /// `A_i` as (rotation matrix, translation), without the quaternion round trip.
    fn parts(&self, theta: f64) -> (Matrix3<f64>, Vector3<f64>) {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = self.alpha.sin_cos();
        // Rot(z, θ) · Rot(x, α); the translation Rot(z, θ) · (a, 0, d).
        let rotation = Matrix3::new(
            ct,
            -st * ca,
            st * sa, //
            st,
            ct * ca,
            -ct * sa, //
            0.0,
            sa,
            ca,
        );
        (rotation, Vector3::new(self.a * ct, self.a * st, self.d))
    }
}

/// The travel of one joint, radians (`min ≤ max`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointRange {
    pub min: f64,
    pub max: f64,
}

impl JointRange {
    /// A range given in degrees, as Table 1 lists them.
    pub fn degrees(min: f64, max: f64) -> Self {
        JointRange {
            min: min.to_radians(),
            max: max.to_radians(),
        }
    }

    /// Whether `angle` (as the joint reads it, not modulo 2π) is inside the
    /// range, allowing the rounding of the closed form.
    pub fn contains(&self, angle: f64) -> bool {
        angle >= self.min - limits::LIMIT_TOLERANCE && angle <= self.max + limits::LIMIT_TOLERANCE
    }
}

/// The PUMA 560 as the paper describes it: DH table and joint limits (Table 1).
///
/// The closed-form inverse assumes the PUMA 560 structure: the twists of
/// Table 1, `a1 = d1 = d3 = a4 = a5 = d5 = a6 = 0`, `a2 > 0`; the lengths
/// `a2, d2, a3, d4, d6` and the limits may be changed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Puma560 {
    pub dh: [DhRow; 6],
    pub limits: [JointRange; 6],
}

impl Default for Puma560 {
    /// Table 1 of the paper (after FGL): a2 = 431.8 mm, d2 = 149.09 mm,
    /// a3 = −20.32 mm, d4 = 433.07 mm, d6 = 56.25 mm, and the table's limits.
    fn default() -> Self {
        let deg = f64::to_radians;
        let row = |alpha: f64, a_mm: f64, d_mm: f64| DhRow {
            a: a_mm * 1e-3,
            alpha: deg(alpha),
            d: d_mm * 1e-3,
        };
        Puma560 {
            dh: [
                row(-90.0, 0.0, 0.0),
                row(0.0, 431.8, 149.09),
                row(90.0, -20.32, 0.0),
                row(-90.0, 0.0, 433.07),
                row(90.0, 0.0, 0.0),
                row(0.0, 0.0, 56.25),
            ],
            limits: [
                JointRange::degrees(-160.0, 160.0),
                JointRange::degrees(-225.0, 45.0),
                JointRange::degrees(-45.0, 225.0),
                JointRange::degrees(-110.0, 170.0),
                JointRange::degrees(-100.0, 100.0),
                JointRange::degrees(-266.0, 266.0),
            ],
        }
    }
}

/// FGL's ARM indicator: RIGHT = +1, LEFT = −1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Arm {
    Right,
    Left,
}

/// FGL's ELBOW indicator: UPPER (above the wrist) = +1, LOWER = −1.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Elbow {
    Upper,
    Lower,
}

/// FGL's WRIST indicator: DOWN = +1 (s · y5 > 0), UP = −1 (s · y5 < 0).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Wrist {
    Down,
    Up,
}

/// The three configuration indicators and the FLIP switch: one of the eight
/// solutions of the six-joint inverse.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Configuration {
    pub arm: Arm,
    pub elbow: Elbow,
    pub wrist: Wrist,
    /// FGL's FLIP (the paper's SWITCH = +1): θ4 + π, −θ5, θ6 + π, which is the
    /// other of the two wrist solutions.
    pub flip: bool,
}

/// The user-facing planar elbow choice of the language (`elbow up|down`,
/// DESIGN.md §2): geometric, not FGL's indicator.
///
/// `Up`: the elbow lies on the counter-clockwise side of the line from the
/// shoulder to the wrist centre, seen in the (y, z) plane with y to the right
/// and z up (above that line when the arm reaches forward). The side is decided
/// at the elbow joint's axis (origin of FGL frame 2, where joint 3 turns): it is
/// the sign of sin φ of eq (17), i.e. of the product ARM · ELBOW, which is why
/// the side stays the same when y changes sign and ARM flips.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ElbowSide {
    Up,
    Down,
}

impl Arm {
    /// ARM = +1 (right) or −1 (left).
    pub fn sign(self) -> f64 {
        match self {
            Arm::Right => 1.0,
            Arm::Left => -1.0,
        }
    }

    pub fn other(self) -> Self {
        match self {
            Arm::Right => Arm::Left,
            Arm::Left => Arm::Right,
        }
    }
}

impl Elbow {
    /// ELBOW = +1 (upper) or −1 (lower).
    pub fn sign(self) -> f64 {
        match self {
            Elbow::Upper => 1.0,
            Elbow::Lower => -1.0,
        }
    }

    pub fn other(self) -> Self {
        match self {
            Elbow::Upper => Elbow::Lower,
            Elbow::Lower => Elbow::Upper,
        }
    }
}

impl Wrist {
    /// WRIST = +1 (down) or −1 (up).
    pub fn sign(self) -> f64 {
        match self {
            Wrist::Down => 1.0,
            Wrist::Up => -1.0,
        }
    }

    pub fn other(self) -> Self {
        match self {
            Wrist::Down => Wrist::Up,
            Wrist::Up => Wrist::Down,
        }
    }
}

impl ElbowSide {
    /// The planar side that the FGL indicators give: `Up` when
    /// ARM · ELBOW = −1 (sin φ < 0 in eq (17)), whatever the sign of y.
    pub fn of(arm: Arm, elbow: Elbow) -> Self {
        if arm.sign() * elbow.sign() < 0.0 {
            ElbowSide::Up
        } else {
            ElbowSide::Down
        }
    }

    pub fn other(self) -> Self {
        match self {
            ElbowSide::Up => ElbowSide::Down,
            ElbowSide::Down => ElbowSide::Up,
        }
    }

    /// K = ARM · ELBOW of eqs (12)–(17) for this side.
    fn k(self) -> f64 {
        match self {
            ElbowSide::Up => -1.0,
            ElbowSide::Down => 1.0,
        }
    }
}

impl Puma560 {
    /// The poses of frames 1..6 in the base frame, T0_1 .. T0_6, by FGL's DH
    /// convention with this table. Frame 2's origin is on the elbow axis, frame
    /// 4's origin is the wrist centre, frame 6 is the flange.
    pub fn frames(&self, q: &Joints) -> [Isometry3<f64>; 6] {
        let mut rotation = Matrix3::identity();
        let mut origin = Vector3::zeros();
        let mut out = [Isometry3::identity(); 6];
        for (i, (row, &theta)) in self.dh.iter().zip(q).enumerate() {
            let (r, t) = row.parts(theta);
            origin += rotation * t;
            rotation *= r;
            out[i] = isometry(&rotation, &origin);
        }
        out
    }

    /// T0_6: the flange pose for all six joints (product of the DH matrices of
    /// Table 1).
    pub fn forward(&self, q: &Joints) -> Isometry3<f64> {
        let mut rotation = Matrix3::identity();
        let mut origin = Vector3::zeros();
        for (row, &theta) in self.dh.iter().zip(q) {
            let (r, t) = row.parts(theta);
            origin += rotation * t;
            rotation *= r;
        }
        isometry(&rotation, &origin)
    }

    /// Eq (3): the wrist centre p (origin of frame 4, where the axes of joints
    /// 4, 5, 6 meet) from θ1..θ3. The same point as the translation of T0_4.
    pub fn wrist_centre(&self, q: &[f64; 3]) -> Point {
        let l = position::Links::of(self);
        let (s1, c1) = q[0].sin_cos();
        let (s2, c2) = q[1].sin_cos();
        let (s23, c23) = (q[1] + q[2]).sin_cos();
        let u = l.a2 * c2 + l.a3 * c23 + l.d4 * s23;
        Point::new(
            c1 * u - l.d2 * s1,
            s1 * u + l.d2 * c1,
            l.d4 * c23 - l.a3 * s23 - l.a2 * s2,
        )
    }

    /// The configuration indicators of a joint vector (FGL): ARM from the sign
    /// of the wrist's reach in the arm plane (eq (9): a2C2 + a3C23 + d4S23 =
    /// −ARM · r), ELBOW from ARM · sign(sin φ) (eq (17)), WRIST from the sign of
    /// s · y5 = cos θ6 (sin θ6 when that is 0). `flip` is always false: a FLIP
    /// solution is the non-flipped solution of the other WRIST.
    pub fn configuration(&self, q: &Joints) -> Configuration {
        let l = position::Links::of(self);
        let u = l.a2 * q[1].cos() + l.a3 * (q[1] + q[2]).cos() + l.d4 * (q[1] + q[2]).sin();
        let arm = if u > 0.0 { Arm::Left } else { Arm::Right };
        let (s3, c3) = q[2].sin_cos();
        let k = if l.d4 * c3 - l.a3 * s3 < 0.0 {
            -1.0
        } else {
            1.0
        };
        let elbow = if k * arm.sign() > 0.0 {
            Elbow::Upper
        } else {
            Elbow::Lower
        };
        let wrist = if orientation::wrist_indicator(q[5].sin(), q[5].cos()) > 0.0 {
            Wrist::Down
        } else {
            Wrist::Up
        };
        Configuration {
            arm,
            elbow,
            wrist,
            flip: false,
        }
    }

    /// The full six-joint inverse of a flange pose: the wrist centre is the
    /// flange origin moved back by d6 along the approach vector a = z6, then
    /// [`inverse_position`](Self::inverse_position) and
    /// [`inverse_orientation`](Self::inverse_orientation).
    pub fn inverse(
        &self,
        pose: &Isometry3<f64>,
        config: Configuration,
    ) -> Result<Joints, KinematicsError> {
        let rotation = pose.rotation.to_rotation_matrix();
        let approach = rotation.matrix().column(2).into_owned();
        let centre = pose.translation.vector - self.dh[5].d * approach;
        let q123 = self.inverse_position(&centre, config.arm, config.elbow)?;
        let q456 = self.inverse_orientation(&q123, &rotation, config.wrist, config.flip)?;
        Ok([q123[0], q123[1], q123[2], q456[0], q456[1], q456[2]])
    }
}

fn isometry(rotation: &Matrix3<f64>, origin: &Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::from(*origin),
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(*rotation)),
    )
}
