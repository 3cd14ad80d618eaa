//! A path sampled in joint space: the inverse kinematics of every sample.
//!
//! The planners work on this, never on the geometry. Between two samples the
//! joints follow a cubic through them with the tangents of
//! [`JointPath::slope_on`]; the DDA instants are sampled on it, and the
//! planners bound its θ' and θ'' ([`JointPath::interval_ends`]).

use crate::error::Located;
use crate::geometry::{Path, Point};
use crate::halves;
use crate::kinematics::KinematicsError;
use crate::robot::{Choice, Robot, Workspace};
use std::ops::Range;

/// (dθ/dλ, d²θ/dλ²) of the three joints at a sample.
pub type Derivatives = ([f64; 3], [f64; 3]);

/// dθ/dλ at each sample of a window of m + 1 equally spaced samples
/// (m = 1…4; row: the sample's place in the window) from the polynomial
/// through them: weights over a common denominator (times the spacing).
type Stencil = ([[f64; 5]; 5], f64);
const SLOPE_STENCILS: [Stencil; 4] = [
    (
        [
            [-1.0, 1.0, 0.0, 0.0, 0.0],
            [-1.0, 1.0, 0.0, 0.0, 0.0],
            [0.0; 5],
            [0.0; 5],
            [0.0; 5],
        ],
        1.0,
    ),
    (
        [
            [-3.0, 4.0, -1.0, 0.0, 0.0],
            [-1.0, 0.0, 1.0, 0.0, 0.0],
            [1.0, -4.0, 3.0, 0.0, 0.0],
            [0.0; 5],
            [0.0; 5],
        ],
        2.0,
    ),
    (
        [
            [-11.0, 18.0, -9.0, 2.0, 0.0],
            [-2.0, -3.0, 6.0, -1.0, 0.0],
            [1.0, -6.0, 3.0, 2.0, 0.0],
            [-2.0, 9.0, -18.0, 11.0, 0.0],
            [0.0; 5],
        ],
        6.0,
    ),
    (
        [
            [-25.0, 48.0, -36.0, 16.0, -3.0],
            [-3.0, -10.0, 18.0, -6.0, 1.0],
            [1.0, -8.0, 0.0, 8.0, -1.0],
            [-1.0, 6.0, -18.0, 10.0, 3.0],
            [3.0, -16.0, 36.0, -48.0, 25.0],
        ],
        12.0,
    ),
];

/// Joint angles θ1–θ3 at samples along a path.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointPath {
    /// Arc length of each sample, metres, strictly increasing from 0.
    pub lambda: Vec<f64>,
    /// θ1–θ3 at each sample, radians.
    pub q: Vec<[f64; 3]>,
    /// Segment each sample lies on ([`Self::segment_of`]). 32 bits: a path
    /// has fewer segments than samples, which are at most 10⁸, and 4 bytes
    /// a sample count on a long move, where the whole joint path is held.
    pub segment: Vec<u32>,
    /// Samples at a corner of the path (a tangent break): the joint path has
    /// a kink there, which an acceleration-limited motion can only pass at rest.
    pub corners: Vec<usize>,
}

impl JointPath {
    /// Number of intervals between samples.
    pub fn intervals(&self) -> usize {
        self.lambda.len().saturating_sub(1)
    }

    /// Length of interval `k`, metres.
    pub fn interval_length(&self, k: usize) -> f64 {
        self.lambda[k + 1] - self.lambda[k]
    }

