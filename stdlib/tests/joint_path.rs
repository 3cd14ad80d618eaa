//! The joint path's tangents and the cubic the DDA instants follow between
//! samples: what the planners bound is what the card is sent.

use pmo_stdlib::geometry::{ArcSpec, PathBuilder, Turn};
use pmo_stdlib::joint_path::JointPath;
use pmo_stdlib::reference::{fig3_path, paper_robot, planar_mm};
use pmo_stdlib::robot::Robot;

/// A one-joint-at-a-time path from λ and per-sample segments, θ_j = f_j(λ).
fn path_of(lambda: &[f64], segment: &[u32], f: impl Fn(u32, f64) -> [f64; 3]) -> JointPath {
    JointPath {
        lambda: lambda.to_vec(),
        q: lambda.iter().zip(segment).map(|(&l, &s)| f(s, l)).collect(),
        segment: segment.to_vec(),
        corners: Vec::new(),
    }
}

fn quartic(l: f64) -> [f64; 3] {
    [
        1.0 + 2.0 * l - 3.0 * l * l,
        0.5 * l.powi(3) - l.powi(4),
        -l + 4.0 * l.powi(4),
    ]
}

fn quartic_slope(l: f64) -> [f64; 3] {
    [
        2.0 - 6.0 * l,
        1.5 * l * l - 4.0 * l.powi(3),
        -1.0 + 16.0 * l.powi(3),
    ]
}

fn assert_close(got: [f64; 3], want: [f64; 3], tol: f64, what: &str) {
    for j in 0..3 {
        assert!(
            (got[j] - want[j]).abs() <= tol * (1.0 + want[j].abs()),
            "{what}: joint {} got {} want {}",
            j + 1,
            got[j],
            want[j]
        );
    }
}

#[test]
fn tangents_are_exact_for_quartics_on_equal_and_unequal_spacing() {
    let equal: Vec<f64> = (0..12).map(|i| 0.1 * i as f64).collect();
    let unequal = vec![0.0, 0.13, 0.2, 0.55, 0.61, 0.9, 1.0];
    // A goto's nodes: 0, the end of the ramp, the start of the stop, 1 (the
    // outer intervals equal, the middle one not: taken for equal spacing,
    // its tangents sent a goto past a joint limit).
    let goto = [0.0, 0.2, 0.8, 1.0];
    for lambda in [equal, unequal] {
        let jp = path_of(&lambda, &vec![0; lambda.len()], |_, l| quartic(l));
        for (i, &l) in lambda.iter().enumerate() {
            assert_close(jp.slope_on(i, 0), quartic_slope(l), 1e-9, &format!("λ {l}"));
        }
    }
    // Four samples: exact for a cubic.
    let cubic = |l: f64| [l * l * l, 2.0 * l - l * l, 0.5 - l];
    let jp = path_of(&goto, &[0; 4], |_, l| cubic(l));
    for (i, &l) in goto.iter().enumerate() {
        let want = [3.0 * l * l, 2.0 - 2.0 * l, -1.0];
        assert_close(jp.slope_on(i, 0), want, 1e-9, &format!("goto λ {l}"));
    }
}

#[test]
fn short_segments_use_every_sample_they_have() {
    // Three samples: the parabola through them, exact for a quadratic.
    let lambda = [0.0, 0.25, 0.5];
    let jp = path_of(&lambda, &[0; 3], |_, l| [l * l, 3.0 * l, 1.0 - l * l]);
    for (i, &l) in lambda.iter().enumerate() {
        assert_close(
            jp.slope_on(i, 0),
            [2.0 * l, 3.0, -2.0 * l],
            1e-12,
            "3 samples",
        );
    }
}

