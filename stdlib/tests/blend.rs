//! Corner blending over random polylines and tolerances: the blended path
//! stays within the tolerance of the programmed one (sampled densely,
//! measured by distance to the polyline), passes every blendable corner
//! without a tangent break, and keeps its ends; and the moves it makes: the
//! 500-sided circle against the circle of two arcs, a welding seam with and
//! without blending.

use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Point, StopReason, Turn, blend};
use pmo_stdlib::profile::Profile;
use pmo_stdlib::reference::{paper_card, paper_robot, planar_mm};
use pmo_stdlib::robot::{MotionLimits, Robot};
use proptest::prelude::*;

fn polyline(points: &[Point]) -> Option<Path> {
    let mut b = PathBuilder::new(points[0]);
    for p in &points[1..] {
        b.line_to(*p).ok()?;
    }
    b.build().ok()
}

/// Distance from `p` to the polyline (every segment).
fn to_polyline(path: &Path, p: &Point) -> f64 {
    path.segments()
        .iter()
        .map(|s| s.distance_to(p))
        .fold(f64::INFINITY, f64::min)
}

/// Random polylines in the plane or in space: sides of 20 µm to 150 mm,
/// turns of any angle, reversals among them.
fn random_polyline() -> impl Strategy<Value = Path> {
    let side = (
        prop_oneof![2e-5..1e-3f64, 1e-3..0.15f64],
        -3.2..3.2f64,
        -0.5..0.5f64,
    );
    (any::<bool>(), proptest::collection::vec(side, 1..12)).prop_filter_map(
        "degenerate polyline",
        |(space, sides)| {
            let mut p = planar_mm(400.0, 200.0);
            let (mut heading, mut points) = (0.0f64, vec![p]);
            for (len, turn, rise) in sides {
                heading += turn;
                let step = Point::new(
                    if space { len * rise } else { 0.0 },
                    len * heading.cos(),
                    len * heading.sin(),
                );
                p += step;
                points.push(p);
            }
            polyline(&points)
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64)
    ))]

    #[test]
    fn blends_stay_within_the_tolerance_and_pass_every_blendable_corner(
        path in random_polyline(),
        tolerance in prop_oneof![1e-5..1e-4f64, 1e-4..2e-3f64],
    ) {
        let corners = path.corners();
        let b = blend(&path, tolerance).unwrap();
        let r = &b.report;
        prop_assert_eq!(r.blended + r.stopped.len(), corners.len());
        // The only tangent breaks left are the corners that stop.
        prop_assert!(b.path.corners().len() <= r.stopped.len());
        // A corner stops only when it reverses or leaves no room for a blend.
        for s in &r.stopped {
            let c = corners.iter().find(|c| (c.lambda - s.lambda).abs() < 1e-12).unwrap();
            match s.reason {
                StopReason::Reversal => prop_assert!(c.angle > pmo_stdlib::geometry::REVERSAL_ANGLE),
                // No room (a short side), or a fillet tighter than MIN_RADIUS
                // tolerances (a turn of more than about 170°).
                StopReason::TooSharp => {
                    let k = c.segment;
                    let shorter = path.segments()[k - 1].length().min(path.segments()[k].length());
                    let d = (0.5 * shorter).min(tolerance / (0.25 * c.angle).tan());
                    let radius = d / (0.5 * c.angle).tan();
                    prop_assert!(
                        d < 2.0 * pmo_stdlib::geometry::MIN_BLEND
                            || radius < 1.01 * pmo_stdlib::geometry::MIN_RADIUS * tolerance,
                        "{s:?} {shorter}"
                    );
                }
            }
        }
        prop_assert!((b.path.start() - path.start()).norm() < 1e-12);
        prop_assert!((b.path.end() - path.end()).norm() < 1e-9);
        prop_assert!(b.path.length() <= path.length() + 1e-12);
        // Dense samples, 500 per segment of the blended path (a blend's arcs
        // are a few mm long at most), within tolerance + 1 µm.
        let mut worst: f64 = 0.0;
        for s in b.path.segments() {
            for i in 0..=500 {
                let p = s.point_at(s.length() * f64::from(i) / 500.0);
                worst = worst.max(to_polyline(&path, &p));
            }
        }
        prop_assert!(worst <= tolerance + 1e-6, "deviation {worst} for tolerance {tolerance}");
        prop_assert!(r.max_deviation <= tolerance);
    }
}

