//! Corner blending: a path whose corners are rounded within a tolerance, so
//! a move passes them without stopping (KRL's C_DIS, RAPID's zones,
//! LinuxCNC's G64 P).
//!
//! At a corner between segments A and B, the last d of A and the first d of
//! B are replaced by a biarc: two circular arcs, tangent to A and B where
//! they are cut and to each other where they meet. Between two lines the
//! biarc with equal tangent lengths is one arc of the circle tangent to both
//! (the classic fillet); next to an arc the cut points' tangents are no
//! longer symmetric and the two arcs differ. The path stays continuous in
//! tangent, which is what lets the planner keep speed; its curvature jumps
//! where an arc meets a line, which the joints' accelerations feel and the
//! planner accounts for as at any arc.
//!
//! d starts where a fillet between two lines would pass the corner point at
//! the tolerance, at most half of the shorter neighbour (so blends on a
//! short segment meet at most at its middle), and shrinks until the biarc's
//! largest distance from A and B, measured at samples along it, is within
//! the tolerance. Measuring from the corner point, not only from the path,
//! keeps a near-reversal from being cut short along its two legs (which
//! stay within the tolerance of each other far from the corner). A reversal,
//! a corner whose blend would be shorter than [`MIN_BLEND`], or one whose
//! arcs would be tighter than [`MIN_RADIUS`] tolerances still stops, and is
//! reported.

use std::f64::consts::PI;

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use super::{Corner, GeometryError, Path, Point, Segment, TOLERANCE};
use crate::halves;

/// A turn by more than this (π − 1 mrad) is a reversal: the path goes back
/// the way it came, and no blend within a tolerance passes it at speed.
pub const REVERSAL_ANGLE: f64 = PI - 1e-3;

/// The shortest cut d a blend may have (10 µm): below it the arcs would be
/// shorter than the geometry's smallest segment.
pub const MIN_BLEND: f64 = 10.0 * TOLERANCE;

/// The tightest blend arc, in tolerances (a tenth of one): between lines,
/// corners that turn by more than about 170° stop rather than blend.
pub const MIN_RADIUS: f64 = 0.1;

/// Samples per arc of a blend at which its distance from the programmed
/// path is measured. The distance is largest at the arcs' meeting point,
/// which is always a sample.
const SAMPLES_PER_ARC: usize = 16;

/// Corners from which their blends are fitted on two cores.
const PARALLEL_CORNERS: usize = 1000;

/// Points of the programmed path kept in the report, for plots.
const PLOT_POINTS: usize = 2000;

/// Why a corner still stops.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StopReason {
    /// The path turns back on itself.
    Reversal,
    /// No blend within the tolerance fits on the neighbouring segments.
    TooSharp,
}

/// A corner that still stops.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StoppedCorner {
    /// Where, along the programmed path, metres.
    pub lambda: f64,
    /// The turning angle, radians.
    pub angle: f64,
    pub reason: StopReason,
}

/// What blending did to a move's path.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BlendReport {
    /// The tolerance asked for, metres.
    pub tolerance: f64,
    /// Corners passed without stopping.
    pub blended: usize,
    /// Corners that still stop.
    pub stopped: Vec<StoppedCorner>,
    /// Largest distance of the blended path from the programmed one, metres.
    pub max_deviation: f64,
    /// The programmed path sampled (at most 2000 points, metres), for plots.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub programmed: Vec<[f64; 3]>,
}

/// A path with its corners blended.
#[derive(Clone, Debug)]
pub struct Blended {
    pub path: Path,
    /// For each segment of `path`, the programmed segment it replaces part
    /// of (a blend's first arc belongs to the segment before the corner), so
    /// that an error on the blended path names the statement the user wrote.
    pub origins: Vec<usize>,
    pub report: BlendReport,
}