#[test]
fn tangents_never_reach_across_a_segment_boundary() {
    // Segment 0 on [0, 0.5] follows a quartic, segment 1 a line from where
    // it ends: the stencils of each side must see only their own.
    let lambda: Vec<f64> = (0..=10).map(|i| 0.1 * i as f64).collect();
    let segment: Vec<u32> = lambda.iter().map(|&l| u32::from(l > 0.5 - 1e-12)).collect();
    let at_joint = quartic(0.5);
    let line = |l: f64| [0, 1, 2].map(|j| at_joint[j] + (l - 0.5) * (j as f64 + 1.0));
    let jp = path_of(
        &lambda,
        &segment,
        |s, l| if s == 0 { quartic(l) } else { line(l) },
    );
    let boundary = 5;
    assert!(jp.is_boundary(boundary));
    for i in 0..=boundary {
        assert_close(
            jp.slope_on(i, 0),
            quartic_slope(lambda[i]),
            1e-9,
            "on the quartic",
        );
    }
    for i in boundary..lambda.len() {
        assert_close(jp.slope_on(i, 1), [1.0, 2.0, 3.0], 1e-9, "on the line");
    }
}

/// θ at four places of interval `k` give the cubic's coefficients in f;
/// its θ'' at both ends, per metre².
fn cubic_curvature(jp: &JointPath, k: usize) -> ([f64; 3], [f64; 3]) {
    let p = [0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0].map(|f| jp.interpolate(k, f));
    let h = jp.interval_length(k);
    let mut start = [0.0; 3];
    let mut end = [0.0; 3];
    for j in 0..3 {
        // Second and third differences at spacing 1/3: c2 and c3 of
        // p = c0 + c1 f + c2 f² + c3 f³.
        let d2 = p[2][j] - 2.0 * p[1][j] + p[0][j];
        let d3 = p[3][j] - 3.0 * p[2][j] + 3.0 * p[1][j] - p[0][j];
        let c3 = d3 * 27.0 / 6.0;
        let c2 = (d2 * 9.0 - 6.0 * c3 / 3.0) / 2.0;
        start[j] = 2.0 * c2 / (h * h);
        end[j] = (2.0 * c2 + 6.0 * c3) / (h * h);
    }
    (start, end)
}

#[test]
fn interval_ends_are_the_cubic_the_dda_instants_follow() {
    let robot = paper_robot();
    let jp = JointPath::sample(&robot, &fig3_path().unwrap(), &robot.home).unwrap();
    for k in (0..jp.intervals())
        .step_by(37)
        .chain([0, jp.intervals() - 1])
    {
        let ((ma, ca), (mb, cb)) = jp.interval_ends(k);
        let (start, end) = cubic_curvature(&jp, k);
        let seg = jp.segment[k];
        assert_close(ma, jp.slope_on(k, seg), 1e-12, "tangent at the start");
        assert_close(mb, jp.slope_on(k + 1, seg), 1e-12, "tangent at the end");
        assert_close(ca, start, 1e-4, &format!("θ'' at the start of {k}"));
        assert_close(cb, end, 1e-4, &format!("θ'' at the end of {k}"));
    }
}

#[test]
fn the_cubic_is_nearly_smooth_at_the_samples_of_a_tight_arc() {
    // A 3 mm arc (a 0.5 mm blend of a 60° corner) sampled every 0.5 mm
    // (a quarter of a 2 mm resolution): with two-slope tangents the cubic's
    // θ'' jumped by up to 47 % at an inner sample (0.24 % now), which the
    // planner then had to bound.
    let robot = Robot {
        resolution: 2e-3,
        ..paper_robot()
    };
    let mut b = PathBuilder::new(planar_mm(400.0, 0.0));
    b.arc_to(
        planar_mm(403.0, 3.0),
        ArcSpec::Radius {
            radius: 3e-3,
            turn: Turn::Ccw,
        },
    )
    .unwrap();
    let jp = JointPath::sample(&robot, &b.build().unwrap(), &robot.home).unwrap();
    assert!(jp.intervals() >= 8, "{} intervals", jp.intervals());
    let mut worst: f64 = 0.0;
    for k in 2..jp.intervals() - 3 {
        let (_, before) = cubic_curvature(&jp, k);
        let (after, _) = cubic_curvature(&jp, k + 1);
        for j in 1..3 {
            worst = worst.max((before[j] - after[j]).abs() / before[j].abs().max(after[j].abs()));
        }
    }
    assert!(
        worst < 0.01,
        "θ'' jumps by {:.2} % at a sample",
        worst * 100.0
    );
}
