//! PUMA 560 kinematics against the paper (section 5.2, eqs (3)–(23), Table 1)
//! and against itself (FK ∘ IK = identity in every configuration).

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use pmo_stdlib::kinematics::{
    Arm, Configuration, DhRow, Elbow, ElbowSide, JointRange, Joints, KinematicsError, Point,
    Puma560, Wrist,
};
use proptest::prelude::*;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const MM: f64 = 1e-3;
const ARMS: [Arm; 2] = [Arm::Right, Arm::Left];
const ELBOWS: [Elbow; 2] = [Elbow::Upper, Elbow::Lower];

/// The FK ∘ IK bar of DESIGN.md §7: 1e-9 mm.
const ROUND_TRIP: f64 = 1e-9 * MM;

/// SplitMix64: reproducible samples without a dependency.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }

    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// The default robot with every joint free over a full turn, so that every
/// configuration of every reachable point fits.
fn free_robot() -> Puma560 {
    Puma560 {
        limits: [JointRange { min: -PI, max: PI }; 6],
        ..Puma560::default()
    }
}

/// |a − b| modulo 2π.
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = a - b;
    (d - TAU * (d / TAU).round()).abs()
}

fn rotation_gap(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    (a.matrix() - b.matrix()).amax()
}

fn lengths(robot: &Puma560) -> (f64, f64, f64, f64) {
    (robot.dh[1].a, robot.dh[1].d, robot.dh[2].a, robot.dh[3].d)
}

#[test]
fn default_is_table_1() {
    let robot = Puma560::default();
    let alphas = [-90.0, 0.0, 90.0, -90.0, 90.0, 0.0];
    let a = [0.0, 431.8, -20.32, 0.0, 0.0, 0.0];
    let d = [0.0, 149.09, 0.0, 433.07, 0.0, 56.25];
    let limits = [
        (-160.0, 160.0),
        (-225.0, 45.0),
        (-45.0, 225.0),
        (-110.0, 170.0),
        (-100.0, 100.0),
        (-266.0, 266.0),
    ];
    for i in 0..6 {
        assert!((robot.dh[i].alpha.to_degrees() - alphas[i]).abs() < 1e-12);
        assert!((robot.dh[i].a - a[i] * MM).abs() < 1e-15);
        assert!((robot.dh[i].d - d[i] * MM).abs() < 1e-15);
        assert!((robot.limits[i].min.to_degrees() - limits[i].0).abs() < 1e-12);
        assert!((robot.limits[i].max.to_degrees() - limits[i].1).abs() < 1e-12);
    }
}

/// FGL's convention A_i = Rot(z, θ) · Trans(z, d) · Trans(x, a) · Rot(x, α),
/// composed from its four factors.
#[test]
fn dh_transform_is_fgl_convention() {
    let mut rng = Rng(1);
    for _ in 0..200 {
        let row = DhRow {
            a: rng.range(-1.0, 1.0),
            alpha: rng.range(-PI, PI),
            d: rng.range(-1.0, 1.0),
        };
        let theta = rng.range(-PI, PI);
        let composed = Isometry3::from_parts(
            Translation3::identity(),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), theta),
        ) * Translation3::new(0.0, 0.0, row.d)
            * Translation3::new(row.a, 0.0, 0.0)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), row.alpha);
        let a = row.transform(theta);
        assert!((a.translation.vector - composed.translation.vector).amax() < 1e-15);
        assert!(a.rotation.angle_to(&composed.rotation) < 1e-12);
    }
}

/// Eq (3) is the origin of frame 4 (and 5) of the DH chain, and the flange
/// minus d6 along the approach vector.
#[test]
fn eq3_is_origin_of_frame_4() {
    let robot = Puma560::default();
    let mut rng = Rng(2);
    let mut worst: f64 = 0.0;
    for _ in 0..2000 {
        let q: Joints = [(); 6].map(|_| rng.range(-PI, PI));
        let centre = robot.wrist_centre(&[q[0], q[1], q[2]]);
        let frames = robot.frames(&q);
        let flange = robot.forward(&q);
        let approach = flange.rotation * Vector3::z();
        for p in [
            frames[3].translation.vector,
            frames[4].translation.vector,
            flange.translation.vector - robot.dh[5].d * approach,
        ] {
            worst = worst.max((p - centre).amax());
        }
        assert!((frames[5].translation.vector - flange.translation.vector).amax() < 1e-15);
    }
    assert!(worst < 1e-15, "eq (3) vs DH: {worst:e} m");
}

