//! The three ways of writing an arc (radius, centre, via point), each turned
//! into the one exact form [`Segment::Arc`].
//!
//! The callers have checked that every input is finite; what remains are the
//! geometric degeneracies, each reported as its own error against `segment`.

use std::f64::consts::TAU;

use nalgebra::Vector3;

use super::{GeometryError, Point, Segment, TOLERANCE, Turn};

/// The arc from `start` to `end` of radius `radius`, turning `turn` about the
/// unit `normal`: of the two such arcs, the shorter (sweep ≤ π).
pub(super) fn by_radius(
    segment: usize,
    start: Point,
    end: Point,
    radius: f64,
    turn: Turn,
    normal: Vector3<f64>,
) -> Result<Segment, GeometryError> {
    if radius <= 0.0 {
        return Err(GeometryError::NonPositiveRadius { segment, radius });
    }
    let chord = end - start;
    let off = chord.dot(&normal);
    if off.abs() > TOLERANCE {
        return Err(GeometryError::NotInPlane {
            segment,
            what: "end point",
            distance: off.abs(),
        });
    }
    let chord = chord - normal * off;
    let d = chord.norm();
    if d <= TOLERANCE {
        return Err(GeometryError::FullCircleNeedsCenter { segment });
    }
    let half = d / 2.0;
    if radius < half - TOLERANCE {
        return Err(GeometryError::RadiusTooSmall {
            segment,
            radius,
            half_chord: half,
        });
    }
    // Within the tolerance a radius just under half the chord is the half
    // circle.
    let r = radius.max(half);
    // Distance from the chord's midpoint to the centre; the centre lies on
    // the left of the chord (seen along the normal) for a counter-clockwise
    // arc, on the right for a clockwise one.
    let h = ((r - half) * (r + half)).sqrt();
    let left = normal.cross(&(chord / d));
    let center = start + chord * 0.5 + left * (h * turn.sign());
    let sweep = 2.0 * half.atan2(h) * turn.sign();
    make(segment, start, center, normal, sweep)
}

/// The arc from `start` to `end` about `center`, turning `turn` about the
/// unit `normal`; `end` = `start` (within [`TOLERANCE`]) is a full circle.
pub(super) fn by_center(
    segment: usize,
    start: Point,
    end: Point,
    center: Point,
    turn: Turn,
    normal: Vector3<f64>,
) -> Result<Segment, GeometryError> {
    for (what, p) in [("centre", center), ("end point", end)] {
        let off = (p - start).dot(&normal).abs();
        if off > TOLERANCE {
            return Err(GeometryError::NotInPlane {
                segment,
                what,
                distance: off,
            });
        }
    }
    let start_radius = (start - center).norm();
    let end_radius = (end - center).norm();
    if start_radius <= TOLERANCE {
        return Err(GeometryError::ZeroRadius { segment });
    }
    if (start_radius - end_radius).abs() > TOLERANCE {
        return Err(GeometryError::CenterNotEquidistant {
            segment,
            start_radius,
            end_radius,
        });
    }
    let sweep = if (end - start).norm() <= TOLERANCE {
        TAU * turn.sign()
    } else {
        let u = in_plane(start - center, normal);
        let v = normal.cross(&u);
        let w = end - center;
        let angle = w.dot(&v).atan2(w.dot(&u)); // (−π, π]
        match turn {
            Turn::Ccw if angle <= 0.0 => angle + TAU,
            Turn::Cw if angle >= 0.0 => angle - TAU,
            _ => angle,
        }
    };
    make(segment, start, center, normal, sweep)
}

/// The arc from `start` through `via` to `end`, in the plane of the three
/// points.
pub(super) fn by_via(
    segment: usize,
    start: Point,
    via: Point,
    end: Point,
) -> Result<Segment, GeometryError> {
    let a = via - start;
    let b = end - start;
    if b.norm() <= TOLERANCE {
        return Err(GeometryError::FullCircleNeedsCenter { segment });
    }
    let n = a.cross(&b);
    // |a × b| / |b| is the distance of the via point from the line through
    // start and end; it also covers a via point on start or end.
    if n.norm() / b.norm() <= TOLERANCE {
        return Err(GeometryError::ViaOnChord { segment });
    }
    // Circumcentre of the triangle (start, via, end).
    let center =
        start + (b * a.norm_squared() - a * b.norm_squared()).cross(&n) / (2.0 * n.norm_squared());
    // Going start → via → end turns positively about a × b.
    let normal = n.normalize();
    let u = in_plane(start - center, normal);
    let v = normal.cross(&u);
    let w = end - center;
    let angle = w.dot(&v).atan2(w.dot(&u));
    let sweep = if angle <= 0.0 { angle + TAU } else { angle };
    make(segment, start, center, normal, sweep)
}

/// The unit vector along the part of `w` in the plane of `normal`.
fn in_plane(w: Vector3<f64>, normal: Vector3<f64>) -> Vector3<f64> {
    (w - normal * w.dot(&normal)).normalize()
}

/// The arc about `center` starting at `start` with basis u (to the start),
/// v = normal × u, checked for finiteness (huge radii overflow).
fn make(
    segment: usize,
    start: Point,
    center: Point,
    normal: Vector3<f64>,
    sweep: f64,
) -> Result<Segment, GeometryError> {
    let to_start = start - center;
    let radius = to_start.norm();
    let u = in_plane(to_start, normal);
    let v = normal.cross(&u);
    let arc = Segment::Arc {
        center,
        radius,
        u,
        v,
        sweep,
    };
    match super::path::check_segment(segment, &arc) {
        Ok(()) => Ok(arc),
        Err(GeometryError::MalformedArc { .. }) => Err(GeometryError::NonFinite { segment }),
        Err(e) => Err(e),
    }
}
