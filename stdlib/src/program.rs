//! The DDA pulse program: what the compiler produces and the executor feeds to a card.
//!
//! A program is plain data (serde). Its pulses are run-length encoded as the
//! card's own driver buffers them: a triple of signed pulse numbers (one per
//! card axis) and how many consecutive DDA cycles repeat it. Alongside it keeps
//! one record per move and the planned joint trajectory at every DDA instant,
//! so that plots and the simulator can compare plan and execution.

use crate::kinematics::Puma560;
use crate::robot::MotionLimits;
use serde::{Deserialize, Serialize};
use std::io::{self, Write};

mod binary;
mod from_pulses;
mod pretty;
mod stored;

pub use binary::{BINARY_MAGIC, BinaryError};
pub use pretty::to_writer_pretty as write_pretty_json;
pub use stored::StoredError;

/// Number of axes of the card (the PCL-832 has three).
pub const AXES: usize = 3;

/// Signed pulse numbers for one DDA cycle, indexed by card axis − 1.
pub type PulseTriple = [i32; AXES];

/// The card and axis settings the program was computed for.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Header {
    /// Card model, e.g. `pcl832`.
    pub card: String,
    /// The card's DDA time base, seconds (PCL-832: 0.511875 ms).
    pub tick_s: f64,
    /// The DDA period the script asked for, seconds.
    pub requested_period_s: f64,
    /// The period the card really runs: a whole number of ticks, seconds.
    pub period_s: f64,
    /// The DDA time word written to the card: `period_s = divisor × tick_s`.
    pub divisor: u32,
    /// Largest pulse magnitude the card accepts in one cycle (PCL-832: 4095).
    pub max_pulses_per_cycle: u32,
    /// The axes in use, in card-axis order.
    pub axes: Vec<AxisHeader>,
    /// Hash of the source the program was compiled from, if any.
    pub source_hash: Option<String>,
    /// The robot the program was planned for: its kinematics (with any `dh`
    /// overrides) and joint limits, so that plots and checks of a program
    /// read back from a file use what the compiler used. `None` in programs
    /// written before it was recorded.
    #[serde(default)]
    pub robot: Option<RobotRecord>,
}

/// The robot's kinematics and joint limits, as the compiler used them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RobotRecord {
    pub kinematics: Puma560,
    pub limits: MotionLimits,
}

/// One card axis and the joint it drives.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AxisHeader {
    /// Card axis, 1-based.
    pub axis: u8,
    /// Robot joint driven by it, 1-based.
    pub joint: u8,
    /// Gear ratio z between motor and joint.
    pub gear: f64,
    /// Encoder pulses per motor revolution R.
    pub encoder: u32,
    /// +1, or −1 when the axis counts against the joint (`invert`).
    pub sign: i8,
    /// Position-loop gain Kp written to the card, 0–63.
    pub gain: u8,
}

impl AxisHeader {
    /// Encoder pulses per radian of joint motion, with the axis sign: z·R/2π (eq. 29).
    pub fn pulses_per_rad(&self) -> f64 {
        f64::from(self.sign) * self.gear * f64::from(self.encoder) / std::f64::consts::TAU
    }
}

/// `repeat` consecutive DDA cycles with the same pulses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct PulseRun {
    pub pulses: PulseTriple,
    pub repeat: u32,
}

/// Which velocity profile a move used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ProfileKind {
    Cruise,
    TimeOptimal,
    ConstantEnergy,
    Speed,
    Goto,
    Wait,
}

impl ProfileKind {
    pub fn name(self) -> &'static str {
        match self {
            ProfileKind::Cruise => "cruise",
            ProfileKind::TimeOptimal => "time_optimal",
            ProfileKind::ConstantEnergy => "constant_energy",
            ProfileKind::Speed => "speed",
            ProfileKind::Goto => "goto",
            ProfileKind::Wait => "wait",
        }
    }
}

/// A change of dominant joint along a move (the joint that runs at its limit).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DominanceSwitch {
    /// Arc length where the switch happens, metres.
    pub lambda: f64,
    /// Joint dominant before, 1-based.
    pub from_joint: u8,
    /// Joint dominant after, 1-based.
    pub to_joint: u8,
}

