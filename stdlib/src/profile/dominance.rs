//! Where the dominant joint changes along a path.

use crate::joint_path::JointPath;
use crate::program::DominanceSwitch;
use crate::robot::MotionLimits;

/// Relative margin a new joint must lead by before a switch is reported, so
/// that two joints running neck and neck do not report a switch per sample.
const HYSTERESIS: f64 = 1e-6;

/// The arc lengths where another joint becomes the one at its velocity limit (eq 24).
pub fn switches(path: &JointPath, limits: &MotionLimits) -> Vec<DominanceSwitch> {
    let mut out = Vec::new();
    let mut current: Option<usize> = None;
    for k in 0..path.intervals() {
        let d = path.delta(k);
        let t = [0, 1, 2].map(|j| d[j].abs() / limits.vmax[j]);
        let lead = (0..3).fold(0, |best, j| if t[j] > t[best] { j } else { best });
        match current {
            None if t[lead] > 0.0 => current = Some(lead),
            Some(c) if lead != c && t[lead] > t[c] * (1.0 + HYSTERESIS) => {
                out.push(DominanceSwitch {
                    lambda: path.lambda[k],
                    from_joint: c as u8 + 1,
                    to_joint: lead as u8 + 1,
                });
                current = Some(lead);
            }
            _ => {}
        }
    }
    out
}
