//! The velocity profiles against their definitions: the paper's closed
//! formula (24)–(26), constant kinetic energy, a user speed law, and the
//! synchronised joint move.

use nalgebra::Vector3;
use pmo_stdlib::dynamics::Puma560Dynamics;
use pmo_stdlib::error::MotionError;
use pmo_stdlib::joint_path::{self, JointPath};
use pmo_stdlib::profile::{
    self, ConstantSpeed, EnergyLevel, Profile, ProfileError, SpeedLaw, goto,
};
use pmo_stdlib::reference::{fig3_path, paper_robot};
use pmo_stdlib::robot::{MotionLimits, Robot};

fn fig3_joints(robot: &Robot) -> JointPath {
    let path = fig3_path().unwrap();
    let start = joint_path::solve(robot, &path.start(), &robot.home).unwrap();
    JointPath::sample(robot, &path, &start).unwrap()
}

/// Eqs (24)–(26) written out: t = Σ_i max_j |Δθ_j^i| / θ̇_j,max.
fn closed_formula(jp: &JointPath, vmax: [f64; 3]) -> f64 {
    (0..jp.intervals())
        .map(|k| {
            let d = jp.delta(k);
            (0..3).map(|j| d[j].abs() / vmax[j]).fold(0.0, f64::max)
        })
        .sum()
}

fn plan(
    jp: &JointPath,
    robot: &Robot,
    p: Profile<'_>,
) -> Result<profile::PlannedMove, pmo_stdlib::Located> {
    profile::plan(jp, robot, &Puma560Dynamics::default(), p)
}

#[test]
fn cruise_without_acceleration_limits_is_the_closed_formula() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let expected = closed_formula(&jp, robot.limits.vmax);
    for p in [Profile::Cruise, Profile::TimeOptimal] {
        let got = plan(&jp, &robot, p).unwrap().timing.duration();
        assert!(
            ((got - expected) / expected).abs() < 1e-9,
            "{got} vs {expected}"
        );
    }
}

#[test]
fn fig3_cruise_switches_dominance() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let planned = plan(&jp, &robot, Profile::Cruise).unwrap();
    assert!(
        !planned.dominance_switches.is_empty(),
        "the paper reports several switches on fig3"
    );
    for s in &planned.dominance_switches {
        assert_ne!(s.from_joint, s.to_joint);
        assert!([2, 3].contains(&s.from_joint) && [2, 3].contains(&s.to_joint));
    }
}

fn with_accel(a: f64) -> Robot {
    Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(a); 3],
        },
        ..paper_robot()
    }
}

#[test]
fn time_optimal_with_acceleration_limits_is_slower_than_the_formula() {
    let free = paper_robot();
    let limited = with_accel(1.0);
    let jp = fig3_joints(&free);
    let formula = plan(&jp, &free, Profile::TimeOptimal)
        .unwrap()
        .timing
        .duration();
    let topp = plan(&jp, &limited, Profile::TimeOptimal)
        .unwrap()
        .timing
        .duration();
    assert!(
        topp > formula,
        "acceleration limits cost time: {topp} vs {formula}"
    );
    // With a huge acceleration limit the optimum tends to the formula.
    let fast = with_accel(1e4);
    let near = plan(&jp, &fast, Profile::TimeOptimal)
        .unwrap()
        .timing
        .duration();
    assert!((near - formula) / formula < 0.01, "{near} vs {formula}");
}

#[test]
fn time_optimal_starts_and_ends_at_rest() {
    let robot = with_accel(1.0);
    let jp = fig3_joints(&robot);
    let t = plan(&jp, &robot, Profile::TimeOptimal).unwrap().timing;
    let ivs: Vec<_> = t.intervals(&jp).collect();
    assert_eq!(ivs.len(), jp.intervals());
    assert_eq!(ivs[0].v_start, 0.0);
    assert_eq!(ivs.last().unwrap().v_end, 0.0);
}

fn kinetic_energy(jp: &JointPath, i: usize, speed: f64) -> f64 {
    let (d1, _) = jp.derivatives_at(i);
    let qd = Vector3::from(d1) * speed;
    0.5 * (qd.transpose() * Puma560Dynamics::default().inertia3(&jp.q[i]) * qd)[0]
}

#[test]
fn constant_energy_holds_the_energy_between_its_transients() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let max = plan(
        &jp,
        &robot,
        Profile::ConstantEnergy {
            energy: EnergyLevel::Max,
            clamp: false,
        },
    )
    .unwrap();
    let e_max = max.energy.unwrap();
    assert!(e_max > 0.0);
    let e = 0.5 * e_max;
    let planned = plan(
        &jp,
        &robot,
        Profile::ConstantEnergy {
            energy: EnergyLevel::Joules(e),
            clamp: false,
        },
    )
    .unwrap();
    for (k, iv) in planned.timing.intervals(&jp).enumerate() {
        let got = kinetic_energy(&jp, k, iv.v_start);
        assert!(
            (got - e).abs() < 1e-9 * e.max(1.0),
            "node {k}: {got} J vs {e} J"
        );
    }
    // Above the maximum: a located error naming a joint, unless clamped.
    let too_much = Profile::ConstantEnergy {
        energy: EnergyLevel::Joules(2.0 * e_max),
        clamp: false,
    };
    let err = plan(&jp, &robot, too_much).unwrap_err();
    assert!(
        matches!(
            err.error,
            MotionError::Profile(ProfileError::EnergyTooHigh { .. })
        ),
        "{err:?}"
    );
    assert!(err.at.is_some());
    let clamped = Profile::ConstantEnergy {
        energy: EnergyLevel::Joules(2.0 * e_max),
        clamp: true,
    };
    assert!(plan(&jp, &robot, clamped).is_ok());
}

