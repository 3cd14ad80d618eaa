//! The summary of a compiled program (DESIGN.md §5): the text `pmo run`
//! prints and the JSON of `pmo compile --format json` and `pmo run --json`.
//!
//! The text is for a person at a terminal, so long lists are cut short (a
//! path with many dominance switches gets a count and the first few); the
//! JSON is for tools and keeps everything.

use pmo_stdlib::geometry::{BlendReport, StopReason, StoppedCorner};
use pmo_stdlib::program::{AXES, CruisePeaks, MoveRecord, PulseProgram};
use pmo_stdlib::robot::MotionLimits;
use serde::Serialize;
use std::fmt::Write as _;

/// How many dominance switches the text lists before "… and N more".
pub(crate) const SWITCHES_LISTED: usize = 3;
/// How many corners that still stop the text lists before "… and N more".
pub(crate) const STOPS_LISTED: usize = 3;

/// The figures people look at, and the JSON summary of `pmo compile`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Program time: cycles × DDA period, s.
    pub duration_s: f64,
    /// DDA cycles in the program.
    pub cycles: u64,
    /// The DDA period asked for and the one the card makes.
    pub dda: DdaSummary,
    /// Per card axis in use: net and peak pulses.
    pub axes: Vec<AxisSummary>,
    /// Per move, in order.
    pub moves: Vec<MoveSummary>,
    /// The joint limits the program was planned for (absent in programs
    /// written before the header recorded them).
    #[serde(skip)]
    pub limits: Option<MotionLimits>,
}

/// The DDA period of a program.
#[derive(Debug, Clone, Serialize)]
pub struct DdaSummary {
    /// Asked for by the script, s.
    pub requested_s: f64,
    /// What the card makes of it (divisor × tick), s.
    pub period_s: f64,
    /// The DDA time word written to the card.
    pub divisor: u32,
}

/// The pulses of one card axis over a program.
#[derive(Debug, Clone, Serialize)]
pub struct AxisSummary {
    /// Card axis, 1–3.
    pub axis: u8,
    /// The robot joint it drives, 1–3.
    pub joint: u8,
    /// Sum of the signed pulse numbers: where the joint ends, pulses.
    pub net_pulses: i64,
    /// Largest |pulse number| in one DDA cycle (at most the card block's `max_pulses`).
    pub max_pulses_per_cycle: u32,
}

/// One move of a program.
#[derive(Debug, Clone, Serialize)]
pub struct MoveSummary {
    /// Its profile (`cruise`, `time_optimal`, `constant_energy`, `speed`).
    pub profile: &'static str,
    /// Its time, s.
    pub duration_s: f64,
    /// Its DDA cycles.
    pub cycles: u64,
    /// Net pulses per card axis.
    pub net_pulses: [i64; AXES],
    /// (λ in metres, from joint, to joint) for every change of dominant joint.
    pub dominance_switches: Vec<(f64, u8, u8)>,
    /// Peak |θ̇| and |θ̈| of joints 1–3 at the DDA samples (rad/s, rad/s²).
    pub peak_joint_velocity: [f64; 3],
    /// Peak |θ̈| of joints 1–3, rad/s².
    pub peak_joint_acceleration: [f64; 3],
    /// `cruise` with acceleration limits: the transients' peak |θ̈| per joint
    /// (bounded by amax) apart from the cruising part's (not bounded by the
    /// paper's method), rad/s².
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cruise_peaks: Option<CruisePeaks>,
    /// `constant_energy`: the kinetic energy held, J.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub energy_j: Option<f64>,
    /// A path move that blends its corners (tolerance > 0): how many it
    /// passed and where it still stops.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub blend: Option<BlendSummary>,
}

/// The corners of one blended move: the program's [`BlendReport`] without
/// the sampled programmed path (which is in the program, for plots).
#[derive(Debug, Clone, Serialize)]
pub struct BlendSummary {
    /// The tolerance the move was blended with, m.
    pub tolerance: f64,
    /// Corners passed without stopping.
    pub blended: usize,
    /// Corners that still stop (a reversal, or too sharp to blend within
    /// the tolerance and the neighbouring segments), in path order.
    pub stopped: Vec<StoppedCorner>,
    /// The largest distance of the blended path from the programmed one, m.
    pub max_deviation: f64,
}

