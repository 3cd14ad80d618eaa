//! Joints 4–6 from the hand orientation: FGL's solution, which the paper
//! leaves out ("attention is not paid for the orientation of the gripper").

use super::{KinematicsError, Puma560, Wrist};
use nalgebra::{Matrix3, Rotation3};
use std::f64::consts::PI;

/// Below this |sin θ5| the wrist is straight: joints 4 and 6 turn about one
/// axis and only θ4 + θ6 is determined (θ4 = atan2 of two numbers at the
/// rounding level would be noise).
const STRAIGHT_WRIST: f64 = 1e-12;

/// The WRIST indicator of a θ6: sign of s · y5 = cos θ6 (FGL: WRIST = +1 down
/// when s · y5 > 0), and where that is 0, of n · y5 = sin θ6 (FGL's fallback
/// from s · z4 to n · z4; y5 = z4 with Table 1's twists).
pub(super) fn wrist_indicator(sin6: f64, cos6: f64) -> f64 {
    if cos6.abs() > STRAIGHT_WRIST {
        cos6.signum()
    } else if sin6 >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// An angle plus π, back in (−π, π].
fn turn_half(angle: f64) -> f64 {
    if angle > 0.0 { angle - PI } else { angle + PI }
}

impl Puma560 {
    /// θ4..θ6 that give the hand orientation `r` (R0_6) with joints 1–3 at
    /// `q123`, for the WRIST indicator and the FLIP switch (FGL).
    ///
    /// With Table 1's twists, R3_6 = R0_3ᵀ·R = Rot(z,θ4)·Rot(x,−90°)·Rot(z,θ5)·
    /// Rot(x,90°)·Rot(z,θ6), whose approach column (C4S5, S4S5, C5) gives θ4 and
    /// θ5; θ6 is what remains, R5_6 = R3_5ᵀ·R3_6 = Rot(z, θ6). The two
    /// solutions are (θ4, θ5, θ6) with S5 > 0 and
    /// (θ4 + π, −θ5, θ6 + π); WRIST picks the one with sign(cos θ6) = WRIST
    /// (s · y5 = cos θ6), FLIP then takes the other. Angles are taken modulo 2π
    /// into the joints' ranges (nearest the principal value for joint 6's
    /// ±266°).
    ///
    /// Errors: `NonFinite`; `Singular` (joint 5) when θ5 = 0; `JointLimit`.
    pub fn inverse_orientation(
        &self,
        q123: &[f64; 3],
        r: &Rotation3<f64>,
        wrist: Wrist,
        flip: bool,
    ) -> Result<[f64; 3], KinematicsError> {
        if !(q123.iter().all(|v| v.is_finite()) && r.matrix().iter().all(|v| v.is_finite())) {
            return Err(KinematicsError::NonFinite);
        }
        let r03 = self.dh[..3]
            .iter()
            .zip(q123)
            .fold(Matrix3::identity(), |acc, (row, &theta)| {
                acc * row.parts(theta).0
            });
        let m = r03.transpose() * r.matrix();
        let (ax, ay, az) = (m[(0, 2)], m[(1, 2)], m[(2, 2)]);
        let s5 = ax.hypot(ay);
        if s5.is_nan() || s5 <= STRAIGHT_WRIST {
            return Err(KinematicsError::Singular {
                joint: 5,
                reason: "the wrist is straight (θ5 = 0): joints 4 and 6 turn about the same axis, \
                         so only θ4 + θ6 is determined",
            });
        }
        let (t4, t5) = (ay.atan2(ax), s5.atan2(az));
        // θ6 from R5_6 = R3_5(θ4, θ5)ᵀ · R3_6 = Rot(z, θ6) rather than from the
        // third row (−S5C6, S5S6): that row divides by S5 and is noise near a
        // straight wrist, while R5_6 absorbs θ4's rounding into θ6.
        let (s4, c4) = t4.sin_cos();
        let (s5, c5) = t5.sin_cos();
        let r35 = Matrix3::new(
            c4 * c5,
            -s4,
            c4 * s5, //
            s4 * c5,
            c4,
            s4 * s5, //
            -s5,
            0.0,
            c5,
        );
        let r56 = r35.transpose() * m;
        let (sin6, cos6) = (r56[(1, 0)], r56[(0, 0)]);
        let positive = [t4, t5, sin6.atan2(cos6)];
        let take_positive = (wrist_indicator(sin6, cos6) == wrist.sign()) != flip;
        let raw = if take_positive {
            positive
        } else {
            [turn_half(positive[0]), -positive[1], turn_half(positive[2])]
        };
        let mut q = [0.0; 3];
        for (i, (&angle, range)) in raw.iter().zip(&self.limits[3..]).enumerate() {
            q[i] = range
                .fit(angle, angle)
                .ok_or_else(|| KinematicsError::JointLimit {
                    joint: i as u8 + 4,
                    angle: range.nearest_outside(angle),
                    min: range.min,
                    max: range.max,
                    other_configuration: None,
                })?;
        }
        Ok(q)
    }
}
