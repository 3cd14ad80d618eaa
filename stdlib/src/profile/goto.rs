//! Joint-space moves (`goto`): all joints start and stop together.
//!
//! The joints move on the straight line from one joint vector to the other,
//! θ(s) = θ_a + s (θ_b − θ_a) with s from 0 to 1, under a trapezoid in s whose
//! velocity and acceleration are the largest every joint allows: the dominant
//! joint runs at its limit, the others proportionally slower, so they all
//! arrive at the same time. Without acceleration limits the dominant joint
//! runs at its velocity limit from the first cycle to the last.

use super::ProfileError;
use super::timing::Timing;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::robot::MotionLimits;

/// A planned joint-space move: the normalised path s ∈ [0, 1] with its time law.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedGoto {
    /// The joint line with nodes where the trapezoid changes phase (λ here is s).
    pub path: JointPath,
    pub timing: Timing,
}

/// Plans the synchronised trapezoid from `from` to `to` (θ1–θ3, radians).
pub fn plan(from: [f64; 3], to: [f64; 3], limits: &MotionLimits) -> Result<PlannedGoto, Located> {
    let d = [0, 1, 2].map(|j| to[j] - from[j]);
    let mut v = f64::INFINITY;
    let mut a = f64::INFINITY;
    for j in 0..3 {
        if d[j] == 0.0 {
            continue;
        }
        let vmax = limits.vmax[j];
        if !(vmax.is_finite() && vmax > 0.0) {
            let e = ProfileError::BadLimit {
                joint: j as u8 + 1,
                what: "velocity",
                value: vmax,
            };
            return Err(e.into());
        }
        v = v.min(vmax / d[j].abs());
        if let Some(amax) = limits.amax[j] {
            a = a.min(amax / d[j].abs());
        }
    }
    let at = |s: f64| [0, 1, 2].map(|j| from[j] + s * d[j]);
    if v.is_infinite() {
        // Already there: an empty move.
        return Ok(PlannedGoto {
            path: JointPath {
                lambda: vec![0.0],
                q: vec![from],
                segment: vec![0],
                corners: Vec::new(),
            },
            timing: Timing::default(),
        });
    }
    // Nodes of s and the speed ṡ at each; constant ṡ̈ between them.
    let (nodes, speeds): (Vec<f64>, Vec<f64>) = if a.is_infinite() {
        (vec![0.0, 1.0], vec![v, v])
    } else if v * v / a >= 1.0 {
        // Triangle: the velocity limit is never reached.
        let peak = a.sqrt();
        (vec![0.0, 0.5, 1.0], vec![0.0, peak, 0.0])
    } else {
        let ramp = v * v / (2.0 * a);
        (vec![0.0, ramp, 1.0 - ramp, 1.0], vec![0.0, v, v, 0.0])
    };
    let path = JointPath {
        q: nodes.iter().map(|&s| at(s)).collect(),
        segment: vec![0; nodes.len()],
        corners: Vec::new(),
        lambda: nodes,
    };
    let x = speeds.iter().map(|v| v * v).collect();
    let timing = Timing::from_nodes(&path, x).map_err(|(k, _)| super::stuck(&path, k))?;
    Ok(PlannedGoto { path, timing })
}
