//! Time-optimal path parameterisation by reachability analysis (TOPP-RA,
//! Pham & Pham, IEEE T-RO 2018).
//!
//! Unknowns on the grid of path samples: x_i = λ̇² at node i and u_i = λ̈ on
//! the interval after it, with x_{i+1} = x_i + 2 Δ_i u_i. Joint j's
//! acceleration θ̈_j = θ'_j u + θ''_j x is bounded at both ends of every
//! interval: at its start with x_i, and at its end with x_{i+1} written in
//! (u_i, x_i) — toppra's "interpolation" discretisation. Bounding the start
//! alone (collocation) lets a fast stop on a tightly curved stretch, where
//! the centripetal θ''x falls quickly, exceed the limit inside the interval
//! (found by the random-path proptest: 4.7 rad/s² against 2.4). Every limit
//! is a half-plane in (u, x). The
//! backward pass computes the largest controllable x at each node (from which
//! the end can still be reached at rest); the forward pass then takes the
//! greatest admissible u at every step. With at most three joints each step
//! is a tiny 2-D linear programme, solved exactly by a Newton
//! search on the active constraints instead of a general LP solver.

use super::limits::IntervalBounds;
use super::retime::LowestCaps;
use crate::joint_path::{Derivatives, IntervalEnds, JointPath};
use crate::robot::MotionLimits;
use std::ops::Range;