/// The paper's check (DESIGN.md §3 item 2): the fig3 start, elbow up.
#[test]
fn fig3_start() {
    let robot = Puma560::default();
    let q = robot
        .inverse_planar(150.0 * MM, 350.0 * MM, ElbowSide::Up)
        .unwrap();
    assert_eq!(q[0], FRAC_PI_2);
    assert!(
        (q[1].to_degrees() - -130.93107).abs() < 1e-5,
        "{}",
        q[1].to_degrees()
    );
    // Eq (20) gives −139.53°; joint 3 reads it modulo 2π inside −45°..225°.
    assert!(
        (q[2].to_degrees() - 220.473768).abs() < 1e-5,
        "{}",
        q[2].to_degrees()
    );
    assert_eq!(
        robot.planar_indicators(150.0 * MM, ElbowSide::Up),
        (Arm::Left, Elbow::Upper)
    );
    // The same point through the 3-D closed form, ARM = −1, ELBOW = +1.
    let d2 = robot.dh[1].d;
    let p = Point::new(-d2, 150.0 * MM, 350.0 * MM);
    let q3 = robot.inverse_position(&p, Arm::Left, Elbow::Upper).unwrap();
    for i in 0..3 {
        assert!((q3[i] - q[i]).abs() < 1e-12, "joint {}", i + 1);
    }
}

/// Random wrist centres everywhere the links reach (joint angles uniform over
/// full turns), ≥ 10⁴ per (ARM, ELBOW): FK(IK(p)) = p.
#[test]
fn round_trip_every_configuration() {
    let robot = free_robot();
    let mut rng = Rng(3);
    let mut worst: f64 = 0.0;
    let mut worst_dh: f64 = 0.0;
    for arm in ARMS {
        for elbow in ELBOWS {
            for i in 0..10_000 {
                let p = robot.wrist_centre(&[(); 3].map(|_| rng.range(-PI, PI)));
                let q = robot.inverse_position(&p, arm, elbow).unwrap();
                worst = worst.max((robot.wrist_centre(&q) - p).amax());
                let q6 = [q[0], q[1], q[2], 0.0, 0.0, 0.0];
                if i % 10 == 0 {
                    let frames = robot.frames(&q6);
                    worst_dh = worst_dh.max((frames[3].translation.vector - p).amax());
                }
                assert_eq!(robot.configuration(&q6).arm, arm);
            }
        }
    }
    eprintln!(
        "FK(IK(p)) max error: {:.3e} mm (eq (3)), {:.3e} mm (DH product)",
        worst / MM,
        worst_dh / MM
    );
    assert!(worst < ROUND_TRIP && worst_dh < ROUND_TRIP);
}

/// The same with Cartesian samples, the default limits, and typed failures:
/// every point either round-trips or says why not.
#[test]
fn round_trip_with_table_1_limits() {
    let robot = Puma560::default();
    let (min_reach, max_reach) = robot.reach();
    let mut rng = Rng(4);
    let mut solved = [0usize; 4];
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        let p = Point::new(
            rng.range(-0.9, 0.9),
            rng.range(-0.9, 0.9),
            rng.range(-0.9, 0.9),
        );
        for (c, (arm, elbow)) in ARMS
            .iter()
            .flat_map(|&a| ELBOWS.iter().map(move |&e| (a, e)))
            .enumerate()
        {
            match robot.inverse_position(&p, arm, elbow) {
                Ok(q) => {
                    solved[c] += 1;
                    worst = worst.max((robot.wrist_centre(&q) - p).amax());
                    robot.check_limits(&q).unwrap();
                }
                Err(KinematicsError::OutOfReach {
                    distance,
                    min_reach: lo,
                    max_reach: hi,
                    ..
                }) => {
                    assert_eq!((lo, hi), (min_reach, max_reach));
                    let (_, d2, _, _) = lengths(&robot);
                    let inside = p.x.hypot(p.y) < d2;
                    assert!(inside || distance < lo || distance > hi, "{p:?} {distance}");
                }
                Err(KinematicsError::JointLimit {
                    joint,
                    angle,
                    min,
                    max,
                    other_configuration,
                }) => {
                    assert!((1..=3).contains(&joint));
                    let range = robot.limits[joint as usize - 1];
                    assert_eq!((min, max), (range.min, range.max));
                    assert!(angle < min || angle > max);
                    if let Some((a, e)) = other_configuration {
                        assert!(robot.inverse_position(&p, a, e).is_ok());
                    }
                }
                Err(e) => panic!("{p:?}: {e}"),
            }
        }
    }
    eprintln!(
        "Table 1 limits: solved per configuration {solved:?}, max error {:.3e} mm",
        worst / MM
    );
    assert!(solved.iter().all(|&n| n > 1000));
    assert!(worst < ROUND_TRIP);
}

/// Joint space round trip: IK(FK(q)) = q in q's own configuration.
#[test]
fn joints_round_trip() {
    let robot = Puma560::default();
    let mut rng = Rng(5);
    for _ in 0..5000 {
        let q: [f64; 3] = [0, 1, 2].map(|i| rng.range(robot.limits[i].min, robot.limits[i].max));
        let config = robot.configuration(&[q[0], q[1], q[2], 0.0, 0.0, 0.0]);
        let p = robot.wrist_centre(&q);
        let back = robot
            .inverse_position(&p, config.arm, config.elbow)
            .unwrap();
        for i in 0..3 {
            assert!((back[i] - q[i]).abs() < 1e-9, "{q:?} → {back:?}");
        }
    }
}

