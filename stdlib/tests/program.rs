//! Invariants of every compiled program, over random paths and limits
//! (DESIGN.md §3): pulses sum exactly, no cycle above the card maximum,
//! sampled joint velocity (and acceleration where limited) within the limits
//! plus one pulse of quantisation, joints inside their ranges, rest at both
//! ends, and the last cycle exactly on the end of the path.

use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::geometry::{ArcSpec, Path, PathBuilder, Turn};
use pmo_stdlib::profile::{ConstantSpeed, EnergyLevel, Profile};
use pmo_stdlib::program::{ProfileKind, PulseProgram};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot, planar_mm};
use pmo_stdlib::robot::{MotionLimits, Robot};
use proptest::prelude::*;

/// Radians per pulse on the tightest axis of the paper's card.
fn pulse_rad(program: &PulseProgram) -> [f64; 3] {
    let mut out = [f64::INFINITY; 3];
    for a in &program.header.axes {
        out[usize::from(a.joint - 1)] = 1.0 / a.pulses_per_rad().abs();
    }
    out
}

fn check_invariants(program: &PulseProgram, robot: &Robot) {
    let period = program.header.period_s;
    let quantum = pulse_rad(program);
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
    // Velocity and acceleration at the DDA samples, per move.
    for m in &program.moves {
        let a = m.start_cycle as usize;
        let b = a + m.cycles as usize;
        let mut prev_v = [0.0; 3];
        for c in a..=b {
            for j in 0..3 {
                let v = if c < b {
                    (traj[c + 1].q[j] - traj[c].q[j]) / period
                } else {
                    0.0
                };
                let tol_v = quantum[j] / period;
                assert!(
                    v.abs() <= robot.limits.vmax[j] + tol_v,
                    "move {:?} cycle {c} joint {}: {v}",
                    m.profile,
                    j + 1
                );
                let checks_accel =
                    matches!(m.profile, ProfileKind::TimeOptimal | ProfileKind::Goto);
                if let (true, Some(amax)) = (checks_accel, robot.limits.amax[j]) {
                    let acc = (v - prev_v[j]) / period;
                    // the pulse tolerance of DESIGN.md §3 plus the collocation error of the grid
                    let tol_a = quantum[j] / (period * period) + 0.02 * amax;
                    assert!(
                        acc.abs() <= amax + tol_a,
                        "move {:?} cycle {c} joint {}: {acc} at λ = {:?} (cycles {a}..{b})",
                        m.profile,
                        j + 1,
                        traj[c].lambda
                    );
                }
                prev_v[j] = v;
            }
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

/// A random planar path of lines and arcs in the comfortable part of the workspace.
fn random_path() -> impl Strategy<Value = Path> {
    let step = (50.0..150.0f64, -1.2..1.2f64, any::<bool>(), 1.2..4.0f64);
    (
        (300.0..500.0f64, 0.0..250.0f64),
        proptest::collection::vec(step, 1..5),
    )
        .prop_filter_map("path leaves the workspace", |((y0, z0), steps)| {
            let mut b = PathBuilder::new(planar_mm(y0, z0));
            let (mut y, mut z, mut heading) = (y0, z0, 0.0f64);
            for (len, turn, is_arc, radius_factor) in steps {
                heading += turn;
                let (ny, nz) = (y + len * heading.cos(), z + len * heading.sin());
                if !(250.0..700.0).contains(&ny) || !(-150.0..400.0).contains(&nz) {
                    return None;
                }
                if is_arc {
                    let spec = ArcSpec::Radius {
                        radius: len * radius_factor / 2.0 * 1e-3,
                        turn: if turn > 0.0 { Turn::Ccw } else { Turn::Cw },
                    };
                    b.arc_to(planar_mm(ny, nz), spec).ok()?;
                } else {
                    b.line_to(planar_mm(ny, nz)).ok()?;
                }
                (y, z) = (ny, nz);
            }
            b.build().ok()
        })
}

fn random_limits() -> impl Strategy<Value = MotionLimits> {
    (
        0.2..2.0f64,
        0.2..2.0f64,
        proptest::option::of(0.5..5.0f64),
        proptest::option::of(0.5..5.0f64),
    )
        .prop_map(|(v2, v3, a2, a3)| MotionLimits {
            vmax: [0.5, v2, v3],
            amax: [None, a2, a3],
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn random_programs_keep_every_invariant(path in random_path(), limits in random_limits(), which in 0..4usize) {
        let robot = Robot { limits, resolution: 1e-3, ..paper_robot() };
        let mut c = MotionCompiler::new(robot.clone(), paper_card()).unwrap();
        if c.goto_point(&path.start()).is_err() {
            return Ok(()); // start outside the joint limits: not this test's business
        }
        let mut law = ConstantSpeed(0.03);
        let profile = match which {
            0 => Profile::Cruise,
            1 => Profile::TimeOptimal,
            2 => Profile::ConstantEnergy { energy: EnergyLevel::Max, clamp: false },
            _ => Profile::Speed { law: &mut law, clamp: true },
        };
        match c.move_path(&path, profile) {
            Ok(_) => check_invariants(c.program(), &robot),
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
