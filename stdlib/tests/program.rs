//! Invariants of every compiled program, over random paths and limits
//! (DESIGN.md §3): pulses sum exactly, no cycle above the card maximum,
//! sampled joint velocity (and acceleration where limited) within the limits
//! plus one pulse of quantisation, joints inside their ranges, rest at both
//! ends, and the last cycle exactly on the end of the path; with corners
//! blended or not.

use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Turn};
use pmo_stdlib::profile::{ConstantSpeed, EnergyLevel, Profile};
use pmo_stdlib::program::{MoveRecord, ProfileKind, PulseProgram};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot, planar_mm, space_card};
use pmo_stdlib::robot::{MotionLimits, Robot};
use proptest::prelude::*;

/// The guarantee of docs/language.md §11 on the planned angles at the DDA
/// instants: finite-difference velocity within vmax and acceleration within
/// amax, × (1 + 1e-6), wherever the profile bounds them.
const LIMIT_TOLERANCE: f64 = 1e-6;

fn check_invariants(program: &PulseProgram, robot: &Robot) {
    let traj = &program.trajectory;
    assert_eq!(traj.len() as u64, program.cycles() + 1);
    // Pulses sum exactly to the rounded displacement of each axis.
    let net = program.net_pulses();
    let (first, last) = (traj[0].q, traj.last().unwrap().q);
    for a in &program.header.axes {
        let j = usize::from(a.joint - 1);
        let expected = ((last[j] - first[j]) * a.pulses_per_rad()).round() as i64;
        assert_eq!(net[usize::from(a.axis - 1)], expected, "axis {}", a.axis);
    }
    // Never more than the card takes in a cycle.
    for p in program.pulses() {
        assert!(
            p.iter()
                .all(|v| v.unsigned_abs() <= program.header.max_pulses_per_cycle)
        );
    }
    // Joints inside their ranges at every cycle.
    for s in traj {
        for j in 0..3 {
            let r = robot.kinematics.limits[j];
            assert!(
                s.q[j] >= r.min - 1e-9 && s.q[j] <= r.max + 1e-9,
                "joint {} at {}",
                j + 1,
                s.q[j]
            );
        }
    }
    for m in &program.moves {
        check_move_limits(program, m, robot);
    }
    check_pulse_rounding(program);
}

/// Velocity and acceleration of one move at the DDA instants, counting the
/// rest before and after it.
fn check_move_limits(program: &PulseProgram, m: &MoveRecord, robot: &Robot) {
    let period = program.header.period_s;
    let traj = &program.trajectory;
    let a = m.start_cycle as usize;
    let b = a + m.cycles as usize;
    // Sample c of the move (0 = its start, m.cycles + 1 = the rest after it).
    let q = |c: usize| traj[(a + c).min(b)].q;
    let lambda = |c: usize| traj[(a + c).min(b)].lambda.unwrap_or(0.0);
    let bounds_acceleration = |c: usize| match (m.profile, &m.cruise_peaks) {
        (ProfileKind::Cruise, Some(peaks)) => {
            let (lo, hi) = (lambda(c.saturating_sub(2)), lambda(c));
            let [start_end, stop_start] = peaks.transients_m;
            hi <= start_end || (lo >= stop_start && c >= 2)
        }
        (ProfileKind::Cruise, None) | (ProfileKind::Wait, _) => false,
        _ => true,
    };
    let mut prev_v = [0.0; 3];
    for c in 1..=m.cycles as usize + 1 {
        for j in 0..3 {
            let v = (q(c)[j] - q(c - 1)[j]) / period;
            assert!(
                v.abs() <= robot.limits.vmax[j] * (1.0 + LIMIT_TOLERANCE),
                "move {:?} cycle {c} joint {}: velocity {v}",
                m.profile,
                j + 1
            );
            let acc = (v - prev_v[j]) / period;
            if let (true, Some(amax)) = (bounds_acceleration(c), robot.limits.amax[j]) {
                assert!(
                    acc.abs() <= amax * (1.0 + LIMIT_TOLERANCE),
                    "move {:?} cycle {c} of {} joint {}: acceleration {acc} at λ = {}",
                    m.profile,
                    m.cycles,
                    j + 1,
                    lambda(c)
                );
            }
            prev_v[j] = v;
        }
    }
    if let (Some(peaks), true) = (&m.cruise_peaks, robot.limits.has_acceleration_limits()) {
        for j in 0..3 {
            if let Some(amax) = robot.limits.amax[j] {
                assert!(peaks.transient_acceleration[j] <= amax * (1.0 + LIMIT_TOLERANCE));
            }
        }
    }
}