/// Full reach and the folded arm: cos φ at ±1 ± rounding is clamped, a point
/// beyond is out of reach.
#[test]
fn reach_boundaries() {
    let robot = free_robot();
    let (a2, d2, a3, d4) = lengths(&robot);
    let full = a2 + a3.hypot(d4);
    let folded = (a2 - a3.hypot(d4)).abs();
    assert!((robot.reach().1 - full).abs() < 1e-15);
    assert!((robot.reach().0 - folded).abs() < 1e-12);
    let mut worst: f64 = 0.0;
    for k in 1..=16 {
        for big_r in [
            full * (1.0 - 10f64.powi(-k)),
            folded * (1.0 + 10f64.powi(-k)),
        ] {
            for angle in [0.3, 1.2, -2.0] {
                // In the plane of θ1 = π/2: p = (−d2, R cos, R sin).
                let p = Point::new(-d2, big_r * f64::cos(angle), big_r * f64::sin(angle));
                for arm in ARMS {
                    for elbow in ELBOWS {
                        let q = robot.inverse_position(&p, arm, elbow).unwrap();
                        worst = worst.max((robot.wrist_centre(&q) - p).amax());
                    }
                }
            }
        }
    }
    // Exactly at full stretch, from eq (3): θ3 = π − β.
    let beta = d4.atan2(-a3);
    for theta2 in [-1.0, 0.2, 2.5] {
        let p = robot.wrist_centre(&[FRAC_PI_2, theta2, PI - beta]);
        let q = robot.inverse_position(&p, Arm::Left, Elbow::Upper).unwrap();
        worst = worst.max((robot.wrist_centre(&q) - p).amax());
    }
    eprintln!("near the reach boundaries: max error {:.3e} mm", worst / MM);
    assert!(worst < ROUND_TRIP);
    let beyond = Point::new(-d2, full + 1e-9, 0.0);
    assert!(matches!(
        robot.inverse_position(&beyond, Arm::Left, Elbow::Upper),
        Err(KinematicsError::OutOfReach { .. })
    ));
}

/// With Table 1, joint 3's travel (−45°..225°) bounds R from below: the reach
/// is R at θ3 = −45° up to full stretch.
#[test]
fn reach_respects_joint_3() {
    let robot = Puma560::default();
    let (lo, hi) = robot.reach();
    let shoulder_r = |q: [f64; 3]| {
        let p = robot.wrist_centre(&q);
        (p.norm_squared() - robot.dh[1].d.powi(2)).sqrt()
    };
    assert!((lo - shoulder_r([0.3, -0.5, -45f64.to_radians()])).abs() < 1e-12);
    assert!((lo / MM - 312.3).abs() < 0.1, "{}", lo / MM);
    assert!((hi / MM - 865.346).abs() < 1e-3, "{}", hi / MM);
    // Every θ3 in range gives R in [lo, hi].
    let mut rng = Rng(6);
    for _ in 0..1000 {
        let t3 = rng.range(robot.limits[2].min, robot.limits[2].max);
        let r = shoulder_r([0.0, 0.1, t3]);
        assert!(r >= lo - 1e-12 && r <= hi + 1e-12);
    }
    // Just inside the folded end (θ3 a hair above −45°): one elbow only (the
    // other would need θ3 = 230°); just outside: out of reach.
    let t3 = robot.limits[2].min;
    let q = [FRAC_PI_2, -FRAC_PI_2, t3 + 1e-4];
    let inside = robot.wrist_centre(&q);
    let config = robot.configuration(&[q[0], q[1], q[2], 0.0, 0.0, 0.0]);
    let fits: Vec<_> = ELBOWS
        .iter()
        .filter(|&&e| robot.inverse_position(&inside, config.arm, e).is_ok())
        .collect();
    assert_eq!(fits, [&config.elbow]);
    assert!(matches!(
        robot.inverse_position(&inside, config.arm, config.elbow.other()),
        Err(KinematicsError::JointLimit { other_configuration: Some(c), .. })
            if c == (config.arm, config.elbow)
    ));
    let d2 = robot.dh[1].d;
    let outside = Point::new(-d2, lo - 1e-6, 0.0);
    let err = robot
        .inverse_position(&outside, Arm::Left, Elbow::Upper)
        .unwrap_err();
    match err {
        KinematicsError::OutOfReach {
            point,
            distance,
            min_reach,
            max_reach,
        } => {
            assert_eq!(point, [-d2, lo - 1e-6, 0.0]);
            assert!((distance - (lo - 1e-6)).abs() < 1e-12);
            assert_eq!((min_reach, max_reach), (lo, hi));
        }
        other => panic!("{other:?}"),
    }
}

