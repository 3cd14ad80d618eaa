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
    /// For each segment, whether its start and its end are graded
    /// ([`JUNCTION_SPLIT`]): arc ends where the curvature jumps.
    #[serde(skip)]
    graded: Vec<[bool; 2]>,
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

/// The largest angle an arc turns between samples, radians: on a tight
/// arc the resolution shrinks with the radius (0.25 mm on a 50 mm arc at
/// 0.005 rad), since the joints' curvature — what the time-optimal planner's
/// grid error grows with — follows the path's.
const MAX_SAMPLE_ANGLE: f64 = 0.005;

/// The finest arc sampling, as a fraction of the resolution: the angle rule
/// alone samples a corner blend's 3 mm arc every 16 µm, 200 samples for a
/// few milliseconds of motion, and made compiling a blended 10⁵-point
/// sawtooth 7.4× as costly as with exact stops. Arcs of 35 mm radius and
/// more at the default 0.5 mm are not affected. 0.35, not coarser: the
/// blended seam's 28 mm arcs keep within 0.10 % of toppra on a fine grid
/// (with their ends split, [`JUNCTION_SPLIT`]); at 0.7 the 50 mm arcs of
/// toppra_compare's `arcs` came to 0.047 %, next to issue 7's 0.05 %.
const MIN_ARC_STEP: f64 = 0.35;

/// Radius, in resolutions, below which an arc is a tight corner blend and
/// the floor above grows as the radius shrinks, inversely, up to the
/// resolution itself (which it reaches for the 3.2 mm blends of 60° corners
/// at 0.5 mm tolerance). On such an arc the planner's loss is largest where
/// it meets its lines, which the split ends take ([`JUNCTION_SPLIT`]): the
/// blended 10⁵-point sawtooth with four intervals a half arc and split ends
/// plans 1107.7 s in 124 000 samples, against 1104.1 s in 175 000 with ten
/// (and 1095.2 s at a tenth of the resolution). Its compile cost against
/// exact stops is issue 12's bar (20 % more at most).
const TIGHT_RADIUS: f64 = 20.0;

/// The most an arc turns between samples however small it is: below a
/// radius of a few millimetres the floors above would leave a tight blend
/// (the 0.3 mm arcs where a raster steps to its next row) a few samples for
/// 120°, and the planner's grid error there broke the limits at the DDA
/// instants (13 rounds of retiming on the blended sawtooth at half of this
/// before the ends were split). With split ends 0.2 to 0.5 need none; 0.3
/// saves 2 % of the sawtooth's samples for 0.2 % of its time.
const COARSEST_ARC_ANGLE: f64 = 0.2;

/// Where an arc meets a segment of another curvature without a corner (a
/// blend arc and its line), the joints' θ'' jumps, and so does the
/// time-optimal u: from the line's full acceleration to what the arc's
/// constraint allows. A time law constant in u over each interval has to
/// keep both intervals' u feasible at the node between them, so it falls
/// short of the bound by about the change of u over an interval, and the
/// change is fastest at the arc's ends (on the blended sawtooth u goes from
/// −0.53 to −0.13 over its first three intervals). One more sample in the
/// arc's end interval, this fraction of it from the junction, took the
/// blended seam from 0.16 % over toppra to 0.10 % (a half: 0.11 %; two
/// halvings, h/4, h/4, h/2: 0.09 % for a sample more at each of its 76
/// ends, and 8 % more samples on the blended sawtooth). Grading the line's
/// side of the junction too changed nothing measurable.
pub const JUNCTION_SPLIT: f64 = 0.25;

/// Number of equal intervals for a segment at resolution `step`, before a
/// junction's split interval ([`JUNCTION_SPLIT`]), as f64 so that absurd
/// counts are caught before any conversion. At least two: a segment shorter
/// than the step between two corners, where the motion is at rest at both
/// ends, needs an inner sample to move at (a 0.2 mm step between the legs of
/// a zigzag was refused, "no joint velocity is allowed there").
fn segment_intervals(seg: &Segment, step: f64) -> f64 {
    let step = match seg {
        Segment::Arc { radius, .. } => {
            let tight = (TIGHT_RADIUS * step / radius).max(1.0);
            let floor = (step * MIN_ARC_STEP * tight).min(radius * COARSEST_ARC_ANGLE);
            step.min(radius * MAX_SAMPLE_ANGLE).max(floor).min(step)
        }
        Segment::Line { .. } => step,
    };
    intervals(seg.length(), step).max(2.0)
}

