//! Time-optimal path parameterisation by reachability analysis (TOPP-RA,
//! Pham & Pham, IEEE T-RO 2018).
//!
//! Unknowns on the grid of path samples: x_i = λ̇² at node i and u_i = λ̈ on
//! the interval after it, with x_{i+1} = x_i + 2 Δ_i u_i. Joint j's
//! acceleration at node i is θ̈_j = θ'_j u_i + θ''_j x_i (collocation, as
//! toppra does by default), so every limit is a half-plane in (u, x). The
//! backward pass computes the largest controllable x at each node (from which
//! the end can still be reached at rest); the forward pass then takes the
//! greatest admissible u at every step. With at most three joints each step
//! is a tiny 2-D linear programme, solved exactly by Fourier–Motzkin
//! elimination of u instead of a general LP solver.

use crate::joint_path::JointPath;
use crate::robot::MotionLimits;

/// One constraint α·u + β·x ≤ γ.
#[derive(Clone, Copy)]
struct HalfPlane {
    alpha: f64,
    beta: f64,
    gamma: f64,
}

/// At most 3 joints × 2 sides + 2 reachability sides.
const MAX_CONSTRAINTS: usize = 8;

/// dθ/dλ and d²θ/dλ² that govern the acceleration on the interval after each
/// node. At a corner the two sides of the kink differ, and the interval after
/// it moves with the outgoing slope, so that side's derivatives are used (the
/// speed there is zero, so the kink itself costs no acceleration).
fn node_derivatives(path: &JointPath) -> Vec<([f64; 3], [f64; 3])> {
    let mut out: Vec<_> = (0..path.lambda.len())
        .map(|i| path.derivatives_at(i))
        .collect();
    for &i in &path.corners {
        if i < path.intervals() {
            out[i] = (path.slope(i), path.derivatives_at(i + 1).1);
        }
    }
    out
}

/// The acceleration constraints of node `i`, plus `x + 2Δu ∈ [lo, hi]`.
fn constraints(
    path: &JointPath,
    limits: &MotionLimits,
    (d1, d2): ([f64; 3], [f64; 3]),
    i: usize,
    next: (f64, f64),
    out: &mut [HalfPlane; MAX_CONSTRAINTS],
) -> usize {
    let delta = path.interval_length(i);
    let mut n = 0;
    for j in 0..3 {
        if let Some(a) = limits.amax[j] {
            out[n] = HalfPlane {
                alpha: d1[j],
                beta: d2[j],
                gamma: a,
            };
            out[n + 1] = HalfPlane {
                alpha: -d1[j],
                beta: -d2[j],
                gamma: a,
            };
            n += 2;
        }
    }
    out[n] = HalfPlane {
        alpha: 2.0 * delta,
        beta: 1.0,
        gamma: next.1,
    };
    out[n + 1] = HalfPlane {
        alpha: -2.0 * delta,
        beta: -1.0,
        gamma: -next.0,
    };
    n + 2
}

/// The interval of x for which some u satisfies all `planes`, within [0, cap].
fn feasible_x(planes: &[HalfPlane], cap: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.0_f64, cap);
    let mut bound = |beta: f64, gamma: f64| {
        // β x ≤ γ
        if beta > 0.0 {
            hi = hi.min(gamma / beta);
        } else if beta < 0.0 {
            lo = lo.max(gamma / beta);
        } else if gamma < 0.0 {
            hi = f64::NEG_INFINITY;
        }
    };
    for p in planes {
        if p.alpha == 0.0 {
            bound(p.beta, p.gamma);
        }
    }
    // u ≤ (γ_U − β_U x)/α_U for α_U > 0 and u ≥ (γ_L − β_L x)/α_L for α_L < 0;
    // some u exists iff every lower bound is below every upper bound.
    for upper in planes.iter().filter(|p| p.alpha > 0.0) {
        for lower in planes.iter().filter(|p| p.alpha < 0.0) {
            // (γ_L − β_L x)/α_L ≤ (γ_U − β_U x)/α_U, multiplied by α_U·(−α_L) > 0:
            let (au, al) = (upper.alpha, -lower.alpha);
            bound(
                au * lower.beta + al * upper.beta,
                au * lower.gamma + al * upper.gamma,
            );
        }
    }
    (lo, hi)
}

/// The largest u the planes allow at a given x.
fn max_u(planes: &[HalfPlane], x: f64) -> f64 {
    planes
        .iter()
        .filter(|p| p.alpha > 0.0)
        .map(|p| (p.gamma - p.beta * x) / p.alpha)
        .fold(f64::INFINITY, f64::min)
}

/// x = λ̇² at every node of the time-optimal rest-to-rest motion under the
/// velocity bound `cap` (x ≤ cap_i) and the joint acceleration limits.
pub fn time_optimal(path: &JointPath, mut cap: Vec<f64>, limits: &MotionLimits) -> Vec<f64> {
    let n = path.intervals();
    cap[0] = 0.0;
    cap[n] = 0.0;
    // A kink in joint space needs an infinite acceleration at any speed but zero.
    for &i in &path.corners {
        cap[i] = 0.0;
    }
    let derivatives = node_derivatives(path);
    // Backward pass: controllable sets K_i = [0, hi_i].
    let mut hi = vec![0.0; n + 1];
    let mut planes = [HalfPlane {
        alpha: 0.0,
        beta: 0.0,
        gamma: 0.0,
    }; MAX_CONSTRAINTS];
    for i in (0..n).rev() {
        let m = constraints(
            path,
            limits,
            derivatives[i],
            i,
            (0.0, hi[i + 1]),
            &mut planes,
        );
        let (lo, top) = feasible_x(&planes[..m], cap[i]);
        // x = 0 with u = 0 is always admissible, so the set is never empty;
        // rounding can only make `top` a hair below `lo` = 0.
        hi[i] = if top >= lo { top } else { 0.0 };
    }
    // Forward pass: greatest admissible acceleration, staying controllable.
    let mut x = vec![0.0; n + 1];
    for i in 0..n {
        let m = constraints(
            path,
            limits,
            derivatives[i],
            i,
            (0.0, hi[i + 1]),
            &mut planes,
        );
        let u = max_u(&planes[..m], x[i]);
        let next = x[i] + 2.0 * path.interval_length(i) * u;
        x[i + 1] = next.clamp(0.0, hi[i + 1]);
    }
    x
}
