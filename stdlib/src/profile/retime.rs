//! The guarantee on what the card receives: the planned joint angles at the
//! DDA instants have finite-difference velocity and acceleration within the
//! limits, for every profile that bounds them.
//!
//! The planners keep the limits at their grid of path samples; the card gets
//! the motion sampled at its own cycles, on the cubic between path samples.
//! The two differ by a little (between samples θ̈ is not linear in λ, a DDA
//! cycle spans several intervals), enough to exceed an acceleration limit on
//! a tight arc sampled coarsely. So every move is checked at its DDA instants, and
//! where it exceeds a bound it is slowed there ([`super::PlannedMove::retime`])
//! and checked again — never only reported.

use super::{Bound, Excess};
use crate::dda::CycleSamples;
use crate::joint_path::JointPath;
use crate::program::SpeedBound;
use crate::robot::MotionLimits;

/// A finite-difference velocity counts as over its limit above vmax × (1 + this).
pub const VELOCITY_TOLERANCE: f64 = 1e-7;
/// A finite-difference acceleration counts as over its limit above amax × (1 + this).
pub const ACCELERATION_TOLERANCE: f64 = 1e-7;
/// A retimed stretch aims this far below the limit, so that it converges in a
/// few rounds instead of creeping up on the bound.
pub const VELOCITY_MARGIN: f64 = 1.0 - 1e-6;
pub const ACCELERATION_MARGIN: f64 = 1.0 - 1e-4;
/// Local retiming rounds before the whole move is stretched in time instead.
pub const LOCAL_ROUNDS: usize = 16;

/// The factor to stretch a move of `duration` seconds, sampled in `cycles`
/// DDA cycles of `period`, so that these excesses go. The card sees the move
/// stretched to whole cycles anyway, so only more cycles slow it down: N′
/// cycles divide velocities by N′/N and accelerations by its square. N′ is
/// at least N + 1 and enough for the worst excess.
pub fn stretch_for(excess: &[Excess], cycles: usize, period: f64, duration: f64) -> f64 {
    let needed = excess
        .iter()
        .map(|e| match e.bound {
            Bound::Velocity => e.ratio / VELOCITY_MARGIN,
            Bound::Acceleration => (e.ratio / ACCELERATION_MARGIN).sqrt(),
        })
        .fold(1.0, f64::max);
    let cycles = cycles as f64;
    let target = (cycles * needed).ceil().max(cycles + 1.0);
    target * period / duration
}

/// Where the planned angles at the DDA instants break a bound, one
/// [`Excess`] per run of consecutive offending cycles and joint.
///
/// `start` is the pose before the move (at rest); the move is at rest after
/// its last sample too, so the first and last cycles' accelerations count.
/// `accel_bounded((λa, λb))` says whether the profile bounds acceleration over
/// the stretch between those arc lengths (cruise bounds it only in its
/// transients).
pub fn excesses(
    start: &[f64; 3],
    samples: &CycleSamples,
    period: f64,
    limits: &MotionLimits,
    accel_bounded: impl Fn((f64, f64)) -> bool,
) -> Vec<Excess> {
    let n = samples.q.len();
    if n == 0 {
        return Vec::new();
    }
    // Sample c of the move: c = 0 the start, 1..=n the cycles, n + 1 the rest after.
    let q = |c: usize| {
        if c == 0 {
            *start
        } else {
            samples.q[(c - 1).min(n - 1)]
        }
    };
    let lambda = |c: usize| sample_lambda(samples, c);
    let mut out: Vec<Excess> = Vec::new();
    let mut open: [[Option<usize>; 2]; 3] = [[None; 2]; 3];
    let mut prev_v = [0.0; 3];
    for c in 1..=n + 1 {
        let (a, b) = (q(c - 1), q(c));
        for j in 0..3 {
            let v = (b[j] - a[j]) / period;
            let acc = (v - prev_v[j]) / period;
            prev_v[j] = v;
            let over_v = v.abs() / limits.vmax[j];
            let velocity =
                (over_v > 1.0 + VELOCITY_TOLERANCE).then(|| (over_v, (lambda(c - 1), lambda(c))));
            let window = acceleration_window(samples, c);
            let acceleration = limits.amax[j].and_then(|amax| {
                let over = acc.abs() / amax;
                (over > 1.0 + ACCELERATION_TOLERANCE && accel_bounded(window))
                    .then_some((over, window))
            });
            for (slot, (bound, found)) in [
                (Bound::Velocity, velocity),
                (Bound::Acceleration, acceleration),
            ]
            .into_iter()
            .enumerate()
            {
                record(&mut out, &mut open[j][slot], found, bound, j);
            }
        }
    }
    out
}

/// The arc length of sample `c` of a move: 0 the start, 1..=n its cycles,
/// n + 1 the rest after the last (where the move ended).
pub fn sample_lambda(samples: &CycleSamples, c: usize) -> f64 {
    match c {
        0 => 0.0,
        c => samples
            .lambda
            .get(c - 1)
            .or(samples.lambda.last())
            .copied()
            .unwrap_or(0.0),
    }
}

/// The arc lengths of the samples the acceleration ending at sample `c` uses.
pub fn acceleration_window(samples: &CycleSamples, c: usize) -> (f64, f64) {
    (
        sample_lambda(samples, c.saturating_sub(2)),
        sample_lambda(samples, c),
    )
}

