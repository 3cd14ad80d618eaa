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
use std::ops::Range;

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
    accel_bounded: impl Fn((f64, f64)) -> bool + Sync,
) -> Vec<Excess> {
    let n = samples.q.len();
    if n == 0 {
        return Vec::new();
    }
    let scan = |cycles| Scan::of(start, samples, period, limits, &accel_bounded, cycles);
    // Sample c of the move: c = 0 the start, 1..=n the cycles, n + 1 the rest after.
    if n < PARALLEL_CYCLES {
        return scan(1..n + 2).out;
    }
    // A long move's second half on another thread; a run of offending
    // cycles across the middle is one run, as in one pass.
    let middle = n / 2 + 1;
    let (mut low, high) = crate::halves::both(|| scan(1..middle), || scan(middle..n + 2));
    let mut merged = Vec::new();
    for (j, slots) in low.open.iter().enumerate() {
        for (slot, open) in slots.iter().enumerate() {
            if let (Some(i), Some(h)) = (*open, high.opened_first[j][slot]) {
                let (e, f) = (&mut low.out[i], &high.out[h]);
                e.ratio = e.ratio.max(f.ratio);
                e.lambda = (e.lambda.0.min(f.lambda.0), e.lambda.1.max(f.lambda.1));
                merged.push(h);
            }
        }
    }
    let rest = high.out.into_iter().enumerate();
    low.out
        .extend(rest.filter(|(h, _)| !merged.contains(h)).map(|(_, e)| e));
    low.out
}

/// Cycles from which [`excesses`] shares the work with a second thread.
const PARALLEL_CYCLES: usize = 20_000;

/// The excesses of a stretch of a move's samples, with what joins them to
/// the stretches on either side.
struct Scan {
    out: Vec<Excess>,
    /// Per joint and bound (velocity, acceleration), the run still open
    /// after the stretch's last sample.
    open: [[Option<usize>; 2]; 3],
    /// Per joint and bound, the run its first sample opened.
    opened_first: [[Option<usize>; 2]; 3],
}

impl Scan {
    fn of(
        start: &[f64; 3],
        samples: &CycleSamples,
        period: f64,
        limits: &MotionLimits,
        accel_bounded: &impl Fn((f64, f64)) -> bool,
        cycles: Range<usize>,
    ) -> Scan {
        let n = samples.q.len();
        let q = |c: usize| {
            if c == 0 {
                *start
            } else {
                samples.q[(c - 1).min(n - 1)]
            }
        };
        let lambda = |c: usize| sample_lambda(samples, c);
        let mut scan = Scan {
            out: Vec::new(),
            open: [[None; 2]; 3],
            opened_first: [[None; 2]; 3],
        };
        // The velocity of the cycle before, as one pass computes it (at
        // rest before the first).
        let first = cycles.start;
        let mut prev_v = [0.0; 3];
        if first >= 2 {
            let (a, b) = (q(first - 2), q(first - 1));
            prev_v = [0, 1, 2].map(|j| (b[j] - a[j]) / period);
        }
        for c in cycles {
            let (a, b) = (q(c - 1), q(c));
            for j in 0..3 {
                let v = (b[j] - a[j]) / period;
                let acc = (v - prev_v[j]) / period;
                prev_v[j] = v;
                let over_v = v.abs() / limits.vmax[j];
                let velocity = (over_v > 1.0 + VELOCITY_TOLERANCE)
                    .then(|| (over_v, (lambda(c - 1), lambda(c))));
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
                    record(&mut scan.out, &mut scan.open[j][slot], found, bound, j);
                    if c == first {
                        scan.opened_first[j][slot] = scan.open[j][slot];
                    }
                }
            }
        }
        scan
    }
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

/// The stretches of nodes each speed bound is the lowest point of, for a
/// path of `nodes`: (nodes a stretch, stretches).
fn stretches(nodes: usize) -> (usize, usize) {
    let bin = nodes.div_ceil(SPEED_BOUND_POINTS).max(1);
    (bin, nodes.div_ceil(bin))
}

/// The node of lowest velocity cap (x = λ̇², from the joints' velocity
/// limits at its tangent) in each stretch of [`speed_bounds`], the first of
/// equal ones. The time-optimal forward pass gathers them from the tangents
/// it has in hand; computing a tangent at every node for them alone was a
/// tenth of a long compile ([`LowestCaps::computed`] still does, for the
/// profiles without that pass).
#[derive(Debug, Clone)]
pub struct LowestCaps {
    bin: usize,
    lowest: Vec<Option<(usize, f64)>>,
    /// The stretch the last node offered is in, and its nodes.
    current: usize,
    nodes: Range<usize>,
}

/// Equal where every stretch has the same lowest node and cap, wherever
/// the passes that found them stopped.
impl PartialEq for LowestCaps {
    fn eq(&self, other: &Self) -> bool {
        (self.bin, &self.lowest) == (other.bin, &other.lowest)
    }
}

impl LowestCaps {
    /// None yet, for a path of `nodes`.
    pub fn new(nodes: usize) -> Self {
        let (bin, bins) = stretches(nodes);
        LowestCaps {
            bin,
            lowest: vec![None; bins],
            current: 0,
            nodes: 0..0,
        }
    }