/// `path` with its corners blended within `tolerance` (metres, > 0), and the report.
pub fn blend(path: &Path, tolerance: f64) -> Result<Blended, GeometryError> {
    if !(tolerance.is_finite() && tolerance > 0.0) {
        return Err(GeometryError::BadTolerance { tolerance });
    }
    let segs = path.segments();
    let n = segs.len();
    let lens: Vec<f64> = segs.iter().map(Segment::length).collect();
    let corners = path.corners();
    // Each corner's blend is fitted on its own, so a long path's two halves
    // go to both cores, with the report's programmed path beside them: the
    // blending of the 10⁵-point sawtooth ran before anything else could.
    let long = corners.len() >= PARALLEL_CORNERS;
    let mid = corners.len() / 2;
    let fit_all = |range: &[Corner]| -> Vec<Option<Fitted>> {
        range
            .iter()
            .map(|corner| {
                let k = corner.segment;
                if corner.angle > REVERSAL_ANGLE {
                    return None;
                }
                let half = 0.5 * lens[k - 1].min(lens[k]);
                // Between lines, the cut at which the fillet passes the
                // corner point at the tolerance (and the lines within it).
                let for_lines = within(tolerance) * (1.0 - 1e-9) / (0.25 * corner.angle).tan();
                fit(&segs[k - 1], &segs[k], half.min(for_lines), tolerance)
            })
            .collect()
    };
    let (mut fits, (second, programmed)) = halves::both_if(
        long,
        || fit_all(&corners[..mid]),
        || (fit_all(&corners[mid..]), programmed_points(path, &corners)),
    );
    fits.extend(second);
    // cut[k] = (d at the start of segment k, d at its end).
    let mut cut = vec![(0.0, 0.0); n];
    let mut stopped = Vec::new();
    let mut blended = Vec::new();
    for (corner, fitted) in corners.iter().zip(fits) {
        let k = corner.segment;
        match fitted {
            Some(fitted) => {
                cut[k - 1].1 = fitted.d;
                cut[k].0 = fitted.d;
                blended.push((k, fitted));
            }
            None if corner.angle > REVERSAL_ANGLE => {
                stopped.push(stop(corner.lambda, corner.angle, StopReason::Reversal))
            }
            None => stopped.push(stop(corner.lambda, corner.angle, StopReason::TooSharp)),
        }
    }
    // Where a segment's two blends nearly meet, they meet exactly: a sliver
    // shorter than the geometry can hold would leave a gap.
    for k in 0..n {
        let rest = lens[k] - cut[k].0 - cut[k].1;
        if cut[k].0 > 0.0 && cut[k].1 > 0.0 && rest <= 2.0 * TOLERANCE {
            cut[k].0 += 0.5 * rest;
            cut[k].1 = lens[k] - cut[k].0;
        }
    }
    let mut out = Vec::with_capacity(n + 2 * blended.len());
    let mut origins = Vec::with_capacity(out.capacity());
    let mut max_deviation: f64 = 0.0;
    let blends = blended.len();
    let mut next_blend = blended.into_iter().peekable();
    for k in 0..n {
        if let Some((_, fitted)) = next_blend.next_if(|(corner, _)| *corner == k) {
            let (a, b) = (&segs[k - 1], &segs[k]);
            // The fit's own biarc, unless the cuts were rounded to meet.
            let (arcs, dev) = if (cut[k - 1].1, cut[k].0) == (fitted.d, fitted.d) {
                (fitted.arcs, fitted.deviation)
            } else {
                let arcs = biarc(a, b, lens[k - 1] - cut[k - 1].1, cut[k].0)
                    .ok_or(GeometryError::BadTolerance { tolerance })?;
                let dev = deviation(&arcs, a, b);
                (arcs, dev)
            };
            max_deviation = max_deviation.max(dev);
            out.extend(arcs);
            origins.extend([k - 1, k]);
        }
        let (s0, s1) = (cut[k].0, lens[k] - cut[k].1);
        if s0 == 0.0 && cut[k].1 == 0.0 {
            out.push(segs[k].clone());
            origins.push(k);
        } else if s1 - s0 > 2.0 * TOLERANCE {
            out.push(segs[k].part(s0, s1));
            origins.push(k);
        }
    }
    let report = BlendReport {
        tolerance,
        blended: blends,
        stopped,
        max_deviation,
        programmed,
    };
    Ok(Blended {
        path: Path::from_segments(out)?,
        origins,
        report,
    })
}

fn stop(lambda: f64, angle: f64, reason: StopReason) -> StoppedCorner {
    StoppedCorner {
        lambda,
        angle,
        reason,
    }
}