/// A literal transcription of the paper's eqs (4)–(22), to check the solver
/// against (away from the singular points where eq (11) loses digits).
fn paper_equations(robot: &Puma560, p: &Point, arm: f64, elbow: f64) -> [f64; 3] {
    let (a2, d2, a3, d4) = lengths(robot);
    let (px, py, pz) = (p.x, p.y, p.z);
    let r = (px * px + py * py - d2 * d2).sqrt(); // (7)
    let theta1 = (-arm * py * r - px * d2).atan2(-arm * px * r + py * d2); // (4)
    let big_r = (px * px + py * py + pz * pz - d2 * d2).sqrt(); // (6)
    let sin_alpha = -pz / big_r; // (8)
    let cos_alpha = -arm * r / big_r; // (9)
    let cos_beta = (a2 * a2 + big_r * big_r - (d4 * d4 + a3 * a3)) / (2.0 * a2 * big_r); // (10)
    let sin_beta = (1.0 - cos_beta * cos_beta).sqrt(); // (11)
    let k = arm * elbow;
    let sin2 = sin_alpha * cos_beta + k * cos_alpha * sin_beta; // (13)
    let cos2 = cos_alpha * cos_beta - k * sin_alpha * sin_beta; // (14)
    let theta2 = sin2.atan2(cos2); // (5)
    let l3 = (d4 * d4 + a3 * a3).sqrt();
    let cos_phi = (a2 * a2 + l3 * l3 - big_r * big_r) / (2.0 * a2 * l3); // (16)
    let sin_phi = k * (1.0 - cos_phi * cos_phi).sqrt(); // (17)
    let sin_b = d4 / l3; // (18)
    let cos_b = a3.abs() / l3; // (19)
    let sin3 = sin_phi * cos_b - cos_phi * sin_b; // (21)
    let cos3 = cos_phi * cos_b + sin_phi * sin_b; // (22)
    [theta1, theta2, sin3.atan2(cos3)] // (20), (23)
}

#[test]
fn agrees_with_the_papers_equations() {
    let robot = free_robot();
    let mut rng = Rng(7);
    let mut compared = 0;
    while compared < 4000 {
        let q = [(); 3].map(|_| rng.range(-PI, PI));
        // Keep clear of the elbow singularities (sin φ → 0), where eq (11) is
        // only good to √ε.
        if (q[2] + robot.dh[3].d.atan2(-robot.dh[2].a)).sin().abs() < 0.05 {
            continue;
        }
        let p = robot.wrist_centre(&q);
        for arm in ARMS {
            for elbow in ELBOWS {
                let ours = robot.inverse_position(&p, arm, elbow).unwrap();
                let paper = paper_equations(&robot, &p, arm.sign(), elbow.sign());
                for i in 0..3 {
                    assert!(angle_gap(ours[i], paper[i]) < 1e-9, "{p:?} joint {}", i + 1);
                }
            }
        }
        compared += 1;
    }
}

/// Planar mode against eq (3) with θ1 = π/2: px = −d2,
/// py = a2C2 + a3C23 + d4S23, pz = d4C23 − a3S23 − a2S2.
#[test]
fn planar_against_eq3() {
    let robot = Puma560::default();
    let (a2, d2, a3, d4) = lengths(&robot);
    let (lo, hi) = robot.reach();
    let mut rng = Rng(8);
    let mut solved = 0;
    let mut worst: f64 = 0.0;
    for _ in 0..10_000 {
        let big_r = rng.range(lo, hi);
        let angle = rng.range(-PI, PI);
        let (y, z) = (big_r * angle.cos(), big_r * angle.sin());
        for side in [ElbowSide::Up, ElbowSide::Down] {
            let Ok(q) = robot.inverse_planar(y, z, side) else {
                continue;
            };
            solved += 1;
            assert_eq!(q[0], FRAC_PI_2);
            let (s2, c2) = q[1].sin_cos();
            let (s23, c23) = (q[1] + q[2]).sin_cos();
            let py = a2 * c2 + a3 * c23 + d4 * s23;
            let pz = d4 * c23 - a3 * s23 - a2 * s2;
            worst = worst.max((py - y).abs()).max((pz - z).abs());
            let p = robot.wrist_centre(&q);
            worst = worst.max((p - Point::new(-d2, y, z)).amax());
            // The language's `elbow up` is FGL's (ARM, ELBOW) from planar_indicators.
            let (arm, elbow) = robot.planar_indicators(y, side);
            let config = robot.configuration(&[q[0], q[1], q[2], 0.0, 0.0, 0.0]);
            if y.abs() > 1e-9 {
                assert_eq!((config.arm, config.elbow), (arm, elbow), "{y} {z} {side:?}");
            }
            assert_eq!(ElbowSide::of(arm, elbow), side);
        }
    }
    eprintln!(
        "planar: {solved} solutions, max error {:.3e} mm",
        worst / MM
    );
    assert!(solved > 10_000);
    assert!(worst < ROUND_TRIP);
}