/// One constraint α·u + β·x ≤ γ.
#[derive(Clone, Copy, Default)]
struct HalfPlane {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

/// At most 3 joints × 2 sides × 2 ends + 2 reachability sides.
const MAX_CONSTRAINTS: usize = 14;

/// The acceleration constraints of interval `i` at both its ends, each limit
/// times the interval's `scale` (≤ 1 where a retiming tightened it), plus
/// `x + 2Δu ∈ [lo, hi]`.
fn constraints(
    path: &JointPath,
    limits: &MotionLimits,
    ((s1, s2), (e1, e2)): (Derivatives, Derivatives),
    (i, scale): (usize, f64),
    next: (f64, f64),
    out: &mut [HalfPlane; MAX_CONSTRAINTS],
) -> usize {
    let delta = path.interval_length(i);
    let mut n = 0;
    for j in 0..3 {
        if let Some(a) = limits.amax[j].map(|a| a * scale) {
            // start: θ'u + θ''x; end: θ'u + θ''(x + 2Δu) = (θ' + 2Δθ'')u + θ''x
            let ends = [(s1[j], s2[j]), (e1[j] + 2.0 * delta * e2[j], e2[j])];
            for (alpha, beta) in ends {
                out[n] = HalfPlane {
                    alpha,
                    beta,
                    gamma: a,
                };
                out[n + 1] = HalfPlane {
                    alpha: -alpha,
                    beta: -beta,
                    gamma: a,
                };
                n += 2;
            }
        }
    }
    out[n] = HalfPlane {
        alpha: 2.0 * delta,
        beta: 1.0,
        gamma: next.1,
    };
    out[n + 1] = HalfPlane {
        alpha: -2.0 * delta,
        beta: -1.0,
        gamma: -next.0,
    };
    n + 2
}

/// The largest x in [0, cap] for which some u satisfies all `planes`.
///
/// At a given x the admissible u form an interval [L(x), U(x)]: L the largest
/// lower bound, U the smallest upper bound, each plane's bound linear in x.
/// f = L − U is convex and piecewise linear, and f(0) ≤ 0 (standing still is
/// always admissible), so the admissible x are [0, x*]. Newton's method from
/// x = cap on the active pieces falls monotonically onto x* in as many steps
/// as pieces it crosses — usually none or one — where eliminating u over every
/// pair of planes would cost 49 pairs per node.
fn largest_feasible_x(planes: &[HalfPlane], cap: f64) -> f64 {
    let mut x = cap;
    for p in planes.iter().filter(|p| p.alpha == 0.0) {
        // β x ≤ γ
        if p.beta > 0.0 {
            x = x.min(p.gamma / p.beta);
        } else if p.beta == 0.0 && p.gamma < 0.0 {
            return 0.0;
        }
    }
    let mut x = x.max(0.0);
    for _ in 0..64 {
        // The active lower and upper bound on u at x, and their planes. Each
        // bound is (γ − βx)/α, not γ/α − (β/α)x, and the step is Newton's on
        // f = L − U from those values: where a joint's θ' is near zero the
        // split terms are huge and their difference is rounding (fig3 at
        // 0.025 mm stopped where θ1' crosses zero).
        let (mut lower, mut upper) = (
            (f64::NEG_INFINITY, HalfPlane::default()),
            (f64::INFINITY, HalfPlane::default()),
        );
        for p in planes.iter().filter(|p| p.alpha != 0.0) {
            let v = (p.gamma - p.beta * x) / p.alpha;
            if p.alpha > 0.0 {
                if v < upper.0 {
                    upper = (v, *p);
                }
            } else if v > lower.0 {
                lower = (v, *p);
            }
        }
        let tolerance = 1e-12 * (1.0 + lower.0.abs().min(upper.0.abs()));
        if lower.0 <= upper.0 + tolerance {
            return x;
        }
        let (p, q) = (lower.1, upper.1);
        let slope = q.beta / q.alpha - p.beta / p.alpha;
        // A non-increasing f above zero at x > 0 would contradict f(0) ≤ 0:
        // only rounding gets here, and standing still is the safe answer.
        if !(slope > 0.0) {
            return 0.0;
        }
        // On a steep piece x* can be closer to x than x's last digit: then
        // one step down is the step.
        let next = (x - (lower.0 - upper.0) / slope).min(x.next_down());
        x = next.max(0.0);
    }
    x
}

/// The largest u the planes allow at a given x.
fn max_u(planes: &[HalfPlane], x: f64) -> f64 {
    planes
        .iter()
        .filter(|p| p.alpha > 0.0)
        .map(|p| (p.gamma - p.beta * x) / p.alpha)
        .fold(f64::INFINITY, f64::min)
}

/// The time-optimal motion on a grid: x = λ̇² at every node, and the largest
/// x at each node from which the end (and every corner) can still be reached
/// at rest (the controllable set, the acceleration-feasible bound). Kept so
/// that a retiming can re-solve only the stretch it changed
/// ([`TimeOptimal::resolve`]). The joints' derivatives are recomputed from
/// the samples at every step rather than stored: 96 bytes an interval, half
/// the planner's memory on a long path.
#[derive(Debug, Clone, PartialEq)]
pub struct TimeOptimal {
    pub x: Vec<f64>,
    pub controllable: Vec<f64>,
    /// The lowest velocity caps for the plot's speed bounds, which the
    /// forward pass of [`time_optimal`] gathers on its way.
    pub lowest_caps: Option<LowestCaps>,
}

/// `cap` with the nodes where the motion must be at rest set to zero: both
/// ends, and every corner (a kink in joint space needs an infinite
/// acceleration at any speed but zero).
pub fn with_stops(path: &JointPath, mut cap: Vec<f64>) -> Vec<f64> {
    let n = path.intervals();
    cap[0] = 0.0;
    cap[n] = 0.0;
    for &i in &path.corners {
        cap[i] = 0.0;
    }
    cap
}

/// The bound on x = λ̇² at every node that a time-optimal motion keeps under.
#[derive(Debug, Clone, PartialEq)]
pub enum Caps {
    /// Given per node, the stops already zero ([`with_stops`]).
    Given(Vec<f64>),
    /// The joints' velocity limits at each node's own tangent (collocated,
    /// as [`IntervalBounds::collocated_node_bound`]), zero at the stops,
    /// times `lowered` where a retiming lowered them (empty until then: 1
    /// everywhere). Each pass computes them from the tangent it has in hand
    /// at the node, where storing them cost 8 bytes a sample.
    VelocityLimits { lowered: Vec<f64> },
}

impl Caps {
    /// The cap at node `i` (not the last), whose tangent is `slope`.
    fn at(&self, path: &JointPath, limits: &MotionLimits, i: usize, slope: &[f64; 3]) -> f64 {
        match self {
            Caps::Given(cap) => cap[i],
            Caps::VelocityLimits { lowered } => {
                if i == 0 || path.is_corner(i) {
                    return 0.0;
                }
                let bound = IntervalBounds::velocity_bound(limits, slope);
                bound * lowered.get(i).copied().unwrap_or(1.0)
            }
        }
    }

