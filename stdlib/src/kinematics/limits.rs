//! Joint ranges: angles taken modulo 2π into a joint's travel, the limit
//! check, and the reach that joint 3's travel allows.

use super::position::Links;
use super::{JointRange, KinematicsError, Puma560};
use std::f64::consts::{PI, TAU};

/// How far (rad) a closed-form angle may pass a limit and still count as
/// inside. The rounding of eqs (4)–(22) is ~1e-15 rad; a point drawn exactly
/// onto a limit must not fail by it. An angle accepted this way is clamped onto
/// the limit, so the joint never reads outside its range.
pub(super) const LIMIT_TOLERANCE: f64 = 1e-12;

impl JointRange {
    /// The representative `angle + 2πk` inside the range, the one nearest to
    /// `near` when the range is wider than 2π (joint 6: ±266°); `None` if no
    /// representative fits. Why: atan2 gives (−π, π], the joints read their own
    /// range (eq (20) gives θ3 = −139.5° where joint 3 reads 220.5°).
    pub(super) fn fit(&self, angle: f64, near: f64) -> Option<f64> {
        let lo = self.min - LIMIT_TOLERANCE;
        let hi = self.max + LIMIT_TOLERANCE;
        // Fast path, every joint of Table 1 but 6: a range narrower than a turn
        // holds at most one representative, and for a principal value it is
        // within one turn.
        if self.max - self.min < TAU {
            for a in [angle, angle + TAU, angle - TAU] {
                if a >= lo && a <= hi {
                    return Some(a.max(self.min).min(self.max));
                }
            }
        }
        // The smallest representative ≥ lo (the product may round a hair below).
        let mut first = angle + TAU * ((lo - angle) / TAU).ceil();
        if first < lo {
            first += TAU;
        }
        if first.is_nan() || first > hi {
            return None; // also NaN
        }
        let last = ((hi - first) / TAU).floor();
        let k = ((near - first) / TAU).round();
        let k = if k.is_finite() {
            k.max(0.0).min(last)
        } else {
            0.0
        };
        Some((first + TAU * k).max(self.min).min(self.max))
    }

    /// For an angle with no representative in the range: the representative
    /// closest to the range, the one an error message should quote.
    pub(super) fn nearest_outside(&self, angle: f64) -> f64 {
        let above = angle + TAU * ((self.max - angle) / TAU).ceil();
        let below = above - TAU;
        if above - self.max <= self.min - below {
            above
        } else {
            below
        }
    }
}

/// Whether some `target + 2πk` lies in `[lo, hi]`.
fn holds_angle(lo: f64, hi: f64, target: f64) -> bool {
    target + TAU * ((lo - target) / TAU).ceil() <= hi
}

impl Puma560 {
    /// Checks joints 1..`q.len()` (at most 6) as the joints read them, not
    /// modulo 2π.
    pub fn check_limits(&self, q: &[f64]) -> Result<(), KinematicsError> {
        for (i, (&angle, range)) in q.iter().zip(&self.limits).enumerate() {
            if !angle.is_finite() {
                return Err(KinematicsError::NonFinite);
            }
            if !range.contains(angle) {
                return Err(KinematicsError::JointLimit {
                    joint: i as u8 + 1,
                    angle,
                    min: range.min,
                    max: range.max,
                    other_configuration: None,
                });
            }
        }
        Ok(())
    }

    /// The smallest and largest distance R of eq (6) (wrist centre from the
    /// shoulder, in the arm plane) that the arm reaches, metres.
    ///
    /// R depends on θ3 alone (law of cosines, eq (16): R² = a2² + L3² −
    /// 2·a2·L3·cos φ with φ = θ3 + β, eq (20), L3 = √(d4² + a3²)), so joint 3's
    /// travel bounds it: with Table 1 the arm cannot fold closer than 312 mm
    /// (θ3 = −45°), although the links alone would allow 1.7 mm. Joints 1 and 2
    /// do not change R; their limits show up as joint-limit errors.
    pub fn reach(&self) -> (f64, f64) {
        let l = Links::of(self);
        let range = self.limits[2];
        let (lo, hi) = (range.min + l.beta(), range.max + l.beta());
        if lo.is_nan() || hi.is_nan() || lo > hi {
            return (0.0, 0.0);
        }
        let (cos_lo, cos_hi) = (lo.cos(), hi.cos());
        let cos_max = if holds_angle(lo, hi, 0.0) {
            1.0
        } else {
            cos_lo.max(cos_hi)
        };
        let cos_min = if holds_angle(lo, hi, PI) {
            -1.0
        } else {
            cos_lo.min(cos_hi)
        };
        (l.distance(cos_max), l.distance(cos_min))
    }
}
