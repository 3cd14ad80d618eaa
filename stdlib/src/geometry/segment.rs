//! One exact piece of a path: a straight line or a circular arc.

use nalgebra::Vector3;

use super::Point;

/// A line or a circular arc, parameterised by its own arc length
/// s ∈ [0, length].
///
/// An arc is stored as centre, radius, an orthonormal in-plane basis (u
/// pointing from the centre to the start, v a quarter turn further in the
/// positive sense about the arc's normal u × v) and a signed sweep, so that
/// the point at angle φ is `center + radius (u cos φ + v sin φ)` with φ going
/// from 0 to `sweep`. That form is the same for all three ways of writing an
/// arc and for arcs in any plane.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub enum Segment {
    Line {
        start: Point,
        end: Point,
    },
    Arc {
        center: Point,
        radius: f64,
        u: Vector3<f64>,
        v: Vector3<f64>,
        /// Signed, radians: positive turns from u towards v. ±2π is a full
        /// circle.
        sweep: f64,
    },
}

/// `s` clamped into [0, len]; NaN is taken as 0 so that no input panics.
fn clamp_s(s: f64, len: f64) -> f64 {
    if s.is_nan() { 0.0 } else { s.max(0.0).min(len) }
}

impl Segment {
    pub fn length(&self) -> f64 {
        match self {
            Segment::Line { start, end } => (end - start).norm(),
            Segment::Arc { radius, sweep, .. } => radius * sweep.abs(),
        }
    }

    pub fn start(&self) -> Point {
        match self {
            Segment::Line { start, .. } => *start,
            Segment::Arc {
                center, radius, u, ..
            } => center + u * *radius,
        }
    }

    pub fn end(&self) -> Point {
        match self {
            Segment::Line { end, .. } => *end,
            Segment::Arc { sweep, .. } => self.at_angle(*sweep),
        }
    }

    /// For an arc, the point at angle φ from the start (in the sense of u → v).
    fn at_angle(&self, phi: f64) -> Point {
        match self {
            Segment::Line { start, .. } => *start,
            Segment::Arc {
                center,
                radius,
                u,
                v,
                ..
            } => {
                let (sin, cos) = phi.sin_cos();
                center + (u * cos + v * sin) * *radius
            }
        }
    }

    /// The point at arc length `s` from the start (clamped into the segment).
    pub fn point_at(&self, s: f64) -> Point {
        let s = clamp_s(s, self.length());
        match self {
            Segment::Line { start, end } => {
                let len = (end - start).norm();
                if len > 0.0 {
                    start + (end - start) * (s / len)
                } else {
                    *start
                }
            }
            Segment::Arc { radius, sweep, .. } => self.at_angle(s / radius * sweep.signum()),
        }
    }

    /// The unit tangent, in the direction of travel, at arc length `s`
    /// (clamped into the segment).
    pub fn tangent_at(&self, s: f64) -> Vector3<f64> {
        match self {
            Segment::Line { start, end } => (end - start).normalize(),
            Segment::Arc {
                radius,
                u,
                v,
                sweep,
                ..
            } => {
                let s = clamp_s(s, self.length());
                let (sin, cos) = (s / radius * sweep.signum()).sin_cos();
                (v * cos - u * sin) * sweep.signum()
            }
        }
    }

    /// The unit tangent at the start: [`Self::tangent_at`] at 0, without
    /// the trigonometry.
    pub fn start_tangent(&self) -> Vector3<f64> {
        match self {
            Segment::Line { start, end } => (end - start).normalize(),
            Segment::Arc { v, sweep, .. } => v * sweep.signum(),
        }
    }

    /// The end point and the unit tangent there, from one sine and cosine
    /// (to rounding, [`Self::end`] and [`Self::tangent_at`] the length).
    pub fn end_frame(&self) -> (Point, Vector3<f64>) {
        match (self, self.end_basis()) {
            (
                Segment::Arc {
                    center,
                    radius,
                    sweep,
                    ..
                },
                Some((out, along)),
            ) => (center + out * *radius, along * sweep.signum()),
            _ => (self.end(), self.start_tangent()),
        }
    }

    /// For an arc, its basis turned through the sweep: the unit vector from
    /// the centre to the end, and the one a quarter turn further (u and v
    /// of the same circle started at the end). `None` for a line.
    pub fn end_basis(&self) -> Option<(Vector3<f64>, Vector3<f64>)> {
        match self {
            Segment::Line { .. } => None,
            Segment::Arc { u, v, sweep, .. } => {
                let (sin, cos) = sweep.sin_cos();
                Some((u * cos + v * sin, v * cos - u * sin))
            }
        }
    }

    /// The piece from arc length `s0` to `s1` (0 ≤ s0 < s1 ≤ length), as
    /// exact as the segment: an arc keeps its centre and radius.
    pub fn part(&self, s0: f64, s1: f64) -> Segment {
        match self {
            Segment::Line { .. } => Segment::Line {
                start: self.point_at(s0),
                end: self.point_at(s1),
            },
            Segment::Arc {
                center,
                radius,
                u,
                v,
                sweep,
            } => {
                let sign = sweep.signum();
                let (sin, cos) = (s0 / radius * sign).sin_cos();
                Segment::Arc {
                    center: *center,
                    radius: *radius,
                    u: u * cos + v * sin,
                    v: v * cos - u * sin,
                    sweep: (s1 - s0) / radius * sign,
                }
            }
        }
    }

    /// The distance from `p` to the nearest point of the segment.
    pub fn distance_to(&self, p: &Point) -> f64 {
        match self {
            Segment::Line { start, end } => {
                let d = end - start;
                let t = ((p - start).dot(&d) / d.norm_squared()).clamp(0.0, 1.0);
                if t.is_nan() {
                    return (p - start).norm();
                }
                (start + d * t - p).norm()
            }
            Segment::Arc {
                center,
                radius,
                u,
                v,
                sweep,
            } => {
                let w = p - center;
                let normal = u.cross(v);
                let h = w.dot(&normal);
                let flat = w - normal * h;
                let phi = flat.dot(v).atan2(flat.dot(u));
                let turned = (phi * sweep.signum()).rem_euclid(std::f64::consts::TAU);
                let ends = (p - self.start()).norm().min((p - self.end()).norm());
                if turned <= sweep.abs() {
                    ((flat.norm() - radius).powi(2) + h * h).sqrt().min(ends)
                } else {
                    ends
                }
            }
        }
    }

    /// 1/radius for an arc, 0 for a line.
    pub fn curvature(&self) -> f64 {
        match self {
            Segment::Line { .. } => 0.0,
            Segment::Arc { radius, .. } => 1.0 / radius,
        }
    }

    /// The normal of the plane an arc turns in, oriented so that its sweep
    /// is positive (counter-clockwise) about it; `None` for a line.
    pub fn arc_normal(&self) -> Option<Vector3<f64>> {
        match self {
            Segment::Line { .. } => None,
            Segment::Arc { u, v, sweep, .. } => Some(u.cross(v) * sweep.signum()),
        }
    }

    pub fn is_arc(&self) -> bool {
        matches!(self, Segment::Arc { .. })
    }

    /// "line" or "arc", for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Segment::Line { .. } => "line",
            Segment::Arc { .. } => "arc",
        }
    }
}