    /// Joint motion over interval `k`, radians.
    pub fn delta(&self, k: usize) -> [f64; 3] {
        let (a, b) = (self.q[k], self.q[k + 1]);
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]]
    }

    /// dθ/dλ on interval `k`, rad/m.
    pub fn slope(&self, k: usize) -> [f64; 3] {
        let d = self.delta(k);
        let l = self.interval_length(k);
        [d[0] / l, d[1] / l, d[2] / l]
    }

    /// dθ/dλ and d²θ/dλ² at sample `i`: the slope of [`Self::slope_on`]
    /// and θ'' from the slopes of the neighbouring intervals (second-order
    /// accurate on a non-uniform grid; at the ends that of the nearest inner
    /// sample).
    pub fn derivatives_at(&self, i: usize) -> Derivatives {
        let n = self.intervals();
        if n == 0 {
            return ([0.0; 3], [0.0; 3]);
        }
        let first = self.tangent(i);
        if n == 1 {
            return (first, [0.0; 3]);
        }
        let inner = i.clamp(1, n - 1);
        let (h0, h1) = (self.interval_length(inner - 1), self.interval_length(inner));
        let (s0, s1) = (self.slope(inner - 1), self.slope(inner));
        (first, [0, 1, 2].map(|j| 2.0 * (s1[j] - s0[j]) / (h0 + h1)))
    }

    /// dθ/dλ at sample `i`: [`Self::slope_on`] the segment of the interval
    /// after it (before it at the end). Zero on a path of one sample.
    pub fn tangent(&self, i: usize) -> [f64; 3] {
        match self.intervals() {
            0 => [0.0; 3],
            n => self.slope_on(i, self.segment[i.min(n - 1)]),
        }
    }

    /// dθ/dλ on each side of sample `i` where the joint path is not smooth
    /// there: both sides of a corner, the inner side of an end, each that
    /// side's own [`Self::slope_on`]. Empty at a smooth inner sample, where
    /// [`Self::derivatives_at`] holds.
    pub fn one_sided_derivatives(&self, i: usize) -> Vec<[f64; 3]> {
        let n = self.intervals();
        if n == 0 || (i != 0 && i != n && !self.is_corner(i)) {
            return Vec::new();
        }
        let before = (i > 0).then(|| self.slope_on(i, self.segment[i - 1]));
        let after = (i < n).then(|| self.slope_on(i, self.segment[i]));
        before.into_iter().chain(after).collect()
    }

    /// The index of the path segment sample `i` lies on.
    pub fn segment_of(&self, i: usize) -> usize {
        self.segment[i] as usize
    }

    /// Whether sample `i` is where one segment meets the next: the path's
    /// curvature (and so θ'') may jump there, even where its tangent does not.
    pub fn is_boundary(&self, i: usize) -> bool {
        i > 0 && i < self.segment.len() && self.segment[i] != self.segment[i - 1]
    }

    /// Whether sample `i` is a corner ([`Self::corners`]).
    pub fn is_corner(&self, i: usize) -> bool {
        self.corners.binary_search(&i).is_ok()
    }

    /// Whether sample `j` lies on segment `s`: its own, or the end of `s`
    /// where the next one begins.
    fn on_segment(&self, j: usize, s: u32) -> bool {
        self.segment[j] == s || (j > 0 && self.segment[j - 1] == s)
    }

    /// dθ/dλ at sample `i` along segment `s` (one it begins, ends or lies
    /// on): the derivative of the polynomial through the five samples of
    /// `s` nearest to it (all of them on a shorter segment), one-sided at
    /// the segment's ends. A stencil never reaches across a boundary, where
    /// the joints' curvature may jump. Any spacing is exact for polynomials
    /// of degree four (a goto's nodes are not equally spaced).
    ///
    /// These are the tangents of the cubic the DDA instants follow
    /// ([`Self::interpolate`]), so their accuracy is that of its θ'' at the
    /// samples. With the central difference of two slopes (error h²θ'''/6)
    /// the cubic's θ'' jumped by about 2hθ''' at every sample, 15 % of θ''
    /// on a 3 mm blend arc sampled at 0.5 mm: the planner either ignored
    /// that and then retimed many rounds at the DDA instants, or paid for it
    /// in time. With O(h⁴) tangents the jump is O(h²).
    pub fn slope_on(&self, i: usize, s: u32) -> [f64; 3] {
        let last = self.intervals();
        // Most samples: two on each side on `s`, equally spaced (the
        // central stencil; the general weights below are three times dearer).
        if i >= 2 && i + 2 <= last && self.segment[i - 2] == s && self.segment[i + 1] == s {
            let l = &self.lambda;
            let h = (l[i + 2] - l[i - 2]) / 4.0;
            if equally_spaced(l, i - 2..i + 2, h) {
                let (q, scale) = (&self.q, 1.0 / (12.0 * h));
                let mut slope = [0.0; 3];
                for (j, d) in slope.iter_mut().enumerate() {
                    *d = (8.0 * (q[i + 1][j] - q[i - 1][j]) - (q[i + 2][j] - q[i - 2][j])) * scale;
                }
                return slope;
            }
        }
        let mut lo = i;
        while lo + 4 > i && lo > 0 && self.segment[lo - 1] == s {
            lo -= 1;
        }
        let mut hi = i;
        while hi < i + 4 && hi < last && self.on_segment(hi + 1, s) {
            hi += 1;
        }
        let a = i
            .saturating_sub(2)
            .max(lo)
            .min(hi.saturating_sub(4).max(lo));
        let b = (a + 4).min(hi);
        let (l, q) = (&self.lambda, &self.q);
        let h = (l[b] - l[a]) / (b - a).max(1) as f64;
        let mut slope = [0.0; 3];
        if b > a && equally_spaced(l, a..b, h) {
            let (rows, denominator) = &SLOPE_STENCILS[b - a - 1];
            // Differences from θ_i: the weights sum to zero, so a joint
            // that does not move gets exactly zero, not rounding noise.
            for (t, w) in (a..=b).zip(rows[i - a]) {
                for j in 0..3 {
                    slope[j] += w * (q[t][j] - q[i][j]) / (denominator * h);
                }
            }
            return slope;
        }
        unequal_slope(l, q, i, a..=b)
    }

    /// (θ', θ'') at the start and at the end of interval `k`, of the cubic
    /// the DDA instants follow on it ([`Self::interpolate`]): the planners
    /// bound exactly what the card is sent at the samples. The tangents are
    /// those of the interval's own segment, so where segments meet (a
    /// corner, or a jump in curvature) each side keeps its own.
    pub fn interval_ends(&self, k: usize) -> (Derivatives, Derivatives) {
        let s = self.segment[k];
        self.ends_with_tangents(k, self.slope_on(k, s), self.slope_on(k + 1, s))
    }

    /// [`Self::interval_ends`] of interval `k` from its tangents at both ends.
    fn ends_with_tangents(
        &self,
        k: usize,
        ma: [f64; 3],
        mb: [f64; 3],
    ) -> (Derivatives, Derivatives) {
        let (a, b) = (self.q[k], self.q[k + 1]);
        let h = self.interval_length(k);
        let (mut start, mut end) = ([0.0; 3], [0.0; 3]);
        for j in 0..3 {
            let chord = (b[j] - a[j]) / h;
            start[j] = (6.0 * chord - 4.0 * ma[j] - 2.0 * mb[j]) / h;
            end[j] = (2.0 * ma[j] + 4.0 * mb[j] - 6.0 * chord) / h;
        }
        ((ma, start), (mb, end))
    }

    /// θ at fraction `f` ∈ [0, 1] of interval `k`: the cubic Hermite curve
    /// through its end samples with their tangents (each side's own at a
    /// corner or where segments meet). The chord between samples is off the
    /// true joint path by h²θ''/8, which a DDA cycle's second difference
    /// divides by T²: enough to exceed an acceleration limit by 0.5 % on a
    /// circle at 0.5 mm. The cubic is off by O(h⁴) and keeps the samples.
    pub fn interpolate(&self, k: usize, f: f64) -> [f64; 3] {
        let (a, b) = (self.q[k], self.q[k + 1]);
        let h = self.interval_length(k);
        let seg = self.segment[k];
        let (ma, mb) = (self.slope_on(k, seg), self.slope_on(k + 1, seg));
        let (f2, f3) = (f * f, f * f * f);
        let (h00, h10, h01, h11) = (
            2.0 * f3 - 3.0 * f2 + 1.0,
            f3 - 2.0 * f2 + f,
            3.0 * f2 - 2.0 * f3,
            f3 - f2,
        );
        [0, 1, 2].map(|j| h00 * a[j] + h10 * h * ma[j] + h01 * b[j] + h11 * h * mb[j])
    }

    /// Total path length, metres.
    pub fn length(&self) -> f64 {
        self.lambda.last().copied().unwrap_or(0.0)
    }

    /// Samples `path` at `robot.resolution` and solves the inverse kinematics
    /// at every sample, starting the configuration choice from `start`.
    ///
    /// Where the configuration is fixed, so that no sample's solution
    /// depends on the one before, a long path's second half is solved on a
    /// second thread: the inverse kinematics were a quarter of a long
    /// compile (issue 14's throughput).
    pub fn sample(robot: &Robot, path: &Path, start: &[f64; 3]) -> Result<JointPath, Located> {
        let count = path.sample_count(robot.resolution).map_err(Located::from)?;
        let mut out = JointPath::zeroed(count);
        let solved = if count >= PARALLEL_SAMPLES && ignores_previous(robot) {
            let half = count / 2;
            let (low, high) = out.rows(half);
            let (first, second) = halves::both(
                || solve_samples(robot, path, 0..half, start, low),
                || solve_samples(robot, path, half..usize::MAX, start, high),
            );
            // The first error along the path is the one to report.
            let first = first?;
            let second = second?;
            if first < half {
                first
            } else {
                if second > 0 {
                    let (segment, lambda) = (out.segment[half] as usize, out.lambda[half]);
                    check_continuity(&out.q[half - 1], &out.q[half])
                        .map_err(|e| Located::at(e, segment, lambda))?;
                }
                half + second
            }
        } else {
            solve_samples(robot, path, 0..usize::MAX, start, out.rows(0).1)?
        };
        out.truncate(solved);
        // Segment boundaries are samples exactly, so a corner's λ is found as is.
        for corner in path.corners() {
            if let Ok(i) = out.lambda.binary_search_by(|l| l.total_cmp(&corner.lambda)) {
                out.corners.push(i);
            } else {
                let i = out.lambda.partition_point(|&l| l < corner.lambda);
                out.corners.push(i.min(out.lambda.len() - 1));
            }
        }
        Ok(out)
    }
}