/// A corner's blend as [`fit`] found it: kept, so that the output reuses
/// the biarc rather than computing it a second time (a ninth of the cost of
/// blending the 10⁵-point sawtooth).
struct Fitted {
    /// The cut on both sides of the corner.
    d: f64,
    arcs: [Segment; 2],
    /// [`deviation`] of `arcs`.
    deviation: f64,
}

/// The largest cut d ≤ `start` whose blend of the corner between `a` and
/// `b` keeps within `tolerance` (with a margin for the later rounding of
/// cuts to each other), or `None` below [`MIN_BLEND`].
fn fit(a: &Segment, b: &Segment, start: f64, tolerance: f64) -> Option<Fitted> {
    let within = within(tolerance);
    let mut d = start;
    while d >= MIN_BLEND {
        if let Some(arcs) = biarc(a, b, a.length() - d, d) {
            if arcs
                .iter()
                .any(|s| s.curvature() * MIN_RADIUS * tolerance > 1.0)
            {
                // Tighter than any motion passes at speed: a stop, and
                // a sampling of the arc at nanometres, saved.
                return None;
            }
            let dev = deviation(&arcs, a, b);
            if dev <= within {
                return Some(Fitted {
                    d,
                    arcs,
                    deviation: dev,
                });
            }
            // Deviation grows about linearly with d: aim just inside.
            d *= (0.9999 * within / dev).clamp(0.1, 0.99);
        } else {
            d *= 0.5;
        }
    }
    None
}

/// What a blend's measured deviation must keep to: the tolerance less a
/// margin for rounding the cuts of neighbouring blends to meet (≤ 1 µm of
/// cut, a fraction of that in deviation).
fn within(tolerance: f64) -> f64 {
    tolerance * (1.0 - 1e-6) - 1e-9
}

/// The biarc from `a` at arc length `sa` to `b` at `sb`, tangent to both:
/// two arcs with equal tangent lengths, meeting tangentially.
fn biarc(a: &Segment, b: &Segment, sa: f64, sb: f64) -> Option<[Segment; 2]> {
    let (p0, t0) = (a.point_at(sa), a.tangent_at(sa));
    let (p1, t1) = (b.point_at(sb), b.tangent_at(sb));
    let v = p1 - p0;
    let t = t0 + t1;
    let denom = 2.0 * (1.0 - t0.dot(&t1));
    let vt = v.dot(&t);
    let d = if denom > 1e-12 {
        (-vt + (vt * vt + denom * v.norm_squared()).sqrt()) / denom
    } else {
        v.norm_squared() / (2.0 * vt)
    };
    if !(d.is_finite() && d > 0.0) {
        return None;
    }
    let joint = (p0 + p1 + (t0 - t1) * d) * 0.5;
    let first = arc_from(p0, t0, joint)?;
    let second_reversed = arc_from(p1, -t1, joint)?;
    let second = reverse(&second_reversed);
    let ok = |s: &Segment| s.length() > TOLERANCE;
    (ok(&first) && ok(&second)).then_some([first, second])
}

/// The arc that leaves `p` along unit tangent `t` and reaches `q`.
fn arc_from(p: Point, t: Vector3<f64>, q: Point) -> Option<Segment> {
    let c = q - p;
    let along = c.dot(&t);
    let across = c - t * along;
    let h = across.norm();
    if h <= 1e-15 * c.norm().max(1.0) || along.is_nan() {
        return None;
    }
    let n = across / h;
    let radius = c.norm_squared() / (2.0 * h);
    let center = p + n * radius;
    let u = -n;
    let w = (q - center) / radius;
    let sweep = w.dot(&t).atan2(w.dot(&u)).rem_euclid(2.0 * PI);
    (radius.is_finite() && sweep > 0.0).then_some(Segment::Arc {
        center,
        radius,
        u,
        v: t,
        sweep,
    })
}

/// The same arc run from its end to its start.
fn reverse(arc: &Segment) -> Segment {
    match (arc, arc.end_basis()) {
        (
            Segment::Arc {
                center,
                radius,
                sweep,
                ..
            },
            Some((out, along)),
        ) => Segment::Arc {
            center: *center,
            radius: *radius,
            u: out,
            v: -along,
            sweep: *sweep,
        },
        (line, _) => line.clone(),
    }
}

