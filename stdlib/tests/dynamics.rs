//! PUMA 560 dynamics: the published check values, the structural properties of a
//! rigid-body model (M symmetric positive definite, energy balance, g = ∇P, the
//! Coriolis term against Lagrange's equations), the inverse/forward round trip, and
//! that the hot paths do not allocate.

use nalgebra::{Matrix6, Vector6};
use pmo_stdlib::dynamics::*;
use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

// --- allocation counter (per thread, so parallel tests do not disturb each other) ---

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: forwards to the system allocator; only counts.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: same contract as the caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as the caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

// --- helpers ---

fn model() -> Puma560Dynamics {
    Puma560Dynamics::default()
}

fn pose(t2_deg: f64, t3_deg: f64) -> Joints {
    [0.0, t2_deg.to_radians(), t3_deg.to_radians(), 0.0, 0.0, 0.0]
}

fn add(q: &Joints, v: &Joints, h: f64) -> Joints {
    std::array::from_fn(|j| q[j] + h * v[j])
}

fn unit(j: usize) -> Joints {
    std::array::from_fn(|k| if k == j { 1.0 } else { 0.0 })
}

/// `value` equals `reference` to the decimals the reference is printed with.
fn assert_digits(what: &str, value: f64, reference: f64, decimals: i32) {
    let tol = 0.5 * 10f64.powi(-decimals) + 1e-12;
    assert!(
        (value - reference).abs() <= tol,
        "{what}: {value} vs {reference} (±{tol})"
    );
}

fn assert_close(what: &str, a: f64, b: f64, rel: f64, abs: f64) {
    assert!(
        (a - b).abs() <= abs + rel * a.abs().max(b.abs()),
        "{what}: {a} vs {b}"
    );
}

// --- check values of shared/puma560-dynamics.md ---

/// One row of the note's table: the paper's θ2, θ3 (degrees) and the five figures
/// (M22, M23, M33 in kg·m², g2, g3 in N·m), each as (value, decimals printed).
struct Check {
    t2: f64,
    t3: f64,
    figures: [(f64, i32); 5],
}

const CHECKS: [Check; 3] = [
    // The fig3 start (y, z) = (150, 350) mm, elbow up.
    Check {
        t2: -130.93107,
        t3: 220.473768,
        figures: [
            (3.95012, 5),
            (0.11948, 5),
            (0.93865, 5),
            (14.8507, 4),
            (-8.7699, 4),
        ],
    },
    Check {
        t2: -90.0,
        t3: 180.0,
        figures: [
            (4.45662, 5),
            (0.37274, 5),
            (0.93865, 5),
            (-9.7964, 4),
            (-8.7722, 4),
        ],
    },
    // Stretched out horizontally.
    Check {
        t2: 0.0,
        t3: 90.0,
        figures: [
            (5.20695, 5),
            (0.74790, 5),
            (0.93865, 5),
            (-46.0069, 4),
            (-8.7722, 4),
        ],
    },
];

const NAMES: [&str; 5] = ["M22", "M23", "M33", "g2", "g3"];

#[test]
fn check_values_of_the_shared_note() {
    let d = model();
    // θ1 turns the arm about the vertical and must not matter.
    for t1 in [0.0, 1.0, -2.5] {
        for Check { t2, t3, figures } in CHECKS {
            let mut q = pose(t2, t3);
            q[0] = t1;
            let m = d.inertia(&q);
            let g = d.gravity(&q);
            assert_eq!(m[(1, 2)], m[(2, 1)]);
            let q3 = [q[0], q[1], q[2]];
            let m3 = d.inertia3(&q3);
            let g3 = d.gravity3(&q3);
            let six = [m[(1, 1)], m[(1, 2)], m[(2, 2)], g[1], g[2]];
            let arm = [m3[(1, 1)], m3[(1, 2)], m3[(2, 2)], g3[1], g3[2]];
            for (k, ((name, (reference, decimals)), (a, b))) in NAMES
                .iter()
                .zip(figures)
                .zip(six.iter().zip(arm))
                .enumerate()
            {
                let what = format!("{name} at θ1 = {t1}, θ2 = {t2}°, θ3 = {t3}° (#{k})");
                assert_digits(&what, *a, reference, decimals);
                assert_digits(&format!("{what}, wrist-locked arm"), b, reference, decimals);
            }
        }
    }
}

