//! The driver's own code against the register-level emulator gives exactly the simulator's trace.

use pmo_runtime::card::Card;
use pmo_runtime::driver::{Pcl832, Pcl832Config, Pcl832Emulator, PortOp, RecordingPort};
use pmo_runtime::exec::{ExecOptions, FaultKind, execute};
use pmo_runtime::sim::demo::{FIG3_START, constant_pulses_program, fig3_header, trapezoid_program};
use pmo_runtime::sim::{Pcl832Model, SimCard, SimParams};
use pmo_stdlib::program::PulseProgram;

fn emulated(program: &PulseProgram) -> Pcl832<Pcl832Emulator> {
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let emulator = Pcl832Emulator::new(0x240, model);
    let cycles = emulator.stepped_cycles();
    Pcl832::new(emulator, Pcl832Config::emulated(), cycles)
}

#[test]
fn driver_on_emulator_equals_simulator() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.3, -0.3], 0.5, 1.0);
    let options = ExecOptions::default();
    let mut sim = SimCard::for_program(&program, SimParams::default());
    let direct = execute(&mut sim, &program, &options).unwrap();
    let mut driver = emulated(&program);
    assert!(driver.is_simulated());
    let via_ports = execute(&mut driver, &program, &options).unwrap();
    assert!(direct.completed() && via_ports.completed());
    assert_eq!(direct.traces.error, via_ports.traces.error);
    assert_eq!(direct.axes, via_ports.axes);
    assert!(via_ports.traces.joint_angles.is_empty());
    // Same physics underneath: the emulated arm ended exactly where the simulated one did.
    assert_eq!(
        driver.io().model().joint_angles(),
        sim.model().joint_angles()
    );
}

#[test]
fn driver_reports_the_emulated_overflow() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 2500, 20);
    let options = ExecOptions {
        following_error_limit: None,
        ..ExecOptions::default()
    };
    let mut sim = SimCard::for_program(&program, SimParams::default());
    let direct = execute(&mut sim, &program, &options).unwrap();
    let mut driver = emulated(&program);
    let via_ports = execute(&mut driver, &program, &options).unwrap();
    assert!(matches!(
        direct.faults[0].kind,
        FaultKind::Overflow { axis: 2 }
    ));
    assert_eq!(direct.faults, via_ports.faults);
    assert_eq!(direct.traces.error, via_ports.traces.error);
    assert!(via_ports.card_left_safe);
    assert!(!driver.io().model().dda_running());
}

#[test]
fn emulator_rejects_stray_ports() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0; 3], 0.5, 1.0);
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let mut emu = Pcl832Emulator::new(0x240, model);
    use pmo_runtime::driver::PortIo;
    assert!(emu.outb(0x241, 0).is_err());
    assert!(emu.inw(0x244).is_err());
    assert!(emu.outw(0x260, 1).is_err());
    assert_eq!(emu.inw(0x248).unwrap(), 0);
}

#[test]
fn recorder_over_emulator_sees_the_status_reads() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.01, 0.0], 0.5, 1.0);
    let model = Pcl832Model::new(SimParams::default(), &program.header, FIG3_START);
    let port = RecordingPort::new(Pcl832Emulator::new(0x240, model));
    let cycles = port.record_waits(port.inner.stepped_cycles());
    let mut driver = Pcl832::new(port, Pcl832Config::emulated(), cycles);
    let options = ExecOptions {
        settle_cycles: 2,
        ..ExecOptions::default()
    };
    let report = execute(&mut driver, &program, &options).unwrap();
    assert!(report.completed(), "{}", report.summary());
    let ops = driver.io().ops();
    let waits = ops.iter().filter(|o| **o == PortOp::Wait).count() as u64;
    assert_eq!(waits, program.cycles() + 2);
    // After every wait the driver reads the (assumed) status byte at +0x1C.
    for (i, op) in ops.iter().enumerate() {
        if *op == PortOp::Wait {
            assert_eq!(ops[i + 1], PortOp::Inb(0x25C));
        }
    }
}
