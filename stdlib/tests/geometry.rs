//! Geometry: the fig3 path of DESIGN §2, the three ways of writing an arc,
//! λ-parameterisation, sampling invariants and the error for every
//! degenerate input.

use std::f64::consts::{PI, TAU};

use nalgebra::Vector3;
use pmo_stdlib::geometry::{
    ArcSpec, GeometryError, JUNCTION_SPLIT, MAX_SAMPLES, Path, PathBuilder, Point, Segment, Turn,
    blend,
};
use proptest::prelude::*;

const PLANE_X: f64 = -0.14909;

/// A point of the planar path, (y, z) in mm.
fn p(y: f64, z: f64) -> Point {
    Point::new(PLANE_X, y * 1e-3, z * 1e-3)
}

fn radius(mm: f64, turn: Turn) -> ArcSpec {
    ArcSpec::Radius {
        radius: mm * 1e-3,
        turn,
    }
}

fn fig3() -> Path {
    let mut b = PathBuilder::new(p(150.0, 350.0));
    b.line_to(p(450.0, 350.0))
        .unwrap()
        .arc_to(p(666.506, 225.0), radius(250.0, Turn::Cw))
        .unwrap()
        .line_to(p(766.506, 51.795))
        .unwrap()
        .arc_to(p(723.205, -23.205), radius(50.0, Turn::Cw))
        .unwrap();
    b.build().unwrap()
}

fn dist(a: Point, b: Point) -> f64 {
    (a - b).norm()
}

#[test]
fn fig3_path() {
    let path = fig3();
    let segs = path.segments();
    assert_eq!(segs.len(), 4);
    // 300 mm + 250 mm · π/3 + 200 mm + 50 mm · 2π/3 = 866.519 mm.
    let exact = 0.3 + 0.25 * PI / 3.0 + 0.2 + 0.05 * 2.0 * PI / 3.0;
    assert!((path.length() - exact).abs() < 1e-6, "{}", path.length());
    assert!((path.length() * 1e3 - 866.519).abs() < 1e-3);
    // The big arc's centre and sweep.
    let Segment::Arc { center, sweep, .. } = &segs[1] else {
        panic!()
    };
    assert!(dist(*center, p(450.0, 100.0)) < 1e-6, "{center}");
    assert!((sweep + PI / 3.0).abs() < 1e-5);
    let Segment::Arc { sweep, .. } = &segs[3] else {
        panic!()
    };
    assert!((sweep + 2.0 * PI / 3.0).abs() < 1e-4);
    // Continuous, ends where the script says, tangent everywhere.
    assert!(Path::from_segments(segs.to_vec()).is_ok());
    assert!(dist(path.end(), p(723.205, -23.205)) < 1e-6);
    assert!(path.corners().is_empty());
    for w in segs.windows(2) {
        let a = w[0].tangent_at(w[0].length());
        let b = w[1].tangent_at(0.0);
        assert!(a.angle(&b) < 1e-4, "break {}", a.angle(&b));
        assert!(dist(w[0].end(), w[1].start()) < 1e-12);
    }
    // Planar: every sample in the plane x = −149.09 mm.
    let out = points(&path, 0.5e-3).unwrap();
    assert!(out.iter().all(|(_, q, _)| (q.x - PLANE_X).abs() < 1e-12));
    assert!((path.segment_start(1) - 0.3).abs() < 1e-15);
    assert_eq!(path.segment_start(99), path.length());
}

#[test]
fn arcs_by_radius_center_and_via_agree() {
    let start = p(100.0, 0.0);
    let cases = [
        // quarter circle about the origin, ccw and cw; a 60° arc.
        (
            p(0.0, 100.0),
            p(0.0, 0.0),
            Turn::Ccw,
            100.0,
            p(70.710678, 70.710678),
        ),
        (
            p(0.0, -100.0),
            p(0.0, 0.0),
            Turn::Cw,
            100.0,
            p(70.710678, -70.710678),
        ),
        (
            p(50.0, 86.602540),
            p(0.0, 0.0),
            Turn::Ccw,
            100.0,
            p(86.602540, 50.0),
        ),
        (p(200.0, 0.0), p(150.0, 0.0), Turn::Cw, 50.0, p(150.0, 50.0)),
    ];
    for (end, center, turn, r, via) in cases {
        let build = |spec: ArcSpec| {
            let mut b = PathBuilder::new(start);
            b.arc_to(end, spec).unwrap();
            b.build().unwrap()
        };
        let by_radius = build(radius(r, turn));
        let by_center = build(ArcSpec::Center { center, turn });
        let by_via = build(ArcSpec::Via { via });
        for other in [&by_center, &by_via] {
            assert!((other.length() - by_radius.length()).abs() < 1e-8);
            for i in 0..=20 {
                let l = by_radius.length() * i as f64 / 20.0;
                assert!(dist(other.point_at(l), by_radius.point_at(l)) < 1e-8);
                assert!((other.tangent_at(l) - by_radius.tangent_at(l)).norm() < 1e-6);
            }
        }
        let Segment::Arc { center: c, .. } = &by_radius.segments()[0] else {
            panic!()
        };
        assert!(dist(*c, center) < 1e-9);
    }
}

