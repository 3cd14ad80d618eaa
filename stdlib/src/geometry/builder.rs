//! Building a path segment by segment, as a `path` block is written.

use nalgebra::Vector3;

use super::{ArcSpec, GeometryError, Path, Point, Segment, arc, path::check_segment};

/// Adds segments from the current point; each call checks its segment and
/// reports errors against that segment's index, so the language layer can
/// point at the statement.
///
/// Each segment starts exactly where the previous one ends as computed (for
/// an arc, the end of the exact arc, which may differ from the point the
/// script wrote by rounding or by up to [`super::TOLERANCE`] for a centre
/// that is not quite equidistant), so a built path is continuous.
#[derive(Clone, Debug)]
pub struct PathBuilder {
    normal: Vector3<f64>,
    current: Point,
    segments: Vec<Segment>,
}

fn finite(p: &Point) -> bool {
    p.iter().all(|c| c.is_finite())
}

impl PathBuilder {
    /// A path starting at `start` whose arcs by radius or centre turn in the
    /// y–z plane (normal +x: counter-clockwise as seen from +x), the plane
    /// of a planar PUMA 560 path.
    pub fn new(start: Point) -> Self {
        Self::with_normal(start, Vector3::x())
    }

    /// A path whose arcs by radius or centre turn about `normal` (any
    /// length; counter-clockwise is positive about it). Arcs by via point
    /// define their own plane. A zero or non-finite normal is reported by the
    /// first arc that needs it.
    pub fn with_normal(start: Point, normal: Vector3<f64>) -> Self {
        PathBuilder {
            normal,
            current: start,
            segments: Vec::new(),
        }
    }

    /// The point the next segment starts from.
    pub fn current(&self) -> Point {
        self.current
    }

    /// Segments added so far.
    pub fn len(&self) -> usize {
        self.segments.len()
    }

    pub fn is_empty(&self) -> bool {
        self.segments.is_empty()
    }

    fn push(&mut self, segment: Segment) -> Result<&mut Self, GeometryError> {
        check_segment(self.segments.len(), &segment)?;
        self.current = segment.end();
        self.segments.push(segment);
        Ok(self)
    }

    pub fn line_to(&mut self, end: Point) -> Result<&mut Self, GeometryError> {
        let segment = self.segments.len();
        if !finite(&self.current) || !finite(&end) {
            return Err(GeometryError::NonFinite { segment });
        }
        self.push(Segment::Line {
            start: self.current,
            end,
        })
    }

    /// An arc to `end`. By radius: the shorter arc (sweep ≤ π) of that
    /// sense. By centre: start = end gives a full circle; the centre must be
    /// equidistant from both within [`super::TOLERANCE`]. By via: the arc
    /// through the three points, in their plane.
    pub fn arc_to(&mut self, end: Point, spec: ArcSpec) -> Result<&mut Self, GeometryError> {
        let segment = self.segments.len();
        let start = self.current;
        let inputs_finite = finite(&start)
            && finite(&end)
            && match spec {
                ArcSpec::Radius { radius, .. } => radius.is_finite(),
                ArcSpec::Center { center, .. } => finite(&center),
                ArcSpec::Via { via } => finite(&via),
            };
        if !inputs_finite {
            return Err(GeometryError::NonFinite { segment });
        }
        if let ArcSpec::Radius { radius, .. } = spec
            && radius > super::MAX_COORDINATE
        {
            return Err(GeometryError::OutOfRange { segment });
        }
        let normal = || {
            // Scaled first so that a huge but finite normal does not overflow.
            let scale = self.normal.amax();
            if scale.is_finite() && scale > 0.0 {
                Ok((self.normal / scale).normalize())
            } else {
                Err(GeometryError::BadNormal { segment })
            }
        };
        let arc = match spec {
            ArcSpec::Radius { radius, turn } => {
                arc::by_radius(segment, start, end, radius, turn, normal()?)?
            }
            ArcSpec::Center { center, turn } => {
                arc::by_center(segment, start, end, center, turn, normal()?)?
            }
            ArcSpec::Via { via } => arc::by_via(segment, start, via, end)?,
        };
        self.push(arc)
    }

    /// The finished path; an error if no segment was added.
    pub fn build(self) -> Result<Path, GeometryError> {
        Path::from_segments(self.segments)
    }
}