/// Whole pulses follow the plan within ±1 pulse per cycle and ±2 pulses in a
/// second difference (docs/language.md §11): counts are rounded, never
/// truncated per cycle.
fn check_pulse_rounding(program: &PulseProgram) {
    let traj = &program.trajectory;
    for axis in &program.header.axes {
        let (j, k) = (usize::from(axis.joint - 1), usize::from(axis.axis - 1));
        let ppr = axis.pulses_per_rad();
        let mut prev: Option<(f64, i32)> = None;
        for (c, p) in program.pulses().enumerate() {
            let planned = (traj[c + 1].q[j] - traj[c].q[j]) * ppr;
            assert!((f64::from(p[k]) - planned).abs() <= 1.0 + 1e-6, "cycle {c}");
            if let Some((planned_before, p_before)) = prev {
                let second = f64::from(p[k] - p_before) - (planned - planned_before);
                assert!(second.abs() <= 2.0 + 1e-6, "cycle {c}: {second}");
            }
            prev = Some((planned, p[k]));
        }
    }
}

fn compile(robot: Robot, path: &Path, profile: Profile<'_>) -> PulseProgram {
    let mut c = MotionCompiler::new(robot, paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(path, profile).unwrap();
    c.wait(0.1).unwrap();
    c.finish()
}

#[test]
fn fig3_programs_keep_every_invariant() {
    let path = fig3_path().unwrap();
    let limited = Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..paper_robot()
    };
    for robot in [paper_robot(), limited] {
        for profile in [
            Profile::Cruise,
            Profile::TimeOptimal,
            Profile::ConstantEnergy {
                energy: EnergyLevel::Max,
                clamp: false,
            },
        ] {
            let program = compile(robot.clone(), &path, profile);
            check_invariants(&program, &robot);
        }
        let mut law = ConstantSpeed(0.05);
        check_invariants(
            &compile(
                robot.clone(),
                &path,
                Profile::Speed {
                    law: &mut law,
                    clamp: true,
                },
            ),
            &robot,
        );
    }
}

#[test]
fn the_last_cycle_lands_on_the_end_of_the_path() {
    let path = fig3_path().unwrap();
    let robot = paper_robot();
    let program = compile(robot.clone(), &path, Profile::Cruise);
    let end = robot
        .kinematics
        .wrist_centre(&program.trajectory.last().unwrap().q);
    assert!((end - path.end()).norm() < 1e-9);
    let m = &program.moves[1];
    assert!((m.duration_s - m.cycles as f64 * program.header.period_s).abs() < 1e-12);
    assert!(
        m.duration_s >= m.planned_duration_s
            && m.duration_s < m.planned_duration_s + program.header.period_s
    );
}

#[test]
fn a_failed_move_leaves_the_compiler_unchanged() {
    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    // Not at the path's start yet.
    assert!(c.move_path(&path, Profile::Cruise).is_err());
    assert_eq!(c.program().cycles(), 0);
    assert_eq!(c.position(), paper_robot().home);
}

/// One step of a random path: length, turn, kind (0 line, 1 radius, 2
/// centre, 3 via), radius factor, and the rise out of the plane (3-D only).
type Step = (f64, f64, u8, f64, f64);