    /// Multiplies the caps of `nodes` by `factor` (of `path`'s nodes).
    pub fn lower(&mut self, path: &JointPath, nodes: std::ops::RangeInclusive<usize>, factor: f64) {
        let cap = match self {
            Caps::Given(cap) => cap,
            Caps::VelocityLimits { lowered } => {
                if lowered.is_empty() {
                    *lowered = vec![1.0; path.lambda.len()];
                }
                lowered
            }
        };
        for x in &mut cap[nodes] {
            *x *= factor;
        }
    }
}

/// The time-optimal rest-to-rest motion under the velocity bound `cap` and
/// the joint acceleration limits, scaled per interval by `scale` (1
/// everywhere but where a retiming tightened them; empty: 1 everywhere).
pub fn time_optimal(
    path: &JointPath,
    cap: &Caps,
    limits: &MotionLimits,
    scale: &[f64],
) -> TimeOptimal {
    let n = path.intervals();
    let mut t = TimeOptimal {
        x: vec![0.0; n + 1],
        controllable: vec![0.0; n + 1],
        lowest_caps: None,
    };
    match split_node(path, n) {
        Some(m) => t.solve_in_halves(path, cap, limits, scale, m),
        None => t.solve_in_one_pass(path, cap, limits, scale),
    }
    t
}

/// Intervals from which a time-optimal solve is split between two threads.
const PARALLEL_INTERVALS: usize = 40_000;

/// Where a long path's solve is split: the corner nearest its middle if one
/// lies between its second and third quarter (the motion is at rest there
/// whatever lies on either side, so each half's guess is exact), else its
/// middle node.
fn split_node(path: &JointPath, n: usize) -> Option<usize> {
    if n < PARALLEL_INTERVALS {
        return None;
    }
    let corner = path
        .corners
        .iter()
        .copied()
        .filter(|&c| c > n / 4 && c < 3 * n / 4)
        .min_by_key(|&c| c.abs_diff(n / 2));
    Some(corner.unwrap_or(n / 2))
}

impl TimeOptimal {
    /// Solves on this thread: the backward pass over the whole path, then
    /// the forward pass.
    fn solve_in_one_pass(
        &mut self,
        path: &JointPath,
        cap: &Caps,
        limits: &MotionLimits,
        scale: &[f64],
    ) {
        let n = path.intervals();
        let mut lowest = LowestCaps::new(n + 1);
        let mut w = self.window();
        w.backward(path, cap, limits, scale, 0..n, None);
        w.forward(path, limits, scale, 0..n, None, Keep::lowest(&mut lowest));
        self.lowest_caps = Some(lowest);
    }

    /// Solves on two threads, split at node `m`, with the same numbers as
    /// one pass. The backward pass below `m` needs the controllable set at
    /// `m`, which the pass above computes last; the forward pass above `m`
    /// needs x at `m`, which the pass below computes last. So the half below
    /// starts its backward pass from no bound at `m`, and the half above its
    /// forward pass from the largest x that can be there (the controllable
    /// set); once the other half is done, the guessed stretch is solved again
    /// from the true value until it meets what it computed from the guess:
    /// from equal values on, a pass computes the same numbers. They meet
    /// wherever the bound that holds does not come from the neighbour (a
    /// velocity cap, a tight curve), so that second solve is usually a few
    /// intervals; at a corner the guesses are exact (rest) and it is one. At
    /// worst it is the whole half again: the one-thread cost.
    fn solve_in_halves(
        &mut self,
        path: &JointPath,
        cap: &Caps,
        limits: &MotionLimits,
        scale: &[f64],
        m: usize,
    ) {
        let n = path.intervals();
        let at_rest = path.is_corner(m);
        self.controllable[m] = if at_rest { 0.0 } else { f64::INFINITY };
        self.halves(m, |low, high| {
            crate::halves::both(
                || low.backward(path, cap, limits, scale, 0..m, None),
                || high.backward(path, cap, limits, scale, m + 1..n, None),
            );
        });
        self.window()
            .backward(path, cap, limits, scale, 0..m + 1, Some(m));
        self.x[m] = self.controllable[m];
        let (mut below, mut above, mut between) = (
            LowestCaps::new(n + 1),
            LowestCaps::new(n + 1),
            LowestCaps::new(n + 1),
        );
        self.halves(m, |low, high| {
            crate::halves::both(
                || {
                    low.forward(
                        path,
                        limits,
                        scale,
                        0..m - 1,
                        None,
                        Keep::lowest(&mut below),
                    )
                },
                || high.forward(path, limits, scale, m..n, None, Keep::lowest(&mut above)),
            );
        });
        self.window().forward(
            path,
            limits,
            scale,
            m - 1..n,
            Some(m),
            Keep::lowest(&mut between),
        );
        self.lowest_caps = Some(below.merged(&above).merged(&between));
    }