/// DESIGN.md §2: `elbow up` puts the elbow on the counter-clockwise side of
/// the shoulder→wrist line in the (y, z) view; for y > 0 that is ARM = −1,
/// ELBOW = +1, for y < 0 ARM = +1, ELBOW = −1.
#[test]
fn elbow_up_is_counter_clockwise() {
    let robot = free_robot();
    assert_eq!(
        robot.planar_indicators(0.1, ElbowSide::Up),
        (Arm::Left, Elbow::Upper)
    );
    assert_eq!(
        robot.planar_indicators(-0.1, ElbowSide::Up),
        (Arm::Right, Elbow::Lower)
    );
    assert_eq!(
        robot.planar_indicators(0.1, ElbowSide::Down),
        (Arm::Left, Elbow::Lower)
    );
    assert_eq!(
        robot.planar_indicators(-0.1, ElbowSide::Down),
        (Arm::Right, Elbow::Upper)
    );
    let (lo, hi) = robot.reach();
    let mut rng = Rng(9);
    for _ in 0..3000 {
        let big_r = rng.range(lo + 0.01, hi - 0.01);
        let angle = rng.range(-PI, PI);
        let (y, z) = (big_r * angle.cos(), big_r * angle.sin());
        for side in [ElbowSide::Up, ElbowSide::Down] {
            let q = robot.inverse_planar(y, z, side).unwrap();
            // The elbow axis: origin of FGL frame 2, where joint 3 turns.
            let elbow = robot.frames(&[q[0], q[1], q[2], 0.0, 0.0, 0.0])[1]
                .translation
                .vector;
            let cross = y * elbow.z - z * elbow.y;
            match side {
                ElbowSide::Up => assert!(cross > 0.0, "({y}, {z}) up: {elbow:?}"),
                ElbowSide::Down => assert!(cross < 0.0, "({y}, {z}) down: {elbow:?}"),
            }
        }
    }
}

/// θ4..θ6 for every WRIST/FLIP: the orientation comes back, WRIST means
/// sign(s · y5), FLIP gives the other solution.
#[test]
fn orientation_round_trip() {
    let robot = free_robot();
    let mut rng = Rng(10);
    let mut worst: f64 = 0.0;
    for _ in 0..1500 {
        let mut q: Joints = [(); 6].map(|_| rng.range(-PI, PI));
        if q[4].abs() < 1e-3 {
            q[4] = 0.5;
        }
        let r = robot.forward(&q).rotation.to_rotation_matrix();
        let q123 = [q[0], q[1], q[2]];
        let own = robot.configuration(&q).wrist;
        for wrist in [Wrist::Down, Wrist::Up] {
            for flip in [false, true] {
                let w = robot.inverse_orientation(&q123, &r, wrist, flip).unwrap();
                let q6 = [q[0], q[1], q[2], w[0], w[1], w[2]];
                let back = robot.forward(&q6).rotation.to_rotation_matrix();
                worst = worst.max(rotation_gap(&back, &r));
                // s · y5 (y5 = second column of T0_5) has the sign WRIST says.
                let frames = robot.frames(&q6);
                let s = frames[5].rotation * Vector3::y();
                let y5 = frames[4].rotation * Vector3::y();
                let expected = if flip { wrist.other() } else { wrist };
                if s.dot(&y5).abs() > 1e-9 {
                    assert_eq!(s.dot(&y5) > 0.0, expected == Wrist::Down);
                }
                assert_eq!(robot.configuration(&q6).wrist, expected);
                if expected == own {
                    for i in 3..6 {
                        assert!(angle_gap(q6[i], q[i]) < 1e-9, "{q:?} → {q6:?}");
                    }
                }
            }
        }
    }
    eprintln!("orientation round trip: max matrix error {worst:.3e}");
    assert!(worst < 1e-12);
}

