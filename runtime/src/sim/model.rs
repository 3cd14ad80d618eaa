//! The simulated PCL-832 and everything behind it, at register level: the card's state machine
//! (gains, DDA time, double-buffered pulses, error counters, overflow) and the plant (DDA pulse
//! stream, P + offset controller, DAC, F/V converter, 12A8 amplifier, motor, gear, arm).
//!
//! [`crate::sim::SimCard`] (typed `Card`) and [`crate::driver::Pcl832Emulator`] (port I/O) both
//! drive this one model, so the driver's code and the simulator give identical traces.
//!
//! # One sub-step, in order
//!
//! 1. DDA: the running cycle's pulses are spread evenly, `P·i/n` after sub-step `i` of `n`
//!    (truncated toward zero), and enter the error counter.
//! 2. P + offset: DAC code = trunc(Kp·e / gain_divisor) + offset·sign(e), saturated to 12 bits;
//!    volts = code × 10 V / 2048.
//! 3. Amplifier (velocity mode): ε = V_dac − V_fv; i = Ka·(ε + ∫ε/Ti), limited to the peak
//!    current and to what the bus voltage can drive through R against the back-EMF; the
//!    integrator stops while the current is limited (anti-windup).
//! 4. Motor and gear: joint torque = sign·gear·Kt·i. Arm: q̈ = M⁻¹(τ − b − f), semi-implicit
//!    Euler; joints no axis drives are locked (brakes).
//! 5. Encoder: floor(pulses_per_rad·(q − q_start)); its change leaves the error counter.
//! 6. F/V: first-order filtered pulse frequency, scaled to volts.
//! 7. |e| > 2047 on any axis: overflow — the card resets itself (DDA stopped, counters cleared,
//!    DAC at 0 V) and flags the axis.

// Per-axis arrays indexed side by side read clearer with indices.
#![allow(clippy::needless_range_loop)]

use super::arm::{ArmModel, Puma560Arm, inverse_reduced};
use super::params::{ArmKind, SimParams};
use crate::card::{AXES, AxisStatus, ERROR_COUNTER_LIMIT, period_for_divisor};
use pmo_stdlib::program::Header;

/// How a card axis is wired to the arm.
#[derive(Debug, Clone, Copy)]
struct Wiring {
    /// Joint index 0..3.
    joint: usize,
    /// Encoder pulses per joint radian, signed (z·R/2π·sign).
    pulses_per_rad: f64,
    /// Motor radians per joint radian, signed (sign·z).
    motor_per_joint: f64,
}

/// Per-cycle constants of the sub-step loop.
struct StepConstants {
    h: f64,
    dac_max: f64,
    volts_per_code: f64,
    fv_per_hz: f64,
    kp: [f64; AXES],
    offset: f64,
    fv_alpha: f64,
    inv_ti: [f64; AXES],
    inv_r: [f64; AXES],
    every: u64,
}

/// What a cycle boundary reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleEnd {
    /// The cycle ended normally; its index.
    Done(u64),
    /// An axis (1-based) overflowed during cycle `cycle`; the card reset itself.
    Overflow {
        /// Card axis, 1–3.
        axis: u8,
        /// The DDA cycle it happened in.
        cycle: u64,
    },
    /// The DDA was not running: nothing happened but time.
    Idle,
}

/// The simulated card + servo + arm.
pub struct Pcl832Model {
    params: SimParams,
    arm: Box<dyn ArmModel + Send>,
    wiring: [Option<Wiring>; AXES],
    free: [bool; 3],
    // ---- card registers ----
    gains: [u8; AXES],
    divisor: u16,
    loaded: [i32; AXES],
    latched: Option<[i32; AXES]>,
    running: Option<[i32; AXES]>,
    cycle: u64,
    overflow: [bool; AXES],
    error: [i32; AXES],
    // ---- plant state ----
    q_start: [f64; 3],
    q: [f64; 3],
    qd: [f64; 3],
    encoder: [i64; AXES],
    fv: [f64; AXES],
    integral: [f64; AXES],
    minv: [[f64; 3]; 3],
    bias: [f64; 3],
    substep: u64,
    time_s: f64,
}

