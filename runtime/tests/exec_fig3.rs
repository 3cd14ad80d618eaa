//! The paper's experiment on the simulator: the fig3 path compiled by the motion core (goto the
//! start, then `cruise` at ≤ 0.5 rad/s and 1 rad/s², gains 8), executed through the executor.

use pmo_runtime::exec::{ExecOptions, FaultKind, simulate};
use pmo_runtime::sim::SimParams;
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::profile::Profile;
use pmo_stdlib::program::PulseProgram;
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};
use pmo_stdlib::robot::{MotionLimits, Robot};

fn fig3_program(gain: u8) -> PulseProgram {
    let robot = Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..paper_robot()
    };
    let mut card = paper_card();
    for a in &mut card.axes {
        a.gain = gain;
    }
    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(robot, card).unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, Profile::Cruise).unwrap();
    c.finish()
}

#[test]
fn fig3_follows_well_inside_the_counter_and_settles() {
    let program = fig3_program(8);
    let report = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    println!("{}", report.summary());
    for a in &report.axes {
        println!(
            "axis {} (joint {}): max |error| {} pulses, RMS {:.1}, final {}",
            a.axis, a.joint, a.max_abs_error, a.rms_error, a.final_error
        );
    }
    println!(
        "final joint error (rad): {:?}",
        report.final_joint_error_rad
    );
    assert!(report.completed(), "{}", report.summary());
    assert!(report.executed_time_s > 3.0, "{}", report.executed_time_s);
    for a in &report.axes {
        assert!(
            a.max_abs_error < 500,
            "axis {}: {}",
            a.axis,
            a.max_abs_error
        );
        assert!(
            a.final_error.abs() <= 1,
            "axis {}: {}",
            a.axis,
            a.final_error
        );
    }
}

#[test]
fn fig3_with_gain_zero_stops_on_following_error() {
    let report = simulate(
        &fig3_program(0),
        SimParams::default(),
        &ExecOptions::default(),
    )
    .unwrap();
    assert!(!report.completed());
    assert!(matches!(
        report.faults[0].kind,
        FaultKind::FollowingError { .. }
    ));
    assert!(report.card_left_safe);
}