/// fig3's robot: the paper's limits on joints 2 and 3.
fn fig3_robot() -> Robot {
    Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..paper_robot()
    }
}

/// The duration of a time-optimal move along `path` (from its start), blended within `tolerance`.
fn time_optimal(path: &Path, tolerance: f64) -> (f64, Option<pmo_stdlib::geometry::BlendReport>) {
    let mut c = MotionCompiler::new(fig3_robot(), paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    let m = c
        .move_path_with(path, Profile::TimeOptimal, Some(tolerance))
        .unwrap();
    (m.duration_s, m.blend.clone())
}

fn circle_of_sides(n: usize) -> Path {
    let points: Vec<Point> = (0..=n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            planar_mm(450.0 + 100.0 * a.cos(), 200.0 + 100.0 * a.sin())
        })
        .collect();
    polyline(&points).unwrap()
}

fn circle_of_two_arcs() -> Path {
    let mut b = PathBuilder::new(planar_mm(550.0, 200.0));
    let half = ArcSpec::Center {
        center: planar_mm(450.0, 200.0),
        turn: Turn::Ccw,
    };
    b.arc_to(planar_mm(350.0, 200.0), half).unwrap();
    b.arc_to(planar_mm(550.0, 200.0), half).unwrap();
    b.build().unwrap()
}

#[test]
fn a_500_sided_circle_blended_at_0_1_mm_runs_as_fast_as_the_circle() {
    let arcs = time_optimal(&circle_of_two_arcs(), 0.0).0;
    let sides = circle_of_sides(500);
    let (blended, report) = time_optimal(&sides, 1e-4);
    let report = report.unwrap();
    assert_eq!((report.blended, report.stopped.len()), (499, 0));
    let ratio = blended / arcs;
    println!("two arcs {arcs:.3} s, 500 sides blended at 0.1 mm {blended:.3} s: ratio {ratio:.4}");
    assert!(ratio <= 1.05, "{ratio}");
}

/// A seam of 20 straight pieces turning 30° left and right in turn.
fn seam() -> Path {
    let mut p = planar_mm(300.0, 300.0);
    let mut points = vec![p];
    for i in 0..20 {
        let heading = if i % 2 == 0 { -15f64 } else { 15.0 }.to_radians();
        p += Point::new(0.0, 0.02 * heading.cos(), 0.02 * heading.sin());
        points.push(p);
    }
    polyline(&points).unwrap()
}

#[test]
fn a_welding_seam_blended_at_1_mm_does_not_stop_at_its_joints() {
    let path = seam();
    assert_eq!(path.corners().len(), 19);
    let exact = time_optimal(&path, 0.0).0;
    let (blended, report) = time_optimal(&path, 1e-3);
    let report = report.unwrap();
    assert_eq!(report.blended, 19);
    assert!(report.max_deviation <= 1e-3);
    println!(
        "seam of 20 pieces, 30° corners: exact stops {exact:.3} s, blended at 1 mm {blended:.3} s ({:.1}×), max deviation {:.3} mm",
        exact / blended,
        report.max_deviation * 1e3
    );
    assert!(blended < 0.5 * exact, "{blended} vs {exact}");
}