/// A random path of lines and arcs of every form (by radius, centre and via
/// point, corners where the heading jumps) in the comfortable part of the
/// workspace; in 3-D the segments also rise and fall in x.
fn random_path(space: bool) -> impl Strategy<Value = Path> {
    let step = (
        50.0..150.0f64,
        -1.2..1.2f64,
        0u8..4,
        1.2..4.0f64,
        -60.0..60.0f64,
    );
    (
        (300.0..500.0f64, 0.0..250.0f64),
        proptest::collection::vec(step, 1..5),
    )
        .prop_filter_map("path leaves the workspace", move |((y0, z0), steps)| {
            build_path(space, y0, z0, &steps)
        })
}

fn build_path(space: bool, y0: f64, z0: f64, steps: &[Step]) -> Option<Path> {
    let x0 = planar_mm(0.0, 0.0).x * 1e3;
    let at =
        |x: f64, y: f64, z: f64| pmo_stdlib::geometry::Point::new(x * 1e-3, y * 1e-3, z * 1e-3);
    let mut b = PathBuilder::new(at(x0, y0, z0));
    let (mut x, mut y, mut z, mut heading) = (x0, y0, z0, 0.0f64);
    for &(len, turn, kind, radius_factor, rise) in steps {
        heading += turn;
        let (ny, nz) = (y + len * heading.cos(), z + len * heading.sin());
        let nx = if space {
            (x + rise).clamp(-350.0, 50.0)
        } else {
            x
        };
        if !(250.0..700.0).contains(&ny) || !(-150.0..400.0).contains(&nz) {
            return None;
        }
        let end = at(nx, ny, nz);
        let sense = if turn > 0.0 { Turn::Ccw } else { Turn::Cw };
        let radius = len * radius_factor / 2.0;
        // The centre on the chord's perpendicular bisector, at the radius.
        let (my, mz) = ((y + ny) / 2.0, (z + nz) / 2.0);
        let half = len / 2.0;
        let off = (radius * radius - half * half).max(0.0).sqrt();
        let (py, pz) = (-(nz - z) / len, (ny - y) / len);
        let spec = match (kind, space) {
            (0, _) => None,
            (1, false) => Some(ArcSpec::Radius {
                radius: radius * 1e-3,
                turn: sense,
            }),
            (2, false) => Some(ArcSpec::Center {
                center: at(x, my + off * py, mz + off * pz),
                turn: sense,
            }),
            // A via point off the chord's middle: in 3-D it tilts the arc's plane.
            _ => Some(ArcSpec::Via {
                via: at(
                    (x + nx) / 2.0 + if space { 0.3 * rise } else { 0.0 },
                    my + 0.3 * half * py,
                    mz + 0.3 * half * pz,
                ),
            }),
        };
        match spec {
            None => b.line_to(end).ok()?,
            Some(spec) => b.arc_to(end, spec).ok()?,
        };
        (x, y, z) = (nx, ny, nz);
    }
    b.build().ok()
}

fn random_limits(space: bool) -> impl Strategy<Value = MotionLimits> {
    (
        0.2..2.0f64,
        0.2..2.0f64,
        0.2..2.0f64,
        proptest::option::of(0.5..5.0f64),
        proptest::option::of(0.5..5.0f64),
        proptest::option::of(0.5..5.0f64),
    )
        .prop_map(move |(v1, v2, v3, a1, a2, a3)| MotionLimits {
            vmax: [if space { v1 } else { 0.5 }, v2, v3],
            amax: [if space { a1 } else { None }, a2, a3],
        })
}

/// The robot and card for a random path: planar as in the paper, or in
/// space with joint 1 on axis 1.
fn random_setup(space: bool, limits: MotionLimits) -> (Robot, pmo_stdlib::compiler::CardSetup) {
    let mut robot = Robot {
        limits,
        resolution: 1e-3,
        ..paper_robot()
    };
    let card = if space {
        robot.workspace = pmo_stdlib::robot::Workspace::Space;
        space_card()
    } else {
        paper_card()
    };
    (robot, card)
}

