//! A continuous chain of segments parameterised by arc length λ, and its
//! sampling for the planner.

use std::ops::ControlFlow;

use nalgebra::Vector3;

use super::{CORNER_ANGLE, GeometryError, MAX_COORDINATE, Point, Segment, TOLERANCE};

/// The most samples [`Path::sample`] and [`Path::for_each_point`] produce
/// (10⁸: a 50 km path at 0.5 mm): a smaller step is an error rather than an
/// allocation that takes the machine down. A move is also bounded by the
/// memory its planning may hold ([`crate::compiler::MotionCompiler::set_memory_budget`]),
/// checked on the count before any sample is made.
pub const MAX_SAMPLES: usize = 100_000_000;

/// Segments joined end to start, with λ = arc length from the path's start.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Path {
    segments: Vec<Segment>,
    /// λ at the start of each segment, and the total length last
    /// (`segments.len() + 1` entries, strictly increasing).
    starts: Vec<f64>,
}

/// A tangent break between two consecutive segments, where the planner has
/// to stop or slow down.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Corner {
    /// The segment that starts at the corner.
    pub segment: usize,
    /// λ of the corner.
    pub lambda: f64,
    /// Angle between the incoming and outgoing tangents, radians (0, π].
    pub angle: f64,
}

/// Checks one segment on its own: finite, within [`MAX_COORDINATE`], with
/// length, and for an arc a well-formed basis and sweep.
pub(super) fn check_segment(segment: usize, seg: &Segment) -> Result<(), GeometryError> {
    let finite = |v: &Vector3<f64>| v.iter().all(|c| c.is_finite());
    let in_range = |v: &Vector3<f64>| v.amax() <= MAX_COORDINATE;
    match seg {
        Segment::Line { start, end } => {
            if !finite(start) || !finite(end) {
                return Err(GeometryError::NonFinite { segment });
            }
            if !in_range(start) || !in_range(end) {
                return Err(GeometryError::OutOfRange { segment });
            }
        }
        Segment::Arc {
            center,
            radius,
            u,
            v,
            sweep,
        } => {
            if !finite(center)
                || !finite(u)
                || !finite(v)
                || !radius.is_finite()
                || !sweep.is_finite()
            {
                return Err(GeometryError::NonFinite { segment });
            }
            let orthonormal = (u.norm() - 1.0).abs() <= 1e-9
                && (v.norm() - 1.0).abs() <= 1e-9
                && u.dot(v).abs() <= 1e-9;
            let sweep_ok = *sweep != 0.0 && sweep.abs() <= std::f64::consts::TAU * (1.0 + 1e-12);
            if !orthonormal || !sweep_ok || *radius <= 0.0 {
                return Err(GeometryError::MalformedArc { segment });
            }
            if !in_range(center) || *radius > MAX_COORDINATE {
                return Err(GeometryError::OutOfRange { segment });
            }
        }
    }
    let length = seg.length();
    if !length.is_finite() {
        return Err(GeometryError::NonFinite { segment });
    }
    if length <= TOLERANCE {
        return Err(GeometryError::ZeroLength { segment });
    }
    Ok(())
}

/// The largest angle an arc turns between two samples, radians: on a tight
/// arc the resolution shrinks with the radius (0.25 mm on a 50 mm arc at
/// 0.005 rad), since the joints' curvature — what the time-optimal planner's
/// grid error grows with — follows the path's.
const MAX_SAMPLE_ANGLE: f64 = 0.005;

/// The finest arc sampling, as a fraction of the resolution: the angle rule
/// alone samples a corner blend's 3 mm arc every 16 µm, 200 samples for a
/// few milliseconds of motion, and made compiling a blended 10⁵-point
/// sawtooth 7.4× as costly as with exact stops. Arcs of 35 mm radius and
/// more at the default 0.5 mm are not affected. 0.35, not coarser: the
/// blended seam's 28 mm arcs then keep within 0.16 % of toppra on a fine
/// grid (0.23 % at a half, over issue 12's 0.2 %).
const MIN_ARC_STEP: f64 = 0.35;