/// Rows of ten 10 mm strokes turning ±30° (60° corners), 1 mm apart and run
/// back and forth: the pipeline bench's sawtooth, `rows` of its 500.
fn sawtooth(rows: usize) -> Path {
    let (mut y, mut z) = (350.0, -100.0);
    let mut points = vec![planar_mm(y, z)];
    for row in 0..rows {
        let dir = if row % 2 == 0 { 1.0 } else { -1.0 };
        for i in 0..10 {
            let tilt = if i % 2 == 0 { 30f64 } else { -30.0 }.to_radians();
            (y, z) = (y + dir * 10.0 * tilt.cos(), z + 10.0 * tilt.sin());
            points.push(planar_mm(y, z));
        }
        z += 1.0;
        points.push(planar_mm(y, z));
    }
    polyline(&points).unwrap()
}

#[test]
fn blending_a_sawtooth_adds_few_samples_and_keeps_its_time() {
    // What a blended compile costs is mostly its samples: issue 12 allows
    // 20 % more than with exact stops. Tight blend arcs are sampled at the
    // resolution, each end next to a line split once.
    let path = sawtooth(20);
    let step = fig3_robot().resolution;
    let exact = path.sample_count(step).unwrap();
    let blended = blend(&path, 0.5e-3)
        .unwrap()
        .path
        .sample_count(step)
        .unwrap();
    let ratio = blended as f64 / exact as f64;
    println!(
        "sawtooth of 20 rows: {exact} samples exact, {blended} blended at 0.5 mm ({ratio:.3}×)"
    );
    assert!(ratio <= 1.25, "{ratio}");
    // The motion loses little to the coarser arcs: within 0.5 % of the same
    // blend planned at a tenth of the resolution.
    let at = |resolution: f64| {
        let robot = Robot {
            resolution,
            ..fig3_robot()
        };
        let mut c = MotionCompiler::new(robot, paper_card()).unwrap();
        c.goto_point(&path.start()).unwrap();
        let m = c.move_path_with(&path, Profile::TimeOptimal, Some(0.5e-3));
        m.unwrap().duration_s
    };
    let (coarse, fine) = (at(step), at(0.1 * step));
    println!("blended: {coarse:.3} s, at a tenth of the resolution {fine:.3} s");
    assert!(coarse <= 1.005 * fine, "{coarse} vs {fine}");
}

/// A path speed of 0.01 m/s, and 10 m/s on the last 300 mm of the path
/// (within 100 rad/s there, over the card's pulses per cycle).
struct FastAtTheEnd(f64);

impl pmo_stdlib::profile::SpeedLaw for FastAtTheEnd {
    fn speed_at(&mut self, lambda: f64) -> Result<f64, String> {
        Ok(if lambda < self.0 - 0.3 { 0.01 } else { 10.0 })
    }
}

/// A cycle the card cannot take is located on the segment the user wrote,
/// not on the blended path's own (where each corner adds two arcs).
#[test]
fn a_cycle_over_the_card_on_a_blended_path_names_the_programmed_segment() {
    let path = polyline(&[
        planar_mm(300.0, 300.0),
        planar_mm(350.0, 300.0),
        planar_mm(350.0, 350.0),
        planar_mm(400.0, 350.0),
        planar_mm(750.0, 350.0),
    ])
    .unwrap();
    let mut robot = Robot {
        limits: MotionLimits {
            vmax: [100.0; 3],
            amax: [None; 3],
        },
        ..paper_robot()
    };
    // Already at the start: the move itself is the first motion.
    robot.home = pmo_stdlib::joint_path::solve(&robot, &path.start(), &robot.home).unwrap();
    let mut c = MotionCompiler::new(robot, paper_card()).unwrap();
    let mut law = FastAtTheEnd(path.length());
    let profile = Profile::Speed {
        law: &mut law,
        clamp: false,
    };
    let Err(e) = c.move_path_with(&path, profile, Some(1e-3)) else {
        panic!("the card cannot take 10 m/s");
    };
    assert!(e.to_string().contains("pulses in DDA cycle"), "{e}");
    let at = e.at.expect("located");
    assert_eq!(at.segment, 3, "{e}");
    assert!(at.lambda >= path.length() - 0.3, "{}", at.lambda);
}
