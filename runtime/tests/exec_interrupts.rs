//! The interrupt path without hardware: the emulated card's timer thread raises the DDA
//! interrupt through a device that speaks UIO's protocol, read by the reader that reads the
//! real card's `/dev/uioN` ([`Interrupts`]).

use std::os::fd::OwnedFd;
use std::os::unix::net::UnixDatagram;
use std::sync::Arc;
use std::time::Duration;

use pmo_runtime::card::Card;
use pmo_runtime::driver::{
    CycleSource, InterruptLine, Interrupts, IrqOptions, Pcl832, Pcl832Config, Pcl832Emulator,
    PortOp, RecordingPort, UioDevice,
};
use pmo_runtime::exec::{
    CycleControl, CycleObserver, ExecOptions, ExecutionReport, FaultKind, Pacing, StopRequest,
    TimingSource, execute,
};
use pmo_runtime::sim::demo::{FIG3_START, constant_pulses_program, fig3_header, trapezoid_program};
use pmo_runtime::sim::{Pcl832Model, SimParams};
use pmo_stdlib::program::PulseProgram;

fn real_time() -> ExecOptions {
    ExecOptions {
        pacing: Pacing::RealTime,
        settle_cycles: 4,
        ..ExecOptions::default()
    }
}

/// Runs `program` on the driver over the emulator, paced by the emulator's interrupt line;
/// the port log with the waits, the report, and the emulator's DDA state afterwards.
fn on_interrupts(
    program: &PulseProgram,
    irq: IrqOptions,
    options: &ExecOptions,
) -> (Vec<PortOp>, ExecutionReport, bool) {
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let port = RecordingPort::new(Pcl832Emulator::new(0x240, model));
    let mut line: InterruptLine = port.inner.interrupt_line(irq).unwrap();
    let cycles = port.record_waits(Interrupts::new(line.device().unwrap()).unwrap());
    let mut card = Pcl832::new(port, Pcl832Config::emulated(), cycles);
    assert!(!card.is_simulated());
    let report = execute(&mut card, program, options).unwrap();
    let running = card.io().inner.model().dda_running();
    (card.io().ops(), report, running)
}

/// The same on the emulator's on-demand clock (no real time).
fn on_stepped(program: &PulseProgram, options: &ExecOptions) -> (Vec<PortOp>, ExecutionReport) {
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let port = RecordingPort::new(Pcl832Emulator::new(0x240, model));
    let cycles = port.record_waits(port.inner.stepped_cycles());
    let mut card = Pcl832::new(port, Pcl832Config::emulated(), cycles);
    let report = execute(&mut card, program, options).unwrap();
    (card.io().ops(), report)
}

/// The pulse words written between consecutive waits: the cycle each wait's cycle latched.
fn loads_per_cycle(ops: &[PortOp]) -> Vec<Vec<PortOp>> {
    ops.split(|op| *op == PortOp::Wait)
        .map(|span| {
            span.iter()
                .filter(|op| matches!(op, PortOp::Outw(p, _) if *p != 0x244))
                .copied()
                .collect()
        })
        .collect()
}

/// A machine too loaded to keep a 15 ms cycle may miss one: then the monitor must have said so
/// and left the card safe, and the test has nothing more to check.
fn missed_on_a_loaded_machine(report: &ExecutionReport) -> bool {
    let missed = report
        .faults
        .first()
        .is_some_and(|f| matches!(f.kind, FaultKind::MissedCycle { .. }));
    if missed {
        assert!(report.card_left_safe);
        println!(
            "a cycle was missed on this loaded machine: {}",
            report.summary()
        );
    }
    missed
}

#[test]
fn every_cycle_is_loaded_exactly_once_and_in_order() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.01, -0.01], 0.5, 1.0);
    let (ops, report, running) = on_interrupts(&program, IrqOptions::default(), &real_time());
    assert!(!running, "the DDA must be stopped after the run");
    if missed_on_a_loaded_machine(&report) {
        return;
    }
    assert!(report.completed(), "{}", report.summary());
    assert!(report.card_left_safe);
    let cycles = program.cycles() + 4;
    assert_eq!(
        ops.iter().filter(|o| **o == PortOp::Wait).count() as u64,
        cycles
    );
    // Exactly the port traffic of the on-demand clock: the same words, between the same waits.
    let (stepped_ops, stepped) = on_stepped(&program, &real_time());
    assert_eq!(loads_per_cycle(&ops), loads_per_cycle(&stepped_ops));
    assert_eq!(ops, stepped_ops);
    assert_eq!(report.traces.error, stepped.traces.error);
    let l = &report.lateness;
    assert_eq!(l.source, TimingSource::Interrupt);
    assert_eq!(l.late_count, 0);
    // The span's first interrupt has no estimate; every other one is timed.
    assert_eq!(l.wake.count, cycles - 1);
    assert_eq!(l.slack.count, cycles - 1);
    assert!(l.slack.max_s <= report.period_s * 1.01, "{:?}", l.slack);
}

/// An observer that stalls the host for 1.5 periods after cycle 3: the card
/// runs out of latched cycles.
fn stall_after_cycle_3() -> CycleObserver {
    CycleObserver(Arc::new(|info| {
        if info.index == 3 {
            std::thread::sleep(Duration::from_millis(22));
        }
        CycleControl::Continue
    }))
}