/// The most an arc turns between samples however small it is: below a
/// radius of a few millimetres the floor above would leave a tight blend
/// (the 0.3 mm arcs where a raster steps to its next row) four samples for
/// 120°, and the planner's grid error there broke the limits at the DDA
/// instants (13 rounds of retiming on the blended sawtooth) or cost time.
const COARSEST_ARC_ANGLE: f64 = 0.1;

/// Number of equal intervals for a segment at resolution `step`, as f64 so
/// that absurd counts are caught before any conversion. At least two: a
/// segment shorter than the step between two corners, where the motion is
/// at rest at both ends, needs an inner sample to move at (a 0.2 mm step
/// between the legs of a zigzag was refused, "no joint velocity is allowed
/// there").
fn segment_intervals(seg: &Segment, step: f64) -> f64 {
    let step = match seg {
        Segment::Arc { radius, .. } => {
            let floor = (step * MIN_ARC_STEP).min(radius * COARSEST_ARC_ANGLE);
            step.min(radius * MAX_SAMPLE_ANGLE).max(floor)
        }
        Segment::Line { .. } => step,
    };
    intervals(seg.length(), step).max(2.0)
}

/// Number of equal intervals of at most `step` for a segment of length
/// `len`.
fn intervals(len: f64, step: f64) -> f64 {
    let mut k = (len / step).ceil().max(1.0);
    // len / k can still round to just above step; a bounded correction.
    for _ in 0..3 {
        if k < MAX_SAMPLES as f64 && len / k > step {
            k += 1.0;
        }
    }
    k
}

impl Path {
    /// A path from segments that are each well formed and join within
    /// [`TOLERANCE`].
    pub fn from_segments(segments: Vec<Segment>) -> Result<Path, GeometryError> {
        if segments.is_empty() {
            return Err(GeometryError::EmptyPath);
        }
        let mut starts = Vec::with_capacity(segments.len() + 1);
        let mut lambda = 0.0;
        for (i, seg) in segments.iter().enumerate() {
            check_segment(i, seg)?;
            if i > 0 {
                let distance = (seg.start() - segments[i - 1].end()).norm();
                if distance > TOLERANCE {
                    return Err(GeometryError::Gap {
                        segment: i,
                        distance,
                    });
                }
            }
            starts.push(lambda);
            let next = lambda + seg.length();
            // Within the coordinate range this holds unless a path has
            // millions of kilometre-long segments; λ must strictly increase.
            if !(next > lambda && next - lambda > 0.5 * seg.length()) {
                return Err(GeometryError::OutOfRange { segment: i });
            }
            lambda = next;
        }
        starts.push(lambda);
        Ok(Path { segments, starts })
    }

    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Total arc length, metres.
    pub fn length(&self) -> f64 {
        self.starts[self.segments.len()]
    }

    pub fn start(&self) -> Point {
        self.segments[0].start()
    }

    pub fn end(&self) -> Point {
        self.segments[self.segments.len() - 1].end()
    }

    /// λ at the start of segment `index`; the total length for an index past
    /// the last segment.
    pub fn segment_start(&self, index: usize) -> f64 {
        self.starts[index.min(self.segments.len())]
    }

    /// The segment holding λ and the arc length within it. λ is clamped into
    /// the path (NaN counts as 0); at a boundary it is the segment that
    /// starts there, except at the very end.
    pub fn locate(&self, lambda: f64) -> (usize, f64) {
        let n = self.segments.len();
        let l = if lambda.is_nan() {
            0.0
        } else {
            lambda.clamp(0.0, self.length())
        };
        let i = self.starts[1..n].partition_point(|&s| s <= l);
        let s = (l - self.starts[i]).clamp(0.0, self.segments[i].length());
        (i, s)
    }

    pub fn point_at(&self, lambda: f64) -> Point {
        let (i, s) = self.locate(lambda);
        self.segments[i].point_at(s)
    }

    /// Unit tangent at λ; at a corner, the tangent of the segment that
    /// starts there.
    pub fn tangent_at(&self, lambda: f64) -> Vector3<f64> {
        let (i, s) = self.locate(lambda);
        self.segments[i].tangent_at(s)
    }

