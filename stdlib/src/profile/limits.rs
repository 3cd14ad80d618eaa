//! The velocity limits turned into path-speed bounds, and the targets of the
//! `constant_energy` and `speed` profiles checked against them.

use super::{EnergyLevel, ProfileError, SpeedLaw};
use crate::dynamics::Puma560Dynamics;
use crate::error::Located;
use crate::joint_path::JointPath;
use crate::robot::MotionLimits;
use nalgebra::Vector3;

/// Rejects limits that would make the planner divide by zero or run forever.
pub fn validate(limits: &MotionLimits, moving: [bool; 3]) -> Result<(), Located> {
    for j in 0..3 {
        let joint = j as u8 + 1;
        let v = limits.vmax[j];
        if moving[j] && !(v.is_finite() && v > 0.0) {
            return Err(ProfileError::BadLimit {
                joint,
                what: "velocity",
                value: v,
            }
            .into());
        }
        if let Some(a) = limits.amax[j]
            && !(a.is_finite() && a > 0.0)
        {
            return Err(ProfileError::BadLimit {
                joint,
                what: "acceleration",
                value: a,
            }
            .into());
        }
    }
    Ok(())
}

/// The largest path speed each interval allows, and which joint sets it.
pub struct IntervalBounds {
    /// max λ̇ on interval k: min over joints of θ̇max / |dθ/dλ| (eq 24 read as a speed).
    pub speed: Vec<f64>,
    /// The dominant joint on interval k (0-based).
    pub dominant: Vec<usize>,
}

impl IntervalBounds {
    pub fn new(path: &JointPath, limits: &MotionLimits) -> Self {
        let n = path.intervals();
        let mut speed = Vec::with_capacity(n);
        let mut dominant = Vec::with_capacity(n);
        for k in 0..n {
            let d = path.delta(k);
            // t_j = |Δθ_j| / θ̇_j,max (eq 24); the dominant joint needs the longest.
            let (mut t, mut dom) = (0.0, 0);
            for j in 0..3 {
                let tj = d[j].abs() / limits.vmax[j];
                if tj > t {
                    t = tj;
                    dom = j;
                }
            }
            speed.push(if t > 0.0 {
                path.interval_length(k) / t
            } else {
                f64::INFINITY
            });
            dominant.push(dom);
        }
        IntervalBounds { speed, dominant }
    }

    /// Bound on x = λ̇² at each node: the speed may not exceed the bound of
    /// either neighbouring interval, since it is reached inside both.
    pub fn node_bounds(&self) -> Vec<f64> {
        let n = self.speed.len();
        (0..=n)
            .map(|i| {
                let before = if i > 0 {
                    self.speed[i - 1]
                } else {
                    f64::INFINITY
                };
                let after = if i < n { self.speed[i] } else { f64::INFINITY };
                let v = before.min(after);
                v * v
            })
            .collect()
    }

    /// Bound on x = λ̇² at each node from the joint derivative at the node
    /// itself (collocation, as toppra does): tighter to the continuous optimum
    /// than [`Self::node_bounds`]; between nodes the slope of the linear
    /// interpolation can exceed it by O(Δλ²), orders of magnitude below one pulse.
    pub fn collocated_node_bounds(path: &JointPath, limits: &MotionLimits) -> Vec<f64> {
        (0..path.lambda.len())
            .map(|i| Self::collocated_node_bound(path, limits, i))
            .collect()
    }

    /// [`Self::collocated_node_bounds`] at node `i` alone.
    pub fn collocated_node_bound(path: &JointPath, limits: &MotionLimits, i: usize) -> f64 {
        Self::velocity_bound(limits, &path.tangent(i))
    }

    /// The largest x = λ̇² at which no joint exceeds its velocity limit where
    /// the joints' tangent is `d1`.
    pub fn velocity_bound(limits: &MotionLimits, d1: &[f64; 3]) -> f64 {
        let v = (0..3)
            .map(|j| limits.vmax[j] / d1[j].abs())
            .fold(f64::INFINITY, f64::min);
        v * v
    }

