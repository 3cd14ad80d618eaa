//! Cost of the dynamics calls the planner and the simulator make in their loops.

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use pmo_stdlib::dynamics::Puma560Dynamics;

fn bench(c: &mut Criterion) {
    let d = Puma560Dynamics::default();
    let q = [0.1, -2.285, 3.848, 0.3, 0.4, -0.5];
    let qd = [0.5, -0.4, 0.3, 1.0, -1.0, 2.0];
    let tau = [1.0, 20.0, -5.0, 0.1, 0.2, 0.0];
    let q3 = [q[0], q[1], q[2]];
    let qd3 = [qd[0], qd[1], qd[2]];
    let tau3 = [tau[0], tau[1], tau[2]];
    c.bench_function("inertia3", |b| b.iter(|| d.inertia3(black_box(&q3))));
    let arm = d.locked_wrist_arm();
    c.bench_function("locked_wrist_arm", |b| {
        b.iter(|| black_box(&d).locked_wrist_arm())
    });
    c.bench_function("LockedWristArm::inertia", |b| {
        b.iter(|| arm.inertia(black_box(&q3)))
    });
    c.bench_function("LockedWristArm::forward_dynamics", |b| {
        b.iter(|| arm.forward_dynamics(black_box(&q3), black_box(&qd3), black_box(&tau3)))
    });
    c.bench_function("inertia", |b| b.iter(|| d.inertia(black_box(&q))));
    c.bench_function("gravity", |b| b.iter(|| d.gravity(black_box(&q))));
    c.bench_function("inverse_dynamics", |b| {
        b.iter(|| d.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&qd)))
    });
    c.bench_function("forward_dynamics", |b| {
        b.iter(|| d.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
    });
    c.bench_function("forward_dynamics3", |b| {
        b.iter(|| d.forward_dynamics3(black_box(&q3), black_box(&qd3), black_box(&tau3)))
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