/// The six-joint inverse of a flange pose, in the pose's own configuration.
#[test]
fn full_pose_round_trip() {
    let robot = Puma560::default();
    let mut rng = Rng(11);
    let mut worst: f64 = 0.0;
    let mut solved = 0;
    for _ in 0..2000 {
        let q: Joints =
            [0, 1, 2, 3, 4, 5].map(|i| rng.range(robot.limits[i].min, robot.limits[i].max));
        if q[4].abs() < 1e-3 {
            continue;
        }
        let pose = robot.forward(&q);
        let config = robot.configuration(&q);
        let back = robot.inverse(&pose, config).unwrap();
        solved += 1;
        let again = robot.forward(&back);
        worst = worst.max((again.translation.vector - pose.translation.vector).amax());
        assert!(again.rotation.angle_to(&pose.rotation) < 1e-9);
        for i in 0..6 {
            assert!(angle_gap(back[i], q[i]) < 1e-8, "{q:?} → {back:?}");
        }
    }
    eprintln!("full pose: max flange error {:.3e} mm", worst / MM);
    assert!(solved > 1900 && worst < ROUND_TRIP);
    // Configuration round trip through a FLIP: the other WRIST.
    let q = [0.1, -0.5, 1.0, 0.4, 0.7, -0.3];
    let c = robot.configuration(&q);
    let flipped = Configuration { flip: true, ..c };
    let other = Configuration {
        wrist: c.wrist.other(),
        ..c
    };
    assert_eq!(
        robot.inverse(&robot.forward(&q), flipped),
        robot.inverse(&robot.forward(&q), other)
    );
}

/// Max joint step along a sampled path, and the number of configuration
/// changes.
fn walk_auto(robot: &Puma560, points: &[Point], start: [f64; 3]) -> (f64, usize) {
    let mut previous = start;
    let mut last_config = None;
    let mut max_step: f64 = 0.0;
    let mut switches = 0;
    for p in points {
        let (q, arm, elbow) = robot.inverse_auto(p, &previous).unwrap();
        for i in 0..3 {
            max_step = max_step.max((q[i] - previous[i]).abs());
        }
        if last_config.is_some_and(|c| c != (arm, elbow)) {
            switches += 1;
        }
        last_config = Some((arm, elbow));
        previous = q;
    }
    (max_step, switches)
}

/// `auto` along a densely sampled line and arc never jumps: the max joint step
/// stays a small multiple of the sample spacing (|dθ/ds| ≲ 1/R_min here).
#[test]
fn auto_is_continuous() {
    let robot = Puma560::default();
    let spacing = 0.1 * MM;
    // A line in space, wrist in front of the robot.
    let (a, b) = (Point::new(0.15, 0.55, 0.25), Point::new(-0.35, 0.45, -0.2));
    let n = ((b - a).norm() / spacing).ceil() as usize;
    let line: Vec<Point> = (0..=n)
        .map(|i| a + (b - a) * (i as f64 / n as f64))
        .collect();
    let start = robot
        .inverse_position(&line[0], Arm::Left, Elbow::Upper)
        .unwrap();
    let (step, switches) = walk_auto(&robot, &line, start);
    eprintln!(
        "auto line: {} points, max joint step {step:.3e} rad",
        line.len()
    );
    assert_eq!(switches, 0);
    assert!(step < 10.0 * spacing / robot.reach().0, "{step}");
    // An arc in the plane x = −d2, through y = 0 (where ARM flips in the
    // planar rule, and the 3-D solver is singular).
    let d2 = robot.dh[1].d;
    let m = 20_000;
    let arc: Vec<(f64, f64)> = (0..=m)
        .map(|i| {
            let t = -1.2 + 2.4 * i as f64 / m as f64;
            (0.5 * t.sin(), 0.5 * t.cos())
        })
        .collect();
    let mut previous = robot
        .inverse_planar(arc[0].0, arc[0].1, ElbowSide::Up)
        .unwrap();
    let mut max_step: f64 = 0.0;
    for &(y, z) in &arc {
        let (q, side) = robot.inverse_planar_auto(y, z, &previous).unwrap();
        assert_eq!(side, ElbowSide::Up);
        for i in 0..3 {
            max_step = max_step.max((q[i] - previous[i]).abs());
        }
        previous = q;
    }
    let arc_spacing = 0.5 * 2.4 / m as f64;
    eprintln!("auto planar arc: max joint step {max_step:.3e} rad for {arc_spacing:.1e} m");
    assert!(max_step < 10.0 * arc_spacing / robot.reach().0);
    // The same arc in 3-D, away from y = 0.
    let arc3: Vec<Point> = arc
        .iter()
        .filter(|(y, _)| *y > 0.01)
        .map(|&(y, z)| Point::new(-d2, y, z))
        .collect();
    let start = robot
        .inverse_position(&arc3[0], Arm::Left, Elbow::Upper)
        .unwrap();
    let (step, switches) = walk_auto(&robot, &arc3, start);
    assert_eq!(switches, 0);
    assert!(step < 10.0 * arc_spacing / robot.reach().0);
}