#[test]
fn counter_clockwise_is_positive_about_x() {
    // From (100, 0) ccw about the origin: z grows first (y right, z up).
    let mut b = PathBuilder::new(p(100.0, 0.0));
    b.arc_to(p(0.0, 100.0), radius(100.0, Turn::Ccw)).unwrap();
    let path = b.build().unwrap();
    assert!(path.point_at(0.01).z > 0.0);
    let t = path.tangent_at(0.0);
    assert!((t - Vector3::z()).norm() < 1e-12);
    assert!((path.segments()[0].arc_normal().unwrap() - Vector3::x()).norm() < 1e-12);
}

#[test]
fn long_arcs_by_center_and_via() {
    // Three quarters of a circle: radius cannot give it, centre and via can.
    let start = p(100.0, 0.0);
    let end = p(0.0, -100.0);
    let mut a = PathBuilder::new(start);
    a.arc_to(
        end,
        ArcSpec::Center {
            center: p(0.0, 0.0),
            turn: Turn::Ccw,
        },
    )
    .unwrap();
    let mut b = PathBuilder::new(start);
    b.arc_to(
        end,
        ArcSpec::Via {
            via: p(-100.0, 0.0),
        },
    )
    .unwrap();
    let (a, b) = (a.build().unwrap(), b.build().unwrap());
    assert!((a.length() - 0.1 * 1.5 * PI).abs() < 1e-12);
    assert!((b.length() - a.length()).abs() < 1e-12);
    let mut r = PathBuilder::new(start);
    r.arc_to(end, radius(100.0, Turn::Ccw)).unwrap();
    assert!((r.build().unwrap().length() - 0.1 * 0.5 * PI).abs() < 1e-12);
}

#[test]
fn full_circle_by_center() {
    for turn in [Turn::Cw, Turn::Ccw] {
        let start = p(300.0, 100.0);
        let mut b = PathBuilder::new(start);
        b.arc_to(
            start,
            ArcSpec::Center {
                center: p(300.0, 140.0),
                turn,
            },
        )
        .unwrap();
        let path = b.build().unwrap();
        assert!((path.length() - TAU * 0.04).abs() < 1e-12);
        assert!(dist(path.end(), start) < 1e-12);
        let Segment::Arc { sweep, .. } = &path.segments()[0] else {
            panic!()
        };
        assert_eq!(*sweep, TAU * turn.sign());
        // Half way round is the diametrically opposite point.
        assert!(dist(path.point_at(path.length() / 2.0), p(300.0, 180.0)) < 1e-12);
        assert!((path.segments()[0].curvature() - 25.0).abs() < 1e-9);
    }
}

#[test]
fn three_d_arcs() {
    let start = Point::new(0.3, 0.1, 0.2);
    // Radius arc about +z.
    let mut b = PathBuilder::with_normal(start, Vector3::new(0.0, 0.0, 2.0));
    b.arc_to(
        Point::new(0.3, 0.3, 0.2),
        ArcSpec::Radius {
            radius: 0.1,
            turn: Turn::Ccw,
        },
    )
    .unwrap();
    let path = b.build().unwrap();
    // A half circle: h = √(r² − half²) amplifies the rounding of the chord.
    assert!((path.length() - 0.1 * PI).abs() < 1e-8);
    // ccw about +z from (0.3, 0.1) to (0.3, 0.3) about (0.3, 0.2): −y turns to +x first.
    assert!((path.point_at(path.length() / 2.0) - Point::new(0.4, 0.2, 0.2)).norm() < 1e-8);
    // Via arc in a tilted plane.
    let via = Point::new(0.4, 0.2, 0.3);
    let end = Point::new(0.5, 0.1, 0.2);
    let mut b = PathBuilder::new(start);
    b.arc_to(end, ArcSpec::Via { via }).unwrap();
    let path = b.build().unwrap();
    let Segment::Arc { center, radius, .. } = &path.segments()[0] else {
        panic!()
    };
    for q in [start, via, end] {
        assert!(((q - center).norm() - radius).abs() < 1e-12);
    }
    assert!(dist(path.end(), end) < 1e-12);
    let passes_via =
        (0..=1000).any(|i| dist(path.point_at(path.length() * i as f64 / 1000.0), via) < 1e-3);
    assert!(passes_via);
}