    /// The interval next to node `i` with the smaller bound (where a limit binds).
    fn binding_interval(&self, i: usize) -> usize {
        let n = self.speed.len();
        if i == 0 {
            0
        } else if i == n || self.speed[i - 1] < self.speed[i] {
            i - 1
        } else {
            i
        }
    }

    /// The error for asking speed² `x` at node `i` where only `bound` is allowed.
    fn too_fast(&self, path: &JointPath, limits: &MotionLimits, i: usize, x: f64) -> Located {
        let k = self.binding_interval(i);
        let j = self.dominant[k];
        let slope = path.slope(k)[j].abs();
        Located::at(
            ProfileError::TooFast {
                lambda: path.lambda[i],
                joint: j as u8 + 1,
                asked: slope * x.sqrt(),
                allowed: limits.vmax[j],
            },
            path.segment_of(i),
            path.lambda[i],
        )
    }
}

/// Relative slack before a requested speed counts as over the limit, so that
/// `constant_energy max` or a speed read off a limit is not rejected by rounding.
const SLACK: f64 = 1e-9;

/// λ̇² targets of `constant_energy`: λ̇ = sqrt(2E / (q'ᵀ M q')), and the energy used.
///
/// The largest energy the velocity limits allow is min over λ and joints of
/// E_j(λ) = ½ m(λ) θ̇²_j,max / θ'_j(λ)², m = q'ᵀ M(q) q' the energy per unit
/// λ̇². It is found from the path's joint derivatives, not the samples'
/// slopes: second-order derivatives at the nodes (one-sided on each side of
/// a corner and at the ends), and a parabola through the neighbours of every
/// near-minimal node, whose vertex is the continuous minimum between
/// samples. So `max` is the continuous optimum at any resolution, not the
/// grid's, which converges only as the grid gets finer.
pub fn energy_target(
    path: &JointPath,
    limits: &MotionLimits,
    velocity_cap: &[f64],
    dynamics: &Puma560Dynamics,
    level: EnergyLevel,
    clamp: bool,
) -> Result<(Vec<f64>, f64), Located> {
    let n = velocity_cap.len();
    // The wrist is lumped into the forearm once, not at every node.
    let arm = dynamics.locked_wrist_arm();
    let limit = energy_limits(
        path,
        |i, d1| {
            let qp = Vector3::from(d1);
            (qp.transpose() * arm.inertia(&path.q[i]) * qp)[0]
        },
        &limits.vmax,
    );
    let (max_energy, i_min, joint) = limit.minimum;
    let energy = match level {
        EnergyLevel::Max => max_energy,
        EnergyLevel::Joules(e) if !(e.is_finite() && e > 0.0) => {
            return Err(ProfileError::BadEnergy { energy: e }.into());
        }
        EnergyLevel::Joules(e) if e > max_energy * (1.0 + SLACK) && !clamp => {
            return Err(Located::at(
                ProfileError::EnergyTooHigh {
                    energy: e,
                    max_energy,
                    lambda: path.lambda[i_min],
                    joint: joint as u8 + 1,
                },
                path.segment_of(i_min),
                path.lambda[i_min],
            ));
        }
        EnergyLevel::Joules(e) => e,
    };
    let target = (0..n)
        .map(|i| (2.0 * energy / limit.mass[i]).min(velocity_cap[i]))
        .collect();
    Ok((target, energy))
}

/// The energy per unit λ̇² at every node, and the smallest energy limit:
/// (joules, node nearest to it, 0-based joint).
struct EnergyLimits {
    mass: Vec<f64>,
    minimum: (f64, usize, usize),
}