/// What one move contributed to the program.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MoveRecord {
    pub profile: ProfileKind,
    /// First DDA cycle of the move (0-based, counted over the whole program).
    pub start_cycle: u64,
    /// DDA cycles the move takes.
    pub cycles: u64,
    /// Duration of the planned profile before rounding up to whole cycles, seconds.
    pub planned_duration_s: f64,
    /// Duration on the card: `cycles × period`, seconds.
    pub duration_s: f64,
    /// Sum of the move's pulses per card axis.
    pub net_pulses: [i64; AXES],
    /// Largest |pulses| in one cycle per card axis.
    pub peak_pulses_per_cycle: [u32; AXES],
    /// Largest |joint velocity| of the planned profile, joints 1–3, rad/s.
    pub peak_joint_velocity: [f64; 3],
    /// Largest |joint acceleration| of the planned profile, joints 1–3, rad/s².
    pub peak_joint_acceleration: [f64; 3],
    /// Where the dominant joint changes (path moves only).
    pub dominance_switches: Vec<DominanceSwitch>,
    /// `cruise` with acceleration limits: the peak |θ̈| per joint in the start
    /// and end transients (bounded by amax) and, apart, in the cruising part
    /// between them (not bounded by the paper's method, reported), rad/s².
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cruise_peaks: Option<CruisePeaks>,
    /// `constant_energy`: the kinetic energy held, joules (the one `max` chose,
    /// or the one given).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub energy_j: Option<f64>,
    /// Path moves: the speed bounds along the path, thinned for plots.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speed_bounds: Vec<SpeedBound>,
    /// Path moves with a blend tolerance: the corners blended and stopped,
    /// the largest deviation, and the programmed path for plots.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub blend: Option<crate::geometry::BlendReport>,
    /// The move was stopped before its end (a feed hold or a fault); its
    /// cycles and pulses are what was sent.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    pub cut_short: bool,
}

/// Peak joint accelerations of a cruise move, transients apart from cruising.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CruisePeaks {
    /// Largest |θ̈| per joint in the start and end transients, rad/s².
    pub transient_acceleration: [f64; 3],
    /// Largest |θ̈| per joint while cruising, rad/s².
    pub cruising_acceleration: [f64; 3],
    /// Arc lengths where the start transient ends and the end transient
    /// begins, metres: accelerations are bounded before the first and after
    /// the second (a finite difference counts in a transient when all its
    /// samples are).
    pub transients_m: [f64; 2],
}

/// The path speed the limits allow at one arc length of a move.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SpeedBound {
    /// Arc length, metres.
    pub lambda: f64,
    /// min over joints of θ̇max / |dθ/dλ|: the velocity-limit curve, m/s.
    pub velocity_limit: f64,
    /// The fastest speed from which the move can still stop at its end (and
    /// at every corner) within the acceleration limits, m/s; equal to
    /// `velocity_limit` without acceleration limits.
    pub feasible: f64,
}

/// The planned state at one DDA instant.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrajectorySample {
    /// Time from the start of the program, seconds.
    pub t: f64,
    /// Joint angles θ1–θ3, radians (the paper's frames).
    pub q: [f64; 3],
    /// Arc length along the current path, metres (`None` outside path moves).
    pub lambda: Option<f64>,
}

/// The version of the program format this build writes. Version 1 had no
/// `format` field and no setting changes; it reads as a version-2 program
/// without changes. Version 3 writes the cycle-0 state as `start` and the
/// trajectory only when asked; a file without one reads with the trajectory
/// the pulses command ([`PulseProgram::planned_from_pulses`]).
pub const FORMAT_VERSION: u32 = 3;

/// A card or robot setting that changes between two moves, from `cycle` on.
///
/// The header holds the settings of cycle 0; every later `card` or `robot`
/// block (or assignment) that changes something the card or a reader of the
/// program must know is recorded here, at the first cycle it applies to.
/// Changes only fall between moves, where the arm is at rest.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SettingChange {
    /// The first DDA cycle (0-based) that runs with the new setting.
    pub cycle: u64,
    #[serde(flatten)]
    pub setting: Setting,
}

/// What a [`SettingChange`] sets.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "setting", rename_all = "snake_case")]
pub enum Setting {
    /// The position-loop gain Kp of a card axis (1-based), written to the card.
    Gain { axis: u8, gain: u8 },
    /// A new DDA period: the time word written to the card, and the period it gives.
    Dda {
        divisor: u32,
        period_s: f64,
        requested_period_s: f64,
    },
    /// A new cap on |pulses| per cycle (checked by the compiler, recorded for readers).
    MaxPulses { max: u32 },
    /// New joint velocity/acceleration limits for the moves that follow.
    Limits { limits: MotionLimits },
}

/// A whole compiled program. It is (de)serialised as its stored form
/// ([`stored`]): with its trajectory, and read from any older version.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(try_from = "stored::Stored")]
pub struct PulseProgram {
    /// The version of the file it was read from; [`FORMAT_VERSION`] when
    /// compiled by this build (a writer always writes the newest).
    pub format: u32,
    pub header: Header,
    pub runs: Vec<PulseRun>,
    pub moves: Vec<MoveRecord>,
    /// Settings that change after cycle 0, in cycle order.
    pub changes: Vec<SettingChange>,
    /// Planned state at cycle 0 and at the end of every cycle: never empty.
    pub trajectory: Vec<TrajectorySample>,
}