impl BlendSummary {
    fn of(b: &BlendReport) -> Self {
        BlendSummary {
            tolerance: b.tolerance,
            blended: b.blended,
            stopped: b.stopped.clone(),
            max_deviation: b.max_deviation,
        }
    }
}

impl MoveSummary {
    fn of(m: &MoveRecord) -> Self {
        MoveSummary {
            profile: m.profile.name(),
            duration_s: m.duration_s,
            cycles: m.cycles,
            net_pulses: m.net_pulses,
            dominance_switches: m
                .dominance_switches
                .iter()
                .map(|s| (s.lambda, s.from_joint, s.to_joint))
                .collect(),
            peak_joint_velocity: m.peak_joint_velocity,
            peak_joint_acceleration: m.peak_joint_acceleration,
            cruise_peaks: m.cruise_peaks,
            energy_j: m.energy_j,
            blend: m.blend.as_ref().map(BlendSummary::of),
        }
    }

    /// Joints (0-based) the move turns, the ones its peaks are printed for.
    /// A joint held still can wobble by the last bit of its angle from one
    /// inverse kinematics to the next (1e-14 rad/s): that is not motion.
    fn moving_joints(&self) -> Vec<usize> {
        (0..3)
            .filter(|&j| self.peak_joint_velocity[j] > STILL_RAD_PER_S)
            .collect()
    }
}

/// Joint speeds below this are rounding, not motion, rad/s.
const STILL_RAD_PER_S: f64 = 1e-9;

impl Summary {
    /// The summary of program `p`.
    pub fn of(p: &PulseProgram) -> Self {
        let net = p.net_pulses();
        let peak = p.peak_pulses_per_cycle();
        Summary {
            duration_s: p.duration_s(),
            cycles: p.cycles(),
            dda: DdaSummary {
                requested_s: p.header.requested_period_s,
                period_s: p.header.period_s,
                divisor: p.header.divisor,
            },
            axes: p
                .header
                .axes
                .iter()
                .map(|a| {
                    let i = usize::from(a.axis.saturating_sub(1)).min(AXES - 1);
                    AxisSummary {
                        axis: a.axis,
                        joint: a.joint,
                        net_pulses: net[i],
                        max_pulses_per_cycle: peak[i],
                    }
                })
                .collect(),
            moves: p.moves.iter().map(MoveSummary::of).collect(),
            limits: p.header.robot.as_ref().map(|r| r.limits),
        }
    }

    /// The plain-text summary `pmo run` prints.
    pub fn to_text(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(s, "total time   {:.3} s", self.duration_s);
        let _ = writeln!(s, "DDA cycles   {}", self.cycles);
        let _ = writeln!(
            s,
            "DDA period   {:.4} ms real ({} ticks), {:.4} ms requested",
            self.dda.period_s * 1e3,
            self.dda.divisor,
            self.dda.requested_s * 1e3
        );
        for a in &self.axes {
            let _ = writeln!(
                s,
                "axis {} (joint {})  net {} pulses, peak {} pulses/cycle",
                a.axis, a.joint, a.net_pulses, a.max_pulses_per_cycle
            );
        }
        for (i, m) in self.moves.iter().enumerate() {
            let _ = write!(
                s,
                "move {:<2} {:<15} {:>8.3} s {:>6} cycles",
                i + 1,
                m.profile,
                m.duration_s,
                m.cycles
            );
            if let Some(e) = m.energy_j {
                let _ = write!(s, "  energy {} J", significant(e, 4));
            }
            s.push('\n');
            let moving = m.moving_joints();
            if !moving.is_empty() {
                let _ = writeln!(
                    s,
                    "         peak velocity {}; peak acceleration {}",
                    per_joint(&moving, &m.peak_joint_velocity, 3, " rad/s"),
                    per_joint(&moving, &m.peak_joint_acceleration, 3, " rad/s²")
                );
                if let Some(c) = &m.cruise_peaks {
                    s.push_str(&self.cruise_lines(&moving, c));
                }
            }
            if let Some(line) = switches_line(&m.dominance_switches) {
                let _ = writeln!(s, "         {line}");
            }
            if let Some(b) = &m.blend {
                let _ = writeln!(s, "         {}", corners_line(b));
            }
        }
        s
    }

