//! Prints, as JSON, the joint paths and our time-optimal durations that
//! `scripts/toppra_compare.py` checks against toppra: a line, an arc, the
//! fig3 path of DESIGN.md §2, a path of arcs in all three forms with a full
//! circle, a 3-D path, and a welding seam with its corners blended, at
//! 0.5 rad/s and 1 rad/s² on every joint.
//!
//! For each path it gives the joint samples at the step asked for (toppra's
//! grid), the grid planner's duration on that same grid (`duration`), and the
//! duration of the move the compiler really makes at that resolution
//! (`compiled_duration`: retimed where the DDA samples needed it, before
//! rounding up to whole cycles).
//!
//! `topp_paths STEP zigzag LEGS` gives instead the one zigzag raster of
//! `scripts/throughput_compare.py` (issue 14's bar against toppra's solve):
//! legs of 400 mm from y = 350 to 750 mm, 0.2 mm apart, as
//! `runtime/benches/samples.rs` writes it in a script.

use nalgebra::Vector3;
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::dynamics::Puma560Dynamics;
use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Point, Turn};
use pmo_stdlib::joint_path::{self, JointPath};
use pmo_stdlib::profile::{self, Profile};
use pmo_stdlib::reference::{fig3_path, paper_card, planar_mm, space_card};
use pmo_stdlib::robot::{Choice, MotionLimits, Robot, Workspace};

/// (name, path, in space) of every compared path.
fn paths() -> Vec<(&'static str, Path, bool)> {
    let line = {
        let mut b = PathBuilder::new(planar_mm(150.0, 350.0));
        b.line_to(planar_mm(450.0, 350.0)).unwrap();
        b.build().unwrap()
    };
    let arc = {
        let mut b = PathBuilder::new(planar_mm(450.0, 350.0));
        let spec = ArcSpec::Radius {
            radius: 0.25,
            turn: Turn::Cw,
        };
        b.arc_to(planar_mm(666.506, 225.0), spec).unwrap();
        b.build().unwrap()
    };
    // Tangent-continuous (toppra interpolates the samples with a spline, so
    // a corner, where pmo stops, would not be the same path to it): a line,
    // a quarter by radius, a quarter by centre, a quarter through a via
    // point, then a full circle about the last centre.
    let arcs = {
        let mut b = PathBuilder::new(planar_mm(400.0, 300.0));
        b.line_to(planar_mm(500.0, 300.0)).unwrap();
        let radius = ArcSpec::Radius {
            radius: 0.1,
            turn: Turn::Cw,
        };
        b.arc_to(planar_mm(600.0, 200.0), radius).unwrap();
        let centre = ArcSpec::Center {
            center: planar_mm(650.0, 200.0),
            turn: Turn::Ccw,
        };
        b.arc_to(planar_mm(650.0, 150.0), centre).unwrap();
        let h = 50.0 * std::f64::consts::FRAC_1_SQRT_2;
        let via = ArcSpec::Via {
            via: planar_mm(650.0 + h, 100.0 + h),
        };
        b.arc_to(planar_mm(700.0, 100.0), via).unwrap();
        let circle = ArcSpec::Center {
            center: planar_mm(650.0, 100.0),
            turn: Turn::Cw,
        };
        b.arc_to(planar_mm(700.0, 100.0), circle).unwrap();
        b.build().unwrap()
    };
    // In space, tangent-continuous too: a line along x, a quarter circle
    // through a via point in a plane tilted out of the y–z plane, and a
    // line leaving it along its tangent.
    let space = {
        let mm = |v: Vector3<f64>| Point::from(v * 1e-3);
        let start = Vector3::new(-149.09, 400.0, 300.0);
        let corner = Vector3::new(200.0, 400.0, 300.0);
        let normal = Vector3::new(0.0, -1.0, -0.25).normalize();
        let r = 150.0;
        let centre = corner + r * normal;
        let quarter = centre + r * Vector3::x();
        let via = centre + r * std::f64::consts::FRAC_1_SQRT_2 * (Vector3::x() - normal);
        let mut b = PathBuilder::new(mm(start));
        b.line_to(mm(corner)).unwrap();
        b.arc_to(mm(quarter), ArcSpec::Via { via: mm(via) })
            .unwrap();
        b.line_to(mm(quarter + 150.0 * normal)).unwrap();
        b.build().unwrap()
    };
    // A welding seam of 20 straight pieces with 30° corners, blended within
    // 1 mm: the blended geometry is tangent-continuous, so toppra's spline
    // through its samples is the same path.
    let seam = {
        let mut p = planar_mm(300.0, 300.0);
        let mut b = PathBuilder::new(p);
        for i in 0..20 {
            let heading = if i % 2 == 0 { -15f64 } else { 15.0 }.to_radians();
            p += Point::new(0.0, 0.02 * heading.cos(), 0.02 * heading.sin());
            b.line_to(p).unwrap();
        }
        pmo_stdlib::geometry::blend(&b.build().unwrap(), 1e-3)
            .unwrap()
            .path
    };
    vec![
        ("line", line, false),
        ("arc", arc, false),
        ("fig3", fig3_path().unwrap(), false),
        ("arcs", arcs, false),
        ("space", space, true),
        ("seam blended at 1 mm", seam, false),
    ]
}