    /// The solution as two windows split at node `m`: below, x of nodes
    /// `..m` and the controllable sets of `..=m`; above, x of `m..` and the
    /// controllable sets of `m + 1..`. What each half reads at `m` is its
    /// own: the guess it starts from.
    fn halves(&mut self, m: usize, work: impl FnOnce(&mut Window<'_>, &mut Window<'_>)) {
        let (x_low, x_high) = self.x.split_at_mut(m);
        let (k_low, k_high) = self.controllable.split_at_mut(m + 1);
        work(
            &mut Window::new(0, x_low, 0, k_low),
            &mut Window::new(m, x_high, m + 1, k_high),
        );
    }
}

/// The x and controllable sets of the nodes a pass works on: x of nodes
/// `x_first..`, the controllable sets of nodes `k_first..` (a stretch solved
/// on its own thread owns its part of each).
struct Window<'a> {
    x_first: usize,
    x: &'a mut [f64],
    k_first: usize,
    controllable: &'a mut [f64],
}

/// The values of x a [`TimeOptimal::resolve`] overwrote, from node `first`
/// on: what puts the solution back as it was when the new one cannot be
/// used, without a copy of the whole solution beforehand.
pub struct Overwritten {
    first: usize,
    old: Vec<f64>,
}

impl Overwritten {
    /// Puts the overwritten values back into `x`.
    pub fn restore(&self, x: &mut [f64]) {
        x[self.first..self.first + self.old.len()].copy_from_slice(&self.old);
    }
}

impl TimeOptimal {
    /// The whole solution as one window.
    fn window(&mut self) -> Window<'_> {
        Window::new(0, &mut self.x, 0, &mut self.controllable)
    }

    /// Solves again after `cap` or `scale` changed on intervals
    /// `first..=last` only. Below them the controllable sets change only
    /// until a node's set comes out as before, and after them the forward
    /// pass rejoins the old motion at the first node where it meets it
    /// again: both passes stop there, since from equal inputs the rest is
    /// the same. A local retiming then costs its stretch, not the path.
    /// Returns the values of x it overwrote.
    pub fn resolve(
        &mut self,
        path: &JointPath,
        cap: &Caps,
        limits: &MotionLimits,
        scale: &[f64],
        (first, last): (usize, usize),
    ) -> Overwritten {
        let n = path.intervals();
        let mut w = self.window();
        let changed_from = w.backward(path, cap, limits, scale, 0..(last + 2).min(n), Some(first));
        let from = changed_from.saturating_sub(1);
        let mut overwritten = Overwritten {
            first: from + 1,
            old: Vec::new(),
        };
        w.forward(
            path,
            limits,
            scale,
            from..n,
            Some(last + 1),
            Keep {
                overwritten: Some(&mut overwritten.old),
                lowest_caps: None,
            },
        );
        overwritten
    }
}

/// What a forward pass keeps besides x: the values it overwrites, in order
/// ([`Overwritten`]), and the lowest velocity caps it passes.
#[derive(Default)]
struct Keep<'k> {
    overwritten: Option<&'k mut Vec<f64>>,
    lowest_caps: Option<&'k mut LowestCaps>,
}

impl<'k> Keep<'k> {
    fn lowest(lowest: &'k mut LowestCaps) -> Self {
        Keep {
            lowest_caps: Some(lowest),
            ..Keep::default()
        }
    }
}

impl<'a> Window<'a> {
    fn new(x_first: usize, x: &'a mut [f64], k_first: usize, controllable: &'a mut [f64]) -> Self {
        Window {
            x_first,
            x,
            k_first,
            controllable,
        }
    }

    fn x(&mut self, i: usize) -> &mut f64 {
        &mut self.x[i - self.x_first]
    }

    fn controllable(&mut self, i: usize) -> &mut f64 {
        &mut self.controllable[i - self.k_first]
    }