/// Whether a cruise with these transients (see
/// [`super::PlannedMove::transients`]) bounds acceleration between arc
/// lengths `lo` and `hi`: inside a transient, not across its meeting with
/// the cruise. Every other profile bounds it everywhere.
pub fn bounds_acceleration(transients: Option<(f64, f64)>, (lo, hi): (f64, f64)) -> bool {
    match transients {
        Some((start_end, stop_start)) => hi <= start_end || lo >= stop_start,
        None => true,
    }
}

/// Extends the open run of this joint and bound with a finding, opens one, or
/// closes it when the cycle kept the bound.
fn record(
    out: &mut Vec<Excess>,
    open: &mut Option<usize>,
    found: Option<(f64, (f64, f64))>,
    bound: Bound,
    j: usize,
) {
    match (found, *open) {
        (Some((ratio, (lo, hi))), Some(i)) => {
            let e = &mut out[i];
            e.ratio = e.ratio.max(ratio);
            e.lambda = (e.lambda.0.min(lo), e.lambda.1.max(hi));
        }
        (Some((ratio, lambda)), None) => {
            *open = Some(out.len());
            out.push(Excess {
                bound,
                ratio,
                lambda,
                joint: j as u8 + 1,
            });
        }
        (None, _) => *open = None,
    }
}

/// The intervals of `path` that the arc lengths `lambda` span, widened by
/// one on each side (a DDA cycle's samples lie inside intervals, and the
/// planner's constraints on an interval reach its neighbours' nodes).
pub fn intervals_spanning(path: &JointPath, (lo, hi): (f64, f64)) -> (usize, usize) {
    let last = path.intervals().saturating_sub(1);
    let first = path.lambda.partition_point(|&l| l <= lo).saturating_sub(2);
    let end = path.lambda.partition_point(|&l| l < hi);
    (first.min(last), end.min(last))
}

/// At most this many points of the speed bounds are kept for plots.
const SPEED_BOUND_POINTS: usize = 1000;

/// The velocity-limit curve (from x caps at the nodes, `velocity_cap(i)`:
/// computed as it is read, since a stored copy was 8 bytes a sample at the
/// planner's peak) and the acceleration-feasible bound (the controllable
/// set, when acceleration is limited), thinned to at most
/// [`SPEED_BOUND_POINTS`] by keeping the lowest point of each stretch, so
/// that every dip stays visible. On a long path the second half of the
/// stretches is computed on a second thread: a tangent at every node was a
/// tenth of a long compile's one thread.
pub fn speed_bounds(
    path: &JointPath,
    velocity_cap: impl Fn(usize) -> f64 + Sync,
    feasible: Option<&[f64]>,
) -> Vec<SpeedBound> {
    let n = path.lambda.len();
    let bin = n.div_ceil(SPEED_BOUND_POINTS).max(1);
    let bins = n.div_ceil(bin);
    let stretch = |b: usize| {
        let range = b * bin..((b + 1) * bin).min(n);
        let (low, cap) = range
            .clone()
            .map(|i| (i, velocity_cap(i)))
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        let velocity_limit = cap.sqrt();
        let feasible = match feasible {
            Some(f) => range.map(|i| f[i]).fold(f64::INFINITY, f64::min).sqrt(),
            None => velocity_limit,
        };
        // A joint that does not move sets no bound: nothing to draw.
        velocity_limit.is_finite().then_some(SpeedBound {
            lambda: path.lambda[low],
            velocity_limit,
            feasible: feasible.min(velocity_limit),
        })
    };
    if n < PARALLEL_NODES {
        return (0..bins).filter_map(stretch).collect();
    }
    let half = bins / 2;
    let (mut low, high): (Vec<_>, Vec<_>) = crate::halves::both(
        || (0..half).filter_map(stretch).collect(),
        || (half..bins).filter_map(stretch).collect(),
    );
    low.extend(high);
    low
}

/// Nodes from which [`speed_bounds`] shares the work with a second thread.
const PARALLEL_NODES: usize = 20_000;

#[cfg(test)]
mod tests {
    use super::*;

    /// On a path long enough for two threads every kept point is still the
    /// lowest of its stretch, in order, with the feasible bound of the
    /// same stretch.
    #[test]
    fn speed_bounds_keep_the_lowest_point_of_each_stretch() {
        let n = 3 * PARALLEL_NODES + 7;
        let lambda: Vec<f64> = (0..n).map(|i| i as f64 * 1e-4).collect();
        let path = JointPath {
            q: vec![[0.0; 3]; n],
            segment: vec![0; n],
            corners: Vec::new(),
            lambda,
        };
        let cap = |i: usize| 1.0 + ((i * 7919) % 1009) as f64;
        let feasible: Vec<f64> = (0..n).map(|i| 0.5 + ((i * 104_729) % 997) as f64).collect();
        let bounds = speed_bounds(&path, cap, Some(&feasible));
        let bin = n.div_ceil(SPEED_BOUND_POINTS);
        assert_eq!(bounds.len(), n.div_ceil(bin));
        for (b, bound) in bounds.iter().enumerate() {
            let range = b * bin..((b + 1) * bin).min(n);
            let low = range
                .clone()
                .min_by(|&i, &j| cap(i).total_cmp(&cap(j)))
                .unwrap();
            assert_eq!(bound.lambda, path.lambda[low], "stretch {b}");
            assert_eq!(bound.velocity_limit, cap(low).sqrt());
            let f = range
                .map(|i| feasible[i])
                .fold(f64::INFINITY, f64::min)
                .sqrt();
            assert_eq!(bound.feasible, f.min(bound.velocity_limit));
        }
    }
}
