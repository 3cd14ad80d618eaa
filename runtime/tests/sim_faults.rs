//! Faults happen when they should, and each ends with a clear report and a safe card.

use pmo_runtime::card::{AxisStatus, Card};
use pmo_runtime::exec::{ExecOptions, FaultKind, Outcome, StopRequest, execute};
use pmo_runtime::sim::demo::{FIG3_START, constant_pulses_program, fig3_header, trapezoid_program};
use pmo_runtime::sim::{SimCard, SimParams};

fn assert_safe(card: &mut SimCard) {
    for axis in 1..=3 {
        assert_eq!(card.axis_status(axis).unwrap(), AxisStatus::default());
        assert_eq!(card.read_error_counter(axis).unwrap(), 0);
    }
    assert!(!card.model().dda_running());
}

#[test]
fn gain_zero_does_not_follow() {
    let program = trapezoid_program(fig3_header(0), FIG3_START, [0.0, 0.3, -0.3], 0.5, 1.0);
    let mut card = SimCard::for_program(&program, SimParams::default());
    let report = execute(&mut card, &program, &ExecOptions::default()).unwrap();
    assert_eq!(report.outcome, Outcome::Stopped);
    assert_eq!(report.faults.len(), 1);
    let fault = &report.faults[0];
    match fault.kind {
        FaultKind::FollowingError { axis, error, limit } => {
            assert_eq!(axis, 2);
            assert!(error.unsigned_abs() > 1500);
            assert_eq!(limit, 1500);
        }
        ref other => panic!("expected a following-error fault, got {other:?}"),
    }
    assert!(report.cycles_run < program.cycles());
    assert!(fault.to_string().contains("following error"));
    assert!(report.summary().starts_with("stopped: cycle"));
    assert!(report.card_left_safe);
    assert_safe(&mut card);
    // The arm did not move (much).
    let q = card.joint_angles().unwrap();
    assert!((q[1] - FIG3_START[1]).abs() < 1e-3);
}

#[test]
fn too_fast_overflows_and_the_card_resets_itself() {
    // 2500 pulses per 14.844 ms on axis 2 is 168 kHz, a motor speed of 1320 rad/s: far beyond the
    // ≈ 218 rad/s the 48 V bus allows, so the error counter runs past ±2047 within a cycle or two.
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 2500, 20);
    let mut card = SimCard::for_program(&program, SimParams::default());
    let options = ExecOptions {
        following_error_limit: None,
        ..ExecOptions::default()
    };
    let report = execute(&mut card, &program, &options).unwrap();
    assert_eq!(report.outcome, Outcome::Stopped);
    let fault = &report.faults[0];
    assert!(
        matches!(fault.kind, FaultKind::Overflow { .. }),
        "{fault:?}"
    );
    assert!(fault.cycle <= 2, "{fault:?}");
    assert!(fault.to_string().contains("overflow"));
    assert!(report.card_left_safe);
    assert_safe(&mut card);
}

#[test]
fn overflow_is_seen_by_the_card_before_the_executor_resets() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 2500, 20);
    let mut card = SimCard::for_program(&program, SimParams::default());
    card.reset().unwrap();
    card.set_gain(2, 8).unwrap();
    card.set_gain(3, 8).unwrap();
    card.set_dda_time(29).unwrap();
    let mut overflowed = None;
    card.load_pulses(2, 2500).unwrap();
    card.enable_dda().unwrap();
    for _ in 0..5 {
        card.load_pulses(2, 2500).unwrap();
        card.enable_dda().unwrap();
        if let Err(e) = card.wait_cycle() {
            overflowed = Some(e);
            break;
        }
    }
    let e = overflowed.expect("overflow");
    assert!(
        matches!(e, pmo_runtime::card::CardError::Overflow { axis: 2, .. }),
        "{e}"
    );
    assert!(card.axis_status(2).unwrap().overflow);
    assert!(!card.axis_status(2).unwrap().dda_running);
    // The counter was cleared; it only counts the motor coasting to rest since.
    assert!(card.read_error_counter(2).unwrap().abs() < 200);
}

#[test]
fn a_second_stop_press_stops_at_once() {
    let program = trapezoid_program(fig3_header(8), FIG3_START, [0.0, 0.3, -0.3], 0.5, 1.0);
    let mut card = SimCard::for_program(&program, SimParams::default());
    let stop = StopRequest::new();
    stop.press();
    stop.press();
    let options = ExecOptions {
        stop: Some(stop),
        ..ExecOptions::default()
    };
    let report = execute(&mut card, &program, &options).unwrap();
    assert_eq!(report.faults[0].kind, FaultKind::Interrupted);
    assert_eq!(report.cycles_run, 0);
    assert_safe(&mut card);
}

#[test]
fn pulses_above_the_card_maximum_are_refused_before_anything_is_sent() {
    let program = constant_pulses_program(fig3_header(8), FIG3_START, 5000, 3);
    let mut card = SimCard::for_program(&program, SimParams::default());
    let err = execute(&mut card, &program, &ExecOptions::default()).unwrap_err();
    assert!(err.to_string().contains("4095"), "{err}");
    assert!(card.load_pulses(2, 4096).is_err());
    assert!(card.load_pulses(2, -4095).is_ok());
}