/// dθ/dλ at sample `i` from its stencil `window` (at most five samples)
/// where they are not equally spaced (a goto's nodes, an arc's graded
/// ends): the derivative at λ_i of the Lagrange polynomial through them.
/// With D_t = ∏_{m≠t}(λ_t − λ_m), sample t's weight is D_i / (D_t (λ_i − λ_t));
/// θ_i's own is not needed, the weights summing to zero. Plain loops over
/// the window: products over filtered ranges cost about 450 instructions a
/// tangent, and the blended sawtooth's graded arcs have 50 000 such samples.
/// Not inlined: inside [`JointPath::slope_on`] it made the equally spaced
/// stencils, which most samples take, dearer.
#[inline(never)]
fn unequal_slope(
    lambda: &[f64],
    q: &[[f64; 3]],
    i: usize,
    window: std::ops::RangeInclusive<usize>,
) -> [f64; 3] {
    let (a, b) = (*window.start(), *window.end());
    let (x, q, p) = (&lambda[a..=b], &q[a..=b], i - a);
    let mut product = [1.0; 5];
    if let Ok(x) = <&[f64; 5]>::try_from(x) {
        // The usual window, its ten differences each used twice.
        let (d01, d02, d03, d04) = (x[0] - x[1], x[0] - x[2], x[0] - x[3], x[0] - x[4]);
        let (d12, d13, d14) = (x[1] - x[2], x[1] - x[3], x[1] - x[4]);
        let (d23, d24, d34) = (x[2] - x[3], x[2] - x[4], x[3] - x[4]);
        product = [
            d01 * d02 * d03 * d04,
            -d01 * d12 * d13 * d14,
            d02 * d12 * d23 * d24,
            -d03 * d13 * d23 * d34,
            d04 * d14 * d24 * d34,
        ];
    } else {
        for (t, pt) in product.iter_mut().enumerate().take(x.len()) {
            for (m, xm) in x.iter().enumerate() {
                if m != t {
                    *pt *= x[t] - xm;
                }
            }
        }
    }
    let mut slope = [0.0; 3];
    for (t, (qt, xt)) in q.iter().zip(x).enumerate() {
        if t != p {
            let w = product[p] / (product[t] * (x[p] - xt));
            for j in 0..3 {
                slope[j] += w * (qt[j] - q[p][j]);
            }
        }
    }
    slope
}

