//! Prints, as JSON, the joint paths and our time-optimal durations that
//! `scripts/toppra_compare.py` checks against toppra: a line, an arc and the
//! fig3 path of DESIGN.md §2, joints 2–3 at 0.5 rad/s and 1 rad/s².

use pmo_stdlib::dynamics::Puma560Dynamics;
use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Turn};
use pmo_stdlib::joint_path::{self, JointPath};
use pmo_stdlib::profile::{self, Profile};
use pmo_stdlib::reference::{fig3_path, planar_mm};
use pmo_stdlib::robot::{MotionLimits, Robot};

fn paths() -> Vec<(&'static str, Path)> {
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
    vec![("line", line), ("arc", arc), ("fig3", fig3_path().unwrap())]
}

fn main() {
    let step: f64 = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(0.5e-3);
    let mut robot = Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..Robot::default()
    };
    robot.resolution = step;
    let dynamics = Puma560Dynamics::default();
    let mut out = Vec::new();
    for (name, path) in paths() {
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
        out.push(serde_json::json!({
            "name": name,
            "lambda": jp.lambda,
            "q": jp.q.iter().map(|q| [q[1], q[2]]).collect::<Vec<_>>(),
            "vmax": [0.5, 0.5],
            "amax": [1.0, 1.0],
            "duration": plan.timing.duration(),
            "seconds_per_point": best / jp.lambda.len() as f64,
        }));
    }
    println!("{}", serde_json::Value::Array(out));
}
