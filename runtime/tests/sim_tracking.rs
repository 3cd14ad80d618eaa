//! The simulator follows short trapezoid moves of joints 2 and 3 like a well-tuned DDA servo.

use pmo_runtime::card::Card;
use pmo_runtime::exec::{ExecOptions, Outcome, execute, simulate};
use pmo_runtime::sim::demo::{FIG3_START, fig3_header, trapezoid_program};
use pmo_runtime::sim::{ArmKind, SimCard, SimParams, SimpleArm};

fn short_move(gain: u8) -> pmo_stdlib::program::PulseProgram {
    // 0.3 rad on joint 2, −0.3 rad on joint 3, at ≤ 0.5 rad/s and 1 rad/s²: 1.1 s, 75 cycles.
    trapezoid_program(fig3_header(gain), FIG3_START, [0.0, 0.3, -0.3], 0.5, 1.0)
}

#[test]
fn trapezoid_follows_and_settles_within_one_pulse() {
    let program = short_move(8);
    let report = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    assert_eq!(report.outcome, Outcome::Completed, "{}", report.summary());
    assert!(report.faults.is_empty());
    for axis in &report.axes {
        assert!(
            axis.max_abs_error > 20 && axis.max_abs_error < 400,
            "axis {} max error {}",
            axis.axis,
            axis.max_abs_error
        );
        assert!(
            axis.final_error.abs() <= 1,
            "axis {} final {}",
            axis.axis,
            axis.final_error
        );
    }
    // The arm ends where the plan ends, to about a pulse (joint 2: 13 670 pulses/rad).
    let err = report.final_joint_error_rad.unwrap();
    assert!(err[1].abs() < 2.0 / 13_670.0, "{err:?}");
    assert!(err[2].abs() < 2.0 / 8_545.0, "{err:?}");
    assert!(report.card_left_safe);
    println!("{}", report.summary());
}

#[test]
fn executed_time_is_cycles_times_period() {
    let program = short_move(8);
    let report = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    assert_eq!(report.cycles_run, program.cycles());
    assert_eq!(report.program_cycles, program.cycles());
    let period = 29.0 * 0.511875e-3;
    assert!((report.period_s - period).abs() < 1e-15);
    assert_eq!(
        report.executed_time_s,
        report.cycles_run as f64 * report.period_s
    );
    assert_eq!(report.settle_cycles_run, 40);
    assert_eq!(report.traces.error.len() as u64, program.cycles() + 40);
    assert_eq!(report.traces.joint_angles.len(), report.traces.error.len());
}

#[test]
fn same_program_same_trace() {
    let program = short_move(8);
    let a = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    let b = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    assert_eq!(a, b);
    // The report round-trips through JSON for plots and `--json`.
    let json = serde_json::to_string(&a).unwrap();
    let back: pmo_runtime::exec::ExecutionReport = serde_json::from_str(&json).unwrap();
    assert_eq!(back.traces.error, a.traces.error);
}

#[test]
fn simple_arm_model_also_follows() {
    let params = SimParams {
        arm: ArmKind::Simple(SimpleArm::default()),
        ..SimParams::default()
    };
    let report = simulate(&short_move(8), params, &ExecOptions::default()).unwrap();
    assert!(report.completed(), "{}", report.summary());
    assert!(report.axes.iter().all(|a| a.final_error.abs() <= 1));
}

#[test]
fn arm_at_rest_stays_put_when_holding() {
    // With the DDA running zero pulses the servo holds the fig3 start pose against gravity.
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0; 3], 0.5, 1.0);
    let mut card = SimCard::for_program(&program, SimParams::default());
    let report = execute(&mut card, &program, &ExecOptions::default()).unwrap();
    assert!(report.completed());
    assert!(report.max_following_error() <= 1, "{:?}", report.axes);
    let q = card.joint_angles().unwrap();
    assert!((q[1] - FIG3_START[1]).abs() < 2e-4 && (q[2] - FIG3_START[2]).abs() < 2e-4);
}

#[test]
fn sim_params_round_trip_and_partial_override() {
    let p = SimParams::default();
    let json = serde_json::to_string(&p).unwrap();
    assert_eq!(serde_json::from_str::<SimParams>(&json).unwrap(), p);
    // A `card` block may override a single field; the rest keep their defaults.
    let q: SimParams = serde_json::from_str(r#"{"card": {"offset_codes": 2.0}}"#).unwrap();
    assert_eq!(q.card.offset_codes, 2.0);
    assert_eq!(q.card.gain_divisor, p.card.gain_divisor);
    assert_eq!(q.drives, p.drives);
}
