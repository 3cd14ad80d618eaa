//! Every physical and electrical parameter of the simulated card, amplifier, motor and arm.
//!
//! No official PCL-832 manual was found, and the 12A8 amplifier's loop settings are set by
//! DIP switches and potentiometers on the real rig, so most of the servo values below are
//! **assumptions**, chosen so that the assumed loop behaves like a well-tuned DDA servo (position
//! loop gain ≈ 50 s⁻¹ at the paper's gain 8, velocity loop ≈ 5× faster). Each field says where its
//! value comes from. The whole struct is serde, so a script's `card` block can override any field.

use serde::{Deserialize, Serialize};

/// The simulator's parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SimParams {
    /// Lowest sub-step rate (Hz). Each DDA cycle is cut into `ceil(period × rate)` equal sub-steps,
    /// so the DDA spreads its pulses over a whole number of sub-steps. Default 10 kHz (the brief's
    /// floor: ≥ 20× the servo's fastest loop, ≈ 300 rad/s).
    pub substep_hz: f64,
    /// The arm's inertia matrix and Coriolis + gravity torques are re-evaluated every this many
    /// sub-steps (at 0.5 rad/s the arm turns 1 mrad in 2 ms: M and g change by < 0.1 %); motor, amplifier,
    /// friction and the card's loop run every sub-step. Default 20 (2 ms at 10 kHz).
    pub dynamics_every: u32,
    /// The card's position loop.
    pub card: CardParams,
    /// Amplifier and motor, per card axis (axis 1 first).
    pub drives: [DriveParams; 3],
    /// Which arm model integrates the joints.
    pub arm: ArmKind,
    /// Velocity below which Coulomb friction is scaled down linearly to zero (rad/s, joint side),
    /// so an explicit integrator does not chatter around rest. Assumption: 1e-3 rad/s.
    pub friction_smoothing: f64,
}

impl Default for SimParams {
    fn default() -> Self {
        SimParams {
            substep_hz: 10_000.0,
            dynamics_every: 20,
            card: CardParams::default(),
            drives: [DriveParams::default(); 3],
            arm: ArmKind::Puma560,
            friction_smoothing: 1e-3,
        }
    }
}

/// The arm the simulator integrates.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ArmKind {
    /// The PUMA 560 joints 1–3 (wrist locked) from `pmo_stdlib::dynamics` (Corke &
    /// Armstrong-Hélouvry 1994 consensus parameters, motor inertia included).
    Puma560,
    /// Constant inertia, constant gravity torque, friction per joint: for tests.
    Simple(crate::sim::arm::SimpleArm),
}

/// The PCL-832's position loop: error counter → P + offset → 12-bit DAC.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CardParams {
    /// DAC code per error pulse is `gain / gain_divisor` (the P controller). Assumption: 8, i.e.
    /// at the paper's gain 8 one pulse of error gives one DAC step (4.9 mV); the ASIC's real
    /// scaling is not published.
    pub gain_divisor: f64,
    /// The "offset" of the P + offset controller: DAC codes added in the direction of a non-zero
    /// error, to overcome the amplifier's dead band with small gains (paper §2.1). Assumption: 0,
    /// since the simulated amplifier's PI velocity loop leaves no dead band; the real value is
    /// unknown.
    pub offset_codes: f64,
    /// DAC full scale, volts (the card's ±10 V 12-bit analog output, paper §2).
    pub dac_full_scale_v: f64,
    /// DAC resolution, bits (paper §2: 12-bit).
    pub dac_bits: u32,
    /// F/V converter: encoder pulse frequency that gives `dac_full_scale_v` (Hz). Assumption:
    /// 100 kHz → 10 V (so 0.5 rad/s on joint 2, 6.8 kHz, reads 0.68 V).
    pub fv_full_scale_hz: f64,
    /// F/V converter output filter time constant (s). Assumption: 0.5 ms (a ripple filter).
    pub fv_filter_s: f64,
}

impl Default for CardParams {
    fn default() -> Self {
        CardParams {
            gain_divisor: 8.0,
            offset_codes: 0.0,
            dac_full_scale_v: 10.0,
            dac_bits: 12,
            fv_full_scale_hz: 100_000.0,
            fv_filter_s: 0.5e-3,
        }
    }
}

/// One axis's 12A8 PWM amplifier (velocity mode, tach input from the card's F/V converter) and
/// its brush DC motor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct DriveParams {
    /// Velocity-loop proportional gain: motor current per volt of (command − tach) (A/V).
    /// Assumption: 30 A/V, giving a velocity-loop bandwidth of ≈ 250–320 rad/s on joints 2–3.
    pub velocity_gain: f64,
    /// Velocity-loop integral time (s): the amplifier's PI compensation, which holds gravity
    /// without a steady position error. Assumption: 20 ms.
    pub velocity_integral_s: f64,
    /// Peak current limit (A). 12A8 (AMC-style "12 A" series): 12 A peak.
    pub peak_current: f64,
    /// Supply (bus) voltage (V): bounds the armature voltage R·i + Ke·ω. Assumption: 48 V
    /// (12A8: 20–80 VDC supply; the PUMA's motors are ≈ 40 V machines).
    pub bus_voltage: f64,
    /// Motor torque constant Kt (N·m/A); back-EMF constant Ke = Kt in SI units. Assumption:
    /// 0.22 N·m/A, the order of magnitude published for the PUMA 560's joint 1–3 motors
    /// (≈ 0.2–0.26 N·m/A in Armstrong, Khatib & Burdick 1986 and the models built on it); not
    /// checked against the papers' tables here.
    pub torque_constant: f64,
    /// Armature resistance (Ω). Assumption: 1.6 Ω, typical of a 40 V, ≈ 0.2 N·m/A brush motor of
    /// the PUMA's size; no datasheet was found. It only matters near the voltage limit.
    pub armature_resistance: f64,
    /// Armature inductance (H). Not integrated: the amplifier's internal current loop makes the
    /// current follow its command far faster than the velocity loop (quasi-static electrical
    /// model); kept for reference. Assumption: 4 mH.
    pub armature_inductance: f64,
}

impl Default for DriveParams {
    fn default() -> Self {
        DriveParams {
            velocity_gain: 30.0,
            velocity_integral_s: 20e-3,
            peak_current: 12.0,
            bus_voltage: 48.0,
            torque_constant: 0.22,
            armature_resistance: 1.6,
            armature_inductance: 4e-3,
        }
    }
}

impl SimParams {
    /// Sub-steps per DDA cycle of `period_s`.
    pub fn substeps_per_cycle(&self, period_s: f64) -> u32 {
        let n = (period_s * self.substep_hz.max(1.0)).ceil();
        n.clamp(1.0, 1.0e6) as u32
    }
}
