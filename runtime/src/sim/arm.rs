//! The arm the simulated motors move: joint-space rigid-body dynamics of joints 1–3.

use pmo_stdlib::dynamics::Puma560Dynamics;
use serde::{Deserialize, Serialize};

/// Joint-space dynamics of joints 1–3 (paper's frames, joint side of the gears):
/// τ = M(q) q̈ + b(q, q̇) + f(q̇), with b = C(q, q̇) q̇ + g(q) and f the friction.
pub trait ArmModel {
    /// M(q) (kg·m², motor rotors included) and b(q, q̇) (N·m).
    fn inertia_and_bias(&self, q: &[f64; 3], qd: &[f64; 3]) -> ([[f64; 3]; 3], [f64; 3]);
    /// Friction torque the drives must supply at joint velocity `qd` (sign of the motion), N·m.
    fn friction(&self, qd: &[f64; 3]) -> [f64; 3];
}

/// A decoupled arm with constant inertia and gravity torque: a test model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct SimpleArm {
    /// Diagonal inertia per joint (kg·m²).
    pub inertia: [f64; 3],
    /// Constant torque needed to hold each joint against gravity (N·m).
    pub gravity: [f64; 3],
    /// Viscous friction per joint (N·m·s/rad).
    pub viscous: [f64; 3],
    /// Coulomb friction magnitude per joint (N·m).
    pub coulomb: [f64; 3],
}

impl Default for SimpleArm {
    /// Values of the PUMA 560 at the fig3 start pose (M, g from `puma560-dynamics.md`; friction
    /// B·G², Tc·G of joints 2–3 from the same table).
    fn default() -> Self {
        SimpleArm {
            inertia: [3.0, 3.95, 0.939],
            gravity: [0.0, 14.85, -8.77],
            viscous: [5.8, 9.5, 3.98],
            coulomb: [26.0, 10.6, 6.4],
        }
    }
}

impl ArmModel for SimpleArm {
    fn inertia_and_bias(&self, _q: &[f64; 3], _qd: &[f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
        let mut m = [[0.0; 3]; 3];
        for (j, row) in m.iter_mut().enumerate() {
            row[j] = self.inertia[j];
        }
        (m, self.gravity)
    }

    fn friction(&self, qd: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|j| self.viscous[j] * qd[j] + self.coulomb[j] * sign(qd[j]))
    }
}

/// The PUMA 560, joints 1–3 with the wrist locked, from `pmo_stdlib::dynamics`.
#[derive(Debug, Clone, Default)]
pub struct Puma560Arm {
    /// Masses, inertias, gravity and friction of joints 1–3.
    pub dynamics: Puma560Dynamics,
}

impl ArmModel for Puma560Arm {
    fn inertia_and_bias(&self, q: &[f64; 3], qd: &[f64; 3]) -> ([[f64; 3]; 3], [f64; 3]) {
        let m = self.dynamics.inertia3(q);
        let b = self.dynamics.inverse_dynamics3(q, qd, &[0.0; 3]);
        (
            std::array::from_fn(|i| std::array::from_fn(|j| m[(i, j)])),
            b,
        )
    }

    fn friction(&self, qd: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|j| self.dynamics.links[j].friction(qd[j]))
    }
}

fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        0.0
    }
}

/// Solves M x = b restricted to the joints in `free` (the others are locked: x = 0 there).
pub(crate) fn solve_reduced(m: &[[f64; 3]; 3], b: &[f64; 3], free: &[bool; 3]) -> [f64; 3] {
    let mut idx = [0usize; 3];
    let mut n = 0;
    for (j, f) in free.iter().enumerate() {
        if *f {
            idx[n] = j;
            n += 1;
        }
    }
    let mut x = [0.0; 3];
    match n {
        0 => {}
        1 => {
            let i = idx[0];
            x[i] = b[i] / m[i][i];
        }
        2 => {
            let (i, j) = (idx[0], idx[1]);
            let det = m[i][i] * m[j][j] - m[i][j] * m[j][i];
            x[i] = (b[i] * m[j][j] - m[i][j] * b[j]) / det;
            x[j] = (m[i][i] * b[j] - m[j][i] * b[i]) / det;
        }
        _ => {
            let mm = nalgebra::Matrix3::from_fn(|r, c| m[r][c]);
            let v = nalgebra::Vector3::from(*b);
            if let Some(s) = mm.cholesky().map(|c| c.solve(&v)) {
                x = [s[0], s[1], s[2]];
            }
        }
    }
    x
}

/// The inverse of M restricted to the free joints (zero rows/columns for locked joints).
pub(crate) fn inverse_reduced(m: &[[f64; 3]; 3], free: &[bool; 3]) -> [[f64; 3]; 3] {
    let mut inv = [[0.0; 3]; 3];
    for c in 0..3 {
        if !free[c] {
            continue;
        }
        let mut e = [0.0; 3];
        e[c] = 1.0;
        let col = solve_reduced(m, &e, free);
        for r in 0..3 {
            inv[r][c] = col[r];
        }
    }
    inv
}