#[test]
fn a_late_load_is_detected_and_stops_the_run_safely() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 5, 20);
    let stall = stall_after_cycle_3();
    let options = ExecOptions {
        observer: Some(stall),
        ..real_time()
    };
    let (_, report, running) = on_interrupts(&program, IrqOptions::default(), &options);
    assert!(!report.completed(), "{}", report.summary());
    assert!(
        matches!(report.faults[0].kind, FaultKind::MissedCycle { late_s } if late_s > 0.0),
        "{}",
        report.summary()
    );
    assert!(report.faults[0].cycle >= 3, "{:?}", report.faults);
    assert_eq!(report.lateness.late_count, 1);
    assert!(report.card_left_safe);
    assert!(!running);
}

#[test]
fn a_latency_test_counts_a_late_load_and_goes_on() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 0, 20);
    let stall = stall_after_cycle_3();
    let options = ExecOptions {
        observer: Some(stall),
        stop_on_missed_cycle: false,
        ..real_time()
    };
    let (_, report, running) = on_interrupts(&program, IrqOptions::default(), &options);
    assert!(report.completed(), "{}", report.summary());
    assert_eq!(report.cycles_run, 20);
    assert!(report.lateness.late_count >= 1, "{:?}", report.lateness);
    assert!(report.lateness.min_margin_s < 0.0);
    assert!(report.card_left_safe);
    assert!(!running);
}

#[test]
fn the_overflow_interrupt_stops_the_run_safely() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 2500, 20);
    let options = ExecOptions {
        following_error_limit: None,
        ..real_time()
    };
    let (_, report, running) = on_interrupts(&program, IrqOptions::default(), &options);
    if missed_on_a_loaded_machine(&report) {
        return;
    }
    let (_, stepped) = on_stepped(&program, &options);
    assert!(matches!(
        report.faults[0].kind,
        FaultKind::Overflow { axis: 2 }
    ));
    assert_eq!(report.faults, stepped.faults);
    assert!(report.card_left_safe);
    assert!(!running);
}

#[test]
fn a_stop_request_leaves_the_card_safe() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 5, 40);
    let stop = StopRequest::new();
    let press = stop.clone();
    let options = ExecOptions {
        stop: Some(stop),
        observer: Some(CycleObserver(Arc::new(move |info| {
            if info.index == 5 {
                press.press();
                press.press();
            }
            CycleControl::Continue
        }))),
        ..real_time()
    };
    let (_, report, running) = on_interrupts(&program, IrqOptions::default(), &options);
    if missed_on_a_loaded_machine(&report) {
        return;
    }
    assert_eq!(report.faults[0].kind, FaultKind::Interrupted);
    assert!(report.card_left_safe);
    assert!(!running);
}

#[test]
fn the_cards_drift_is_measured() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 0, 120);
    let irq = IrqOptions {
        drift_ppm: 2000.0,
        priority: None,
    };
    let options = ExecOptions {
        clock_tolerance_ppm: 5000.0,
        ..real_time()
    };
    let (_, report, _) = on_interrupts(&program, irq, &options);
    if missed_on_a_loaded_machine(&report) {
        return;
    }
    let ppm = report.lateness.drift_ppm.unwrap();
    assert!((1000.0..3000.0).contains(&ppm), "measured {ppm} ppm");
    assert!(report.lateness.drift_s.unwrap() > 0.0);
}

/// The test plays the kernel's side of a UIO device.
fn uio_pair() -> (Interrupts, UnixDatagram) {
    let (device, kernel) = UnixDatagram::pair().unwrap();
    let file = std::fs::File::from(OwnedFd::from(device));
    let interrupts = Interrupts::new(UioDevice::from_file(file, "test".into())).unwrap();
    (interrupts, kernel)
}

fn acks(kernel: &UnixDatagram) -> Vec<u32> {
    kernel.set_nonblocking(true).unwrap();
    let mut seen = Vec::new();
    let mut word = [0u8; 4];
    while let Ok(4) = kernel.recv(&mut word) {
        seen.push(u32::from_ne_bytes(word));
    }
    seen
}

#[test]
fn the_reader_speaks_uio_and_counts_missed_interrupts() {
    let (mut irq, kernel) = uio_pair();
    // Enabling the interrupt is a 32-bit 1.
    assert_eq!(acks(&kernel), [1]);
    irq.start(Duration::from_millis(15)).unwrap();
    for count in [41u32, 42, 45] {
        kernel.send(&count.to_ne_bytes()).unwrap();
    }
    // Counts from the first interrupt of the run; 42 → 45 are two missed boundaries.
    let ended: Vec<u64> = (0..3).map(|_| irq.wait().unwrap().ended).collect();
    assert_eq!(ended, [1, 2, 5]);
    // Each read is acknowledged (re-enabled) with a 1.
    assert_eq!(acks(&kernel), [1, 1, 1]);
}

#[test]
fn no_interrupt_is_an_error_not_a_hang() {
    let (mut irq, _kernel) = uio_pair();
    irq.start(Duration::from_millis(2)).unwrap();
    let started = std::time::Instant::now();
    let err = irq.wait().unwrap_err().to_string();
    assert!(err.contains("no interrupt"), "{err}");
    assert!(started.elapsed() < Duration::from_secs(5));
}

#[test]
fn a_missing_uio_device_says_what_to_do() {
    let err = UioDevice::open(std::path::Path::new("/nonexistent/uio9"))
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("does not exist") && err.contains("docs/hardware.md"),
        "{err}"
    );
}