    /// The cruise move's transients (within amax) apart from its cruising
    /// part (where the paper's method leaves acceleration unbounded).
    fn cruise_lines(&self, moving: &[usize], c: &CruisePeaks) -> String {
        let amax = self.limits.map(|l| {
            let each: Vec<String> = moving
                .iter()
                .map(|&j| l.amax[j].map_or("none".into(), |a| a.to_string()))
                .collect();
            format!(" (amax {} rad/s²)", each.join(", "))
        });
        format!(
            "         transients peak acceleration {} rad/s²{}\n\
             \x20        cruising   peak acceleration {} rad/s² (not bounded by the cruise method)\n",
            per_joint(moving, &c.transient_acceleration, 3, ""),
            amax.unwrap_or_default(),
            per_joint(moving, &c.cruising_acceleration, 3, ""),
        )
    }
}

/// "θ2 0.500 rad/s, θ3 0.494 rad/s" for the given joints.
fn per_joint(joints: &[usize], v: &[f64; 3], decimals: usize, unit: &str) -> String {
    joints
        .iter()
        .map(|&j| format!("θ{} {:.decimals$}{unit}", j + 1, v[j]))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The dominance switches of one move on one line: all of them when few,
/// else the count, the first [`SWITCHES_LISTED`] and how many more.
fn switches_line(switches: &[(f64, u8, u8)]) -> Option<String> {
    let listed: Vec<String> = switches
        .iter()
        .take(SWITCHES_LISTED)
        .enumerate()
        .map(|(i, (lambda, from, to))| {
            let at = if i == 0 { "at λ = " } else { "at " };
            format!("{from} → {to} {at}{:.1} mm", lambda * 1e3)
        })
        .collect();
    let times = match switches.len() {
        0 => return None,
        1 => "once".to_string(),
        n => format!("{n} times"),
    };
    let mut line = format!("dominant joint switches {times}: {}", listed.join(", "));
    let more = switches.len().saturating_sub(SWITCHES_LISTED);
    if more > 0 {
        let _ = write!(line, ", … and {more} more (the JSON summary lists all)");
    }
    Some(line)
}

/// A blended move's corners on one line: how many were blended and
/// stopped, the first [`STOPS_LISTED`] stops with their reasons and how
/// many more, the largest deviation and the tolerance.
fn corners_line(b: &BlendSummary) -> String {
    let tolerance = format!("tolerance {} mm", short_mm(b.tolerance));
    if b.blended == 0 && b.stopped.is_empty() {
        return format!("corners      none on this path ({tolerance})");
    }
    let listed: Vec<String> = b
        .stopped
        .iter()
        .take(STOPS_LISTED)
        .enumerate()
        .map(|(i, c)| {
            let why = match c.reason {
                StopReason::Reversal => "reversal",
                StopReason::TooSharp => "too sharp",
            };
            let at = if i == 0 { "at λ = " } else { "at " };
            format!("{why} {at}{:.1} mm", c.lambda * 1e3)
        })
        .collect();
    let more = b.stopped.len().saturating_sub(STOPS_LISTED);
    let stops = match b.stopped.len() {
        0 => "none stopped".to_string(),
        n if more > 0 => format!("{n} stopped ({}, … and {more} more)", listed.join(", ")),
        n => format!("{n} stopped ({})", listed.join(", ")),
    };
    format!(
        "corners      {} blended, {stops}, max deviation {:.3} mm ({tolerance})",
        b.blended,
        b.max_deviation * 1e3
    )
}

/// A length in mm without trailing zeros: 0.5, 1, 0.125.
fn short_mm(m: f64) -> String {
    let s = format!("{:.4}", m * 1e3);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    s.to_string()
}

/// `v` to `digits` significant digits: 0.1089, 2.000, 12.35 (energies
/// here and in the plots' legends).
pub(crate) fn significant(v: f64, digits: i32) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let magnitude = v.abs().log10().floor() as i32;
    let decimals = (digits - 1 - magnitude).max(0) as usize;
    format!("{v:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cruise_move(switches: usize) -> MoveSummary {
        MoveSummary {
            profile: "cruise",
            duration_s: 4.691,
            cycles: 316,
            net_pulses: [0, 13957, -3100],
            dominance_switches: (0..switches)
                .map(|i| (0.1 + 0.01 * i as f64, 2 + (i % 2) as u8, 3 - (i % 2) as u8))
                .collect(),
            peak_joint_velocity: [0.0, 0.499, 0.499],
            peak_joint_acceleration: [0.0, 2.22, 4.435],
            cruise_peaks: None,
            energy_j: None,
            blend: None,
        }
    }

    fn summary(moves: Vec<MoveSummary>, limits: Option<MotionLimits>) -> Summary {
        Summary {
            duration_s: 1.0,
            cycles: 67,
            dda: DdaSummary {
                requested_s: 0.015,
                period_s: 0.0148444,
                divisor: 29,
            },
            axes: Vec::new(),
            moves,
            limits,
        }
    }

    #[test]
    fn a_few_switches_are_all_listed_with_their_count() {
        let text = summary(vec![cruise_move(3)], None).to_text();
        assert!(
            text.contains(
                "dominant joint switches 3 times: 2 → 3 at λ = 100.0 mm, 3 → 2 at 110.0 mm, \
                 2 → 3 at 120.0 mm\n"
            ),
            "{text}"
        );
        let one = summary(vec![cruise_move(1)], None).to_text();
        assert!(
            one.contains("dominant joint switches once: 2 → 3 at λ = 100.0 mm\n"),
            "{one}"
        );
        assert!(
            !summary(vec![cruise_move(0)], None)
                .to_text()
                .contains("dominant")
        );
    }

    #[test]
    fn many_switches_are_counted_and_cut_short_in_the_text() {
        let s = summary(vec![cruise_move(40)], None);
        let text = s.to_text();
        let line = text.lines().find(|l| l.contains("dominant")).unwrap();
        assert!(line.contains("switches 40 times"), "{line}");
        assert!(line.contains("at 120.0 mm, … and 37 more"), "{line}");
        assert!(!line.contains("130.0 mm"), "{line}");
        assert_eq!(text.lines().filter(|l| l.contains("dominant")).count(), 1);
        // The JSON keeps every one of them.
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(
            json["moves"][0]["dominance_switches"]
                .as_array()
                .unwrap()
                .len(),
            40
        );
    }

    #[test]
    fn constant_energy_gives_the_energy_held() {
        let mut m = cruise_move(0);
        m.profile = "constant_energy";
        m.energy_j = Some(0.108_934);
        let s = summary(vec![m], None);
        let text = s.to_text();
        let line = text.lines().find(|l| l.starts_with("move 1")).unwrap();
        assert!(line.ends_with("cycles  energy 0.1089 J"), "{line}");
        let json = serde_json::to_value(&s).unwrap();
        assert_eq!(json["moves"][0]["energy_j"], 0.108_934);
        // Other moves carry no energy key at all.
        let json = serde_json::to_value(summary(vec![cruise_move(0)], None)).unwrap();
        assert!(json["moves"][0].get("energy_j").is_none());
    }

    #[test]
    fn cruise_transients_are_reported_apart_from_cruising() {
        let mut m = cruise_move(0);
        m.cruise_peaks = Some(CruisePeaks {
            transient_acceleration: [0.0, 0.998, 1.0],
            cruising_acceleration: [0.0, 0.24, 0.58],
            transients_m: [0.1, 0.7],
        });
        let limits = MotionLimits {
            vmax: [0.5; 3],
            amax: [None, Some(1.0), Some(1.0)],
        };
        let s = summary(vec![m], Some(limits));
        let text = s.to_text();
        assert!(
            text.contains(
                "transients peak acceleration θ2 0.998, θ3 1.000 rad/s² (amax 1, 1 rad/s²)\n"
            ),
            "{text}"
        );
        assert!(
            text.contains(
                "cruising   peak acceleration θ2 0.240, θ3 0.580 rad/s² \
                 (not bounded by the cruise method)\n"
            ),
            "{text}"
        );
        let json = serde_json::to_value(&s).unwrap();
        let peaks = &json["moves"][0]["cruise_peaks"];
        assert_eq!(peaks["transient_acceleration"][2], 1.0);
        assert_eq!(peaks["cruising_acceleration"][2], 0.58);
    }

    fn stop(lambda: f64, reason: StopReason) -> StoppedCorner {
        StoppedCorner {
            lambda,
            angle: 3.0,
            reason,
        }
    }

    #[test]
    fn a_blended_move_gives_its_corners_and_deviation() {
        let mut m = cruise_move(0);
        m.profile = "time_optimal";
        m.blend = Some(BlendSummary {
            tolerance: 0.0005,
            blended: 12,
            stopped: vec![stop(0.25, StopReason::Reversal)],
            max_deviation: 0.000_498,
        });
        let s = summary(vec![m], None);
        let text = s.to_text();
        assert!(
            text.contains(
                "\n         corners      12 blended, 1 stopped (reversal at λ = 250.0 mm), \
                 max deviation 0.498 mm (tolerance 0.5 mm)\n"
            ),
            "{text}"
        );
        let json = serde_json::to_value(&s).unwrap();
        let b = &json["moves"][0]["blend"];
        assert_eq!(b["blended"], 12);
        assert_eq!(b["tolerance"], 0.0005);
        assert_eq!(b["stopped"][0]["reason"], "reversal");
        assert_eq!(b["stopped"][0]["lambda"], 0.25);
        assert!(b.get("programmed").is_none(), "{b}");
        // A move without blending has no key and no line.
        let plain = summary(vec![cruise_move(0)], None);
        assert!(!plain.to_text().contains("corners"));
        let json = serde_json::to_value(plain).unwrap();
        assert!(json["moves"][0].get("blend").is_none());
    }

    #[test]
    fn many_stops_are_counted_and_cut_short_in_the_text() {
        let mut m = cruise_move(0);
        m.blend = Some(BlendSummary {
            tolerance: 0.001,
            blended: 3,
            stopped: (0..5)
                .map(|i| stop(0.1 * (i + 1) as f64, StopReason::TooSharp))
                .collect(),
            max_deviation: 0.000_9,
        });
        let text = summary(vec![m.clone()], None).to_text();
        let line = text.lines().find(|l| l.contains("corners")).unwrap();
        assert_eq!(
            line.trim(),
            "corners      3 blended, 5 stopped (too sharp at λ = 100.0 mm, too sharp at 200.0 mm, \
             too sharp at 300.0 mm, … and 2 more), max deviation 0.900 mm (tolerance 1 mm)"
        );
        m.blend = Some(BlendSummary {
            tolerance: 0.0001,
            blended: 499,
            stopped: Vec::new(),
            max_deviation: 0.000_1,
        });
        let text = summary(vec![m.clone()], None).to_text();
        assert!(
            text.contains(
                "corners      499 blended, none stopped, max deviation 0.100 mm (tolerance 0.1 mm)"
            ),
            "{text}"
        );
        m.blend = Some(BlendSummary {
            tolerance: 0.0005,
            blended: 0,
            stopped: Vec::new(),
            max_deviation: 0.0,
        });
        let text = summary(vec![m], None).to_text();
        assert!(
            text.contains("corners      none on this path (tolerance 0.5 mm)"),
            "{text}"
        );
    }

    #[test]
    fn significant_digits() {
        assert_eq!(significant(0.108_934, 4), "0.1089");
        assert_eq!(significant(2.0, 4), "2.000");
        assert_eq!(significant(12.345_6, 4), "12.35");
        assert_eq!(significant(1234.5, 4), "1234");
    }
}