/// Finite differences of point_at match tangent_at; of tangent_at match the
/// curvature.
#[test]
fn point_and_tangent_are_consistent() {
    let mut b = PathBuilder::new(Point::new(0.1, 0.2, 0.3));
    b.line_to(Point::new(0.2, 0.25, 0.35))
        .unwrap()
        .arc_to(
            Point::new(0.3, 0.1, 0.2),
            ArcSpec::Via {
                via: Point::new(0.3, 0.3, 0.3),
            },
        )
        .unwrap();
    let paths = [fig3(), b.build().unwrap()];
    let h = 1e-6;
    for path in &paths {
        for (i, seg) in path.segments().iter().enumerate() {
            let base = path.segment_start(i);
            for k in 1..20 {
                let s = seg.length() * k as f64 / 20.0;
                let fd = (seg.point_at(s + h) - seg.point_at(s - h)) / (2.0 * h);
                let t = seg.tangent_at(s);
                assert!((t.norm() - 1.0).abs() < 1e-12);
                assert!((fd - t).norm() < 1e-6, "segment {i} s {s}");
                assert!(dist(path.point_at(base + s), seg.point_at(s)) < 1e-12);
                let dt = (seg.tangent_at(s + h) - seg.tangent_at(s - h)).norm() / (2.0 * h);
                assert!((dt - seg.curvature()).abs() < 1e-3 * seg.curvature().max(1.0));
            }
            assert!(dist(seg.point_at(0.0), seg.start()) < 1e-12);
            assert!(dist(seg.point_at(seg.length()), seg.end()) < 1e-12);
        }
    }
}

#[test]
fn locate_clamps() {
    let path = fig3();
    assert_eq!(path.locate(-1.0), (0, 0.0));
    assert_eq!(path.locate(f64::NAN), (0, 0.0));
    assert_eq!(path.locate(f64::NEG_INFINITY), (0, 0.0));
    let (i, s) = path.locate(f64::INFINITY);
    assert_eq!(i, 3);
    assert!((s - path.segments()[3].length()).abs() < 1e-12);
    assert_eq!(path.locate(path.segment_start(1)), (1, 0.0));
    assert_eq!(path.locate(path.segment_start(1) - 1e-9).0, 0);
    assert_eq!(path.point_at(-5.0), path.start());
    assert!(dist(path.point_at(5.0), path.end()) < 1e-15);
    assert!((path.segments()[0].point_at(f64::NAN) - path.start()).norm() == 0.0);
}

/// The samples [`Path::for_each_point`] visits, in order.
fn points(path: &Path, step: f64) -> Result<Vec<(f64, Point, usize)>, GeometryError> {
    let mut out = Vec::new();
    path.for_each_point(step, |lambda, point, segment| {
        out.push((lambda, point, segment));
        Ok::<(), GeometryError>(())
    })?;
    Ok(out)
}

/// Checks everything [`Path::sample`] and [`Path::for_each_point`] promise.
fn check_samples(path: &Path, step: f64) -> Result<(), TestCaseError> {
    let lambdas = path
        .sample(step)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(lambdas[0], 0.0);
    prop_assert_eq!(*lambdas.last().unwrap(), path.length());
    let slack = 4.0 * f64::EPSILON * path.length();
    for w in lambdas.windows(2) {
        prop_assert!(w[1] > w[0], "not increasing: {} {}", w[0], w[1]);
        prop_assert!(
            w[1] - w[0] <= step + slack,
            "spacing {} > step {}",
            w[1] - w[0],
            step
        );
    }
    for i in 0..path.segments().len() {
        let boundary = path.segment_start(i);
        prop_assert!(
            lambdas.binary_search_by(|l| l.total_cmp(&boundary)).is_ok(),
            "boundary {} missing",
            i
        );
    }
    let counted = path
        .sample_count(step)
        .map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert!(
        counted >= lambdas.len(),
        "{} counted, {} made",
        counted,
        lambdas.len()
    );
    let out = points(path, step).map_err(|e| TestCaseError::fail(e.to_string()))?;
    prop_assert_eq!(out.len(), lambdas.len());
    for (k, (l, q, seg)) in out.iter().enumerate() {
        prop_assert_eq!(*l, lambdas[k]);
        prop_assert_eq!(*seg, path.locate(*l).0);
        prop_assert!(dist(*q, path.point_at(*l)) < 1e-9);
    }
    Ok(())
}

