//! Exact path geometry: lines and circular arcs, parameterised by arc length
//! λ (DESIGN §3 item 1).
//!
//! A script's `path` block becomes a [`PathBuilder`] call per segment; the
//! builder turns the three ways of writing an arc (radius, centre, via point)
//! into one exact [`Segment::Arc`] and checks each segment as it is added, so
//! an error names the segment the user wrote. The planner then samples the
//! finished [`Path`] at a step or at the exact λ it needs.
//!
//! Everything is in metres in the robot base frame. Planar paths lie in a
//! plane x = const and are viewed in (y, z) with y to the right and z up, so
//! +x points at the viewer and counter-clockwise is a positive rotation about
//! +x.

mod arc;
mod blend;
mod builder;
mod path;
mod segment;

pub use blend::{
    BlendReport, Blended, MIN_BLEND, MIN_RADIUS, REVERSAL_ANGLE, StopReason, StoppedCorner, blend,
};
pub use builder::PathBuilder;
pub use path::{Corner, JUNCTION_SPLIT, MAX_SAMPLES, Path};
pub use segment::Segment;

/// A point in the robot base frame, metres.
pub type Point = nalgebra::Vector3<f64>;

/// Distance under which two points are the same point (1 µm): the
/// continuity check, the equidistance of an arc's centre and the smallest
/// segment all use it. It is far below the resolution of the arm (an encoder
/// pulse moves the wrist by tens of µm), and far above `f64` rounding on
/// metre-sized coordinates.
pub const TOLERANCE: f64 = 1e-6;

/// Largest coordinate or radius, metres (1000 km). Far beyond any arm, and
/// small enough that λ along a path keeps better than µm resolution, which
/// sampling and locating rely on.
pub const MAX_COORDINATE: f64 = 1e6;

/// Tangent break above which the junction of two segments is a
/// [`Corner`] the planner has to stop or slow for.
pub const CORNER_ANGLE: f64 = 1e-3;

/// Sense of rotation of an arc about the plane's normal (seen with the normal
/// pointing at the viewer).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub enum Turn {
    /// Clockwise: a negative rotation about the normal.
    Cw,
    /// Counter-clockwise: a positive rotation about the normal.
    Ccw,
}

impl Turn {
    /// +1 for counter-clockwise, −1 for clockwise.
    pub fn sign(self) -> f64 {
        match self {
            Turn::Ccw => 1.0,
            Turn::Cw => -1.0,
        }
    }
}

/// The ways a script writes an arc to a given end point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ArcSpec {
    /// The shorter (at most half-circle) arc of this radius in that sense.
    Radius { radius: f64, turn: Turn },
    /// The arc about this centre in that sense; end = start is a full circle.
    Center { center: Point, turn: Turn },
    /// The arc through this point; its plane is the plane of the three
    /// points.
    Via { via: Point },
}