/// [`PulseProgram::push_cycle`] on the runs alone, while the trajectory is
/// written elsewhere.
pub(crate) fn push_cycle_to(runs: &mut Vec<PulseRun>, pulses: PulseTriple) {
    match runs.last_mut() {
        Some(run) if run.pulses == pulses && run.repeat < u32::MAX => run.repeat += 1,
        _ => runs.push(PulseRun { pulses, repeat: 1 }),
    }
}

impl Serialize for PulseProgram {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.written(true).serialize(s)
    }
}

impl PulseProgram {
    pub fn new(header: Header, start: TrajectorySample) -> Self {
        PulseProgram {
            format: FORMAT_VERSION,
            header,
            runs: Vec::new(),
            moves: Vec::new(),
            changes: Vec::new(),
            trajectory: vec![start],
        }
    }

    /// The DDA period that `cycle` runs with, seconds.
    pub fn period_at(&self, cycle: u64) -> f64 {
        self.changes
            .iter()
            .take_while(|c| c.cycle <= cycle)
            .fold(self.header.period_s, |p, c| match c.setting {
                Setting::Dda { period_s, .. } => period_s,
                _ => p,
            })
    }

    /// The DDA time word that `cycle` runs with.
    pub fn divisor_at(&self, cycle: u64) -> u32 {
        self.changes
            .iter()
            .take_while(|c| c.cycle <= cycle)
            .fold(self.header.divisor, |d, c| match c.setting {
                Setting::Dda { divisor, .. } => divisor,
                _ => d,
            })
    }

