//! The motion core's cost per path point: each profile alone, and the whole
//! pipeline (sampling + IK + planning + DDA + pulses) on the fig3 path at
//! 0.5 mm and on a 10⁵-point zigzag with corners. Throughput is reported per
//! path point, so criterion's "time per element" is the figure to read.

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::dynamics::Puma560Dynamics;
use pmo_stdlib::geometry::{Path, PathBuilder};
use pmo_stdlib::joint_path::{self, JointPath};
use pmo_stdlib::profile::{self, ConstantSpeed, EnergyLevel, Profile};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot, planar_mm};
use pmo_stdlib::robot::{MotionLimits, Robot};
use std::hint::black_box;

fn limited() -> Robot {
    Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..paper_robot()
    }
}

/// 500 strokes of 100 mm, 0.6 mm apart, sampled at 0.5 mm: 10⁵ points and
/// 499 corners, each of which the acceleration-limited planner must stop at.
fn zigzag() -> Path {
    let mut b = PathBuilder::new(planar_mm(350.0, 0.0));
    for i in 1..=500 {
        let y = if i % 2 == 1 { 450.0 } else { 350.0 };
        b.line_to(planar_mm(y, 0.6 * i as f64))
            .expect("a valid stroke");
    }
    b.build().expect("a valid zigzag")
}

/// 500 rows of 10 strokes of 10 mm turning ±30° about the row's direction
/// (60° corners), the rows 1 mm apart and run back and forth: 50 m, 10⁵
/// points at 0.5 mm, with corners a blend passes without stopping.
fn sawtooth() -> Path {
    let (mut y, mut z) = (350.0, -100.0);
    let mut b = PathBuilder::new(planar_mm(y, z));
    for row in 0..500 {
        let dir = if row % 2 == 0 { 1.0 } else { -1.0 };
        for i in 0..10 {
            let tilt = if i % 2 == 0 { 30f64 } else { -30.0 }.to_radians();
            (y, z) = (y + dir * 10.0 * tilt.cos(), z + 10.0 * tilt.sin());
            b.line_to(planar_mm(y, z)).expect("a valid stroke");
        }
        z += 1.0;
        b.line_to(planar_mm(y, z))
            .expect("a valid step to the next row");
    }
    b.build().expect("a valid sawtooth")
}

fn joints(robot: &Robot, path: &Path) -> JointPath {
    let start = joint_path::solve(robot, &path.start(), &robot.home).unwrap();
    JointPath::sample(robot, path, &start).unwrap()
}

fn profiles(c: &mut Criterion) {
    let robot = limited();
    let jp = joints(&robot, &fig3_path().unwrap());
    let dynamics = Puma560Dynamics::default();
    let mut g = c.benchmark_group("profile per path point (fig3, 0.5 mm)");
    g.throughput(Throughput::Elements(jp.lambda.len() as u64));
    let free = paper_robot();
    g.bench_function("cruise, velocity limits only", |b| {
        b.iter(|| profile::plan(black_box(&jp), &free, &dynamics, Profile::Cruise).unwrap())
    });
    g.bench_function("cruise with transients", |b| {
        b.iter(|| profile::plan(black_box(&jp), &robot, &dynamics, Profile::Cruise).unwrap())
    });
    g.bench_function("time_optimal", |b| {
        b.iter(|| profile::plan(black_box(&jp), &robot, &dynamics, Profile::TimeOptimal).unwrap())
    });
    g.bench_function("constant_energy max", |b| {
        let p = || Profile::ConstantEnergy {
            energy: EnergyLevel::Max,
            clamp: false,
        };
        b.iter(|| profile::plan(black_box(&jp), &robot, &dynamics, p()).unwrap())
    });
    g.bench_function("speed 20 mm/s", |b| {
        b.iter(|| {
            let mut law = ConstantSpeed(0.02);
            profile::plan(
                black_box(&jp),
                &robot,
                &dynamics,
                Profile::Speed {
                    law: &mut law,
                    clamp: false,
                },
            )
            .unwrap()
        })
    });
    g.finish();
}

fn pipeline(c: &mut Criterion) {
    let mut g = c.benchmark_group("whole pipeline per path point");
    g.sample_size(10);
    // The same paths with corners blended within 0.5 mm (issue 12: at most
    // 20 % more per point than the exact stops of the same run).
    let cases = [
        ("fig3 at 0.5 mm", fig3_path().unwrap(), 0.0),
        ("zigzag 1e5 points", zigzag(), 0.0),
        ("zigzag 1e5 points, blend 0.5 mm", zigzag(), 0.5e-3),
        ("sawtooth 1e5 points", sawtooth(), 0.0),
        ("sawtooth 1e5 points, blend 0.5 mm", sawtooth(), 0.5e-3),
    ];
    for (name, path, blend) in cases {
        let robot = Robot {
            resolution: 0.5e-3,
            blend,
            ..limited()
        };
        let points = joints(&robot, &path).lambda.len() as u64;
        g.throughput(Throughput::Elements(points));
        g.bench_with_input(BenchmarkId::new("time_optimal", name), &path, |b, path| {
            b.iter(|| {
                let mut c = MotionCompiler::new(robot.clone(), paper_card()).unwrap();
                c.goto_point(&path.start()).unwrap();
                c.move_path(path, Profile::TimeOptimal).unwrap();
                black_box(c.finish())
            })
        });
    }
    g.finish();
}

criterion_group!(benches, profiles, pipeline);
criterion_main!(benches);