impl Pcl832Model {
    /// A card wired to the axes of `header`, with the arm at rest at `q_start` (θ1–θ3, rad).
    pub fn new(params: SimParams, header: &Header, q_start: [f64; 3]) -> Self {
        let mut wiring = [None; AXES];
        let mut free = [false; 3];
        for a in &header.axes {
            let ai = usize::from(a.axis.saturating_sub(1));
            let j = usize::from(a.joint.saturating_sub(1));
            if ai < AXES && j < 3 {
                wiring[ai] = Some(Wiring {
                    joint: j,
                    pulses_per_rad: a.pulses_per_rad(),
                    motor_per_joint: f64::from(a.sign) * a.gear,
                });
                free[j] = true;
            }
        }
        let arm: Box<dyn ArmModel + Send> = match &params.arm {
            ArmKind::Puma560 => Box::new(Puma560Arm::default()),
            ArmKind::Simple(s) => Box::new(s.clone()),
        };
        let mut m = Pcl832Model {
            params,
            arm,
            wiring,
            free,
            gains: [0; AXES],
            divisor: 0,
            loaded: [0; AXES],
            latched: None,
            running: None,
            cycle: 0,
            overflow: [false; AXES],
            error: [0; AXES],
            q_start,
            q: q_start,
            qd: [0.0; 3],
            encoder: [0; AXES],
            fv: [0.0; AXES],
            integral: [0.0; AXES],
            minv: [[0.0; 3]; 3],
            bias: [0.0; 3],
            substep: 0,
            time_s: 0.0,
        };
        m.update_dynamics();
        // Start in equilibrium: the amplifiers' integrators already hold the arm's weight.
        m.preload_integrators();
        m
    }

    /// Host reset: DDA stopped, buffers, counters, gains and overflow flags cleared.
    pub fn reset(&mut self) {
        self.card_reset();
        self.overflow = [false; AXES];
    }

    fn card_reset(&mut self) {
        self.gains = [0; AXES];
        self.loaded = [0; AXES];
        self.latched = None;
        self.running = None;
        self.cycle = 0;
        self.error = [0; AXES];
    }

    /// Sets the gain of 0-based axis `axis` (6 bits; higher bits are dropped).
    pub fn set_gain(&mut self, axis: usize, gain: u8) {
        self.gains[axis] = gain & 0x3F;
    }

    /// Sets the DDA time word: period = divisor × the card's tick.
    pub fn set_divisor(&mut self, divisor: u16) {
        self.divisor = divisor;
    }

    /// The DDA time word (0: not set).
    pub fn divisor(&self) -> u16 {
        self.divisor
    }

    /// The DDA period the divisor gives, s.
    pub fn period_s(&self) -> f64 {
        period_for_divisor(self.divisor)
    }

    /// Writes an axis's pulse register (signed pulses for the next cycle).
    pub fn write_pulses(&mut self, axis: usize, pulses: i32) {
        self.loaded[axis] = pulses;
    }

    /// Latches the pulse registers for the next cycle; starts the DDA when idle.
    /// Returns false (and does nothing) when no DDA time is set.
    pub fn enable(&mut self) -> bool {
        if self.divisor == 0 {
            return false;
        }
        if self.running.is_none() {
            self.running = Some(self.loaded);
        } else {
            self.latched = Some(self.loaded);
        }
        true
    }

    /// The error counter of 0-based axis `axis`, pulses.
    pub fn error_counter(&self, axis: usize) -> i32 {
        self.error[axis]
    }

    /// The status of 0-based axis `axis`.
    pub fn status(&self, axis: usize) -> AxisStatus {
        AxisStatus {
            overflow: self.overflow[axis],
            dda_running: self.running.is_some(),
        }
    }

    /// Whether the DDA cycle generator is running.
    pub fn dda_running(&self) -> bool {
        self.running.is_some()
    }

    /// Actual joint angles θ1–θ3 (rad).
    pub fn joint_angles(&self) -> [f64; 3] {
        self.q
    }

    /// Actual joint velocities (rad/s).
    pub fn joint_velocities(&self) -> [f64; 3] {
        self.qd
    }

    /// Simulated time since creation (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Runs the DDA cycle in progress to its end. With the DDA idle it does nothing.
    pub fn run_cycle(&mut self) -> CycleEnd {
        let Some(pulses) = self.running else {
            return CycleEnd::Idle;
        };
        let n = self.params.substeps_per_cycle(self.period_s());
        let h = self.period_s() / f64::from(n);
        let mut k = self.step_constants(h);
        let ended = self.cycle;
        let mut fault = None;
        let mut emitted = [0i64; AXES];
        for i in 1..=i64::from(n) {
            let mut cmd = [0i32; AXES];
            if fault.is_none() {
                for a in 0..AXES {
                    let cum = i64::from(pulses[a]) * i / i64::from(n);
                    cmd[a] = (cum - emitted[a]) as i32;
                    emitted[a] = cum;
                }
            }
            if let Some(axis) = self.substep(&k, &cmd)
                && fault.is_none()
            {
                fault = Some(axis);
                self.overflow[axis] = true;
                self.card_reset();
                k = self.step_constants(h);
            }
        }
        if let Some(axis) = fault {
            return CycleEnd::Overflow {
                axis: axis as u8 + 1,
                cycle: ended,
            };
        }
        self.running = self.latched.take();
        self.cycle += 1;
        CycleEnd::Done(ended)
    }