/// Whether the intervals after samples `intervals` are all `h` long, to
/// rounding: within 1e-9 of h, and of what rounding the arc lengths
/// themselves carries. A sample's λ is exact to about its last digit, which
/// beyond about 1 km of path is more than 1e-9 of a 0.5 mm step: a 5 km
/// zigzag (10⁷ samples) sent a tenth of its tangents to the general
/// weights, three times dearer, and a 50 km one would have sent all.
fn equally_spaced(lambda: &[f64], intervals: Range<usize>, h: f64) -> bool {
    let rounding = 8.0 * f64::EPSILON * lambda[intervals.end];
    intervals
        .map(|t| lambda[t + 1] - lambda[t] - h)
        .all(|d| d.abs() <= 1e-9 * h + rounding)
}

/// [`JointPath::interval_ends`] for a pass over the intervals in order, up
/// or down: a node's tangent on a segment is computed once for the two
/// intervals of that segment that share it. The planners' passes spent a
/// fifth of a long compile on tangents, each computed twice.
pub struct IntervalEnds<'a> {
    path: &'a JointPath,
    /// The last interval's tangents, start and end: (node, its segment,
    /// dθ/dλ); a node past the path before the first.
    known: [(usize, u32, [f64; 3]); 2],
}

impl<'a> IntervalEnds<'a> {
    pub fn new(path: &'a JointPath) -> Self {
        IntervalEnds {
            path,
            known: [(usize::MAX, 0, [0.0; 3]); 2],
        }
    }

