//! The paper's cruise: the dominant joint at its velocity limit on every
//! interval, eqs (24)–(26).

use super::limits::IntervalBounds;
use super::timing::Timing;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::robot::MotionLimits;

/// Without acceleration limits: interval k takes t_k = max_j |Δθ_j| / θ̇_j,max
/// (eq 24) at constant speed, so the total is exactly Σ t_k (eq 26) and the
/// joint velocities are Δθ_j / t_k (eq 25), jumping at the nodes.
pub fn dominant_joint(path: &JointPath, bounds: &IntervalBounds) -> Result<Timing, Located> {
    let lengths = (0..path.intervals()).map(|k| path.interval_length(k));
    let speeds = bounds.speed.iter().map(|&v| (v, v));
    Timing::from_speeds(lengths, speeds).map_err(|k| super::stuck(path, k))
}

/// With acceleration limits: the cruise bound, cut by a constant path
/// acceleration ramp at each end (the paper's "constant realisable
/// acceleration" transients). Returns x = λ̇² at every node.
///
/// The ramp's path acceleration is the largest one that no acceleration-limited
/// joint exceeds through dθ/dλ · λ̈ anywhere on the ramp; it is found over the
/// whole path first, then refined over the ramp it gives (a subset, so the
/// refined value is at least as large and still safe on its ramp). The
/// centripetal part d²θ/dλ² · λ̇² is not bounded: as in the paper, cruise
/// bounds acceleration only in its transients, and the move reports its peak.
pub fn cruise_with_transients(
    path: &JointPath,
    bounds: &IntervalBounds,
    limits: &MotionLimits,
) -> Vec<f64> {
    let cruise = bounds.node_bounds();
    let length = path.length();
    let ramp_accel = |range: std::ops::Range<usize>| {
        range
            .map(|i| {
                let (d1, _) = path.derivatives_at(i);
                (0..3)
                    .filter_map(|j| limits.amax[j].map(|a| a / d1[j].abs()))
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(f64::INFINITY, f64::min)
    };
    let n = cruise.len();
    let global = ramp_accel(0..n);
    // Ramp ends: where 2 a λ first reaches the cruise bound, from each side.
    let start_end = (0..n)
        .find(|&i| 2.0 * global * path.lambda[i] >= cruise[i])
        .unwrap_or(n - 1);
    let stop_start = (0..n)
        .rev()
        .find(|&i| 2.0 * global * (length - path.lambda[i]) >= cruise[i])
        .unwrap_or(0);
    let a_start = ramp_accel(0..start_end + 1).max(global);
    let a_stop = ramp_accel(stop_start..n).max(global);
    // No acceleration-limited joint moves: nothing bounds the transients.
    let ramp = |a: f64, distance: f64| {
        if a.is_finite() {
            2.0 * a * distance
        } else {
            f64::INFINITY
        }
    };
    (0..n)
        .map(|i| {
            let up = ramp(a_start, path.lambda[i]);
            let down = ramp(a_stop, length - path.lambda[i]);
            cruise[i].min(up).min(down)
        })
        .collect()
}