    /// Constants of the sub-step loop for one cycle of sub-step `h`.
    fn step_constants(&self, h: f64) -> StepConstants {
        let card = self.params.card;
        let dac_max = f64::from(1u32 << (card.dac_bits.clamp(2, 24) - 1));
        StepConstants {
            h,
            dac_max,
            volts_per_code: card.dac_full_scale_v / dac_max,
            fv_per_hz: card.dac_full_scale_v / card.fv_full_scale_hz,
            kp: std::array::from_fn(|a| f64::from(self.gains[a]) / card.gain_divisor),
            offset: card.offset_codes,
            fv_alpha: if card.fv_filter_s > 0.0 {
                1.0 - (-h / card.fv_filter_s).exp()
            } else {
                1.0
            },
            inv_ti: std::array::from_fn(|a| 1.0 / self.params.drives[a].velocity_integral_s),
            inv_r: std::array::from_fn(|a| 1.0 / self.params.drives[a].armature_resistance),
            every: u64::from(self.params.dynamics_every.max(1)),
        }
    }

    /// Advances the plant by one sub-step with `cmd` DDA pulses per axis; returns the 0-based
    /// axis that overflowed, if any.
    fn substep(&mut self, k: &StepConstants, cmd: &[i32; AXES]) -> Option<usize> {
        if self.substep.is_multiple_of(k.every) {
            self.update_dynamics();
        }
        self.substep += 1;
        let h = k.h;
        self.time_s += h;

        let mut tau = [0.0; 3];
        for a in 0..AXES {
            self.error[a] += cmd[a];
            let Some(w) = self.wiring[a] else { continue };
            let d = &self.params.drives[a];
            let e = f64::from(self.error[a]);
            let mut code = (k.kp[a] * e).trunc();
            if self.error[a] != 0 {
                code += k.offset * e.signum();
            }
            let code = code.clamp(-k.dac_max, k.dac_max - 1.0);
            let eps = code * k.volts_per_code - self.fv[a];
            let i_cmd = d.velocity_gain * (eps + self.integral[a] * k.inv_ti[a]);
            let back_emf = d.torque_constant * w.motor_per_joint * self.qd[w.joint];
            let i_hi = ((d.bus_voltage - back_emf) * k.inv_r[a]).min(d.peak_current);
            let i_lo = ((-d.bus_voltage - back_emf) * k.inv_r[a]).max(-d.peak_current);
            let i = i_cmd.clamp(i_lo, i_hi.max(i_lo));
            if i == i_cmd || (i_cmd > i) == (eps < 0.0) {
                self.integral[a] += eps * h;
            }
            tau[w.joint] += w.motor_per_joint * d.torque_constant * i;
        }

        let f = self.arm.friction(&self.qd);
        let smooth = self.params.friction_smoothing;
        let mut net = [0.0; 3];
        for j in 0..3 {
            let scale = if smooth > 0.0 {
                (self.qd[j].abs() / smooth).min(1.0)
            } else {
                1.0
            };
            net[j] = tau[j] - self.bias[j] - f[j] * scale;
        }
        for j in 0..3 {
            if !self.free[j] {
                continue;
            }
            let qdd =
                self.minv[j][0] * net[0] + self.minv[j][1] * net[1] + self.minv[j][2] * net[2];
            self.qd[j] += qdd * h;
            self.q[j] += self.qd[j] * h;
        }

        let mut overflow = None;
        for a in 0..AXES {
            if let Some(w) = self.wiring[a] {
                let enc =
                    (w.pulses_per_rad * (self.q[w.joint] - self.q_start[w.joint])).floor() as i64;
                self.error[a] -= (enc - self.encoder[a]) as i32;
                self.encoder[a] = enc;
                let hz = w.pulses_per_rad * self.qd[w.joint];
                self.fv[a] += k.fv_alpha * (hz * k.fv_per_hz - self.fv[a]);
            }
            if self.error[a].abs() > ERROR_COUNTER_LIMIT && overflow.is_none() {
                overflow = Some(a);
            }
        }
        overflow
    }

    fn update_dynamics(&mut self) {
        let (m, b) = self.arm.inertia_and_bias(&self.q, &self.qd);
        self.minv = inverse_reduced(&m, &self.free);
        self.bias = b;
    }

    /// Sets each amplifier's integrator so that the motor torque at zero error holds the arm
    /// still against gravity.
    fn preload_integrators(&mut self) {
        for a in 0..AXES {
            let Some(w) = self.wiring[a] else { continue };
            let d = self.params.drives[a];
            let torque = self.bias[w.joint] / (w.motor_per_joint * d.torque_constant);
            let current = torque.clamp(-d.peak_current, d.peak_current);
            self.integral[a] = current / d.velocity_gain * d.velocity_integral_s;
        }
    }
}