#[test]
fn reflected_motor_inertias_of_the_shared_note() {
    let d = model();
    assert_digits(
        "Jm·G² joint 2",
        d.links[1].reflected_motor_inertia(),
        2.32481,
        5,
    );
    assert_digits(
        "Jm·G² joint 3",
        d.links[2].reflected_motor_inertia(),
        0.57687,
        5,
    );
}

#[test]
fn gravity_vanishes_without_gravity_and_joint_one_never_feels_it() {
    let mut d = model();
    let q = [0.3, -0.7, 2.9, 0.4, -1.1, 0.8];
    assert!(d.gravity(&q)[0].abs() < 1e-12);
    d.gravity = 0.0;
    assert!(d.gravity(&q).norm() < 1e-15);
}

#[test]
fn default_table_is_the_published_one() {
    let d = model();
    assert_eq!(d.links, PUMA560_LINKS);
    assert_eq!(d.gravity, 9.81);
    let g: Vec<f64> = d.links.iter().map(|l| l.gear).collect();
    assert_eq!(g, [-62.6111, 107.815, -53.7063, 76.0364, 71.923, 76.686]);
    let m: f64 = d.links.iter().map(|l| l.mass).sum();
    assert!((m - 23.45).abs() < 1e-12);
    // The table serialises (it goes into reports).
    let json = serde_json::to_string(&d.links[1]).unwrap();
    assert!(json.contains("\"gear\":107.815"), "{json}");
    assert!(json.contains("\"coulomb\":[0.126,-0.071]"), "{json}");
}

#[test]
fn paper_to_model_offsets() {
    let m = paper_to_model(&[0.0; 6]);
    let deg: Vec<f64> = m.iter().map(|x| x.to_degrees()).collect();
    assert_eq!(deg, [-180.0, 180.0, 180.0, 0.0, 0.0, 0.0]);
}

// --- friction ---

#[test]
fn friction_convention() {
    let d = model();
    assert_eq!(d.friction(&[0.0; 6]), Vector6::zeros());
    let up = d.friction(&[1.0; 6]);
    let down = d.friction(&[-1.0; 6]);
    for (j, l) in d.links.iter().enumerate() {
        let g = l.gear.abs();
        let viscous = l.viscous * l.gear * l.gear;
        assert_close("up", up[j], viscous + g * l.coulomb.0, 1e-12, 0.0);
        assert_close("down", down[j], -viscous + g * l.coulomb.1, 1e-12, 0.0);
        // It has the sign of the motion, for the negative gears too.
        assert!(up[j] > 0.0 && down[j] < 0.0, "joint {}", j + 1);
        // Tiny velocities: Coulomb only.
        assert_close("creep", l.friction(1e-12), g * l.coulomb.0, 1e-6, 0.0);
    }
    // Joint 2 at 1 rad/s: 0.817e-3·107.815² + 107.815·0.126 N·m.
    assert_digits("joint 2 at 1 rad/s", up[1], 23.0816, 4);
}

// --- structure ---

fn joint_angles() -> impl Strategy<Value = Joints> {
    prop::array::uniform6(-std::f64::consts::PI..std::f64::consts::PI)
}

fn joint_rates() -> impl Strategy<Value = Joints> {
    prop::array::uniform6(-3.0..3.0f64)
}

fn torques() -> impl Strategy<Value = Joints> {
    prop::array::uniform6(-60.0..60.0f64)
}