    /// (θ', θ'') at the start and at the end of interval `k`.
    pub fn of(&mut self, k: usize) -> (Derivatives, Derivatives) {
        let s = self.path.segment[k];
        let [a, b] = self.known;
        let tangent = |node: usize| match (a, b) {
            ((i, seg, m), _) | (_, (i, seg, m)) if i == node && seg == s => m,
            _ => self.path.slope_on(node, s),
        };
        let (ma, mb) = (tangent(k), tangent(k + 1));
        self.known = [(k, s, ma), (k + 1, s, mb)];
        self.path.ends_with_tangents(k, ma, mb)
    }
}

/// Samples from which the inverse kinematics are shared with a second
/// thread: below, starting it costs more than it saves.
const PARALLEL_SAMPLES: usize = 20_000;

/// The rows of a joint path being filled: λ, θ and segment of consecutive
/// samples.
struct Rows<'a> {
    lambda: &'a mut [f64],
    q: &'a mut [[f64; 3]],
    segment: &'a mut [u32],
}

impl JointPath {
    /// Room for `count` samples, all zero. Zeroed memory comes from the
    /// system untouched, so each page is first written by the thread that
    /// fills it, once: the second half solved into vectors of its own and
    /// copied after the first was 18 MB written twice, serially, on a
    /// 10⁶-sample move.
    fn zeroed(count: usize) -> JointPath {
        JointPath {
            lambda: vec![0.0; count],
            q: vec![[0.0; 3]; count],
            segment: vec![0; count],
            corners: Vec::new(),
        }
    }

    /// The rows before sample `at` and those from it on.
    fn rows(&mut self, at: usize) -> (Rows<'_>, Rows<'_>) {
        let (l0, l1) = self.lambda.split_at_mut(at);
        let (q0, q1) = self.q.split_at_mut(at);
        let (s0, s1) = self.segment.split_at_mut(at);
        (
            Rows {
                lambda: l0,
                q: q0,
                segment: s0,
            },
            Rows {
                lambda: l1,
                q: q1,
                segment: s1,
            },
        )
    }