/// Why a path could not be built or sampled. `segment` is the 0-based index
/// of the offending segment in its path (messages number segments from 1,
/// as a person counts the statements of a `path` block).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// A corner-blending tolerance that is not a positive length.
    #[error(
        "the blend tolerance must be a positive length, found {} m; write `blend 0.5 mm`, or `blend 0 mm` for exact stops",
        tolerance
    )]
    BadTolerance { tolerance: f64 },
    /// The segment does not start where the previous one ends.
    #[error(
        "segment {}: starts {} away from where segment {} ends; a path must be continuous, so start it at the previous end point",
        segment + 1, mm(*distance), segment
    )]
    Gap { segment: usize, distance: f64 },
    /// No circle of this radius reaches from start to end.
    #[error(
        "segment {} (arc): radius {} is shorter than half the chord ({}); use a radius of at least {} or move the end point",
        segment + 1, mm(*radius), mm(*half_chord), mm_at_least(*half_chord)
    )]
    RadiusTooSmall {
        segment: usize,
        radius: f64,
        half_chord: f64,
    },
    /// A zero or negative radius.
    #[error(
        "segment {} (arc): the radius must be positive, found {}; the sense of the arc is given by `cw` or `ccw`",
        segment + 1, mm(*radius)
    )]
    NonPositiveRadius { segment: usize, radius: f64 },
    /// The via point is on the straight line through start and end, so no
    /// circle passes through the three points.
    #[error(
        "segment {} (arc): the via point lies on the straight line through the start and end points, so it defines no arc; move it off that line or use `line to`",
        segment + 1
    )]
    ViaOnChord { segment: usize },
    /// The centre is not the same distance from start and end.
    #[error(
        "segment {} (arc): the centre is {} from the start but {} from the end; move the centre or the end point so the distances agree",
        segment + 1, mm(*start_radius), mm(*end_radius)
    )]
    CenterNotEquidistant {
        segment: usize,
        start_radius: f64,
        end_radius: f64,
    },
    /// The centre of an arc is its start point.
    #[error("segment {} (arc): the centre coincides with the start point; an arc needs a radius", segment + 1)]
    ZeroRadius { segment: usize },
    /// An arc by radius or via whose end is its start: a full circle, which
    /// only a centre determines.
    #[error(
        "segment {} (arc): the end point is the start point; for a full circle give the centre (`center (y, z) cw|ccw`)",
        segment + 1
    )]
    FullCircleNeedsCenter { segment: usize },
    /// An arc's end point or centre is off the plane the arc turns in.
    #[error(
        "segment {} (arc): the {what} lies {} off the plane of the arc; arcs by radius or centre turn in the path's plane, use `via` for an arc in another plane",
        segment + 1, mm(*distance)
    )]
    NotInPlane {
        segment: usize,
        what: &'static str,
        distance: f64,
    },
    /// A segment with no length (a line whose end is its start).
    #[error("segment {}: it has no length (its end point is its start point); remove it", segment + 1)]
    ZeroLength { segment: usize },
    /// A NaN or infinite coordinate or radius, or one that makes the arc's
    /// centre overflow.
    #[error("segment {}: a coordinate or radius is not a finite number", segment + 1)]
    NonFinite { segment: usize },
    /// A coordinate or radius beyond [`MAX_COORDINATE`], or a path so long
    /// that λ no longer resolves its segments.
    #[error(
        "segment {}: coordinates or radius beyond 1000 km, or a path that long, cannot be handled with µm precision; check the units of the numbers",
        segment + 1
    )]
    OutOfRange { segment: usize },
    /// The plane normal given to [`PathBuilder::with_normal`] is zero or not
    /// finite.
    #[error("segment {} (arc): the plane normal of the path is zero or not finite", segment + 1)]
    BadNormal { segment: usize },
    /// A hand-made [`Segment::Arc`] whose basis is not orthonormal, whose
    /// radius is not positive or whose sweep is zero or beyond a full turn.
    #[error(
        "segment {} (arc): malformed arc (u, v must be orthonormal, the radius positive and the sweep non-zero and within ±2π)",
        segment + 1
    )]
    MalformedArc { segment: usize },
    /// A path with no segment.
    #[error("the path has no segment; add a `line to` or `arc to`")]
    EmptyPath,
    /// A sampling step that is not a positive finite length.
    #[error("the sampling step must be a positive length, found {}", mm(*step))]
    BadStep { step: f64 },
    /// A sampling step so small that the samples would not fit in memory.
    #[error(
        "a sampling step of {} gives {} samples, more than the limit of {limit}; use a larger step",
        mm(*step), if *count < 1e15 { format!("{count:.0}") } else { format!("{count:.1e}") }
    )]
    TooManySamples { step: f64, count: f64, limit: usize },
}

/// A length for messages: metres shown in mm, one decimal above 1 mm and
/// three significant digits below.
fn mm(metres: f64) -> String {
    let v = metres * 1e3;
    if !v.is_finite() {
        format!("{v} mm")
    } else if v.abs() >= 1.0 || v == 0.0 {
        format!("{v:.1} mm")
    } else {
        format!(
            "{v:.*} mm",
            (2 - v.abs().log10().floor() as i32).clamp(0, 9) as usize
        )
    }
}

/// A minimum length for advice, rounded up to the 0.1 mm shown so that the
/// advised value is accepted (within [`TOLERANCE`]).
fn mm_at_least(metres: f64) -> String {
    let v = ((metres - TOLERANCE) * 1e4).ceil() / 10.0;
    if v.is_finite() {
        format!("{v:.1} mm")
    } else {
        mm(metres)
    }
}