/// M by columns from inverse dynamics with unit accelerations (the RNE way).
fn inertia_by_rne(d: &Puma560Dynamics, q: &Joints) -> Matrix6<f64> {
    let g = d.gravity(q);
    let mut m = Matrix6::zeros();
    for j in 0..6 {
        m.set_column(j, &(d.inverse_dynamics(q, &[0.0; 6], &unit(j)) - g));
    }
    m
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn inertia_is_symmetric_positive_definite(q in joint_angles()) {
        let d = model();
        let m = d.inertia(&q);
        prop_assert!((m - m.transpose()).abs().max() < 1e-14);
        let eig = m.symmetric_eigen().eigenvalues;
        // The wrist rotors alone give more than 0.17 kg·m² on the diagonal.
        prop_assert!(eig.min() > 0.1, "eigenvalues {eig}");
        prop_assert!(m.cholesky().is_some());
    }

    #[test]
    fn inertia_agrees_with_newton_euler(q in joint_angles()) {
        let d = model();
        let diff = (d.inertia(&q) - inertia_by_rne(&d, &q)).abs().max();
        prop_assert!(diff < 1e-12, "max difference {diff}");
    }

    #[test]
    fn arm_block_is_the_wrist_locked_block(q in joint_angles(), qd in joint_rates(), qdd in joint_rates()) {
        let d = model();
        let q3 = [q[0], q[1], q[2]];
        let qd3 = [qd[0], qd[1], qd[2]];
        let qdd3 = [qdd[0], qdd[1], qdd[2]];
        let q6 = [q[0], q[1], q[2], 0.0, 0.0, 0.0];
        let qd6 = [qd[0], qd[1], qd[2], 0.0, 0.0, 0.0];
        let qdd6 = [qdd[0], qdd[1], qdd[2], 0.0, 0.0, 0.0];
        let m = d.inertia(&q6);
        let m3 = d.inertia3(&q3);
        prop_assert!((m.fixed_view::<3, 3>(0, 0) - m3).abs().max() < 1e-12);
        // With the wrist not moving, links 3–6 move as one body: the arm's torques agree.
        let tau = d.inverse_dynamics(&q6, &qd6, &qdd6);
        let tau3 = d.inverse_dynamics3(&q3, &qd3, &qdd3);
        let g = d.gravity(&q6);
        let g3 = d.gravity3(&q3);
        for j in 0..3 {
            prop_assert!((tau[j] - tau3[j]).abs() < 1e-10, "joint {}: {} vs {}", j + 1, tau[j], tau3[j]);
            prop_assert!((g[j] - g3[j]).abs() < 1e-10);
        }
        let ke = d.kinetic_energy(&q6, &qd6);
        prop_assert!((ke - d.kinetic_energy3(&q3, &qd3)).abs() < 1e-10 * (1.0 + ke));
        let arm = d.locked_wrist_arm();
        prop_assert_eq!(arm.inertia(&q3), m3);
        prop_assert_eq!(arm.gravity(&q3), g3);
        prop_assert_eq!(arm.inverse_dynamics(&q3, &qd3, &qdd3), tau3);
        prop_assert!((arm.potential_energy(&q3) - d.potential_energy(&q6)).abs() < 1e-12);
        // And the locked-wrist forward dynamics inverts the locked-wrist inverse.
        let back = d.forward_dynamics3(&q3, &qd3, &tau3);
        for j in 0..3 {
            prop_assert!((back[j] - qdd3[j]).abs() < 1e-9, "joint {}: {} vs {}", j + 1, back[j], qdd3[j]);
        }
    }

    #[test]
    fn forward_dynamics_inverts_inverse_dynamics(q in joint_angles(), qd in joint_rates(), tau in torques()) {
        let d = model();
        let qdd = d.forward_dynamics(&q, &qd, &tau);
        let back = d.inverse_dynamics(&q, &qd, &qdd.into());
        for j in 0..6 {
            prop_assert!((back[j] - tau[j]).abs() < 1e-9, "joint {}: {} vs {}", j + 1, back[j], tau[j]);
        }
    }

    #[test]
    fn inverse_dynamics_is_the_sum_of_its_terms(q in joint_angles(), qd in joint_rates(), qdd in joint_rates()) {
        let d = model();
        let tau = d.inverse_dynamics(&q, &qd, &qdd);
        let sum = d.inertia(&q) * Vector6::from(qdd) + d.coriolis(&q, &qd) + d.gravity(&q);
        prop_assert!((tau - sum).abs().max() < 1e-10);
    }

    #[test]
    fn gravity_is_the_gradient_of_potential_energy(q in joint_angles()) {
        let d = model();
        let g = d.gravity(&q);
        let h = 1e-6;
        for j in 0..6 {
            let e = unit(j);
            let grad = (d.potential_energy(&add(&q, &e, h)) - d.potential_energy(&add(&q, &e, -h))) / (2.0 * h);
            prop_assert!((grad - g[j]).abs() < 1e-6, "joint {}: {} vs {}", j + 1, grad, g[j]);
        }
    }

    /// Lagrange: C(q, q̇) q̇ = Ṁ q̇ − ∂(½ q̇ᵀ M q̇)/∂q, and so ½ q̇ᵀ Ṁ q̇ = q̇ᵀ C q̇
    /// (Ṁ − 2C skew). Ṁ = dM/dt along q̇, by central differences.
    #[test]
    fn coriolis_term_follows_from_lagrange(q in joint_angles(), qd in joint_rates()) {
        let d = model();
        let h = 1e-6;
        let v = Vector6::from(qd);
        let m_dot = (d.inertia(&add(&q, &qd, h)) - d.inertia(&add(&q, &qd, -h))) / (2.0 * h);
        let grad_ke = Vector6::from_fn(|j, _| {
            let e = unit(j);
            (d.kinetic_energy(&add(&q, &e, h), &qd) - d.kinetic_energy(&add(&q, &e, -h), &qd)) / (2.0 * h)
        });
        let c = d.coriolis(&q, &qd);
        let lagrange = m_dot * v - grad_ke;
        prop_assert!((c - lagrange).abs().max() < 1e-5, "{c} vs {lagrange}");
        let lhs = 0.5 * v.dot(&(m_dot * v));
        let rhs = v.dot(&c);
        prop_assert!((lhs - rhs).abs() < 1e-6 * (1.0 + lhs.abs()), "{lhs} vs {rhs}");
    }
}