/// `auto` picks the configuration nearest to the previous joints, and a
/// configuration that breaks a limit is never picked.
#[test]
fn auto_picks_nearest_fitting() {
    let robot = Puma560::default();
    let mut rng = Rng(12);
    let mut checked = 0;
    for _ in 0..3000 {
        let q: [f64; 3] = [0, 1, 2].map(|i| rng.range(robot.limits[i].min, robot.limits[i].max));
        let p = robot.wrist_centre(&q);
        let Ok((back, arm, elbow)) = robot.inverse_auto(&p, &q) else {
            panic!("{q:?}");
        };
        for i in 0..3 {
            assert!((back[i] - q[i]).abs() < 1e-9);
        }
        let c = robot.configuration(&[q[0], q[1], q[2], 0.0, 0.0, 0.0]);
        assert_eq!((arm, elbow), (c.arm, c.elbow));
        // Starting far away: whatever is returned fits and is a solution.
        let (far, ..) = robot.inverse_auto(&p, &[0.0, 0.0, 0.0]).unwrap();
        robot.check_limits(&far).unwrap();
        assert!((robot.wrist_centre(&far) - p).amax() < ROUND_TRIP);
        checked += 1;
    }
    assert_eq!(checked, 3000);
}

#[test]
fn joint_limit_errors_are_typed() {
    let robot = Puma560::default();
    // Scan the plane for points where one elbow side breaks a limit and the
    // other fits: the error names the other configuration.
    let mut found = 0;
    for iy in -40..=40 {
        for iz in -40..=40 {
            let (y, z) = (iy as f64 * 20.0 * MM, iz as f64 * 20.0 * MM);
            for side in [ElbowSide::Up, ElbowSide::Down] {
                match robot.inverse_planar(y, z, side) {
                    Err(KinematicsError::JointLimit {
                        joint,
                        angle,
                        min,
                        max,
                        other_configuration: Some(other),
                    }) => {
                        let range = robot.limits[joint as usize - 1];
                        assert_eq!((min, max), (range.min, range.max));
                        assert!(angle < min || angle > max);
                        assert!(angle_gap(angle, min).min(angle_gap(angle, max)) < PI);
                        assert_eq!(other, robot.planar_indicators(y, side.other()));
                        assert!(robot.inverse_planar(y, z, side.other()).is_ok());
                        found += 1;
                    }
                    Err(KinematicsError::JointLimit {
                        other_configuration: None,
                        ..
                    }) => {
                        assert!(robot.inverse_planar(y, z, side.other()).is_err());
                    }
                    _ => {}
                }
            }
        }
    }
    assert!(found > 10, "{found}");
    // check_limits reads the joints as they are, 1-based.
    let q = [0.0, -1.0, 230f64.to_radians()];
    assert_eq!(
        robot.check_limits(&q),
        Err(KinematicsError::JointLimit {
            joint: 3,
            angle: 230f64.to_radians(),
            min: robot.limits[2].min,
            max: robot.limits[2].max,
            other_configuration: None,
        })
    );
    assert!(robot.check_limits(&[0.0, -1.0, 1.0, 0.0, 0.0, 0.0]).is_ok());
    assert!(matches!(
        robot.check_limits(&[0.0, 0.0, 0.0, 0.0, 0.0, 5.0]),
        Err(KinematicsError::JointLimit { joint: 6, .. })
    ));
    let message = robot.check_limits(&q).unwrap_err().to_string();
    assert_eq!(
        message,
        "joint 3 would have to be at 230.0°, 5.0° beyond its range -45.0° to 225.0°"
    );
}

#[test]
fn out_of_reach_message() {
    let robot = Puma560::default();
    let p = Point::new(0.0, 900.0 * MM, 0.0);
    let err = robot
        .inverse_position(&p, Arm::Left, Elbow::Upper)
        .unwrap_err();
    let (lo, hi) = robot.reach();
    let d2 = robot.dh[1].d;
    assert_eq!(
        err,
        KinematicsError::OutOfReach {
            point: [0.0, 0.9, 0.0],
            distance: (0.81f64 - d2 * d2).sqrt(),
            min_reach: lo,
            max_reach: hi,
        }
    );
    assert_eq!(
        err.to_string(),
        "point (0.0, 900.0, 0.0) mm is out of reach: it is 887.6 mm from the shoulder, \
         the arm reaches 312.3–865.3 mm"
    );
    // Closer to joint 1's axis than d2: no θ1.
    let p = Point::new(0.0, 50.0 * MM, 500.0 * MM);
    let err = robot
        .inverse_position(&p, Arm::Left, Elbow::Upper)
        .unwrap_err();
    assert!(matches!(err, KinematicsError::OutOfReach { .. }));
    assert!(
        err.to_string().contains("50.0 mm from the axis of joint 1"),
        "{err}"
    );
    // In the plane.
    let err = robot.inverse_planar(0.0, 0.0, ElbowSide::Up).unwrap_err();
    assert!(
        err.to_string()
            .starts_with("point (-149.1, 0.0, 0.0) mm is out of reach"),
        "{err}"
    );
}