/// The positions s along a segment of `k` intervals of `h` (length `len`)
/// at which it is sampled inside, in order: the equal division, and a split
/// of the first and of the last interval towards a graded end (`graded`:
/// start, end; [`JUNCTION_SPLIT`]).
fn inner_positions(k: usize, h: f64, len: f64, graded: [bool; 2]) -> impl Iterator<Item = f64> {
    let split = h * JUNCTION_SPLIT;
    let start = graded[0].then_some(split);
    let end = graded[1].then_some(len - split);
    start
        .into_iter()
        .chain((1..k).map(move |j| j as f64 * h))
        .chain(end)
}

/// Whether the junction of `a`, ending at `end` with tangent `ta`, with the
/// next segment `b` is one whose arcs get graded ends ([`JUNCTION_SPLIT`]):
/// no corner (at a corner the motion is at rest) and a jump in the
/// curvature vector, more than a hundredth of the larger curvature (the two
/// arcs of a fillet between lines, one circle, do not jump; the fillet arcs
/// of a polygonised circle barely).
fn curvature_jumps(a: &Segment, (end, ta): (Point, Vector3<f64>), b: &Segment) -> bool {
    // cos of the turn against cos CORNER_ANGLE (1 − 5·10⁻⁷, well inside
    // f64), without the corners' atan2.
    if ta.dot(&b.start_tangent()) < CORNER_ANGLE.cos() {
        return false;
    }
    let bend = |seg: &Segment| match seg {
        Segment::Line { .. } => Vector3::zeros(),
        Segment::Arc { center, radius, .. } => (center - end) / (radius * radius),
    };
    (bend(a) - bend(b)).norm() > 0.01 * a.curvature().max(b.curvature())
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
        let mut graded = vec![[false; 2]; segments.len()];
        let mut lambda = 0.0;
        let mut previous_end: Option<(Point, Vector3<f64>)> = None;
        for (i, seg) in segments.iter().enumerate() {
            check_segment(i, seg)?;
            if let Some(end) = previous_end {
                let distance = (seg.start() - end.0).norm();
                if distance > TOLERANCE {
                    return Err(GeometryError::Gap {
                        segment: i,
                        distance,
                    });
                }
                let before = &segments[i - 1];
                if curvature_jumps(before, end, seg) {
                    graded[i - 1][1] = before.is_arc();
                    graded[i][0] = seg.is_arc();
                }
            }
            previous_end = Some(seg.end_frame());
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
        Ok(Path {
            segments,
            starts,
            graded,
        })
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
                let b = pair[1].start_tangent();
                // Most junctions turn by far less (cos of half the corner
                // angle): no atan2 for them.
                if a.dot(&b) > (0.5 * CORNER_ANGLE).cos() {
                    return None;
                }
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
            .zip(&self.graded)
            .map(|(seg, graded)| {
                let splits = graded.iter().filter(|&&g| g).count();
                segment_intervals(seg, step) + splits as f64
            })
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
            for s in inner_positions(k, h, len, self.graded[i]) {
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
    /// spacing at most `step` (up to the rounding of λ itself) but for the
    /// graded ends of arcs ([`JUNCTION_SPLIT`]), strictly increasing.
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
        visit: impl FnMut(f64, Point, usize) -> Result<(), E>,
    ) -> Result<(), E> {
        self.plan(step)?;
        self.for_each_counted_point_in(step, range, visit)
    }

    /// [`Self::for_each_point_in`] where [`Self::sample_count`] already
    /// passed at `step`: the inverse kinematics' two halves, which would
    /// each count the path's samples again (a move counted them four times).
    pub(crate) fn for_each_counted_point_in<E>(
        &self,
        step: f64,
        range: std::ops::Range<usize>,
        mut visit: impl FnMut(f64, Point, usize) -> Result<(), E>,
    ) -> Result<(), E> {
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
