//! The real-time executor holds its period against the register-level emulator.

use std::time::Instant;

use pmo_runtime::driver::{PcClock, Pcl832, Pcl832Config, Pcl832Emulator};
use pmo_runtime::exec::{ExecOptions, FaultKind, Pacing, execute};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};
use pmo_runtime::sim::{Pcl832Model, SimCard, SimParams};
use pmo_stdlib::program::PulseProgram;

fn run_real_time(program: &PulseProgram, settle: u32) -> pmo_runtime::exec::ExecutionReport {
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let emulator = Pcl832Emulator::new(0x240, model);
    let cycles = PcClock::driving(Box::new(emulator.stepped_cycles()));
    let mut card = Pcl832::new(emulator, Pcl832Config::emulated(), cycles);
    let options = ExecOptions {
        pacing: Pacing::RealTime,
        settle_cycles: settle,
        ..ExecOptions::default()
    };
    execute(&mut card, program, &options).unwrap()
}

#[test]
fn short_real_time_run_keeps_deadlines() {
    // 10 cycles ≈ 0.15 s of wall time.
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.005, -0.005], 0.5, 1.0);
    let start = Instant::now();
    let report = run_real_time(&program, 10 - program.cycles() as u32);
    let wall = start.elapsed().as_secs_f64();
    let cycles = report.program_cycles + report.settle_cycles_run;
    if !report.completed() {
        // A heavily loaded machine can oversleep a whole period: then the monitor must have
        // stopped the motion, said so, and left the card safe. Nothing else may go wrong.
        assert!(
            matches!(report.faults[0].kind, FaultKind::MissedCycle { .. }),
            "{}",
            report.summary()
        );
        assert_eq!(report.lateness.late_count, 1);
        assert!(report.card_left_safe);
        return;
    }
    assert_eq!(cycles, 10);
    assert!(wall >= cycles as f64 * report.period_s * 0.99, "{wall}");
    assert_eq!(report.lateness.cycles, cycles);
    assert_eq!(report.lateness.late_count, 0);
    // Same trace as the fast simulator: pacing changes when, not what.
    let fast = pmo_runtime::exec::execute(
        &mut SimCard::for_program(&program, SimParams::default()),
        &program,
        &ExecOptions {
            settle_cycles: 10 - program.cycles() as u32,
            ..ExecOptions::default()
        },
    )
    .unwrap();
    assert_eq!(fast.traces.error, report.traces.error);
}

#[test]
#[ignore = "runs ≈ 2 s of wall-clock time and needs a quiet machine; `cargo test --release -- --ignored --nocapture` prints lateness figures"]
fn real_time_holds_its_period_for_seconds() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.5, -0.5], 0.5, 1.0);
    let start = Instant::now();
    let report = run_real_time(&program, 40);
    let wall = start.elapsed().as_secs_f64();
    let l = &report.lateness;
    println!(
        "real time: {} cycles in {:.3} s (planned {:.3} s); wake-up lateness max {:.1} µs mean {:.1} µs; \
         min slack {:.2} ms; late {}",
        l.cycles,
        wall,
        l.cycles as f64 * report.period_s,
        l.max_s * 1e6,
        l.mean_s * 1e6,
        l.min_margin_s * 1e3,
        l.late_count
    );
    assert!(report.completed(), "{}", report.summary());
    assert_eq!(l.late_count, 0);
    assert!(l.max_s < report.period_s, "woke {} ms late", l.max_s * 1e3);
    assert!((wall - l.cycles as f64 * report.period_s).abs() < 0.05);
}
