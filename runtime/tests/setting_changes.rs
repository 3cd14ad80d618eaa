//! Settings changed between moves in a file reach the card at their cycle,
//! through the driver's own port writes, and change what the loop does.

mod common;

use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::driver::{Pcl832, Pcl832Config, Pcl832Emulator, PortOp, RecordingPort};
use pmo_runtime::exec::{ExecOptions, execute};
use pmo_runtime::sim::{Pcl832Model, SimParams};
use pmo_stdlib::program::{PulseProgram, Setting};

/// Two moves at gain 8, then 16, then a third at a 10 ms DDA cycle.
fn script() -> String {
    format!(
        "{}{}",
        common::PAPER_SETUP,
        r#"
path out { from (150 mm, 350 mm); line to (450 mm, 350 mm); }
path back { from (450 mm, 350 mm); line to (150 mm, 350 mm); }
goto out.start;
move out time_optimal;
card pcl832 { axis 2 { gain 16; } axis 3 { gain 16; } }
move back time_optimal;
card pcl832 { dda 10 ms; }
move out time_optimal;
"#
    )
}

fn program() -> PulseProgram {
    compile(&script(), &CompileOptions::default())
        .unwrap()
        .program
}

/// Runs on the driver over the register-level emulator, recording every port access.
fn run_on_emulator(program: &PulseProgram) -> (Vec<PortOp>, pmo_runtime::exec::ExecutionReport) {
    let q0 = program.trajectory[0].q;
    let model = Pcl832Model::new(SimParams::default(), &program.header, q0);
    let port = RecordingPort::new(Pcl832Emulator::new(0x240, model));
    let cycles = port.record_waits(port.inner.stepped_cycles());
    let mut card = Pcl832::new(port, Pcl832Config::emulated(), cycles);
    let report = execute(&mut card, program, &ExecOptions::default()).unwrap();
    (card.io().ops(), report)
}

/// The index of the cycle that was running when port op `i` happened:
/// the number of cycle ends (`Wait`) before it.
fn cycle_of(ops: &[PortOp], i: usize) -> usize {
    ops[..i].iter().filter(|o| **o == PortOp::Wait).count()
}

#[test]
fn gain_and_dda_changes_are_written_at_the_cycle_they_apply_from() {
    let p = program();
    let gain_at = p.moves[2].start_cycle;
    let dda_at = p.moves[3].start_cycle;
    let cycles: Vec<(u64, &Setting)> = p.changes.iter().map(|c| (c.cycle, &c.setting)).collect();
    assert_eq!(cycles.len(), 3, "{cycles:?}");
    assert!(
        cycles[..2]
            .iter()
            .all(|(c, s)| *c == gain_at && matches!(s, Setting::Gain { gain: 16, .. }))
    );
    assert!(matches!(cycles[2], (c, Setting::Dda { divisor: 20, .. }) if c == dda_at));

    let (ops, report) = run_on_emulator(&p);
    assert!(report.completed(), "{}", report.summary());
    // Axis 2's gain register is base + 0x0A, axis 3's base + 0x12; the DDA word base + 4.
    let writes = |port: u16, value: u8| -> Vec<usize> {
        ops.iter()
            .enumerate()
            .filter(|(_, o)| **o == PortOp::Outb(port, value))
            .map(|(i, _)| cycle_of(&ops, i))
            .collect()
    };
    assert_eq!(writes(0x24A, 8), vec![0], "gain 8 at the start");
    assert_eq!(writes(0x24A, 16), vec![gain_at as usize]);
    assert_eq!(writes(0x252, 16), vec![gain_at as usize]);
    let dda: Vec<usize> = ops
        .iter()
        .enumerate()
        .filter(|(_, o)| matches!(o, PortOp::Outw(0x244, _)))
        .map(|(i, _)| cycle_of(&ops, i))
        .collect();
    assert_eq!(dda, vec![0, dda_at as usize]);
    // The card ran every cycle: the DDA was stopped and started again at each change.
    assert_eq!(report.cycles_run, p.cycles());
}

#[test]
fn doubling_the_gain_halves_the_following_error() {
    // The same move there and back, at gain 8 and then 16: a P position loop's
    // lag at a given speed is v / Kp.
    let p = program();
    let (_, report) = run_on_emulator(&p);
    let peak = |m: usize| -> i32 {
        let mv = &p.moves[m];
        let r = mv.start_cycle as usize..(mv.start_cycle + mv.cycles) as usize;
        report.traces.error[r]
            .iter()
            .map(|e| e[1].abs())
            .max()
            .unwrap()
    };
    let (low, high) = (peak(1), peak(2));
    let ratio = f64::from(low) / f64::from(high);
    println!("peak following error of joint 2: gain 8 {low} pulses, gain 16 {high} pulses");
    assert!(
        (1.7..2.3).contains(&ratio),
        "gain 8: {low} pulses, gain 16: {high} pulses"
    );
}

#[test]
fn a_fixed_setting_after_motion_is_a_located_error() {
    let script = script().replace(
        "card pcl832 { dda 10 ms; }",
        "card pcl832 { axis 2 { encoder 500; } }",
    );
    let e = compile(&script, &CompileOptions::default())
        .unwrap_err()
        .diagnostics;
    assert_eq!(e[0].code, "E0920");
    let at = &script[e[0].span.start..e[0].span.end];
    assert!(at.contains("encoder"), "{at:?}");
}