    /// Every DDA time word the program uses (the header's and the changes').
    pub fn divisors(&self) -> impl Iterator<Item = u32> + '_ {
        std::iter::once(self.header.divisor).chain(self.changes.iter().filter_map(|c| {
            match c.setting {
                Setting::Dda { divisor, .. } => Some(divisor),
                _ => None,
            }
        }))
    }

    /// Every gain written to `axis` (the header's and the changes').
    pub fn gains(&self) -> impl Iterator<Item = (u8, u8)> + '_ {
        let initial = self.header.axes.iter().map(|a| (a.axis, a.gain));
        initial.chain(self.changes.iter().filter_map(|c| match c.setting {
            Setting::Gain { axis, gain } => Some((axis, gain)),
            _ => None,
        }))
    }

    /// Appends one cycle's pulses, extending the last run when it repeats.
    pub fn push_cycle(&mut self, pulses: PulseTriple) {
        push_cycle_to(&mut self.runs, pulses);
    }

    /// Appends `n` cycles of the same pulses as runs (a long wait costs one run, not `n` cycles).
    pub fn push_cycles(&mut self, pulses: PulseTriple, mut n: u64) {
        if n == 0 {
            return;
        }
        self.push_cycle(pulses);
        n -= 1;
        while n > 0 {
            let run = self.runs.last_mut().expect("just pushed");
            let room = u64::from(u32::MAX - run.repeat);
            let add = n.min(room);
            run.repeat += add as u32;
            n -= add;
            if n > 0 {
                self.runs.push(PulseRun { pulses, repeat: 0 });
            }
        }
    }

    /// Total number of DDA cycles.
    pub fn cycles(&self) -> u64 {
        self.runs.iter().map(|r| u64::from(r.repeat)).sum()
    }

    /// The cycles `range` as a program of their own: the settings in force
    /// at its start in the header, its moves and changes rebased to cycle 0,
    /// its trajectory from the sample before its first cycle (for the
    /// plots and the file of one REPL statement).
    pub fn slice(&self, range: std::ops::Range<u64>) -> PulseProgram {
        let end = range.end.min(self.cycles());
        let start = range.start.min(end);
        let mut header = self.header.clone();
        header.period_s = self.period_at(start);
        header.divisor = self.divisor_at(start);
        for c in self.changes.iter().take_while(|c| c.cycle <= start) {
            match &c.setting {
                Setting::Gain { axis, gain } => {
                    if let Some(a) = header.axes.iter_mut().find(|a| a.axis == *axis) {
                        a.gain = *gain;
                    }
                }
                Setting::Dda {
                    requested_period_s, ..
                } => header.requested_period_s = *requested_period_s,
                Setting::MaxPulses { max } => header.max_pulses_per_cycle = *max,
                Setting::Limits { limits } => {
                    if let Some(r) = header.robot.as_mut() {
                        r.limits = *limits;
                    }
                }
            }
        }
        let mut out = PulseProgram::new(header, self.trajectory[start as usize]);
        let skip = usize::try_from(start).unwrap_or(usize::MAX);
        for p in self.pulses().skip(skip).take((end - start) as usize) {
            out.push_cycle(p);
        }
        out.trajectory = self.trajectory[start as usize..=end as usize].to_vec();
        out.moves = self
            .moves
            .iter()
            .filter(|m| m.start_cycle >= start && m.start_cycle < end)
            .map(|m| MoveRecord {
                start_cycle: m.start_cycle - start,
                ..m.clone()
            })
            .collect();
        out.changes = self
            .changes
            .iter()
            .filter(|c| c.cycle > start && c.cycle <= end)
            .map(|c| SettingChange {
                cycle: c.cycle - start,
                ..c.clone()
            })
            .collect();
        out
    }

    /// Time of the last planned sample, seconds: where the next move starts.
    pub fn end_time(&self) -> f64 {
        self.trajectory.last().map_or(0.0, |s| s.t)
    }

    /// Total duration on the card, seconds (each cycle at its own period).
    pub fn duration_s(&self) -> f64 {
        let mut t = 0.0;
        let mut from = 0;
        let mut period = self.header.period_s;
        let end = self.cycles();
        for c in &self.changes {
            if let Setting::Dda { period_s, .. } = c.setting {
                let to = c.cycle.min(end);
                t += to.saturating_sub(from) as f64 * period;
                from = from.max(to);
                period = period_s;
            }
        }
        t + end.saturating_sub(from) as f64 * period
    }

    /// Pulses cycle by cycle (the run-length encoding expanded lazily).
    pub fn pulses(&self) -> impl Iterator<Item = PulseTriple> + '_ {
        self.runs
            .iter()
            .flat_map(|r| std::iter::repeat_n(r.pulses, r.repeat as usize))
    }

    /// Sum of all pulses per card axis.
    pub fn net_pulses(&self) -> [i64; AXES] {
        let mut net = [0i64; AXES];
        for run in &self.runs {
            for (n, p) in net.iter_mut().zip(run.pulses) {
                *n += i64::from(p) * i64::from(run.repeat);
            }
        }
        net
    }

    /// Largest |pulses| in one cycle per card axis.
    pub fn peak_pulses_per_cycle(&self) -> [u32; AXES] {
        let mut peak = [0u32; AXES];
        for run in &self.runs {
            for (m, p) in peak.iter_mut().zip(run.pulses) {
                *m = (*m).max(p.unsigned_abs());
            }
        }
        peak
    }

    /// The program as pretty JSON, with its trajectory (a convenience for
    /// small programs: [`PulseProgram::write_json`] streams).
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a pulse program always serialises")
    }

    /// Streams the program as pretty JSON into `w` (buffered by the caller),
    /// the trajectory only `with_trajectory`.
    pub fn write_json(&self, w: impl Write, with_trajectory: bool) -> io::Result<()> {
        write_pretty_json(w, &self.written(with_trajectory))
    }

    /// The stored form, to embed in a larger JSON document (as `pmo compile`
    /// puts it beside its summary).
    pub fn stored(&self, with_trajectory: bool) -> impl Serialize + '_ {
        self.written(with_trajectory)
    }

    /// Reads a program of this build's [`FORMAT_VERSION`] or older; a newer
    /// one is refused rather than half understood.
    pub fn from_json(text: &str) -> Result<Self, serde_json::Error> {
        serde_json::from_str(text)
    }

    /// [`PulseProgram::from_json`] from a reader, without holding the text.
    pub fn read_json(r: impl io::Read) -> Result<Self, serde_json::Error> {
        serde_json::from_reader(r)
    }

    /// One row per DDA cycle: cycle, end time, pulses per axis, planned θ1–θ3 at the end of the cycle.
    pub fn to_csv(&self) -> String {
        let mut out = Vec::new();
        self.write_csv(&mut out)
            .expect("writing into memory cannot fail");
        String::from_utf8(out).expect("the CSV is ASCII")
    }

    /// [`PulseProgram::to_csv`] streamed into `w` (buffered by the caller).
    pub fn write_csv(&self, mut w: impl Write) -> io::Result<()> {
        w.write_all(b"cycle,t_s,pulses_1,pulses_2,pulses_3,theta1_rad,theta2_rad,theta3_rad\n")?;
        for (j, (p, s)) in self
            .pulses()
            .zip(self.trajectory.iter().skip(1))
            .enumerate()
        {
            writeln!(
                w,
                "{},{:.6},{},{},{},{:.9},{:.9},{:.9}",
                j + 1,
                s.t,
                p[0],
                p[1],
                p[2],
                s.q[0],
                s.q[1],
                s.q[2]
            )?;
        }
        Ok(())
    }
}