    /// Controllable sets of the starts of `intervals`, from the last down
    /// (that of the node after them as it is: 0 at the end, rest there).
    /// With `settle_below = Some(a)`, stops below node `a` at the first node
    /// whose set is unchanged. Returns the lowest node recomputed.
    fn backward(
        &mut self,
        path: &JointPath,
        cap: &Caps,
        limits: &MotionLimits,
        scale: &[f64],
        intervals: Range<usize>,
        settle_below: Option<usize>,
    ) -> usize {
        let mut planes = [HalfPlane::default(); MAX_CONSTRAINTS];
        let mut ends_of = IntervalEnds::new(path);
        let bottom = intervals.start;
        for i in intervals.rev() {
            let ends = ends_of.of(i);
            let cap = cap.at(path, limits, i, &ends.0.0);
            let m = self.interval_planes(path, limits, scale, (i, ends), &mut planes);
            let new = largest_feasible_x(&planes[..m], cap);
            if settle_below.is_some_and(|a| i < a) && new == *self.controllable(i) {
                return i + 1;
            }
            *self.controllable(i) = new;
        }
        bottom
    }

    /// The greatest admissible acceleration over `intervals`, from the
    /// first's start on, staying controllable. With `rejoin_after =
    /// Some(b)`, stops after node `b` at the first node where the motion is
    /// as before. Keeps what `keep` asks for on the way.
    fn forward(
        &mut self,
        path: &JointPath,
        limits: &MotionLimits,
        scale: &[f64],
        intervals: Range<usize>,
        rejoin_after: Option<usize>,
        mut keep: Keep<'_>,
    ) {
        let mut planes = [HalfPlane::default(); MAX_CONSTRAINTS];
        let mut ends_of = IntervalEnds::new(path);
        let last = path.intervals().saturating_sub(1);
        for i in intervals {
            let ends = ends_of.of(i);
            if let Some(lowest) = keep.lowest_caps.as_deref_mut() {
                let bound = |slope| IntervalBounds::velocity_bound(limits, slope);
                lowest.offer(i, bound(&ends.0.0));
                if i == last {
                    lowest.offer(i + 1, bound(&ends.1.0));
                }
            }
            let m = self.interval_planes(path, limits, scale, (i, ends), &mut planes);
            let x = *self.x(i);
            let u = max_u(&planes[..m], x);
            let next = x + 2.0 * path.interval_length(i) * u;
            let next = next.clamp(0.0, *self.controllable(i + 1));
            if rejoin_after.is_some_and(|b| i + 1 > b) && next == *self.x(i + 1) {
                return;
            }
            if let Some(old) = keep.overwritten.as_deref_mut() {
                old.push(*self.x(i + 1));
            }
            *self.x(i + 1) = next;
        }
    }

    /// The constraints of interval `i` with its `ends`, ending inside the
    /// next node's controllable set.
    fn interval_planes(
        &mut self,
        path: &JointPath,
        limits: &MotionLimits,
        scale: &[f64],
        (i, ends): (usize, (Derivatives, Derivatives)),
        planes: &mut [HalfPlane; MAX_CONSTRAINTS],
    ) -> usize {
        let next = (0.0, *self.controllable(i + 1));
        constraints(
            path,
            limits,
            ends,
            (i, scale.get(i).copied().unwrap_or(1.0)),
            next,
            planes,
        )
    }
}