    /// Keeps the first `count` samples (the geometry can give fewer than it
    /// counted: [`Path::sample_count`] is an upper bound).
    fn truncate(&mut self, count: usize) {
        self.lambda.truncate(count);
        self.q.truncate(count);
        self.segment.truncate(count);
    }
}

/// Solves `path`'s samples `range` (by index, in order) into `rows`, which
/// has room for all of them, and returns how many there were: each sample's
/// inverse kinematics, the configuration chosen from the sample before (the
/// first from `start`), and the joints checked for jumps between them.
fn solve_samples(
    robot: &Robot,
    path: &Path,
    range: std::ops::Range<usize>,
    start: &[f64; 3],
    rows: Rows<'_>,
) -> Result<usize, Located> {
    let mut n = 0;
    let mut previous = *start;
    // JointPath::sample counted the samples (the rows' size) before.
    path.for_each_counted_point_in(robot.resolution, range, |lambda, point, segment| {
        let located = |e| Located::at(e, segment, lambda);
        let q = solve(robot, &point, &previous).map_err(located)?;
        if n > 0 {
            check_continuity(&previous, &q).map_err(located)?;
        }
        // In bounds: the rows hold every sample the geometry counted.
        rows.lambda[n] = lambda;
        rows.q[n] = q;
        rows.segment[n] = u32::try_from(segment).expect("fewer segments than samples");
        n += 1;
        previous = q;
        Ok::<(), Located>(())
    })?;
    Ok(n)
}

/// Whether [`solve`] gives each point the same joint angles whatever the
/// previous ones were (a fixed configuration, not `auto`).
fn ignores_previous(robot: &Robot) -> bool {
    match (robot.workspace, robot.elbow) {
        (Workspace::Plane, Choice::Fixed(_)) => true,
        (Workspace::Space, _) => robot.fixed_space_indicators().is_some(),
        (Workspace::Plane, Choice::Auto) => false,
    }
}

/// The largest joint motion between two path samples, radians: more is not a
/// path followed but a jump of the configuration (the wrist centre passing
/// next to the joint-1 axis, where θ1 swings through a half turn), which no
/// finite velocity can follow at the DDA cycles.
const MAX_SAMPLE_STEP: f64 = 0.25;

fn check_continuity(previous: &[f64; 3], q: &[f64; 3]) -> Result<(), KinematicsError> {
    match (0..3).find(|&j| (q[j] - previous[j]).abs() > MAX_SAMPLE_STEP) {
        Some(j) => Err(KinematicsError::Singular {
            joint: j as u8 + 1,
            reason: "the configuration jumps here (the path passes too close to a singularity); move the path away from it",
        }),
        None => Ok(()),
    }
}