/// The zigzag of `legs` legs of `scripts/throughput_compare.py`.
fn zigzag(legs: usize) -> Path {
    let mut b = PathBuilder::new(planar_mm(350.0, 100.0));
    for i in 0..legs {
        let y = if i % 2 == 0 { 750.0 } else { 350.0 };
        let row = (i % 1000) as f64;
        b.line_to(planar_mm(y, 100.0 + row * 0.2)).unwrap();
        b.line_to(planar_mm(y, 100.0 + (row + 1.0) * 0.2)).unwrap();
    }
    b.build().unwrap()
}

fn robot(step: f64, space: bool) -> Robot {
    let mut robot = Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        resolution: step,
        ..Robot::default()
    };
    if space {
        robot.workspace = Workspace::Space;
        robot.arm = Choice::Fixed(pmo_stdlib::kinematics::Arm::Right);
    }
    robot
}

/// The duration of the move the compiler makes along `path`, seconds.
fn compiled_duration(robot: &Robot, path: &Path, space: bool) -> f64 {
    let card = if space { space_card() } else { paper_card() };
    let mut c = MotionCompiler::new(robot.clone(), card).expect("the paper's card");
    c.goto_point(&path.start()).expect("reachable start");
    let m = c.move_path(path, Profile::TimeOptimal).expect("plannable");
    m.planned_duration_s
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let step: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(0.5e-3);
    let cases = match (args.get(2).map(String::as_str), args.get(3)) {
        (Some("zigzag"), Some(legs)) => {
            let legs = legs.parse().expect("a number of legs");
            vec![("zigzag", zigzag(legs), false)]
        }
        _ => paths(),
    };
    let dynamics = Puma560Dynamics::default();
    let mut out = Vec::new();
    for (name, path, space) in cases {
        let robot = robot(step, space);
        let start = joint_path::solve(&robot, &path.start(), &robot.home).expect("reachable start");
        let jp = JointPath::sample(&robot, &path, &start).expect("reachable path");
        let plan = profile::plan(&jp, &robot, &dynamics, Profile::TimeOptimal).expect("plannable");
        // Planner time per grid point, best of a few batches (the machine is shared).
        let best = (0..5)
            .map(|_| {
                let t = std::time::Instant::now();
                for _ in 0..20 {
                    let p = profile::plan(&jp, &robot, &dynamics, Profile::TimeOptimal);
                    std::hint::black_box(p.ok());
                }
                t.elapsed().as_secs_f64() / 20.0
            })
            .fold(f64::INFINITY, f64::min);
        let joints = if space { 0..3 } else { 1..3 };
        // The blended seam's joint path has 38 jumps of q'' (where its blend
        // arcs meet its lines): one C² spline through all the samples
        // overshoots at each, so toppra gets a spline per segment, joined
        // at the segments' boundary samples (`breaks`). So does the
        // zigzag, whose every boundary is a corner.
        let breaks: Vec<usize> = if name.contains("blended") || name == "zigzag" {
            (1..jp.lambda.len())
                .filter(|&i| jp.segment[i] != jp.segment[i - 1])
                .collect()
        } else {
            Vec::new()
        };
        out.push(serde_json::json!({
            "breaks": breaks,
            "name": name,
            "lambda": jp.lambda,
            "q": jp.q.iter().map(|q| q[joints.clone()].to_vec()).collect::<Vec<_>>(),
            "vmax": vec![0.5; joints.len()],
            "amax": vec![1.0; joints.len()],
            "duration": plan.timing.duration(),
            "compiled_duration": compiled_duration(&robot, &path, space),
            "seconds_per_point": best / jp.lambda.len() as f64,
        }));
    }
    println!("{}", serde_json::Value::Array(out));
}
