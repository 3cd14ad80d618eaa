//! Feed hold and setting changes, against the program they act on: a hold
//! from any cycle keeps every joint limit at the DDA instants, ends at rest,
//! retraces the planned angles, and its pulses count to where it stands.

use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::hold;
use pmo_stdlib::profile::Profile;
use pmo_stdlib::program::{FORMAT_VERSION, PulseProgram, Setting};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};
use proptest::prelude::*;

/// fig3 with acceleration limits, time-optimal and cruise after a goto.
fn fig3_program(profile: Profile<'_>) -> PulseProgram {
    let mut robot = paper_robot();
    robot.limits.amax = [None, Some(1.0), Some(1.0)];
    let mut c = MotionCompiler::new(robot, paper_card()).unwrap();
    let path = fig3_path().unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, profile).unwrap();
    c.finish()
}

/// Largest |θ̇|/vmax and |θ̈|/amax over the held samples at the DDA instants,
/// from the two planned samples before the hold to rest after it.
fn worst_ratio(program: &PulseProgram, h: &hold::Hold) -> f64 {
    let c = h.from_cycle as usize;
    let period = program.period_at(h.from_cycle);
    let limits = hold::limits_at(program, h.from_cycle);
    let traj = &program.trajectory;
    let mut seq = vec![traj[c.saturating_sub(1)].q, traj[c].q];
    seq.extend(&h.q);
    let last = *seq.last().unwrap();
    seq.extend([last, last]);
    let mut worst: f64 = 0.0;
    for w in seq.windows(3).skip(1) {
        for j in 1..3 {
            let v = (w[2][j] - w[1][j]) / period;
            let a = (w[2][j] - 2.0 * w[1][j] + w[0][j]) / (period * period);
            worst = worst
                .max(v.abs() / limits.vmax[j])
                .max(a.abs() / limits.amax[j].unwrap());
        }
    }
    worst
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn a_hold_from_any_cycle_keeps_the_limits_and_counts_its_pulses(
        at in 0.0f64..1.0, optimal in any::<bool>()
    ) {
        let program = fig3_program(if optimal { Profile::TimeOptimal } else { Profile::Cruise });
        let mv = &program.moves[1];
        let from = mv.start_cycle + ((mv.cycles as f64) * at) as u64;
        let h = hold::plan(&program, from).unwrap();
        prop_assert_eq!(h.excess, 0.0);
        prop_assert!(worst_ratio(&program, &h) <= 1.0 + 1e-6, "ratio {}", worst_ratio(&program, &h));
        prop_assert_eq!(h.pulses.len(), h.q.len());
        // The pulses sent before and during the hold count to the held angles.
        let mut net = [0i64; 3];
        for p in program.pulses().take(from as usize).chain(h.pulses.iter().copied()) {
            for a in 0..3 { net[a] += i64::from(p[a]); }
        }
        let end = h.end().unwrap_or(program.trajectory[from as usize].q);
        let origin = program.trajectory[0].q;
        for axis in &program.header.axes {
            let (a, j) = (usize::from(axis.axis - 1), usize::from(axis.joint - 1));
            let count = ((end[j] - origin[j]) * axis.pulses_per_rad()).round() as i64;
            prop_assert_eq!(net[a], count);
        }
    }
}

#[test]
fn a_hold_brakes_sooner_than_the_plan_would_stop() {
    let program = fig3_program(Profile::Cruise);
    let mv = &program.moves[1];
    let from = mv.start_cycle + mv.cycles / 2;
    let h = hold::plan(&program, from).unwrap();
    // At 0.5 rad/s and 1 rad/s² a joint stops in about 0.5 s: tens of cycles, not the
    // hundreds left of the move.
    assert!(h.q.len() > 5 && h.q.len() < 120, "{} cycles", h.q.len());
    assert!(h.progress_cycles < (mv.start_cycle + mv.cycles - from) as f64 / 2.0);
}

#[test]
fn a_hold_between_moves_is_empty() {
    let program = fig3_program(Profile::TimeOptimal);
    let h = hold::plan(&program, program.moves[1].start_cycle).unwrap();
    assert!(h.pulses.is_empty());
    assert!(hold::plan(&program, program.cycles() + 1).is_err());
}

#[test]
fn settings_changed_between_moves_are_recorded_at_their_cycle() {
    let mut robot = paper_robot();
    robot.limits.amax = [None, Some(1.0), Some(1.0)];
    let mut card = paper_card();
    let mut c = MotionCompiler::new(robot.clone(), card.clone()).unwrap();
    let path = fig3_path().unwrap();
    c.goto_point(&path.start()).unwrap();
    let at = c.program().cycles();
    card.axes[0].gain = 16;
    card.requested_period = 10e-3;
    robot.limits.vmax = [0.5, 0.4, 0.4];
    c.apply_settings(&robot, &card).unwrap();
    c.move_path(&path, Profile::TimeOptimal).unwrap();
    let p = c.finish();
    let kinds: Vec<_> = p.changes.iter().map(|c| (c.cycle, &c.setting)).collect();
    assert!(kinds.iter().all(|(cycle, _)| *cycle == at), "{kinds:?}");
    assert!(
        matches!(kinds[0].1, Setting::Dda { divisor: 20, .. }),
        "{kinds:?}"
    );
    assert!(
        matches!(kinds[1].1, Setting::Gain { axis: 2, gain: 16 }),
        "{kinds:?}"
    );
    assert!(matches!(kinds[2].1, Setting::Limits { .. }), "{kinds:?}");
    // The second move runs at 20 ticks; the duration adds each part at its period.
    let first = at as f64 * p.header.period_s;
    let second = (p.cycles() - at) as f64 * 20.0 * p.header.tick_s;
    assert!((p.duration_s() - first - second).abs() < 1e-9);
    assert!((p.trajectory.last().unwrap().t - p.duration_s()).abs() < 1e-9);
    // The gear is fixed: it counted the pulses sent.
    card.axes[0].gear = 50.0;
    let mut again = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    again.goto_point(&path.start()).unwrap();
    let e = again.apply_settings(&paper_robot(), &card).unwrap_err();
    assert!(e.to_string().contains("gear ratio of axis 2"), "{e}");
}

#[test]
fn a_program_of_format_1_reads_as_one_without_changes() {
    let p = fig3_program(Profile::TimeOptimal);
    let mut json: serde_json::Value = serde_json::from_str(&p.to_json()).unwrap();
    let fields = json.as_object_mut().unwrap();
    fields.remove("format");
    fields.remove("start");
    let old = PulseProgram::from_json(&json.to_string()).unwrap();
    assert_eq!(old.format, 1);
    assert!(old.changes.is_empty());
    assert_eq!(old.cycles(), p.cycles());
}

#[test]
fn a_program_of_a_newer_format_is_refused() {
    let p = fig3_program(Profile::TimeOptimal);
    let newer = FORMAT_VERSION + 1;
    let text = p.to_json().replacen(
        &format!("\"format\": {FORMAT_VERSION}"),
        &format!("\"format\": {newer}"),
        1,
    );
    let e = PulseProgram::from_json(&text).unwrap_err();
    assert!(e.to_string().contains(&format!("format {newer}")), "{e}");
}