/// The controllable sets alone (the backward pass) under `cap` (stops
/// zero) and the (scaled) acceleration limits.
pub fn controllable(
    path: &JointPath,
    cap: &Caps,
    limits: &MotionLimits,
    scale: &[f64],
) -> Vec<f64> {
    let n = path.intervals();
    let mut t = TimeOptimal {
        x: Vec::new(),
        controllable: vec![0.0; n + 1],
        lowest_caps: None,
    };
    t.window().backward(path, cap, limits, scale, 0..n, None);
    t.controllable
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::{fig3_path, paper_robot};
    use crate::robot::{MotionLimits, Robot};

    /// The joints' limits of these tests: 0.5 rad/s and 1 rad/s².
    const AT_THE_LIMITS: MotionLimits = MotionLimits {
        vmax: [0.5; 3],
        amax: [Some(1.0); 3],
    };

    /// fig3 sampled at 0.5 rad/s and 1 rad/s², with its caps and stops.
    fn fig3_at_the_limits() -> (JointPath, MotionLimits, Caps) {
        let robot = Robot {
            limits: AT_THE_LIMITS,
            ..paper_robot()
        };
        let jp = JointPath::sample(&robot, &fig3_path().unwrap(), &robot.home).unwrap();
        let bounds = IntervalBounds::collocated_node_bounds(&jp, &robot.limits);
        let cap = Caps::Given(with_stops(&jp, bounds));
        (jp, robot.limits, cap)
    }

    /// A local re-solve gives exactly what a whole solve with the same
    /// inputs gives, for a tightened stretch anywhere on the path.
    #[test]
    fn resolve_equals_a_whole_solve() {
        let (jp, limits, cap) = fig3_at_the_limits();
        let limits = &limits;
        let n = jp.intervals();
        for (first, last, factor) in [(10, 14, 0.9), (n / 2, n / 2 + 3, 0.7), (n - 6, n - 1, 0.95)]
        {
            let mut scale = vec![1.0; n];
            let mut local = time_optimal(&jp, &cap, limits, &scale);
            for k in first..=last {
                scale[k] *= factor;
            }
            local.resolve(&jp, &cap, limits, &scale, (first, last));
            let whole = time_optimal(&jp, &cap, limits, &scale);
            assert_eq!(local.x, whole.x, "stretch {first}..={last}");
            assert_eq!(local.controllable, whole.controllable);
        }
    }

    /// Stretches tightened at once and re-solved one by one (as a retiming
    /// of excesses far apart does) give exactly the whole solve.
    #[test]
    fn resolving_disjoint_stretches_one_by_one_equals_a_whole_solve() {
        let (jp, limits, cap) = fig3_at_the_limits();
        let limits = &limits;
        let n = jp.intervals();
        let stretches = [(n / 5, n / 5 + 4), (n / 2, n / 2 + 2), (n - 9, n - 3)];
        let mut scale = vec![1.0; n];
        let mut local = time_optimal(&jp, &cap, limits, &scale);
        for &(first, last) in &stretches {
            for k in first..=last {
                scale[k] *= 0.8;
            }
        }
        for &range in &stretches {
            local.resolve(&jp, &cap, limits, &scale, range);
        }
        let whole = time_optimal(&jp, &cap, limits, &scale);
        assert_eq!(local.x, whole.x);
        assert_eq!(local.controllable, whole.controllable);
    }

    /// Caps computed as the passes reach each node are the stored
    /// collocated velocity bounds with their stops, to the bit; and a
    /// lowered stretch lowers both alike.
    #[test]
    fn velocity_caps_on_the_fly_equal_the_stored_ones() {
        let (jp, limits, mut stored) = fig3_at_the_limits();
        let mut on_the_fly = Caps::VelocityLimits {
            lowered: Vec::new(),
        };
        for _ in 0..2 {
            let a = time_optimal(&jp, &stored, &limits, &[]);
            let b = time_optimal(&jp, &on_the_fly, &limits, &[]);
            assert_eq!(a, b);
            let n = jp.intervals();
            stored.lower(&jp, n / 2..=n / 2 + 3, 0.5);
            on_the_fly.lower(&jp, n / 2..=n / 2 + 3, 0.5);
        }
    }

    /// A long path with corners is solved on two threads, split at the
    /// corner nearest its middle: the same numbers as one pass.
    #[test]
    fn a_solve_split_at_a_stop_is_the_solve_in_one_pass() {
        let robot = Robot {
            limits: AT_THE_LIMITS,
            resolution: 0.05e-3,
            ..paper_robot()
        };
        let mut b = crate::geometry::PathBuilder::new(crate::reference::planar_mm(350.0, 100.0));
        for i in 0..5 {
            let y = if i % 2 == 0 { 750.0 } else { 350.0 };
            b.line_to(crate::reference::planar_mm(y, 100.0 + i as f64))
                .unwrap();
        }
        let jp = JointPath::sample(&robot, &b.build().unwrap(), &robot.home).unwrap();
        let n = jp.intervals();
        assert!(jp.is_corner(split_node(&jp, n).unwrap()), "{n} intervals");
        let split = time_optimal(&jp, &VELOCITY_CAPS, &robot.limits, &[]);
        assert_eq!(split, in_one_pass(&jp, &robot.limits));
        assert!(split.x.iter().filter(|&&x| x > 0.0).count() > n / 2);
        // The lowest caps its passes gathered are every node's.
        let every_node = LowestCaps::computed(n + 1, |i| {
            IntervalBounds::collocated_node_bound(&jp, &robot.limits, i)
        });
        assert_eq!(split.lowest_caps, Some(every_node));
    }

    const VELOCITY_CAPS: Caps = Caps::VelocityLimits {
        lowered: Vec::new(),
    };

    /// The solve on one thread, backward then forward over the whole path.
    fn in_one_pass(jp: &JointPath, limits: &MotionLimits) -> TimeOptimal {
        let n = jp.intervals();
        let mut one = TimeOptimal {
            x: vec![0.0; n + 1],
            controllable: vec![0.0; n + 1],
            lowest_caps: None,
        };
        one.solve_in_one_pass(jp, &VELOCITY_CAPS, limits, &[]);
        one
    }

    /// A long path with no corner near its middle is split there all the
    /// same, each half starting from a guess at the split: the same numbers
    /// as one pass, with the split where the motion cruises at its velocity
    /// limit, where it slows for a bend, and on the bend's blend arc.
    #[test]
    fn a_solve_split_between_corners_is_the_solve_in_one_pass() {
        let mm = crate::reference::planar_mm;
        // (where the first line ends, the second's length): the middle of
        // the path lies 100 mm before the bend, 5 mm before it, on its arc.
        for (bend, rise) in [(650.0, 100.0), (460.0, 100.0), (450.0, 100.0)] {
            let mut b = crate::geometry::PathBuilder::new(mm(350.0, 100.0));
            b.line_to(mm(bend, 100.0)).unwrap();
            b.line_to(mm(bend, 100.0 + rise)).unwrap();
            let blended = crate::geometry::blend(&b.build().unwrap(), 1e-3).unwrap();
            let robot = Robot {
                limits: AT_THE_LIMITS,
                resolution: blended.path.length() / 45_000.0,
                ..paper_robot()
            };
            let jp = JointPath::sample(&robot, &blended.path, &robot.home).unwrap();
            let n = jp.intervals();
            assert!(jp.corners.is_empty());
            assert_eq!(split_node(&jp, n), Some(n / 2));
            let split = time_optimal(&jp, &VELOCITY_CAPS, &robot.limits, &[]);
            assert_eq!(split, in_one_pass(&jp, &robot.limits), "bend at {bend} mm");
        }
    }

    /// What a re-solve overwrote puts the solution back bit for bit: the
    /// time law a retiming that cannot be used leaves as it was.
    #[test]
    fn a_resolve_can_be_undone() {
        let (jp, limits, cap) = fig3_at_the_limits();
        let n = jp.intervals();
        let before = time_optimal(&jp, &cap, &limits, &[]);
        let mut t = before.clone();
        let mut scale = vec![1.0; n];
        // The first millimetres, where the motion accelerates from rest.
        let stretch = (1, 5);
        for k in &mut scale[stretch.0..=stretch.1] {
            *k *= 0.5;
        }
        let overwritten = t.resolve(&jp, &cap, &limits, &scale, stretch);
        assert_ne!(t.x, before.x);
        overwritten.restore(&mut t.x);
        assert_eq!(t.x, before.x);
    }

    /// A joint whose θ' is all but zero at a node bounds x alone (θ''x ≤ a);
    /// its plane's u-bound is huge on both sides of x = γ/β. The largest
    /// feasible x is that bound, not a stop: fig3 at 0.025 mm, where θ1'
    /// crosses zero at a sample, stopped there (5.28 s against toppra's 5.00).
    #[test]
    fn a_near_zero_slope_bounds_x_without_stopping() {
        for alpha in [1e-9, -1e-9, 1e-13, 3e-16] {
            let planes = [
                HalfPlane {
                    alpha,
                    beta: 50.0,
                    gamma: 1.0,
                },
                HalfPlane {
                    alpha: -alpha,
                    beta: -50.0,
                    gamma: 1.0,
                },
                HalfPlane {
                    alpha: 2.3,
                    beta: 78.0,
                    gamma: 1.0,
                },
                HalfPlane {
                    alpha: -2.3,
                    beta: -78.0,
                    gamma: 1.0,
                },
            ];
            let x = largest_feasible_x(&planes, 1.0);
            assert!((x - 1.0 / 50.0).abs() < 1e-9, "α {alpha}: x {x}");
        }
    }
}
