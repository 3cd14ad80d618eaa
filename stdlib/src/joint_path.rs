//! A path sampled in joint space: the inverse kinematics of every sample.
//!
//! The planners work on this, never on the geometry: between two samples the
//! joints are interpolated linearly, so the slope on an interval is exactly
//! Δθ/Δλ, the quantity of the paper's eq (24).

use crate::error::Located;
use crate::geometry::{Path, Point};
use crate::kinematics::KinematicsError;
use crate::robot::{Choice, Robot, Workspace};

/// (dθ/dλ, d²θ/dλ²) of the three joints at a sample.
pub type Derivatives = ([f64; 3], [f64; 3]);

/// Joint angles θ1–θ3 at samples along a path.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct JointPath {
    /// Arc length of each sample, metres, strictly increasing from 0.
    pub lambda: Vec<f64>,
    /// θ1–θ3 at each sample, radians.
    pub q: Vec<[f64; 3]>,
    /// Segment each sample lies on.
    pub segment: Vec<usize>,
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

    /// dθ/dλ and d²θ/dλ² at sample `i`, from the slopes of the neighbouring
    /// intervals (second-order accurate on a non-uniform grid; one-sided at the
    /// ends, where the second derivative is that of the nearest inner sample).
    pub fn derivatives_at(&self, i: usize) -> Derivatives {
        let n = self.intervals();
        if n == 0 {
            return ([0.0; 3], [0.0; 3]);
        }
        if n == 1 {
            return (self.slope(0), [0.0; 3]);
        }
        let inner = i.clamp(1, n - 1);
        let (h0, h1) = (self.interval_length(inner - 1), self.interval_length(inner));
        let (s0, s1) = (self.slope(inner - 1), self.slope(inner));
        let mut first = [0.0; 3];
        let mut second = [0.0; 3];
        for j in 0..3 {
            second[j] = 2.0 * (s1[j] - s0[j]) / (h0 + h1);
            first[j] = if i == 0 {
                s0[j]
            } else if i == n {
                s1[j]
            } else {
                (h1 * s0[j] + h0 * s1[j]) / (h0 + h1)
            };
        }
        (first, second)
    }

    /// dθ/dλ on each side of sample `i` where the joint path is not smooth
    /// there: both sides of a corner, the inner side of an end. Each is the
    /// side's slope carried to the sample with that side's second
    /// derivative (second-order accurate, where the slope alone is first).
    /// Empty at a smooth inner sample, where [`Self::derivatives_at`] holds.
    pub fn one_sided_derivatives(&self, i: usize) -> Vec<[f64; 3]> {
        let n = self.intervals();
        if n == 0 || (i != 0 && i != n && !self.is_corner(i)) {
            return Vec::new();
        }
        [self.incoming(i), self.outgoing(i)]
            .into_iter()
            .flatten()
            .map(|(d1, _)| d1)
            .collect()
    }

    /// Whether sample `i` is where one segment meets the next: the path's
    /// curvature (and so θ'') may jump there, even where its tangent does not.
    pub fn is_boundary(&self, i: usize) -> bool {
        i > 0 && i < self.segment.len() && self.segment[i] != self.segment[i - 1]
    }

    fn is_corner(&self, i: usize) -> bool {
        self.corners.binary_search(&i).is_ok()
    }

    /// θ'' from the slopes of intervals `a` and `a + 1`.
    fn curvature(&self, a: usize) -> [f64; 3] {
        let (sa, sb) = (self.slope(a), self.slope(a + 1));
        let h = self.interval_length(a) + self.interval_length(a + 1);
        [0, 1, 2].map(|j| 2.0 * (sb[j] - sa[j]) / h)
    }

    /// Whether sample `m` is inside one smooth stretch: an inner sample that
    /// is neither a corner nor where two segments meet, so that the
    /// curvature there belongs to one side.
    fn is_smooth(&self, m: usize) -> bool {
        m >= 1 && m < self.intervals() && !self.is_corner(m) && !self.is_boundary(m)
    }

    /// (θ', θ'') at sample `i` seen from the interval before it alone; `None`
    /// at the start. See [`Self::carried`].
    pub fn incoming(&self, i: usize) -> Option<Derivatives> {
        let k = i.checked_sub(1)?;
        let near = (k >= 1 && self.is_smooth(k)).then(|| self.curvature(k - 1));
        let far = (k >= 2 && self.is_smooth(k - 1)).then(|| self.curvature(k - 2));
        let between = k.checked_sub(1).map_or(1.0, |m| self.interval_length(m));
        Some(self.carried(k, near, far, between, 1.0))
    }

    /// (θ', θ'') at sample `i` seen from the interval after it alone; `None`
    /// at the end. See [`Self::carried`].
    pub fn outgoing(&self, i: usize) -> Option<Derivatives> {
        let n = self.intervals();
        if i >= n {
            return None;
        }
        let near = self.is_smooth(i + 1).then(|| self.curvature(i));
        let far = self.is_smooth(i + 2).then(|| self.curvature(i + 1));
        let between = if i + 1 < n {
            self.interval_length(i + 1)
        } else {
            1.0
        };
        Some(self.carried(i, near, far, between, -1.0))
    }

    /// Interval `k`'s slope carried to its end (`sign` +1) or its start
    /// (−1), with θ'' extrapolated from the side's inner samples: `near`
    /// (the curvature at the sample next to that end, if smooth) and `far`
    /// (at the one after it, `between` metres further in). With θ'' from
    /// `near` alone, θ' is second-order accurate but θ'' is off by hθ''',
    /// which on a 28 mm blend arc sampled at 0.14 mm let the acceleration
    /// where it meets a line exceed its limit by 1.3 % between samples
    /// (found against toppra's spline, issue 12). With θ''' from `near` and
    /// `far`, θ' is third-order and θ'' second-order accurate.
    fn carried(
        &self,
        k: usize,
        near: Option<[f64; 3]>,
        far: Option<[f64; 3]>,
        between: f64,
        sign: f64,
    ) -> Derivatives {
        let c = near.unwrap_or([0.0; 3]);
        // dθ''/dλ towards the end, per metre.
        let growth = match (near, far) {
            (Some(a), Some(b)) => [0, 1, 2].map(|j| (a[j] - b[j]) / between),
            _ => [0.0; 3],
        };
        let (s, h) = (self.slope(k), self.interval_length(k));
        (
            [0, 1, 2].map(|j| s[j] + sign * (0.5 * h * c[j] + h * h * growth[j] / 3.0)),
            [0, 1, 2].map(|j| c[j] + h * growth[j]),
        )
    }

    /// (θ', θ'') at the start and at the end of interval `k`: each side's
    /// own where the joint path is not smooth (a corner, or where segments
    /// meet and the curvature may jump), else the sample's. A finite
    /// difference across such a sample would average the two sides and let
    /// the tighter one exceed its limit.
    pub fn interval_ends(&self, k: usize) -> (Derivatives, Derivatives) {
        let rough = |i: usize| self.is_corner(i) || self.is_boundary(i);
        let start = rough(k).then(|| self.outgoing(k)).flatten();
        let end = rough(k + 1).then(|| self.incoming(k + 1)).flatten();
        (
            start.unwrap_or_else(|| self.derivatives_at(k)),
            end.unwrap_or_else(|| self.derivatives_at(k + 1)),
        )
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
        let ((ma, _), (mb, _)) = self.interval_ends(k);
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
    pub fn sample(robot: &Robot, path: &Path, start: &[f64; 3]) -> Result<JointPath, Located> {
        let mut points = Vec::new();
        path.sample_points(robot.resolution, &mut points)
            .map_err(Located::from)?;
        let mut out = JointPath {
            lambda: Vec::with_capacity(points.len()),
            q: Vec::with_capacity(points.len()),
            segment: Vec::with_capacity(points.len()),
            corners: Vec::new(),
        };
        let mut previous = *start;
        for (i, &(lambda, point, segment)) in points.iter().enumerate() {
            let q = solve(robot, &point, &previous).map_err(|e| Located::at(e, segment, lambda))?;
            if i > 0 {
                check_continuity(&previous, &q).map_err(|e| Located::at(e, segment, lambda))?;
            }
            out.lambda.push(lambda);
            out.q.push(q);
            out.segment.push(segment);
            previous = q;
        }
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