    /// Junctions where the tangent turns by more than [`CORNER_ANGLE`].
    pub fn corners(&self) -> Vec<Corner> {
        self.segments
            .windows(2)
            .enumerate()
            .filter_map(|(i, pair)| {
                let a = pair[0].tangent_at(pair[0].length());
                let b = pair[1].tangent_at(0.0);
                let angle = a.cross(&b).norm().atan2(a.dot(&b));
                (angle > CORNER_ANGLE).then_some(Corner {
                    segment: i + 1,
                    lambda: self.starts[i + 1],
                    angle,
                })
            })
            .collect()
    }

    /// Intervals per segment for `step`, checked.
    fn plan(&self, step: f64) -> Result<usize, GeometryError> {
        if !(step.is_finite() && step > 0.0) {
            return Err(GeometryError::BadStep { step });
        }
        let count = self
            .segments
            .iter()
            .map(|seg| segment_intervals(seg, step))
            .sum::<f64>()
            + 1.0;
        if count > MAX_SAMPLES as f64 {
            return Err(GeometryError::TooManySamples {
                step,
                count,
                limit: MAX_SAMPLES,
            });
        }
        Ok(count as usize)
    }

    /// Walks the samples in order, segment by segment, calling
    /// `emit(λ, segment, s)` until it breaks. Interior samples that rounding
    /// would put on or past the next boundary, or not above the previous
    /// sample, are skipped, so λ strictly increases and every boundary is
    /// emitted exactly.
    fn walk(&self, step: f64, mut emit: impl FnMut(f64, usize, f64) -> ControlFlow<()>) {
        for (i, seg) in self.segments.iter().enumerate() {
            let len = seg.length();
            let k = segment_intervals(seg, step) as usize;
            let h = len / k as f64;
            let base = self.starts[i];
            let next = self.starts[i + 1];
            if emit(base, i, 0.0).is_break() {
                return;
            }
            let mut last = base;
            for j in 1..k {
                let s = j as f64 * h;
                let lambda = base + s;
                if lambda > last && lambda < next {
                    if emit(lambda, i, s).is_break() {
                        return;
                    }
                    last = lambda;
                }
            }
        }
        let n = self.segments.len();
        let _ = emit(self.length(), n - 1, self.segments[n - 1].length());
    }

    /// How many samples [`Self::sample`] gives at `step`, without making
    /// them (an error above [`MAX_SAMPLES`]).
    pub fn sample_count(&self, step: f64) -> Result<usize, GeometryError> {
        self.plan(step)
    }

    /// λ values for sampling at `step`: every segment boundary exactly (the
    /// first 0, the last the length), uniform within each segment with
    /// spacing at most `step` (up to the rounding of λ itself), strictly
    /// increasing.
    pub fn sample(&self, step: f64) -> Result<Vec<f64>, GeometryError> {
        let count = self.plan(step)?;
        let mut out = Vec::with_capacity(count);
        self.walk(step, |lambda, _, _| {
            out.push(lambda);
            ControlFlow::Continue(())
        });
        Ok(out)
    }

    /// Visits the samples of [`Path::sample`] in order with their points
    /// and segment index, `visit(λ, point, segment)`, and stops at its first
    /// error. Costs one point evaluation per sample and keeps none: a caller
    /// that turns each into something else (the inverse kinematics) holds
    /// only what it makes, where a list of the points cost 40 bytes a sample
    /// beside it.
    pub fn for_each_point<E: From<GeometryError>>(
        &self,
        step: f64,
        visit: impl FnMut(f64, Point, usize) -> Result<(), E>,
    ) -> Result<(), E> {
        self.for_each_point_in(step, 0..usize::MAX, visit)
    }

    /// [`Self::for_each_point`] for the samples `range` alone (by index, in
    /// order): the samples before it are walked but no point is made.
    pub fn for_each_point_in<E: From<GeometryError>>(
        &self,
        step: f64,
        range: std::ops::Range<usize>,
        mut visit: impl FnMut(f64, Point, usize) -> Result<(), E>,
    ) -> Result<(), E> {
        self.plan(step)?;
        let segments = &self.segments;
        let mut result = Ok(());
        let mut index = 0;
        self.walk(step, |lambda, i, s| {
            index += 1;
            if index <= range.start {
                return ControlFlow::Continue(());
            }
            if index > range.end {
                return ControlFlow::Break(());
            }
            match visit(lambda, segments[i].point_at(s), i) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    result = Err(e);
                    ControlFlow::Break(())
                }
            }
        });
        result
    }
}