/// RK4 step of the six-joint forward dynamics under constant torque.
fn rk4(d: &Puma560Dynamics, q: &mut Joints, qd: &mut Joints, tau: &Joints, dt: f64) {
    let f = |q: &Joints, qd: &Joints| -> (Joints, Joints) {
        (*qd, d.forward_dynamics(q, qd, tau).into())
    };
    let (k1q, k1v) = f(q, qd);
    let (k2q, k2v) = f(&add(q, &k1q, dt / 2.0), &add(qd, &k1v, dt / 2.0));
    let (k3q, k3v) = f(&add(q, &k2q, dt / 2.0), &add(qd, &k2v, dt / 2.0));
    let (k4q, k4v) = f(&add(q, &k3q, dt), &add(qd, &k3v, dt));
    for j in 0..6 {
        q[j] += dt / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
        qd[j] += dt / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
    }
}

/// Along a simulated motion under constant torque τ the total energy changes by the
/// work done, ∫ q̇ᵀτ dt = τᵀ(q(T) − q(0)); with τ = 0 it is conserved.
#[test]
fn energy_balance_along_simulated_motion() {
    let d = model();
    for tau in [[0.0; 6], [5.0, -20.0, 8.0, 0.3, -0.2, 0.1]] {
        let q0 = [0.4, -2.0, 3.5, 0.5, -0.6, 0.2];
        let (mut q, mut qd) = (q0, [0.5, -1.0, 1.5, 2.0, -1.0, 3.0]);
        let energy = |q: &Joints, qd: &Joints| d.kinetic_energy(q, qd) + d.potential_energy(q);
        let e0 = energy(&q, &qd);
        for _ in 0..1000 {
            rk4(&d, &mut q, &mut qd, &tau, 2e-4);
        }
        let work: f64 = (0..6).map(|j| tau[j] * (q[j] - q0[j])).sum();
        let moved: f64 = (0..6).map(|j| (q[j] - q0[j]).abs()).sum();
        assert!(moved > 0.1, "the arm should have moved: {moved}");
        let e1 = energy(&q, &qd);
        assert!(
            (e1 - e0 - work).abs() < 1e-7,
            "ΔE = {} vs work {work}",
            e1 - e0
        );
    }
}

