//! The paper's cruise: the dominant joint at its velocity limit on every
//! interval, eqs (24)–(26).

use super::timing::Timing;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::robot::MotionLimits;

/// Without acceleration limits: interval k takes t_k = max_j |Δθ_j| / θ̇_j,max
/// (eq 24) at constant speed, so the total is exactly Σ t_k (eq 26) and the
/// joint velocities are Δθ_j / t_k (eq 25), jumping at the nodes. `speed`
/// is that bound per interval read as a path speed, lowered where a
/// retiming had to.
pub fn dominant_joint(path: &JointPath, speed: &[f64]) -> Result<Timing, Located> {
    Timing::from_interval_speeds(path, speed.to_vec()).map_err(|k| super::stuck(path, k))
}

/// A cruise with its transients: x = λ̇² at every node, and where the
/// transients end.
pub struct Cruise {
    pub x: Vec<f64>,
    /// Arc length where the start transient reaches the cruise (or the end
    /// transient), metres.
    pub start_ramp_end: f64,
    /// Arc length where the end transient leaves the cruise, metres.
    pub end_ramp_start: f64,
}

/// With acceleration limits: the cruise bound `cruise` (x at the nodes),
/// entered and left by constant path-acceleration ramps (the paper's
/// "constant realisable acceleration" transients, §5.4).
///
/// On a ramp from rest x = 2aλ, so joint j accelerates at
/// θ'_j λ̈ + θ''_j λ̇² = a (θ'_j + 2λ θ''_j): the centripetal part is
/// counted, not only the tangential one. Each ramp's a is the largest for
/// which no acceleration-limited joint (its limit times the interval's
/// `scale`, empty for 1 everywhere) exceeds it at any node of the ramp, up to the node where the ramp
/// meets the cruise. Between the ramps the motion is the paper's cruise,
/// whose joint accelerations the method does not bound.
pub fn cruise_with_transients(
    path: &JointPath,
    cruise: &[f64],
    limits: &MotionLimits,
    scale: &[f64],
) -> Cruise {
    let n = cruise.len();
    let length = path.length();
    // w_i: joint acceleration per unit ramp acceleration at node i, relative
    // to the (scaled) limit, for a ramp from the start (+) and to the end (−).
    let (mut up, mut down) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let (d1, d2) = path.derivatives_at(i);
        let s = node_scale(scale, i);
        for j in 0..3 {
            if let Some(a) = limits.amax[j] {
                let a = a * s;
                let start = (d1[j] + 2.0 * path.lambda[i] * d2[j]).abs() / a;
                let end = (-d1[j] + 2.0 * (length - path.lambda[i]) * d2[j]).abs() / a;
                up[i] = f64::max(up[i], start);
                down[i] = f64::max(down[i], end);
            }
        }
    }
    // The end ramp first, against the cruise; the start ramp against the
    // cruise cut by the end ramp, so that a short move is a triangle.
    let to_end: Vec<f64> = (0..n).map(|i| length - path.lambda[i]).collect();
    let a_stop = ramp((0..n).rev().map(|i| (to_end[i], cruise[i], down[i])));
    let ceiling: Vec<f64> = (0..n)
        .map(|i| cruise[i].min(rise(a_stop, to_end[i])))
        .collect();
    let a_start = ramp((0..n).map(|i| (path.lambda[i], ceiling[i], up[i])));
    let start_meet = (0..n)
        .find(|&i| rise(a_start, path.lambda[i]) >= ceiling[i])
        .unwrap_or(n - 1);
    let stop_meet = (0..n)
        .rev()
        .find(|&i| rise(a_stop, to_end[i]) >= cruise[i])
        .unwrap_or(0);
    let x = (0..n)
        .map(|i| {
            if i < start_meet {
                rise(a_start, path.lambda[i])
            } else {
                ceiling[i]
            }
        })
        .collect();
    Cruise {
        x,
        start_ramp_end: path.lambda[start_meet],
        end_ramp_start: path.lambda[stop_meet.max(start_meet)],
    }
}

/// x = 2aλ on a ramp from rest; an unlimited ramp (a = ∞) rises at once.
fn rise(a: f64, distance: f64) -> f64 {
    if a.is_finite() {
        2.0 * a * distance
    } else {
        f64::INFINITY
    }
}

/// The scale of the tighter interval next to node `i`.
fn node_scale(scale: &[f64], i: usize) -> f64 {
    let before = i
        .checked_sub(1)
        .and_then(|k| scale.get(k))
        .copied()
        .unwrap_or(1.0);
    let after = scale.get(i).copied().unwrap_or(1.0);
    before.min(after)
}

/// The largest constant path acceleration a of a ramp x = 2aλ from rest,
/// over nodes given in ramp order as (distance from the rest end, ceiling on
/// x, joint acceleration per unit a relative to the limit).
///
/// A ramp that first meets the ceiling at node m covers nodes 0..=m and must
/// keep a·w_k ≤ 1 on all of them; it meets there for every a in
/// [α_m, min_{k<m} α_k] with α_k = ceiling_k / 2λ_k. One pass over m gives
/// the best a of every meeting node (at the upper end of the range it meets
/// earlier, on fewer nodes: still safe). `f64::INFINITY` means no joint
/// limits the ramp: the cruise starts at once.
fn ramp(nodes: impl Iterator<Item = (f64, f64, f64)>) -> f64 {
    let mut best = 0.0f64;
    let (mut earlier_alpha, mut worst_w) = (f64::INFINITY, 0.0f64);
    for (lambda, ceiling, w) in nodes {
        worst_w = worst_w.max(w);
        let alpha = if lambda > 0.0 {
            ceiling / (2.0 * lambda)
        } else if ceiling > 0.0 {
            f64::INFINITY
        } else {
            0.0
        };
        let a = earlier_alpha.min(1.0 / worst_w);
        if a >= alpha {
            best = best.max(a);
        }
        earlier_alpha = earlier_alpha.min(alpha);
    }
    if best > 0.0 {
        best
    } else {
        // The ramp never meets the ceiling: it may cover the whole path.
        1.0 / worst_w
    }
}