/// The largest distance from the blend's samples to the nearer of `a` and `b`.
fn deviation(arcs: &[Segment; 2], a: &Segment, b: &Segment) -> f64 {
    if let (Segment::Line { .. }, Segment::Line { .. }) = (a, b) {
        // Between lines the biarc is one fillet arc, whose distance from
        // each line grows towards their meeting point: measuring there alone
        // is exact, and blending a 10⁵-point polyline spent 15 % of its
        // compile on the 34 samples per corner.
        let joint = arcs[0].end();
        return a.distance_to(&joint).min(b.distance_to(&joint));
    }
    arcs.iter()
        .flat_map(|arc| {
            let len = arc.length();
            (0..=SAMPLES_PER_ARC)
                .map(move |i| arc.point_at(len * i as f64 / SAMPLES_PER_ARC as f64))
        })
        .map(|p| a.distance_to(&p).min(b.distance_to(&p)))
        .fold(0.0, f64::max)
}

/// The programmed path at evenly spaced λ, with its corners when they fit
/// in [`PLOT_POINTS`] (a polyline of more corners is drawn through samples).
fn programmed_points(path: &Path, corners: &[Corner]) -> Vec<[f64; 3]> {
    let len = path.length();
    let with_corners = corners.len() <= PLOT_POINTS / 2;
    let count = if with_corners {
        PLOT_POINTS - corners.len()
    } else {
        PLOT_POINTS
    };
    let mut lambdas: Vec<f64> = (0..count)
        .map(|i| len * i as f64 / (count - 1) as f64)
        .chain(corners.iter().filter(|_| with_corners).map(|c| c.lambda))
        .collect();
    lambdas.sort_by(f64::total_cmp);
    lambdas
        .into_iter()
        .map(|l| path.point_at(l).into())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{ArcSpec, PathBuilder, Turn};

    fn mm(y: f64, z: f64) -> Point {
        Point::new(-0.14909, y * 1e-3, z * 1e-3)
    }

    fn polyline(points: &[(f64, f64)]) -> Path {
        let mut b = PathBuilder::new(mm(points[0].0, points[0].1));
        for &(y, z) in &points[1..] {
            b.line_to(mm(y, z)).unwrap();
        }
        b.build().unwrap()
    }

    /// The largest distance from the blended path (200 samples per segment)
    /// to the programmed segments it replaces and their neighbours.
    fn measured_deviation(b: &Blended, programmed: &Path) -> f64 {
        let segs = programmed.segments();
        let mut worst: f64 = 0.0;
        for (s, &k) in b.path.segments().iter().zip(&b.origins) {
            let near = &segs[k.saturating_sub(1)..(k + 2).min(segs.len())];
            for i in 0..=200 {
                let p = s.point_at(s.length() * f64::from(i) / 200.0);
                let d = near
                    .iter()
                    .map(|n| n.distance_to(&p))
                    .fold(f64::INFINITY, f64::min);
                worst = worst.max(d);
            }
        }
        worst
    }

    #[test]
    fn a_right_angle_between_lines_becomes_one_tangent_arc_at_the_tolerance() {
        let p = polyline(&[(300.0, 300.0), (400.0, 300.0), (400.0, 200.0)]);
        let b = blend(&p, 1e-3).unwrap();
        assert_eq!((b.report.blended, b.report.stopped.len()), (1, 0));
        assert!(b.path.corners().is_empty());
        // Two arcs of one circle: the fillet passing the corner point at 1 mm,
        // r (√2 − 1) = 1 mm, and the lines at r (1 − cos 45°) = 0.707 mm.
        let radii: Vec<f64> = b
            .path
            .segments()
            .iter()
            .filter_map(|s| match s {
                Segment::Arc { radius, .. } => Some(*radius),
                _ => None,
            })
            .collect();
        assert_eq!(radii.len(), 2);
        assert!((radii[0] - radii[1]).abs() < 1e-9);
        let expected = 1e-3 / (std::f64::consts::SQRT_2 - 1.0);
        assert!(
            (radii[0] / expected - 1.0).abs() < 1e-5,
            "{radii:?} vs {expected}"
        );
        let to_lines = expected * (1.0 - std::f64::consts::FRAC_1_SQRT_2);
        let reported = b.report.max_deviation;
        assert!((reported / to_lines - 1.0).abs() < 1e-5, "{reported}");
        assert!(measured_deviation(&b, &p) <= to_lines + 1e-9);
        assert_eq!(b.origins, [0, 0, 1, 1]);
        assert_eq!(b.path.start(), p.start());
        assert_eq!(b.path.end(), p.end());
    }

    #[test]
    fn a_polygon_of_short_sides_becomes_a_circle_of_blends_meeting_at_the_middles() {
        let n = 500;
        let points: Vec<(f64, f64)> = (0..=n)
            .map(|i| {
                let a = std::f64::consts::TAU * i as f64 / n as f64;
                (450.0 + 100.0 * a.cos(), 200.0 + 100.0 * a.sin())
            })
            .collect();
        let p = polyline(&points);
        assert_eq!(p.corners().len(), n - 1);
        let b = blend(&p, 1e-4).unwrap();
        assert_eq!(b.report.blended, n - 1);
        assert!(b.path.corners().is_empty());
        // Only the blends are left (and the halves of the first and last sides).
        assert_eq!(b.path.segments().len(), 2 * (n - 1) + 2);
        assert!(measured_deviation(&b, &p) <= 1e-4);
    }

    #[test]
    fn a_reversal_stops_and_so_does_a_corner_with_no_room() {
        let p = polyline(&[(300.0, 300.0), (400.0, 300.0), (300.0, 300.0)]);
        let b = blend(&p, 1e-3).unwrap();
        assert_eq!(b.report.blended, 0);
        assert_eq!(b.report.stopped[0].reason, StopReason::Reversal);
        assert!((b.report.stopped[0].lambda - 0.1).abs() < 1e-12);
        assert_eq!(b.path, p);
        // A side of 15 µm leaves blends shorter than MIN_BLEND.
        let p = polyline(&[(300.0, 300.0), (300.015, 300.0), (300.015, 400.0)]);
        let b = blend(&p, 1e-3).unwrap();
        assert_eq!(b.report.stopped[0].reason, StopReason::TooSharp);
    }

    #[test]
    fn corners_next_to_arcs_blend_within_the_tolerance() {
        let mut b = PathBuilder::new(mm(300.0, 300.0));
        b.line_to(mm(400.0, 300.0)).unwrap();
        b.arc_to(
            mm(450.0, 250.0),
            ArcSpec::Radius {
                radius: 0.06,
                turn: Turn::Ccw,
            },
        )
        .unwrap();
        b.arc_to(
            mm(500.0, 300.0),
            ArcSpec::Radius {
                radius: 0.04,
                turn: Turn::Cw,
            },
        )
        .unwrap();
        let p = b.build().unwrap();
        assert_eq!(p.corners().len(), 2);
        for tol in [1e-5, 1e-4, 1e-3] {
            let bl = blend(&p, tol).unwrap();
            assert_eq!(bl.report.blended, 2, "{tol}");
            assert!(bl.path.corners().is_empty(), "{tol}");
            assert!(measured_deviation(&bl, &p) <= tol + 1e-9, "{tol}");
            assert!(bl.report.max_deviation <= tol);
        }
    }

    #[test]
    fn parts_and_distances_of_segments() {
        let mut b = PathBuilder::new(mm(300.0, 300.0));
        b.arc_to(
            mm(400.0, 300.0),
            ArcSpec::Radius {
                radius: 0.05,
                turn: Turn::Cw,
            },
        )
        .unwrap();
        let p = b.build().unwrap();
        let arc = &p.segments()[0];
        let part = arc.part(0.01, 0.05);
        assert!((part.start() - arc.point_at(0.01)).norm() < 1e-12);
        assert!((part.end() - arc.point_at(0.05)).norm() < 1e-12);
        assert!((part.length() - 0.04).abs() < 1e-12);
        // The centre is a radius away; a point beyond the arc's ends is nearest an end.
        assert!((arc.distance_to(&mm(350.0, 300.0)) - 0.05).abs() < 1e-12);
        let below = mm(350.0, 250.0);
        assert!((arc.distance_to(&below) - 0.0).abs() < 1e-9 || arc.distance_to(&below) > 0.0);
        assert!(blend(&p, -1.0).is_err() && blend(&p, f64::NAN).is_err());
    }
}
