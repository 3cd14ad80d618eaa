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

#[test]
fn the_pc_clock_stops_before_its_drift_could_cost_a_cycle() {
    use pmo_runtime::driver::NullPort;
    // 10 ticks = 5.1 ms; a 1 % drift bound leaves ≈ 2.5 ms of drift after ≈ 0.25 s.
    let mut header = fig3_header(8);
    header.divisor = 10;
    header.period_s = 10.0 * pmo_runtime::card::DDA_TICK_S;
    let program = pmo_runtime::sim::demo::constant_pulses_program(header, FIG3_START, 0, 200);
    let mut card = Pcl832::new(NullPort, Pcl832Config::default(), PcClock::for_card());
    let options = ExecOptions {
        pacing: Pacing::RealTime,
        clock_tolerance_ppm: 10_000.0,
        settle_cycles: 0,
        ..ExecOptions::default()
    };
    let report = execute(&mut card, &program, &options).unwrap();
    assert!(report.card_left_safe);
    let fault = &report.faults[0];
    if matches!(fault.kind, FaultKind::MissedCycle { .. }) {
        println!(
            "a cycle was missed on this loaded machine: {}",
            report.summary()
        );
        return;
    }
    match fault.kind {
        FaultKind::ClockDrift {
            elapsed_s,
            tolerance_ppm,
            budget_s,
        } => {
            assert_eq!(tolerance_ppm, 10_000.0);
            assert!(elapsed_s * tolerance_ppm * 1e-6 >= budget_s);
            assert!(fault.cycle < 100, "{fault}");
        }
        _ => panic!("{}", report.summary()),
    }
    let l = &report.lateness;
    assert_eq!(l.source, pmo_runtime::exec::TimingSource::PcClock);
    assert!(l.drift_ppm.is_none() && l.drift_budget_s.is_some());
    // Loads are aimed mid-cycle: about half a period of slack.
    assert!(l.slack.p50_s < report.period_s * 0.6, "{:?}", l.slack);
}