#[derive(Clone, Debug)]
enum Step {
    Line(Point),
    Radius(Point, f64, bool),
    Via(Point, Point),
    Circle(Point, bool),
}

fn point() -> impl Strategy<Value = Point> {
    (-1.0..1.0f64, -1.0..1.0f64).prop_map(|(y, z)| Point::new(PLANE_X, y, z))
}

fn steps() -> impl Strategy<Value = Vec<Step>> {
    let step = prop_oneof![
        point().prop_map(Step::Line),
        (point(), 1.0..5.0f64, any::<bool>()).prop_map(|(p, f, c)| Step::Radius(p, f, c)),
        (point(), point()).prop_map(|(v, p)| Step::Via(v, p)),
        (point(), any::<bool>()).prop_map(|(c, t)| Step::Circle(c, t)),
    ];
    prop::collection::vec(step, 1..8)
}

/// A path from random steps; degenerate steps (the builder's errors) are
/// skipped, which also exercises that an error leaves the builder usable.
fn random_path(start: Point, steps: &[Step]) -> Option<Path> {
    let mut b = PathBuilder::new(start);
    for s in steps {
        let cur = b.current();
        let turn = |ccw: bool| if ccw { Turn::Ccw } else { Turn::Cw };
        let _ = match *s {
            Step::Line(e) => b.line_to(e).map(|_| ()),
            Step::Radius(e, f, ccw) => {
                let r = (e - cur).norm() / 2.0 * f;
                b.arc_to(
                    e,
                    ArcSpec::Radius {
                        radius: r,
                        turn: turn(ccw),
                    },
                )
                .map(|_| ())
            }
            Step::Via(v, e) => b.arc_to(e, ArcSpec::Via { via: v }).map(|_| ()),
            Step::Circle(c, ccw) => b
                .arc_to(
                    cur,
                    ArcSpec::Center {
                        center: c,
                        turn: turn(ccw),
                    },
                )
                .map(|_| ()),
        };
    }
    b.build().ok()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn sample_invariants(start in point(), steps in steps(), step in prop_oneof![1e-3..0.3f64, 0.3..5.0f64]) {
        if let Some(path) = random_path(start, &steps) {
            prop_assert!(Path::from_segments(path.segments().to_vec()).is_ok());
            check_samples(&path, step)?;
        }
    }

    #[test]
    fn radius_arcs_end_where_asked(a in point(), e in point(), f in 1.0..10.0f64, ccw in any::<bool>()) {
        let r = (e - a).norm() / 2.0 * f;
        let mut b = PathBuilder::new(a);
        let turn = if ccw { Turn::Ccw } else { Turn::Cw };
        if b.arc_to(e, ArcSpec::Radius { radius: r, turn }).is_ok() {
            let path = b.build().unwrap();
            prop_assert!(dist(path.end(), e) < 1e-9);
            let Segment::Arc { sweep, .. } = &path.segments()[0] else { unreachable!() };
            prop_assert!(sweep.abs() <= PI + 1e-12 && sweep.signum() == turn.sign());
        }
    }
}

/// The intervals of segment `i`'s samples at `step`, in order.
fn intervals_on(path: &Path, step: f64, i: usize) -> Vec<f64> {
    let (start, end) = (path.segment_start(i), path.segment_start(i + 1));
    let lambdas = path.sample(step).unwrap();
    let on: Vec<f64> = lambdas
        .into_iter()
        .filter(|&l| l >= start && l <= end)
        .collect();
    on.windows(2).map(|w| w[1] - w[0]).collect()
}