    /// Every node's `velocity_cap(i)` of a path of `nodes`, on two threads
    /// for a long one.
    pub fn computed(nodes: usize, velocity_cap: impl Fn(usize) -> f64 + Sync) -> Self {
        let offer_all = |range: Range<usize>| {
            let mut lowest = LowestCaps::new(nodes);
            for i in range {
                lowest.offer(i, velocity_cap(i));
            }
            lowest
        };
        if nodes < PARALLEL_NODES {
            return offer_all(0..nodes);
        }
        let (a, b) =
            crate::halves::both(|| offer_all(0..nodes / 2), || offer_all(nodes / 2..nodes));
        a.merged(&b)
    }

    /// Node `i`'s cap: kept if lower than its stretch's so far (nodes come
    /// in order; one offered again changes nothing).
    #[inline]
    pub fn offer(&mut self, i: usize, cap: f64) {
        if !self.nodes.contains(&i) {
            self.current = i / self.bin;
            let start = self.current * self.bin;
            self.nodes = start..start + self.bin;
        }
        let Some(slot) = self.lowest.get_mut(self.current) else {
            return;
        };
        match slot {
            Some((_, low)) if cap.total_cmp(low).is_ge() => {}
            _ => *slot = Some((i, cap)),
        }
    }

    /// The lower of this and `other` in each stretch, the first node of equal ones.
    pub fn merged(mut self, other: &LowestCaps) -> Self {
        for (mine, theirs) in self.lowest.iter_mut().zip(&other.lowest) {
            if let Some((j, c)) = *theirs {
                match *mine {
                    Some((i, low)) if low.total_cmp(&c).then(i.cmp(&j)).is_le() => {}
                    _ => *mine = Some((j, c)),
                }
            }
        }
        self
    }
}

/// The velocity-limit curve (the `lowest` caps) and the
/// acceleration-feasible bound (the controllable set, when acceleration is
/// limited), thinned to at most `SPEED_BOUND_POINTS` (1000) by keeping the lowest
/// point of each stretch, so that every dip stays visible.
pub fn speed_bounds(
    path: &JointPath,
    lowest: &LowestCaps,
    feasible: Option<&[f64]>,
) -> Vec<SpeedBound> {
    let n = path.lambda.len();
    let (bin, bins) = stretches(n);
    let stretch = |b: usize| {
        let range = b * bin..((b + 1) * bin).min(n);
        let (low, cap) = lowest.lowest.get(b).copied().flatten()?;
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

    /// On a move long enough for two threads the excesses are those of one
    /// pass, in order: a velocity run across the middle is one run, an
    /// acceleration jump at the middle itself is found, and runs on either
    /// side stay apart.
    #[test]
    fn excesses_found_in_halves_are_those_of_one_pass() {
        let n = 2 * PARALLEL_CYCLES + 9;
        let middle = n / 2 + 1;
        let period = 1e-3;
        // Joint 1 at 1 rad/s, 1.5 rad/s over cycles middle-40..middle+30;
        // joint 2 still but for one step at the middle; joint 3 too fast early.
        let mut q = vec![[0.0; 3]; n];
        let mut theta = [0.0; 3];
        for (c, sample) in q.iter_mut().enumerate() {
            let c = c + 1;
            let fast = c + 40 >= middle && c < middle + 30;
            theta[0] += period * if fast { 1.5 } else { 1.0 };
            if c == middle {
                theta[1] += 1e-6;
            }
            theta[2] += period * if (100..200).contains(&c) { 2.0 } else { 0.1 };
            *sample = theta;
        }
        let samples = CycleSamples {
            lambda: (1..=n).map(|c| c as f64 * 1e-4).collect(),
            q,
        };
        let limits = MotionLimits {
            vmax: [1.2, 1.0, 1.0],
            amax: [Some(10.0), Some(0.5), None],
        };
        let all = |_| true;
        let halves = excesses(&[0.0; 3], &samples, period, &limits, all);
        let one = Scan::of(&[0.0; 3], &samples, period, &limits, &all, 1..n + 2).out;
        assert_eq!(halves, one);
        let velocity_runs = |j| {
            one.iter()
                .filter(|e| e.joint == j && e.bound == Bound::Velocity)
                .count()
        };
        assert_eq!((velocity_runs(1), velocity_runs(3)), (1, 1), "{one:?}");
        assert!(
            one.iter()
                .any(|e| e.joint == 2 && e.bound == Bound::Acceleration)
        );
    }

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
        let bounds = speed_bounds(&path, &LowestCaps::computed(n, cap), Some(&feasible));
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

    /// Caps offered by passes over pieces of the path, in any order of
    /// pieces and some nodes twice, merge into every node's in one pass:
    /// the first of equal lowest caps too.
    #[test]
    fn lowest_caps_offered_in_pieces_are_those_of_one_pass() {
        let n = 5 * SPEED_BOUND_POINTS + 3;
        let cap = |i: usize| ((i * 7919) % 13) as f64;
        let one = LowestCaps::computed(n, cap);
        let piece = |range: std::ops::Range<usize>| {
            let mut l = LowestCaps::new(n);
            range.for_each(|i| l.offer(i, cap(i)));
            l
        };
        let pieces = piece(n / 2..n)
            .merged(&piece(n / 3..n / 2 + 40))
            .merged(&piece(0..n / 3 + 1));
        assert_eq!(pieces.lowest, one.lowest);
        for (b, lowest) in one.lowest.iter().enumerate() {
            let range = b * one.bin..((b + 1) * one.bin).min(n);
            let first_lowest = range.min_by(|&i, &j| cap(i).total_cmp(&cap(j)));
            assert_eq!(lowest.map(|(i, _)| i), first_lowest, "stretch {b}");
        }
    }
}