#[test]
fn speed_law_faster_than_a_joint_allows_is_located() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let mut law = ConstantSpeed(1.0);
    let err = plan(
        &jp,
        &robot,
        Profile::Speed {
            law: &mut law,
            clamp: false,
        },
    )
    .unwrap_err();
    match err.error {
        MotionError::Profile(ProfileError::TooFast {
            joint,
            asked,
            allowed,
            lambda,
        }) => {
            assert!([2, 3].contains(&joint));
            assert!(asked > allowed);
            assert_eq!(allowed, 0.5);
            assert_eq!(err.at.unwrap().lambda, lambda);
        }
        other => panic!("{other:?}"),
    }
    let clamped = plan(
        &jp,
        &robot,
        Profile::Speed {
            law: &mut law,
            clamp: true,
        },
    )
    .unwrap();
    let formula = closed_formula(&jp, robot.limits.vmax);
    assert!(clamped.timing.duration() >= formula * (1.0 - 1e-9));
}

#[test]
fn constant_speed_takes_length_over_speed() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let mut law = ConstantSpeed(0.02);
    let t = plan(
        &jp,
        &robot,
        Profile::Speed {
            law: &mut law,
            clamp: false,
        },
    )
    .unwrap()
    .timing
    .duration();
    let expected = jp.length() / 0.02;
    assert!(
        ((t - expected) / expected).abs() < 1e-9,
        "{t} vs {expected}"
    );
}

struct Failing;
impl SpeedLaw for Failing {
    fn speed_at(&mut self, lambda: f64) -> Result<f64, String> {
        if lambda > 0.1 {
            Err("boom".into())
        } else {
            Ok(0.01)
        }
    }
}

#[test]
fn a_failing_speed_law_reports_where() {
    let robot = paper_robot();
    let jp = fig3_joints(&robot);
    let err = plan(
        &jp,
        &robot,
        Profile::Speed {
            law: &mut Failing,
            clamp: false,
        },
    )
    .unwrap_err();
    let at = err.at.unwrap();
    assert!(at.lambda > 0.1 && at.lambda < 0.1006);
    assert!(matches!(
        err.error,
        MotionError::Profile(ProfileError::SpeedLaw { .. })
    ));
}

#[test]
fn goto_is_synchronised_with_the_dominant_joint_at_its_limit() {
    let limits = MotionLimits {
        vmax: [0.5, 0.5, 0.25],
        amax: [Some(1.0); 3],
    };
    let from = [1.5, -1.5, 3.0];
    let to = [1.5, -1.0, 2.0];
    let g = goto::plan(from, to, &limits).unwrap();
    let t = g.timing.duration();
    // Joint 3 dominates: 1 rad at 0.25 rad/s with 1 rad/s² ramps: 1/0.25 + 0.25/1 = 4.25 s.
    assert!((t - 4.25).abs() < 1e-12, "{t}");
    let free = MotionLimits {
        vmax: [0.5, 0.5, 0.25],
        amax: [None; 3],
    };
    assert!((goto::plan(from, to, &free).unwrap().timing.duration() - 4.0).abs() < 1e-12);
    assert_eq!(
        goto::plan(from, from, &limits).unwrap().timing.duration(),
        0.0
    );
}

/// A finer grid never makes time_optimal slower by more than its grid
/// error, and never stops inside a path without corners: at 0.025 mm a
/// sample of fig3 falls where θ1' crosses zero, which once made the planner
/// stop there (5.28 s, against 5.0006 s at 0.5 mm).
#[test]
fn time_optimal_on_a_fine_grid_does_not_stop_where_a_joint_turns() {
    let robot = |resolution| Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        resolution,
        ..paper_robot()
    };
    let coarse = plan(
        &fig3_joints(&robot(0.5e-3)),
        &robot(0.5e-3),
        Profile::TimeOptimal,
    )
    .unwrap()
    .timing
    .duration();
    let fine_robot = robot(0.025e-3);
    let fine_joints = fig3_joints(&fine_robot);
    let fine = plan(&fine_joints, &fine_robot, Profile::TimeOptimal).unwrap();
    assert!(
        fine.timing
            .intervals(&fine_joints)
            .skip(1)
            .all(|i| i.v_start > 0.0),
        "a stop inside fig3 at 0.025 mm"
    );
    let fine = fine.timing.duration();
    assert!(
        fine <= coarse && fine > coarse * 0.999,
        "{fine} s against {coarse} s"
    );
}

/// A segment shorter than the resolution between two corners (the step
/// between a zigzag's legs) is at rest at both ends and still traversed,
/// by every profile that bounds acceleration.
#[test]
fn a_step_shorter_than_the_resolution_between_corners_is_traversed() {
    use pmo_stdlib::geometry::PathBuilder;
    use pmo_stdlib::reference::planar_mm;
    let robot = Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [Some(1.0); 3],
        },
        ..paper_robot()
    };
    let mut b = PathBuilder::new(planar_mm(350.0, 100.0));
    b.line_to(planar_mm(450.0, 100.0)).unwrap();
    b.line_to(planar_mm(450.0, 100.2)).unwrap();
    b.line_to(planar_mm(350.0, 100.2)).unwrap();
    let path = b.build().unwrap();
    let start = joint_path::solve(&robot, &path.start(), &robot.home).unwrap();
    let jp = JointPath::sample(&robot, &path, &start).unwrap();
    for p in [Profile::TimeOptimal, Profile::Cruise] {
        let planned = plan(&jp, &robot, p).unwrap();
        assert!(planned.timing.duration().is_finite());
    }
}