#[test]
fn arc_ends_where_the_curvature_jumps_are_split() {
    // A 90° corner blended within 1 mm: line, two arcs of one fillet, line.
    let mut b = PathBuilder::new(p(300.0, 0.0));
    b.line_to(p(400.0, 0.0)).unwrap();
    b.line_to(p(400.0, 100.0)).unwrap();
    let path = blend(&b.build().unwrap(), 1e-3).unwrap().path;
    let kinds: Vec<bool> = path.segments().iter().map(Segment::is_arc).collect();
    assert_eq!(kinds, [false, true, true, false]);
    let step = 0.5e-3;
    check_samples(&path, step).unwrap();
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * b;
    // Each arc's interval at its line is split JUNCTION_SPLIT from the
    // line; where the two arcs meet (one circle) nothing is split.
    let first = intervals_on(&path, step, 1);
    let h = first[2];
    assert!(close(first[0], JUNCTION_SPLIT * h), "{first:?}");
    assert!(close(first[1], (1.0 - JUNCTION_SPLIT) * h), "{first:?}");
    assert!(first[2..].iter().all(|&d| close(d, h)), "{first:?}");
    let second = intervals_on(&path, step, 2);
    let n = second.len();
    assert!(close(second[n - 1], JUNCTION_SPLIT * h), "{second:?}");
    assert!(
        close(second[n - 2], (1.0 - JUNCTION_SPLIT) * h),
        "{second:?}"
    );
    assert!(second[..n - 2].iter().all(|&d| close(d, h)), "{second:?}");
    // The lines keep their equal division.
    for i in [0, 3] {
        let line = intervals_on(&path, step, i);
        assert!(line.iter().all(|&d| close(d, line[0])), "{line:?}");
    }
    // At a corner the motion stops: an arc leaving a line at an angle keeps
    // its equal division.
    let mut b = PathBuilder::new(p(300.0, 0.0));
    b.line_to(p(400.0, 0.0)).unwrap();
    b.arc_to(p(450.0, 50.0), radius(50.0, Turn::Cw)).unwrap();
    let cornered = b.build().unwrap();
    assert_eq!(cornered.corners().len(), 1);
    let arc = intervals_on(&cornered, step, 1);
    assert!(arc.iter().all(|&d| close(d, arc[0])), "{arc:?}");
}

#[test]
fn sample_edge_cases() {
    let path = fig3();
    check_samples(&path, 0.5e-3).unwrap();
    check_samples(&path, 10.0).unwrap();
    // Exactly divisible lengths get exactly that many intervals.
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(300.0, 0.0)).unwrap();
    let line = b.build().unwrap();
    assert_eq!(line.sample(0.5e-3).unwrap().len(), 601);
    // A step longer than the segment still gives it two intervals (an inner
    // sample to move at between two corners).
    let l = line.length();
    assert_eq!(line.sample(1.0).unwrap(), vec![0.0, 0.5 * l, l]);
    // 10⁵ points, the planner's size, and one more at each of the three arc
    // ends where fig3's arcs meet its lines (JUNCTION_SPLIT).
    let out = points(&path, path.length() / 100_000.0).unwrap();
    assert!(
        out.len() >= 100_004 && out.len() <= 100_008,
        "{}",
        out.len()
    );
    for step in [0.0, -1.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(
            matches!(path.sample(step), Err(GeometryError::BadStep { .. })),
            "{step}"
        );
        assert!(matches!(
            points(&path, step),
            Err(GeometryError::BadStep { .. })
        ));
    }
    for step in [1e-12, f64::MIN_POSITIVE, 1e-300] {
        let err = path.sample(step).unwrap_err();
        assert!(
            matches!(
                err,
                GeometryError::TooManySamples {
                    limit: MAX_SAMPLES,
                    ..
                }
            ),
            "{err}"
        );
    }
}

#[test]
fn corners_are_found() {
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(100.0, 0.0))
        .unwrap()
        .line_to(p(100.0, 100.0))
        .unwrap()
        .line_to(p(200.0, 100.0))
        .unwrap();
    let path = b.build().unwrap();
    let corners = path.corners();
    assert_eq!(corners.len(), 2);
    assert_eq!(corners[0].segment, 1);
    assert_eq!(corners[0].lambda, path.segment_start(1));
    assert!((corners[0].angle - PI / 2.0).abs() < 1e-12);
    // Turning back on itself is the largest corner.
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(100.0, 0.0))
        .unwrap()
        .line_to(p(50.0, 0.0))
        .unwrap();
    assert!((b.build().unwrap().corners()[0].angle - PI).abs() < 1e-12);
}

#[test]
fn gap_names_the_segment() {
    let line = |a: Point, b: Point| Segment::Line { start: a, end: b };
    let segs = vec![
        line(p(0.0, 0.0), p(100.0, 0.0)),
        line(p(100.0, 0.0), p(100.0, 100.0)),
        line(p(100.0, 102.5), p(0.0, 100.0)),
    ];
    let err = Path::from_segments(segs.clone()).unwrap_err();
    let GeometryError::Gap { segment, distance } = err else {
        panic!("{err:?}")
    };
    assert_eq!(segment, 2);
    assert!((distance - 2.5e-3).abs() < 1e-12);
    assert_eq!(
        err.to_string(),
        "segment 3: starts 2.5 mm away from where segment 2 ends; a path must be continuous, so start it at the previous end point"
    );
    // Within the tolerance is continuous.
    let mut ok = segs;
    ok[2] = line(p(100.0, 100.0005), p(0.0, 100.0));
    assert!(Path::from_segments(ok).is_ok());
    assert_eq!(Path::from_segments(vec![]), Err(GeometryError::EmptyPath));
    assert_eq!(
        PathBuilder::new(p(0.0, 0.0)).build(),
        Err(GeometryError::EmptyPath)
    );
}

