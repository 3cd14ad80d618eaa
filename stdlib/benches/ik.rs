//! Inverse kinematics per path point: the compiler solves one per sample, so
//! this is a share of DESIGN.md §7's 0.3 µs-per-point pipeline budget.
//! Each benchmark solves a batch of `POINTS` points; criterion's throughput
//! line gives points per second (ns/point = 1e9 / that).

use criterion::{Criterion, Throughput, black_box, criterion_group, criterion_main};
use pmo_stdlib::kinematics::{Arm, Elbow, ElbowSide, Point, Puma560};

const POINTS: usize = 1000;

/// The fig3 path's first line, densely sampled: (y, z) from (150, 350) mm to
/// (450, 350) mm, like a `move` at 0.3 mm resolution.
fn planar_line() -> Vec<(f64, f64)> {
    (0..POINTS)
        .map(|i| (0.150 + 0.300 * i as f64 / POINTS as f64, 0.350))
        .collect()
}

/// A 3-D line in front of the robot.
fn spatial_line() -> Vec<Point> {
    let (a, b) = (Point::new(0.15, 0.55, 0.25), Point::new(-0.35, 0.45, -0.2));
    (0..POINTS)
        .map(|i| a + (b - a) * (i as f64 / POINTS as f64))
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = Puma560::default();
    let planar = planar_line();
    let spatial = spatial_line();
    let mut group = c.benchmark_group("ik");
    group.throughput(Throughput::Elements(POINTS as u64));

    group.bench_function("inverse_position", |b| {
        b.iter(|| {
            for p in &spatial {
                black_box(robot.inverse_position(black_box(p), Arm::Left, Elbow::Upper)).ok();
            }
        })
    });
    group.bench_function("inverse_planar", |b| {
        b.iter(|| {
            for &(y, z) in &planar {
                black_box(robot.inverse_planar(black_box(y), black_box(z), ElbowSide::Up)).ok();
            }
        })
    });
    let start = robot
        .inverse_position(&spatial[0], Arm::Left, Elbow::Upper)
        .unwrap();
    group.bench_function("inverse_auto", |b| {
        b.iter(|| {
            let mut previous = start;
            for p in &spatial {
                if let Ok((q, ..)) = robot.inverse_auto(black_box(p), &previous) {
                    previous = q;
                }
            }
            previous
        })
    });
    let start = robot
        .inverse_planar(planar[0].0, planar[0].1, ElbowSide::Up)
        .unwrap();
    group.bench_function("inverse_planar_auto", |b| {
        b.iter(|| {
            let mut previous = start;
            for &(y, z) in &planar {
                if let Ok((q, _)) = robot.inverse_planar_auto(black_box(y), black_box(z), &previous)
                {
                    previous = q;
                }
            }
            previous
        })
    });
    group.bench_function("wrist_centre", |b| {
        b.iter(|| {
            for &(y, _) in &planar {
                black_box(robot.wrist_centre(black_box(&[1.5, y - 2.0, 3.8])));
            }
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
