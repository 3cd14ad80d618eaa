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
            .map(|i| {
                let (d1, _) = path.derivatives_at(i);
                let v = (0..3)
                    .map(|j| limits.vmax[j] / d1[j].abs())
                    .fold(f64::INFINITY, f64::min);
                v * v
            })
            .collect()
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
            path.segment[i],
            path.lambda[i],
        )
    }
}

/// Relative slack before a requested speed counts as over the limit, so that
/// `constant_energy max` or a speed read off a limit is not rejected by rounding.
const SLACK: f64 = 1e-9;

/// λ̇² targets of `constant_energy`: λ̇ = sqrt(2E / (q'ᵀ M q')), and the energy used.
pub fn energy_target(
    path: &JointPath,
    bounds: &IntervalBounds,
    dynamics: &Puma560Dynamics,
    level: EnergyLevel,
    clamp: bool,
) -> Result<(Vec<f64>, f64), Located> {
    let nodes = bounds.node_bounds();
    // m_i = q'ᵀ M(q) q' at every node: the energy per unit λ̇². The wrist is
    // lumped into the forearm once, not at every node.
    let arm = dynamics.locked_wrist_arm();
    let mass: Vec<f64> = (0..nodes.len())
        .map(|i| {
            let (d1, _) = path.derivatives_at(i);
            let qp = Vector3::from(d1);
            (qp.transpose() * arm.inertia(&path.q[i]) * qp)[0]
        })
        .collect();
    // The largest energy node i allows: ½ m_i x_max,i.
    let (i_min, max_energy) = nodes
        .iter()
        .zip(&mass)
        .map(|(&x, &m)| 0.5 * m * x)
        .enumerate()
        .fold(
            (0, f64::INFINITY),
            |best, (i, e)| if e < best.1 { (i, e) } else { best },
        );
    let energy = match level {
        EnergyLevel::Max => max_energy,
        EnergyLevel::Joules(e) if !(e.is_finite() && e > 0.0) => {
            return Err(ProfileError::BadEnergy { energy: e }.into());
        }
        EnergyLevel::Joules(e) if e > max_energy * (1.0 + SLACK) && !clamp => {
            let k = bounds.binding_interval(i_min);
            return Err(Located::at(
                ProfileError::EnergyTooHigh {
                    energy: e,
                    max_energy,
                    lambda: path.lambda[i_min],
                    joint: bounds.dominant[k] as u8 + 1,
                },
                path.segment[i_min],
                path.lambda[i_min],
            ));
        }
        EnergyLevel::Joules(e) => e,
    };
    let target = nodes
        .iter()
        .zip(&mass)
        .map(|(&x, &m)| (2.0 * energy / m).min(x))
        .collect();
    Ok((target, energy))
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
        let at = |e: ProfileError| Located::at(e, path.segment[i], lambda);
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