#[test]
fn radius_too_small() {
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(100.0, 0.0)).unwrap();
    let err = b
        .arc_to(p(200.0, 70.7107), radius(40.0, Turn::Cw))
        .unwrap_err();
    let GeometryError::RadiusTooSmall {
        segment,
        radius: r,
        half_chord,
    } = err
    else {
        panic!("{err:?}")
    };
    assert_eq!(segment, 1);
    assert_eq!(r, 0.04);
    assert!((half_chord - 0.0612372).abs() < 1e-6);
    assert_eq!(
        err.to_string(),
        "segment 2 (arc): radius 40.0 mm is shorter than half the chord (61.2 mm); use a radius of at least 61.3 mm or move the end point"
    );
    // The advised radius works; exactly half the chord is a half circle.
    assert!(
        b.clone()
            .arc_to(p(200.0, 70.7107), radius(61.3, Turn::Cw))
            .is_ok()
    );
    let mut h = PathBuilder::new(p(0.0, 0.0));
    h.arc_to(p(100.0, 0.0), radius(50.0, Turn::Ccw)).unwrap();
    assert!((h.build().unwrap().length() - 0.05 * PI).abs() < 1e-12);
    let mut h = PathBuilder::new(p(0.0, 0.0));
    h.arc_to(p(100.0, 0.0), radius(49.9995, Turn::Ccw)).unwrap();
    for r in [0.0, -10.0] {
        let e = PathBuilder::new(p(0.0, 0.0))
            .arc_to(p(100.0, 0.0), radius(r, Turn::Cw))
            .unwrap_err();
        assert!(matches!(
            e,
            GeometryError::NonPositiveRadius { segment: 0, .. }
        ));
    }
}

#[test]
fn degenerate_arcs() {
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(10.0, 0.0))
        .unwrap()
        .line_to(p(20.0, 0.0))
        .unwrap();
    let via = |v: Point, e: Point| b.clone().arc_to(e, ArcSpec::Via { via: v }).unwrap_err();
    assert_eq!(
        via(p(30.0, 0.0), p(40.0, 0.0)),
        GeometryError::ViaOnChord { segment: 2 }
    );
    assert_eq!(
        via(p(50.0, 0.0), p(40.0, 0.0)),
        GeometryError::ViaOnChord { segment: 2 }
    );
    assert_eq!(
        via(p(20.0, 0.0), p(40.0, 0.0)),
        GeometryError::ViaOnChord { segment: 2 }
    );
    assert_eq!(
        via(p(40.0, 0.0), p(40.0, 0.0)),
        GeometryError::ViaOnChord { segment: 2 }
    );
    assert_eq!(
        via(p(30.0, 5.0), p(20.0, 0.0)),
        GeometryError::FullCircleNeedsCenter { segment: 2 }
    );
    let start = p(20.0, 0.0);
    let mut b2 = PathBuilder::new(start);
    let e = b2.arc_to(start, radius(30.0, Turn::Cw)).unwrap_err();
    assert_eq!(e, GeometryError::FullCircleNeedsCenter { segment: 0 });
    let e = b2.arc_to(
        p(40.0, 0.0),
        ArcSpec::Center {
            center: p(30.0, 1.0),
            turn: Turn::Cw,
        },
    );
    assert!(e.is_ok());
    let e = b2
        .arc_to(
            p(60.0, 0.0),
            ArcSpec::Center {
                center: p(52.0, 5.0),
                turn: Turn::Cw,
            },
        )
        .unwrap_err();
    let GeometryError::CenterNotEquidistant {
        segment,
        start_radius,
        end_radius,
    } = e
    else {
        panic!("{e:?}")
    };
    assert_eq!(segment, 1);
    assert!((start_radius - 0.013).abs() < 1e-9 && (end_radius - 0.0094340).abs() < 1e-6);
    assert!(
        e.to_string()
            .contains("13.0 mm from the start but 9.4 mm from the end")
    );
    let here = b2.current();
    let e = b2
        .arc_to(
            p(60.0, 0.0),
            ArcSpec::Center {
                center: here,
                turn: Turn::Cw,
            },
        )
        .unwrap_err();
    assert_eq!(e, GeometryError::ZeroRadius { segment: 1 });
    // Off the plane of the path.
    let off = Point::new(PLANE_X + 0.01, 0.05, 0.0);
    let e = b2.arc_to(off, radius(100.0, Turn::Cw)).unwrap_err();
    assert!(
        matches!(
            e,
            GeometryError::NotInPlane {
                segment: 1,
                what: "end point",
                ..
            }
        ),
        "{e:?}"
    );
    let e = b2
        .arc_to(
            p(60.0, 0.0),
            ArcSpec::Center {
                center: off,
                turn: Turn::Cw,
            },
        )
        .unwrap_err();
    assert!(
        matches!(
            e,
            GeometryError::NotInPlane {
                segment: 1,
                what: "centre",
                ..
            }
        ),
        "{e:?}"
    );
    // A bad normal shows at the first arc that needs it, not at lines or via arcs.
    let mut bad = PathBuilder::with_normal(p(0.0, 0.0), Vector3::zeros());
    bad.line_to(p(10.0, 0.0))
        .unwrap()
        .arc_to(p(20.0, 0.0), ArcSpec::Via { via: p(15.0, 5.0) })
        .unwrap();
    assert_eq!(
        bad.arc_to(p(30.0, 0.0), radius(10.0, Turn::Cw))
            .unwrap_err(),
        GeometryError::BadNormal { segment: 2 }
    );
    let mut nan_normal = PathBuilder::with_normal(p(0.0, 0.0), Vector3::new(f64::NAN, 0.0, 0.0));
    assert!(matches!(
        nan_normal.arc_to(p(30.0, 0.0), radius(20.0, Turn::Cw)),
        Err(GeometryError::BadNormal { .. })
    ));
    let mut huge = PathBuilder::with_normal(p(0.0, 0.0), Vector3::new(1e300, 0.0, 0.0));
    assert!(huge.arc_to(p(30.0, 0.0), radius(20.0, Turn::Cw)).is_ok());
}