/// E_j at every node from second-order joint derivatives (both one-sided
/// values at corners and ends, the smaller counting), then refined between
/// samples around every node within 1 % of the smallest.
fn energy_limits(
    path: &JointPath,
    mass_at: impl Fn(usize, [f64; 3]) -> f64,
    vmax: &[f64; 3],
) -> EnergyLimits {
    let n = path.lambda.len();
    let e_j = |m: f64, d1: [f64; 3], j: usize| 0.5 * m * (vmax[j] / d1[j]).powi(2);
    let mut mass = Vec::with_capacity(n);
    // Per node and joint, the limit; per node whether it is a smooth sample.
    let mut per_joint = Vec::with_capacity(n);
    let mut smooth = Vec::with_capacity(n);
    for i in 0..n {
        let sides = path.one_sided_derivatives(i);
        let (d1, _) = path.derivatives_at(i);
        let m = mass_at(i, d1);
        mass.push(m);
        let limits = [0, 1, 2].map(|j| {
            sides
                .iter()
                .map(|&d| e_j(mass_at(i, d), d, j))
                .fold(e_j(m, d1, j), f64::min)
        });
        per_joint.push(limits);
        smooth.push(sides.is_empty());
    }
    let node_min = |i: usize| -> (f64, usize) {
        let l: &[f64; 3] = &per_joint[i];
        (0..3).fold(
            (f64::INFINITY, 0),
            |b, j| if l[j] < b.0 { (l[j], j) } else { b },
        )
    };
    let mut minimum = (f64::INFINITY, 0, 0);
    for i in 0..n {
        let (e, j) = node_min(i);
        if e < minimum.0 {
            minimum = (e, i, j);
        }
    }
    let threshold = minimum.0 * 1.01;
    for i in 1..n.saturating_sub(1) {
        // The parabola stands for one smooth function: not across a
        // boundary, where each side's tangents are its own and a 3 µm blend
        // arc next to 250 µm intervals put its vertex below zero.
        if !(smooth[i - 1] && smooth[i] && smooth[i + 1]) || path.is_boundary(i) {
            continue;
        }
        for j in 0..3 {
            let (a, b, c) = (per_joint[i - 1][j], per_joint[i][j], per_joint[i + 1][j]);
            if b > threshold || b > a || b > c {
                continue;
            }
            let vertex = parabola_minimum(
                (path.lambda[i - 1], a),
                (path.lambda[i], b),
                (path.lambda[i + 1], c),
            );
            if vertex < minimum.0 {
                minimum = (vertex, i, j);
            }
        }
    }
    EnergyLimits { mass, minimum }
}

/// The smallest value of the parabola through three points whose middle one
/// is lowest; the middle value itself if they are not convex.
fn parabola_minimum((x0, y0): (f64, f64), (x1, y1): (f64, f64), (x2, y2): (f64, f64)) -> f64 {
    let (h0, h1) = (x1 - x0, x2 - x1);
    let (s0, s1) = ((y1 - y0) / h0, (y2 - y1) / h1);
    let curvature = (s1 - s0) / (h0 + h1); // y = y1 + g (x − x1) + curvature (x − x1)²
    if !(curvature > 0.0) {
        return y1;
    }
    let g = (h1 * s0 + h0 * s1) / (h0 + h1);
    let at = -g / (2.0 * curvature);
    if at.abs() > h0.max(h1) {
        return y1;
    }
    (y1 + g * at + curvature * at * at).min(y1)
}

/// λ̇² targets of a `speed` profile, checked (or clamped) against the limits.
pub fn speed_target(
    path: &JointPath,
    bounds: &IntervalBounds,
    limits: &MotionLimits,
    law: &mut dyn SpeedLaw,
    clamp: bool,
) -> Result<Vec<f64>, Located> {
    let nodes = bounds.node_bounds();
    let mut target = Vec::with_capacity(nodes.len());
    for (i, &bound) in nodes.iter().enumerate() {
        let lambda = path.lambda[i];
        let at = |e: ProfileError| Located::at(e, path.segment_of(i), lambda);
        let v = law
            .speed_at(lambda)
            .map_err(|message| at(ProfileError::SpeedLaw { lambda, message }))?;
        if !(v.is_finite() && v > 0.0) {
            return Err(at(ProfileError::BadSpeed { lambda, speed: v }));
        }
        let x = v * v;
        if x > bound * (1.0 + SLACK) && !clamp {
            return Err(bounds.too_fast(path, limits, i, x));
        }
        target.push(x.min(bound));
    }
    Ok(target)
}
