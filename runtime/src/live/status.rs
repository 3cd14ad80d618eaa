//! `:status` and `:card`: where the robot and the card are, and the settings in force.

use std::fmt;

use pmo_stdlib::robot::Choice;
use serde::Serialize;

use super::CardStatus;
use crate::engine::MotionState;

/// Where the robot and the card are.
#[derive(Debug, Clone, Serialize)]
pub struct Status {
    /// Joint angles θ1–θ3 where the compiler stands (home before any motion), rad.
    pub joints: [f64; 3],
    /// The wrist centre there, metres (x, y, z).
    pub wrist: [f64; 3],
    /// Program cycles sent to the card so far.
    pub cycles_sent: u64,
    /// Gain per card axis in use, as the script has set it.
    pub gains: Vec<(u8, u8)>,
    /// The DDA period the settings give, s.
    pub dda_period_s: f64,
    /// The card, once a motion opened it.
    pub card: Option<CardStatus>,
}

impl Status {
    pub(super) fn of(s: &MotionState, card: Option<CardStatus>, cycles_sent: u64) -> Self {
        let joints = s.compiler.as_ref().map_or(s.robot.home, |c| c.position());
        let w = s.robot.kinematics.wrist_centre(&joints);
        let period = pmo_stdlib::dda::DdaClock::new(s.card.tick, s.card.requested_period)
            .map_or(s.card.requested_period, |c| c.period);
        Status {
            joints,
            wrist: [w.x, w.y, w.z],
            cycles_sent,
            gains: s.card.axes.iter().map(|a| (a.axis, a.gain)).collect(),
            dda_period_s: period,
            card,
        }
    }
}

fn degrees(q: &[f64; 3]) -> String {
    format!(
        "({:.3}°, {:.3}°, {:.3}°)",
        q[0].to_degrees(),
        q[1].to_degrees(),
        q[2].to_degrees()
    )
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "joints       θ = {}", degrees(&self.joints))?;
        writeln!(
            f,
            "wrist        ({:.3} mm, {:.3} mm, {:.3} mm)",
            self.wrist[0] * 1e3,
            self.wrist[1] * 1e3,
            self.wrist[2] * 1e3
        )?;
        let gains: Vec<String> = self
            .gains
            .iter()
            .map(|(a, g)| format!("axis {a}: {g}"))
            .collect();
        writeln!(f, "gains        {}", gains.join(", "))?;
        writeln!(f, "DDA period   {:.4} ms", self.dda_period_s * 1e3)?;
        writeln!(f, "cycles sent  {}", self.cycles_sent)?;
        match &self.card {
            None => writeln!(f, "card         not opened yet (no motion so far)"),
            Some(c) => {
                let counters: Vec<String> = c
                    .error_counters
                    .iter()
                    .map(|(a, e)| format!("axis {a}: {e}"))
                    .collect();
                writeln!(f, "error        {} pulses", counters.join(", "))?;
                let overflow: Vec<String> = c
                    .axes
                    .iter()
                    .filter(|(_, s)| s.overflow)
                    .map(|(a, _)| a.to_string())
                    .collect();
                let running = c.axes.iter().any(|(_, s)| s.dda_running);
                writeln!(
                    f,
                    "card         {}, DDA {}{}",
                    if c.configured { "configured" } else { "reset" },
                    if running { "running" } else { "stopped" },
                    if overflow.is_empty() {
                        String::new()
                    } else {
                        format!(", counter overflow on axis {}", overflow.join(", "))
                    }
                )?;
                if let Some(q) = c.joint_angles {
                    writeln!(f, "arm          θ = {} (simulated)", degrees(&q))?;
                }
                Ok(())
            }
        }
    }
}

/// The card and robot settings in force.
#[derive(Debug, Clone, Serialize)]
pub struct Settings {
    /// The card model (`pcl832`).
    pub card: String,
    /// The DDA period the script asked for, s.
    pub dda_requested_s: f64,
    /// The DDA period the card makes of it (a whole number of its ticks), s.
    pub dda_period_s: f64,
    /// The card's I/O base address.
    pub base: u16,
    /// Largest pulse number per axis and DDA cycle.
    pub max_pulses_per_cycle: u32,
    /// The card axes in use: joint, gear, encoder, gain, direction.
    pub axes: Vec<pmo_stdlib::program::AxisHeader>,
    /// Velocity limit of joints 1–3, rad/s.
    pub vmax: [f64; 3],
    /// Acceleration limit of joints 1–3, rad/s² (`None`: no limit).
    pub amax: [Option<f64>; 3],
    /// Sampling step along paths (`resolution`), m.
    pub resolution_m: f64,
    /// Elbow choice (`upper`, `lower` or `auto`).
    pub elbow: String,
    /// Arm choice (`left`, `right` or `auto`).
    pub arm: String,
}

impl Settings {
    pub(super) fn of(s: &MotionState) -> Self {
        Settings {
            card: s.card.model.clone(),
            dda_requested_s: s.card.requested_period,
            dda_period_s: pmo_stdlib::dda::DdaClock::new(s.card.tick, s.card.requested_period)
                .map_or(s.card.requested_period, |c| c.period),
            base: s.base,
            max_pulses_per_cycle: s.card.max_pulses_per_cycle,
            axes: s.card.axes.clone(),
            vmax: s.robot.limits.vmax,
            amax: s.robot.limits.amax,
            resolution_m: s.robot.resolution,
            elbow: match s.robot.elbow {
                Choice::Auto => "auto".into(),
                Choice::Fixed(e) => format!("{e:?}").to_lowercase(),
            },
            arm: match s.robot.arm {
                Choice::Auto => "auto".into(),
                Choice::Fixed(a) => format!("{a:?}").to_lowercase(),
            },
        }
    }
}

impl fmt::Display for Settings {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "card {} {{", self.card)?;
        writeln!(
            f,
            "    dda {:.4} ms;   // runs {:.6} ms",
            self.dda_requested_s * 1e3,
            self.dda_period_s * 1e3
        )?;
        writeln!(f, "    base {:#x};", self.base)?;
        writeln!(f, "    max_pulses {};", self.max_pulses_per_cycle)?;
        for a in &self.axes {
            writeln!(
                f,
                "    axis {} {{ joint {}; gear {}; encoder {}; gain {};{} }}",
                a.axis,
                a.joint,
                a.gear,
                a.encoder,
                a.gain,
                if a.sign < 0 { " invert;" } else { "" }
            )?;
        }
        writeln!(f, "}}")?;
        writeln!(f, "robot puma560 {{")?;
        writeln!(f, "    elbow {}; arm {};", self.elbow, self.arm)?;
        writeln!(f, "    resolution {} mm;", self.resolution_m * 1e3)?;
        for j in 0..3 {
            let amax = self.amax[j]
                .map(|a| format!(" amax {:.4} deg/s^2;", a.to_degrees()))
                .unwrap_or_default();
            writeln!(
                f,
                "    joint {} {{ vmax {:.4} deg/s;{amax} }}",
                j + 1,
                self.vmax[j].to_degrees()
            )?;
        }
        writeln!(f, "}}")
    }
}