/// The same for the wrist-locked arm, the simulator's model.
#[test]
fn energy_is_conserved_by_the_arm_model() {
    let d = model();
    let arm = d.locked_wrist_arm();
    let (mut q, mut qd) = ([0.2, -1.5, 3.0], [0.3, 1.0, -2.0]);
    let e = |q: &[f64; 3], qd: &[f64; 3]| arm.kinetic_energy(q, qd) + arm.potential_energy(q);
    let e0 = e(&q, &qd);
    let dt = 2e-4;
    let step = |q: &[f64; 3], v: &[f64; 3], kq: &[f64; 3], kv: &[f64; 3], h: f64| {
        let qq = std::array::from_fn(|j| q[j] + h * kq[j]);
        let vv = std::array::from_fn(|j| v[j] + h * kv[j]);
        (vv, arm.forward_dynamics(&qq, &vv, &[0.0; 3]))
    };
    for _ in 0..1000 {
        let (k1q, k1v) = step(&q, &qd, &[0.0; 3], &[0.0; 3], 0.0);
        let (k2q, k2v) = step(&q, &qd, &k1q, &k1v, dt / 2.0);
        let (k3q, k3v) = step(&q, &qd, &k2q, &k2v, dt / 2.0);
        let (k4q, k4v) = step(&q, &qd, &k3q, &k3v, dt);
        for j in 0..3 {
            q[j] += dt / 6.0 * (k1q[j] + 2.0 * k2q[j] + 2.0 * k3q[j] + k4q[j]);
            qd[j] += dt / 6.0 * (k1v[j] + 2.0 * k2v[j] + 2.0 * k3v[j] + k4v[j]);
        }
    }
    assert!((e(&q, &qd) - e0).abs() < 1e-7, "{} vs {e0}", e(&q, &qd));
}

#[test]
fn hot_paths_do_not_allocate() {
    let d = model();
    let q = [0.1, -1.2, 2.8, 0.3, 0.4, -0.5];
    let qd = [0.5, -0.4, 0.3, 1.0, -1.0, 2.0];
    let before = allocations();
    let mut sink = 0.0;
    for _ in 0..10 {
        sink += d.inertia3(&[q[0], q[1], q[2]])[(1, 1)];
        sink += d.inertia(&q)[(0, 0)];
        sink += d.gravity(&q)[1];
        sink += d.coriolis(&q, &qd)[1];
        sink += d.inverse_dynamics(&q, &qd, &qd)[2];
        sink += d.forward_dynamics(&q, &qd, &[1.0; 6])[2];
        sink += d.forward_dynamics3(&[q[0], q[1], q[2]], &[qd[0], qd[1], qd[2]], &[1.0; 3])[1];
        sink += d.friction(&qd)[1];
        let arm = d.locked_wrist_arm();
        sink += arm.inertia(&[q[0], q[1], q[2]])[(2, 2)];
        sink += arm.forward_dynamics(&[q[0], q[1], q[2]], &[qd[0], qd[1], qd[2]], &[1.0; 3])[1];
        sink += d.kinetic_energy(&q, &qd);
        sink += d.potential_energy(&q);
    }
    assert_eq!(allocations() - before, 0);
    assert!(sink.is_finite());
}