#[test]
fn singular_points() {
    let robot = Puma560::default();
    let d2 = robot.dh[1].d;
    // r = 0: the wrist centre straight above the shoulder.
    let p = Point::new(-d2, 0.0, 0.5);
    assert!(matches!(
        robot.inverse_position(&p, Arm::Left, Elbow::Upper),
        Err(KinematicsError::Singular { joint: 1, .. })
    ));
    assert!(matches!(
        robot.inverse_auto(&p, &[FRAC_PI_2, -1.0, 1.0]),
        Err(KinematicsError::Singular { joint: 1, .. })
    ));
    // In the plane θ1 is fixed, so y = 0 is an ordinary point.
    let q = robot.inverse_planar(0.0, 0.5, ElbowSide::Up).unwrap();
    assert!((robot.wrist_centre(&q) - p).amax() < ROUND_TRIP);
    // θ5 = 0.
    let q = [0.2, -0.4, 1.2, 0.3, 0.0, 0.5];
    let r = robot.forward(&q).rotation.to_rotation_matrix();
    let err = robot
        .inverse_orientation(&[q[0], q[1], q[2]], &r, Wrist::Down, false)
        .unwrap_err();
    assert!(matches!(err, KinematicsError::Singular { joint: 5, .. }));
    assert!(
        err.to_string()
            .starts_with("joint 5 has no unique angle here")
    );
}

#[test]
fn non_finite_input() {
    let robot = Puma560::default();
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let p = Point::new(0.1, bad, 0.3);
        assert_eq!(
            robot.inverse_position(&p, Arm::Left, Elbow::Upper),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.inverse_auto(&p, &[0.0; 3]),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.inverse_auto(&Point::new(-0.149, 0.3, 0.3), &[0.0, bad, 0.0]),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.inverse_planar(bad, 0.3, ElbowSide::Up),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.inverse_planar_auto(0.3, bad, &[0.0; 3]),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.inverse_orientation(&[0.0, bad, 0.0], &Rotation3::identity(), Wrist::Up, false),
            Err(KinematicsError::NonFinite)
        );
        assert_eq!(
            robot.check_limits(&[0.0, bad]),
            Err(KinematicsError::NonFinite)
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    /// Any input: a solution that round-trips, or a typed error; never a panic.
    #[test]
    fn never_panics(
        x in prop::num::f64::ANY,
        y in prop::num::f64::ANY,
        z in prop::num::f64::ANY,
        prev in prop::array::uniform3(prop::num::f64::ANY),
    ) {
        let robot = Puma560::default();
        let p = Point::new(x, y, z);
        for arm in ARMS {
            for elbow in ELBOWS {
                if let Ok(q) = robot.inverse_position(&p, arm, elbow) {
                    prop_assert!((robot.wrist_centre(&q) - p).amax() < ROUND_TRIP);
                }
            }
        }
        let _ = robot.inverse_auto(&p, &prev);
        let _ = robot.inverse_planar_auto(y, z, &prev);
        for side in [ElbowSide::Up, ElbowSide::Down] {
            let _ = robot.inverse_planar(y, z, side);
        }
        let _ = robot.check_limits(&prev);
        let _ = robot.to_owned().inverse_orientation(&prev, &Rotation3::identity(), Wrist::Down, true);
        let _ = robot.check_limits(&[x, y, z]);
    }

    /// Points in the workspace box: round trip or a typed, sensible error.
    #[test]
    fn workspace_points(
        x in -0.9f64..0.9,
        y in -0.9f64..0.9,
        z in -0.9f64..0.9,
    ) {
        let robot = Puma560::default();
        let p = Point::new(x, y, z);
        match robot.inverse_auto(&p, &[0.0, -1.0, 1.5]) {
            Ok((q, arm, elbow)) => {
                prop_assert!((robot.wrist_centre(&q) - p).amax() < ROUND_TRIP);
                prop_assert_eq!(robot.inverse_position(&p, arm, elbow), Ok(q));
            }
            Err(KinematicsError::OutOfReach { .. } | KinematicsError::JointLimit { .. }) => {
                for arm in ARMS {
                    for elbow in ELBOWS {
                        prop_assert!(robot.inverse_position(&p, arm, elbow).is_err());
                    }
                }
            }
            Err(e) => prop_assert!(false, "{}", e),
        }
    }

    /// Planar mode is the 3-D closed form at (−d2, y, z) with the indicators
    /// of `planar_indicators`.
    #[test]
    fn planar_is_3d_in_the_plane(r in 0.32f64..0.86, angle in -PI..PI) {
        let robot = free_robot();
        let (y, z) = (r * angle.cos(), r * angle.sin());
        prop_assume!(y.abs() > 1e-6);
        for side in [ElbowSide::Up, ElbowSide::Down] {
            let planar = robot.inverse_planar(y, z, side).unwrap();
            let (arm, elbow) = robot.planar_indicators(y, side);
            let p = Point::new(-robot.dh[1].d, y, z);
            let spatial = robot.inverse_position(&p, arm, elbow).unwrap();
            for i in 0..3 {
                prop_assert!((planar[i] - spatial[i]).abs() < 1e-9);
            }
        }
    }
}
