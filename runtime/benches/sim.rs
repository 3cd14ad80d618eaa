//! Simulator speed (simulated seconds per wall second; target ≥ 1000× real time) and the
//! executor's per-cycle overhead on a card that does nothing.

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use pmo_runtime::card::{AxisStatus, Card, CardError, period_for_divisor};
use pmo_runtime::driver::{Immediate, NullPort, Pcl832, Pcl832Config};
use pmo_runtime::exec::{ExecOptions, execute, simulate};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};
use pmo_runtime::sim::{ArmKind, SimParams, SimpleArm};

/// A card that accepts everything and never waits: only the executor's own work is timed.
struct NullCard {
    divisor: u16,
    cycle: u64,
}

impl Card for NullCard {
    fn reset(&mut self) -> Result<(), CardError> {
        self.cycle = 0;
        Ok(())
    }
    fn set_gain(&mut self, _axis: u8, _gain: u8) -> Result<(), CardError> {
        Ok(())
    }
    fn set_dda_time(&mut self, divisor: u16) -> Result<(), CardError> {
        self.divisor = divisor;
        Ok(())
    }
    fn period_s(&self) -> f64 {
        period_for_divisor(self.divisor)
    }
    fn load_pulses(&mut self, _axis: u8, pulses: i32) -> Result<(), CardError> {
        black_box(pulses);
        Ok(())
    }
    fn enable_dda(&mut self) -> Result<(), CardError> {
        Ok(())
    }
    fn read_error_counter(&mut self, _axis: u8) -> Result<i32, CardError> {
        Ok(black_box(0))
    }
    fn axis_status(&mut self, _axis: u8) -> Result<AxisStatus, CardError> {
        Ok(AxisStatus::default())
    }
    fn wait_cycle(&mut self) -> Result<u64, CardError> {
        self.cycle += 1;
        Ok(self.cycle - 1)
    }
    fn is_simulated(&self) -> bool {
        true
    }
}

fn fig3_like() -> pmo_stdlib::program::PulseProgram {
    // 0.5 rad each on joints 2 and 3 at 0.5 rad/s: 1.5 s of motion + 40 settling cycles.
    trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.5, -0.5], 0.5, 1.0)
}

fn print_speed(name: &str, params: SimParams) {
    let program = fig3_like();
    let options = ExecOptions::default();
    let runs = 50;
    let cpu0 = thread_cpu_s();
    let t = Instant::now();
    let mut sim_s = 0.0;
    for _ in 0..runs {
        let r = simulate(&program, params.clone(), &options).unwrap();
        sim_s += (r.program_cycles + r.settle_cycles_run) as f64 * r.period_s;
    }
    let wall = t.elapsed().as_secs_f64();
    let cpu = thread_cpu_s().map(|c| c - cpu0.unwrap_or(0.0));
    println!(
        "{name}: {sim_s:.1} simulated s in {wall:.3} wall s = {:.0}× real time{}",
        sim_s / wall,
        cpu.map(|c| format!(" ({:.0}× per CPU second: {c:.3} s on CPU)", sim_s / c))
            .unwrap_or_default()
    );
}

/// This thread's CPU time (Linux `/proc/thread-self/schedstat`), so a loaded machine does not
/// hide the simulator's own speed.
fn thread_cpu_s() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: f64 = s.split_whitespace().next()?.parse().ok()?;
    Some(ns * 1e-9)
}

fn bench(c: &mut Criterion) {
    print_speed("simulator (PUMA 560 arm)", SimParams::default());
    print_speed(
        "simulator (simple arm)",
        SimParams {
            arm: ArmKind::Simple(SimpleArm::default()),
            ..SimParams::default()
        },
    );

    let program = fig3_like();
    let cycles = program.cycles() + 40;
    let mut g = c.benchmark_group("sim");
    g.throughput(Throughput::Elements(cycles));
    g.bench_function("fig3_like_move_puma560", |b| {
        b.iter(|| {
            simulate(
                black_box(&program),
                SimParams::default(),
                &ExecOptions::default(),
            )
            .unwrap()
        })
    });
    g.finish();

    let long = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 20.0, -20.0], 0.5, 1.0);
    let cycles = long.cycles();
    let mut g = c.benchmark_group("executor_per_cycle");
    g.throughput(Throughput::Elements(cycles));
    let opts = ExecOptions {
        settle_cycles: 0,
        following_error_limit: Some(1500),
        ..ExecOptions::default()
    };
    g.bench_function("null_card", |b| {
        b.iter(|| {
            let mut card = NullCard {
                divisor: 0,
                cycle: 0,
            };
            execute(&mut card, black_box(&long), &opts).unwrap()
        })
    });
    g.bench_function("driver_on_null_port", |b| {
        b.iter(|| {
            let mut card = Pcl832::new(NullPort, Pcl832Config::default(), Immediate::default());
            execute(&mut card, black_box(&long), &opts).unwrap()
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