#[test]
fn non_finite_inputs() {
    let nan = f64::NAN;
    let inf = f64::INFINITY;
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(10.0, 0.0)).unwrap();
    let e = GeometryError::NonFinite { segment: 1 };
    assert_eq!(b.line_to(Point::new(PLANE_X, nan, 0.0)).unwrap_err(), e);
    assert_eq!(b.line_to(Point::new(PLANE_X, 0.0, inf)).unwrap_err(), e);
    assert_eq!(
        b.arc_to(p(20.0, 0.0), radius(nan, Turn::Cw)).unwrap_err(),
        e
    );
    assert_eq!(
        b.arc_to(
            p(20.0, 0.0),
            ArcSpec::Radius {
                radius: inf,
                turn: Turn::Cw
            }
        )
        .unwrap_err(),
        e
    );
    assert_eq!(
        b.arc_to(
            p(20.0, 0.0),
            ArcSpec::Center {
                center: Point::new(nan, 0.0, 0.0),
                turn: Turn::Cw
            }
        )
        .unwrap_err(),
        e
    );
    assert_eq!(
        b.arc_to(
            p(20.0, 0.0),
            ArcSpec::Via {
                via: Point::new(PLANE_X, -inf, 0.0)
            }
        )
        .unwrap_err(),
        e
    );
    assert_eq!(
        b.arc_to(Point::new(nan, nan, nan), ArcSpec::Via { via: p(1.0, 1.0) })
            .unwrap_err(),
        e
    );
    // Finite but absurd radii do not produce NaN geometry.
    let r = b
        .clone()
        .arc_to(
            p(20.0, 0.0),
            ArcSpec::Radius {
                radius: 1e200,
                turn: Turn::Cw,
            },
        )
        .map(|_| ());
    assert_eq!(r.unwrap_err(), GeometryError::OutOfRange { segment: 1 });
    let r = b
        .clone()
        .arc_to(
            p(20.0, 0.0),
            ArcSpec::Radius {
                radius: 1e6,
                turn: Turn::Cw,
            },
        )
        .map(|b| b.current());
    assert!(dist(r.unwrap(), p(20.0, 0.0)) < 1e-9);
    let mut s = PathBuilder::new(Point::new(nan, 0.0, 0.0));
    assert_eq!(
        s.line_to(p(1.0, 1.0)).unwrap_err(),
        GeometryError::NonFinite { segment: 0 }
    );
    let far = Point::new(0.0, 3e146, 0.0);
    assert_eq!(
        b.line_to(far).unwrap_err(),
        GeometryError::OutOfRange { segment: 1 }
    );
    assert_eq!(
        PathBuilder::new(far).line_to(Point::zeros()).unwrap_err(),
        GeometryError::OutOfRange { segment: 0 }
    );
    // The failed calls left the builder as it was.
    assert_eq!(b.len(), 1);
    assert_eq!(b.current(), p(10.0, 0.0));
    let seg = Segment::Line {
        start: p(0.0, 0.0),
        end: Point::new(PLANE_X, nan, 0.0),
    };
    assert_eq!(
        Path::from_segments(vec![seg]),
        Err(GeometryError::NonFinite { segment: 0 })
    );
}