fn random_profile(which: usize, law: &mut ConstantSpeed) -> Profile<'_> {
    match which {
        0 => Profile::Cruise,
        1 => Profile::TimeOptimal,
        2 => Profile::ConstantEnergy {
            energy: EnergyLevel::Max,
            clamp: false,
        },
        3 => Profile::ConstantEnergy {
            energy: EnergyLevel::Joules(0.05),
            clamp: true,
        },
        _ => Profile::Speed { law, clamp: true },
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(96),
        ..ProptestConfig::default()
    })]

    #[test]
    fn random_programs_keep_every_invariant(
        (space, path, limits) in any::<bool>().prop_flat_map(|space| (Just(space), random_path(space), random_limits(space))),
        which in 0..5usize,
        blend in prop_oneof![Just(0.0), 1e-5..3e-3f64],
    ) {
        let (robot, card) = random_setup(space, limits);
        let mut c = MotionCompiler::new(robot.clone(), card).unwrap();
        if c.goto_point(&path.start()).is_err() {
            return Ok(()); // start outside the joint limits: not this test's business
        }
        let mut law = ConstantSpeed(0.03);
        match c.move_path_with(&path, random_profile(which, &mut law), Some(blend)) {
            Ok(m) => {
                prop_assert_eq!(m.blend.is_some(), blend > 0.0);
                check_invariants(c.program(), &robot)
            }
            // Only kinematic failures (limits, reach) may stop a random path.
            Err(e) => prop_assert!(matches!(e.error, pmo_stdlib::MotionError::Kinematics(_)), "{e}"),
        }
    }
}
#[test]
fn a_ten_hour_wait_is_one_run() {
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    c.wait(36_000.0).unwrap();
    let program = c.program();
    assert_eq!(program.runs.len(), 1);
    let period = program.header.period_s;
    assert_eq!(program.cycles(), (36_000.0 / period).round() as u64);
}

#[test]
fn runs_longer_than_a_u32_split_and_keep_their_count() {
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    c.wait(0.1).unwrap();
    let mut program = c.finish();
    let before = program.cycles();
    program.push_cycles([0; 3], u64::from(u32::MAX) + 5);
    assert_eq!(program.cycles(), before + u64::from(u32::MAX) + 5);
    assert_eq!(program.runs.len(), 2);
}

#[test]
fn durations_past_the_cycle_limit_are_refused_before_sampling() {
    use pmo_stdlib::compiler::MAX_CYCLES;
    use pmo_stdlib::profile::ProfileError;
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    let too_long = |e: pmo_stdlib::Located| {
        matches!(
            e.error,
            pmo_stdlib::MotionError::Profile(ProfileError::TooLong {
                limit: MAX_CYCLES,
                ..
            })
        )
    };
    for seconds in [1e6, 1e9, 1e300, f64::MAX] {
        assert!(too_long(c.wait(seconds).unwrap_err()), "wait {seconds} s");
    }
    // A speed that would take years, and a joint move under a tiny velocity limit.
    let path = fig3_path().unwrap();
    c.goto_point(&path.start()).unwrap();
    let mut crawl = ConstantSpeed(1e-12);
    let crawl = Profile::Speed {
        law: &mut crawl,
        clamp: true,
    };
    assert!(too_long(c.move_path(&path, crawl).unwrap_err()));
    let slow = Robot {
        limits: MotionLimits {
            vmax: [1e-9; 3],
            amax: [None; 3],
        },
        ..paper_robot()
    };
    let mut c = MotionCompiler::new(slow, paper_card()).unwrap();
    assert!(too_long(c.goto_point(&path.start()).unwrap_err()));
    assert_eq!(c.program().cycles(), 0);
}