/// Inverse kinematics of one point with the robot's configuration choice.
pub fn solve(
    robot: &Robot,
    point: &Point,
    previous: &[f64; 3],
) -> Result<[f64; 3], KinematicsError> {
    let kin = &robot.kinematics;
    match (robot.workspace, robot.elbow) {
        (Workspace::Plane, Choice::Fixed(side)) => kin.inverse_planar(point.y, point.z, side),
        (Workspace::Space, _) => match robot.fixed_space_indicators() {
            Some((arm, elbow)) => kin.inverse_position(point, arm, elbow),
            None => kin.inverse_auto(point, previous).map(|(q, _, _)| q),
        },
        (Workspace::Plane, Choice::Auto) => kin
            .inverse_planar_auto(point.y, point.z, previous)
            .map(|(q, _)| q),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::PathBuilder;
    use crate::reference::{paper_robot, planar_mm};

    /// 5 km along a path, samples 0.5 mm apart as the geometry makes them
    /// (segment start plus j steps) are equally spaced, though λ's rounding
    /// there is more than 1e-9 of the step; a sample 1 nm off is not.
    #[test]
    fn equal_spacing_allows_for_the_rounding_of_long_arc_lengths() {
        let (base, h) = (4_999.123_457, 0.5e-3 / 1.000_000_3);
        let lambda: Vec<f64> = (0..2000).map(|j| base + j as f64 * h).collect();
        let windows = || (0..lambda.len() - 4).map(|a| a..a + 4);
        let off = |w: Range<usize>| {
            w.map(|t| (lambda[t + 1] - lambda[t] - h).abs())
                .fold(0.0, f64::max)
        };
        assert!(
            windows().any(|w| off(w) > 1e-9 * h),
            "this λ rounds by less than 1e-9 of the step"
        );
        assert!(windows().all(|w| equally_spaced(&lambda, w, h)));
        let mut moved = lambda.clone();
        moved[1002] += 1e-9;
        assert!(!equally_spaced(&moved, 1000..1004, h));
    }

    /// Three legs of 400 mm in reach, then a line to `end_y` mm.
    fn raster_then(end_y: f64) -> Path {
        let mut b = PathBuilder::new(planar_mm(350.0, 100.0));
        for (i, y) in [750.0, 350.0, 750.0].into_iter().enumerate() {
            b.line_to(planar_mm(y, 100.0 + i as f64)).unwrap();
        }
        b.line_to(planar_mm(end_y, 103.0)).unwrap();
        b.build().unwrap()
    }

    /// All of `path`'s `count` samples solved on this thread.
    fn one_thread(
        robot: &Robot,
        path: &Path,
        start: &[f64; 3],
        count: usize,
    ) -> Result<JointPath, Located> {
        let mut out = JointPath::zeroed(count);
        let n = solve_samples(robot, path, 0..usize::MAX, start, out.rows(0).1)?;
        out.truncate(n);
        Ok(out)
    }

    /// The two halves solved apart join into the path solved in one go, bit
    /// for bit; an unreachable point in the second half, or in both, is the
    /// error of one go.
    #[test]
    fn a_path_solved_in_halves_is_the_path_solved_in_one_go() {
        let robot = Robot {
            resolution: 0.05e-3,
            ..paper_robot()
        };
        assert!(ignores_previous(&robot));
        let one_go = |path: &Path| {
            let start = solve(&robot, &path.start(), &robot.home).unwrap();
            let count = path.sample_count(robot.resolution).unwrap();
            assert!(count >= PARALLEL_SAMPLES, "{count} samples");
            (
                one_thread(&robot, path, &start, count),
                JointPath::sample(&robot, path, &start),
            )
        };
        let (whole, halves) = one_go(&raster_then(350.0));
        let mut whole = whole.unwrap();
        let halves = halves.unwrap();
        whole.corners = halves.corners.clone();
        assert_eq!(whole, halves);
        // Out of reach from about 850 mm: past the middle sample.
        let far = raster_then(2000.0);
        let (whole, halves) = one_go(&far);
        let whole = whole.unwrap_err();
        let middle = far.sample(robot.resolution).unwrap().len() / 2;
        let at = whole.at.expect("located").lambda;
        assert!(at > far.sample(robot.resolution).unwrap()[middle], "{at}");
        assert_eq!(format!("{whole:?}"), format!("{:?}", halves.unwrap_err()));
        // Out of reach in the first leg too: its error comes first.
        let mut b = PathBuilder::new(planar_mm(350.0, 100.0));
        b.line_to(planar_mm(2000.0, 100.0)).unwrap();
        b.line_to(planar_mm(2000.0, 900.0)).unwrap();
        let both = b.build().unwrap();
        let start = solve(&robot, &both.start(), &robot.home).unwrap();
        let count = both.sample_count(robot.resolution).unwrap();
        let whole = one_thread(&robot, &both, &start, count).unwrap_err();
        let halves = JointPath::sample(&robot, &both, &start).unwrap_err();
        assert_eq!(format!("{whole:?}"), format!("{halves:?}"));
    }
}