#[test]
fn zero_length_and_malformed_segments() {
    let mut b = PathBuilder::new(p(0.0, 0.0));
    b.line_to(p(10.0, 0.0)).unwrap();
    assert_eq!(
        b.line_to(p(10.0, 0.0)).unwrap_err(),
        GeometryError::ZeroLength { segment: 1 }
    );
    assert_eq!(
        b.line_to(p(10.0, 0.0005)).unwrap_err(),
        GeometryError::ZeroLength { segment: 1 }
    );
    assert_eq!(
        GeometryError::ZeroLength { segment: 1 }.to_string(),
        "segment 2: it has no length (its end point is its start point); remove it"
    );
    let arc = |radius: f64, u: Vector3<f64>, v: Vector3<f64>, sweep: f64| Segment::Arc {
        center: Point::zeros(),
        radius,
        u,
        v,
        sweep,
    };
    let (x, y) = (Vector3::x(), Vector3::y());
    assert!(Path::from_segments(vec![arc(0.1, x, y, 1.0)]).is_ok());
    for bad in [
        arc(0.1, x, x, 1.0),
        arc(0.1, x * 2.0, y, 1.0),
        arc(0.1, x, y, 0.0),
        arc(0.1, x, y, 7.0),
        arc(-0.1, x, y, 1.0),
    ] {
        assert_eq!(
            Path::from_segments(vec![bad]),
            Err(GeometryError::MalformedArc { segment: 0 })
        );
    }
    assert_eq!(
        Path::from_segments(vec![arc(1e-9, x, y, 1.0)]),
        Err(GeometryError::ZeroLength { segment: 0 })
    );
    assert_eq!(
        Path::from_segments(vec![arc(0.1, x, y, f64::NAN)]),
        Err(GeometryError::NonFinite { segment: 0 })
    );
}

#[test]
fn serialises() {
    let json = serde_json::to_string(&fig3()).unwrap();
    assert!(json.contains("\"Arc\"") && json.contains("\"Line\""));
}

fn any_point() -> impl Strategy<Value = Point> {
    let c = prop_oneof![
        4 => -1.0..1.0f64,
        1 => any::<f64>(),
        1 => Just(0.0),
        1 => Just(f64::NAN),
    ];
    (c.clone(), c.clone(), c).prop_map(|(x, y, z)| Point::new(x, y, z))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// No input makes the builder, the path or the sampler panic.
    #[test]
    fn never_panics(
        start in any_point(),
        ends in prop::collection::vec((any_point(), any_point(), any::<f64>(), 0..4u8), 1..6),
        normal in any_point(),
        step in prop_oneof![1e-3..1.0f64, any::<f64>()],
        lambda in any::<f64>(),
    ) {
        let mut b = PathBuilder::with_normal(start, normal);
        for (end, aux, r, kind) in ends {
            let turn = if r.is_sign_negative() { Turn::Cw } else { Turn::Ccw };
            let _ = match kind {
                0 => b.line_to(end).map(|_| ()),
                1 => b.arc_to(end, ArcSpec::Radius { radius: r, turn }).map(|_| ()),
                2 => b.arc_to(end, ArcSpec::Center { center: aux, turn }).map(|_| ()),
                _ => b.arc_to(end, ArcSpec::Via { via: aux }).map(|_| ()),
            };
        }
        if let Ok(path) = b.build() {
            prop_assert!(path.length().is_finite() && path.length() > 0.0);
            let _ = path.point_at(lambda);
            let _ = path.tangent_at(lambda);
            let _ = path.locate(lambda);
            let _ = path.corners();
            if let Ok(l) = path.sample(step.abs().max(path.length() / 1000.0)) {
                prop_assert!(l.windows(2).all(|w| w[1] > w[0]));
            }
            let _ = path.sample(step);
        }
    }
}
