//! From moves to a pulse program: the state a script's motion statements act on.
//!
//! A [`MotionCompiler`] holds where the robot is, the DDA clock and the pulse
//! counts so far. Each move is planned, sampled at the DDA cycles and turned
//! into pulses on copies of that state; only when all of it succeeded is it
//! appended to the program, so a failed statement (at the REPL, say) leaves
//! the compiler exactly as it was.

use crate::dda::{self, CycleSamples, DdaClock};
use crate::dynamics::Puma560Dynamics;
use crate::error::Located;
use crate::geometry::{self, BlendReport, Path, Point};
use crate::joint_path::{self, JointPath};
use crate::profile::{self, Excess, PlannedMove, Profile, ProfileError, Timing, goto, retime};
use crate::program::{
    AxisHeader, CruisePeaks, DominanceSwitch, Header, MoveRecord, ProfileKind, PulseProgram,
    RobotRecord, SpeedBound, TrajectorySample,
};
use crate::pulses::PulseEncoder;
use crate::robot::{MotionLimits, Robot};

mod cut;
mod settings;
pub use settings::{COUNTS_PULSES, FIXES_POSE, FixedSetting, fixed_difference};

/// The card settings a `card` block gives.
#[derive(Debug, Clone, PartialEq)]
pub struct CardSetup {
    pub model: String,
    /// DDA time base, seconds.
    pub tick: f64,
    /// The DDA period asked for, seconds.
    pub requested_period: f64,
    pub max_pulses_per_cycle: u32,
    pub axes: Vec<AxisHeader>,
}

/// The most DDA cycles a program may have: 16.5 hours at 15 ms. Every move's
/// cycle count is checked against it before anything per cycle is allocated,
/// so no duration a script asks for (a `wait 1e9 s`, a speed of 1e-9 mm/s, a
/// tiny `vmax`) can exhaust memory.
pub const MAX_CYCLES: u64 = 4_000_000;

/// Heap bytes a move's planning holds per path sample at its peak, for
/// [`MotionCompiler::set_memory_budget`]: the joint path (θ, λ, segment:
/// 36 bytes), the time law that is also the planner's x (8) and its
/// controllable set (8), with the DDA cycles being checked. Measured by
/// `runtime/benches/samples.rs`: 62 bytes of peak resident memory per
/// sample of a time-optimal move at 10⁷ samples, the process's own 12 MB
/// included. A profile with targets of its own (constant energy, a speed
/// law) holds them too, 8 bytes a sample more.
pub const PLANNING_BYTES_PER_SAMPLE: usize = 64;

/// Distance between the robot's wrist centre and a path's start below which
/// the move may begin there, metres.
const START_TOLERANCE: f64 = 1e-5;

/// Compiles moves, one at a time, into a [`PulseProgram`].
///
/// `Clone` so that a session can take a checkpoint before a statement that
/// may run several moves and fail after some of them.
#[derive(Clone)]
pub struct MotionCompiler {
    robot: Robot,
    /// Bytes one move's planning may hold, checked before anything per
    /// sample is allocated (`None`: no bound).
    memory_budget: Option<usize>,
    /// The card settings in force (the header's plus the changes so far).
    card: CardSetup,
    dynamics: Puma560Dynamics,
    clock: DdaClock,
    encoder: PulseEncoder,
    program: PulseProgram,
    q: [f64; 3],
}

/// A move, planned and sampled, not yet appended.
struct Sampled<'p> {
    kind: ProfileKind,
    planned_duration: f64,
    samples: CycleSamples,
    /// The path of a path move, which names where a cycle fails.
    on_path: Option<OnPath<'p>>,
    switches: Vec<DominanceSwitch>,
    /// Where a cruise's transients end and begin (λ, metres).
    cruise_transients: Option<(f64, f64)>,
    energy: Option<f64>,
    speed_bounds: Vec<SpeedBound>,
    blend: Option<BlendReport>,
    /// The joint path and the plan (time law, controllable set) of a path
    /// move, about 50 bytes a sample: freed while the pulses are counted,
    /// before the trajectory is made, so that they do not add to its peak.
    planned_from: Option<(JointPath, PlannedMove)>,
}

impl MotionCompiler {
    pub fn new(robot: Robot, card: CardSetup) -> Result<Self, Located> {
        let clock = DdaClock::new(card.tick, card.requested_period)?;
        let encoder = PulseEncoder::new(&card.axes, robot.home, card.max_pulses_per_cycle)?;
        let header = Header {
            card: card.model.clone(),
            tick_s: clock.tick,
            requested_period_s: clock.requested,
            period_s: clock.period,
            divisor: clock.divisor,
            max_pulses_per_cycle: card.max_pulses_per_cycle,
            axes: card.axes.clone(),
            source_hash: None,
            robot: Some(RobotRecord {
                kinematics: robot.kinematics.clone(),
                limits: robot.limits,
            }),
        };
        let start = TrajectorySample {
            t: 0.0,
            q: robot.home,
            lambda: None,
        };
        Ok(MotionCompiler {
            q: robot.home,
            program: PulseProgram::new(header, start),
            robot,
            card,
            dynamics: Puma560Dynamics::default(),
            clock,
            encoder,
            memory_budget: None,
        })
    }

    /// Bounds the memory one move's planning may hold (`None`: no bound): a
    /// move whose samples would need more is refused before they are made.
    /// A sandbox's memory limit is only checked between script operations,
    /// and a move is one operation: a 10⁷-sample move under a 256 MB limit
    /// took 1.3 GB.
    pub fn set_memory_budget(&mut self, bytes: Option<usize>) {
        self.memory_budget = bytes;
    }

    pub fn robot(&self) -> &Robot {
        &self.robot
    }
    pub fn clock(&self) -> &DdaClock {
        &self.clock
    }
    /// Joint angles θ1–θ3 where the robot is after the last move.
    pub fn position(&self) -> [f64; 3] {
        self.q
    }
    /// The wrist centre where the robot is after the last move.
    pub fn wrist_centre(&self) -> Point {
        self.robot.kinematics.wrist_centre(&self.q)
    }
    pub fn program(&self) -> &PulseProgram {
        &self.program
    }
    pub fn finish(self) -> PulseProgram {
        self.program
    }

    /// Moves along `path` with `profile`; the path must start where the robot
    /// is. Corners are blended within the robot's [`Robot::blend`] tolerance.
    pub fn move_path(&mut self, path: &Path, profile: Profile<'_>) -> Result<&MoveRecord, Located> {
        self.move_path_with(path, profile, None)
    }

    /// [`MotionCompiler::move_path`] with this move's own blend tolerance
    /// (metres; `Some(0.0)`: exact stops at corners), `None` for the robot's.
    pub fn move_path_with(
        &mut self,
        path: &Path,
        profile: Profile<'_>,
        blend: Option<f64>,
    ) -> Result<&MoveRecord, Located> {
        let here = self.wrist_centre();
        let distance = (path.start() - here).norm();
        if distance > START_TOLERANCE {
            return Err(Located::at(
                ProfileError::NotAtStart {
                    robot: here.into(),
                    start: path.start().into(),
                    distance,
                },
                0,
                0.0,
            ));
        }
        let tolerance = blend.unwrap_or(self.robot.blend);
        let (blended, origins, report) = if tolerance == 0.0 {
            (None, None, None)
        } else {
            let b = geometry::blend(path, tolerance).map_err(|e| Located::at(e, 0, 0.0))?;
            (Some(b.path), Some(b.origins), Some(b.report))
        };
        let path = blended.as_ref().unwrap_or(path);
        let origins = origins.as_ref();
        let on_path = OnPath { path, origins };
        let relocate = |mut e: Located| {
            if let Some(at) = e.at.as_mut() {
                at.segment = on_path.programmed(at.segment);
            }
            e
        };
        self.check_memory(path)?;
        let joints = JointPath::sample(&self.robot, path, &self.q).map_err(relocate)?;
        let kind = profile.kind();
        let mut planned =
            profile::plan(&joints, &self.robot, &self.dynamics, profile).map_err(relocate)?;
        let samples = self
            .sample_within_limits(&joints, &mut planned)
            .map_err(relocate)?;
        let planned_duration = planned.timing.duration();
        let switches = std::mem::take(&mut planned.dominance_switches);
        let speed_bounds = std::mem::take(&mut planned.speed_bounds);
        let (cruise_transients, energy) = (planned.transients, planned.energy);
        let sampled = Sampled {
            planned_from: Some((joints, planned)),
            kind,
            planned_duration,
            samples,
            on_path: Some(on_path),
            switches,
            cruise_transients,
            energy,
            speed_bounds,
            blend: report,
        };
        self.append(sampled)
    }

    /// Samples a planned move at the DDA cycles, retiming it until the angles
    /// the card receives keep every bound the profile promises
    /// ([`profile::retime`]): locally first where the plan can, then by
    /// stretching the whole move in time, which lowers every velocity and
    /// acceleration.
    fn sample_within_limits(
        &self,
        joints: &JointPath,
        planned: &mut impl Retime,
    ) -> Result<CycleSamples, Located> {
        let limits = &self.robot.limits;
        let period = self.clock.period;
        let mut round = 0;
        loop {
            self.check_length(planned.timing().duration())?;
            let samples = dda::sample(joints, planned.timing(), period);
            let transients = planned.transients();
            let bounded = |window| retime::bounds_acceleration(transients, window);
            let excess = retime::excesses(&self.q, &samples, period, limits, bounded);
            if excess.is_empty() {
                return Ok(samples);
            }
            round += 1;
            if round <= retime::LOCAL_ROUNDS && planned.retime_locally(joints, limits, &excess)? {
                continue;
            }
            if round > 2 * retime::LOCAL_ROUNDS {
                let worst = excess.iter().max_by(|a, b| a.ratio.total_cmp(&b.ratio));
                let e = worst.expect("not empty");
                let node = joints.lambda.partition_point(|&l| l < e.lambda.0);
                let segment = joints.segment_of(node.min(joints.segment.len() - 1));
                let error = ProfileError::LimitNotKept {
                    lambda: e.lambda.0,
                    joint: e.joint,
                    ratio: e.ratio,
                };
                return Err(Located::at(error, segment, e.lambda.0));
            }
            let duration = planned.timing().duration();
            let factor = retime::stretch_for(&excess, samples.q.len(), period, duration);
            planned.timing_mut().stretch(factor);
        }
    }

    /// Joint-space move to the joint angles that put the wrist centre at `point`.
    pub fn goto_point(&mut self, point: &Point) -> Result<&MoveRecord, Located> {
        let q = joint_path::solve(&self.robot, point, &self.q).map_err(Located::from)?;
        self.goto_joints(q)
    }

    /// Joint-space move to θ1–θ3 (synchronised trapezoid).
    pub fn goto_joints(&mut self, target: [f64; 3]) -> Result<&MoveRecord, Located> {
        self.robot
            .kinematics
            .check_limits(&target)
            .map_err(Located::from)?;
        let mut planned = goto::plan(self.q, target, &self.robot.limits)?;
        let samples = self.sample_within_limits(&planned.path.clone(), &mut planned)?;
        self.append(Sampled {
            kind: ProfileKind::Goto,
            planned_duration: planned.timing.duration(),
            samples,
            on_path: None,
            switches: Vec::new(),
            cruise_transients: None,
            energy: None,
            speed_bounds: Vec::new(),
            blend: None,
            planned_from: None,
        })
    }

    /// Holds the pose for `seconds` (whole DDA cycles, rounded to the nearest).
    pub fn wait(&mut self, seconds: f64) -> Result<&MoveRecord, Located> {
        if !(seconds.is_finite() && seconds >= 0.0) {
            return Err(ProfileError::BadWait { seconds }.into());
        }
        let cycles = (seconds / self.clock.period).round();
        self.check_cycles(cycles)?;
        let n = cycles as u64;
        let start_cycle = self.program.cycles();
        let t0 = self.program.end_time();
        self.program.push_cycles([0; 3], n);
        let period = self.clock.period;
        self.program
            .trajectory
            .extend((1..=n).map(|j| TrajectorySample {
                t: t0 + j as f64 * period,
                q: self.q,
                lambda: None,
            }));
        self.program.moves.push(MoveRecord {
            profile: ProfileKind::Wait,
            start_cycle,
            cycles: n,
            planned_duration_s: seconds,
            duration_s: n as f64 * period,
            net_pulses: [0; 3],
            peak_pulses_per_cycle: [0; 3],
            peak_joint_velocity: [0.0; 3],
            peak_joint_acceleration: [0.0; 3],
            dominance_switches: Vec::new(),
            cruise_peaks: None,
            energy_j: None,
            speed_bounds: Vec::new(),
            blend: None,
            cut_short: false,
        });
        Ok(self.program.moves.last().expect("just pushed"))
    }

    /// Refuses a move along `path` whose planning would hold more than the
    /// memory budget, before any sample is made.
    fn check_memory(&self, path: &Path) -> Result<(), Located> {
        let Some(budget) = self.memory_budget else {
            return Ok(());
        };
        let samples = path
            .sample_count(self.robot.resolution)
            .map_err(|e| Located::at(e, 0, 0.0))?;
        let bytes = samples.saturating_mul(PLANNING_BYTES_PER_SAMPLE);
        if bytes <= budget {
            return Ok(());
        }
        Err(ProfileError::TooLarge {
            samples,
            bytes,
            budget,
        }
        .into())
    }

    /// Refuses a move of `duration` seconds that would take the program past
    /// [`MAX_CYCLES`], before it is sampled.
    fn check_length(&self, duration: f64) -> Result<(), Located> {
        self.check_cycles((duration / self.clock.period).ceil())
    }

    fn check_cycles(&self, cycles: f64) -> Result<(), Located> {
        let total = self.program.cycles() as f64 + cycles;
        if total <= MAX_CYCLES as f64 {
            return Ok(());
        }
        let period = self.clock.period;
        Err(ProfileError::TooLong {
            cycles: total,
            seconds: total * period,
            limit: MAX_CYCLES,
            period,
        }
        .into())
    }

    fn append(&mut self, mut m: Sampled<'_>) -> Result<&MoveRecord, Located> {
        let start_cycle = self.program.cycles();
        let mut encoder = self.encoder.clone();
        encoder.check_mapped(&self.q, &m.samples.q)?;
        let before = encoder.counts();
        let period = self.clock.period;
        let planned_from = m.planned_from.take();
        let sampled = &m;
        let start = self.q;
        // The pulses need the encoder's count cycle after cycle; the peaks
        // and the freeing of the plan do not, and on a long move they go to
        // the other core.
        let long = sampled.samples.q.len() >= PARALLEL_APPEND_CYCLES;
        let (pulses, (peak_v, peak_a, cruise_peaks)) = crate::halves::both_if(
            long,
            || {
                let mut pulses = Vec::with_capacity(sampled.samples.q.len());
                for (j, q) in sampled.samples.q.iter().enumerate() {
                    let cycle = start_cycle + j as u64 + 1;
                    let p = encoder.next(q, cycle).map_err(|e| match &sampled.on_path {
                        Some(on) => {
                            let lambda = sampled.samples.lambda[j];
                            Located::at(e, on.segment_at(lambda), lambda)
                        }
                        None => Located::from(e),
                    })?;
                    pulses.push(p);
                }
                Ok::<_, Located>(pulses)
            },
            || {
                drop(planned_from);
                move_peaks(&start, sampled, period)
            },
        );
        let pulses = pulses?;
        let after = encoder.counts();
        let mut peak_pulses = [0u32; 3];
        for p in &pulses {
            for (m, v) in peak_pulses.iter_mut().zip(p) {
                *m = (*m).max(v.unsigned_abs());
            }
        }
        let cycles = pulses.len() as u64;
        // Everything succeeded: commit.
        let t0 = self.program.end_time();
        let PulseProgram {
            runs, trajectory, ..
        } = &mut self.program;
        let (samples, on_path) = (&m.samples, m.on_path.is_some());
        // The runs need the run before; a trajectory sample needs only its
        // cycle, and on a long move they are written on the other core.
        crate::halves::both_if(
            long,
            || {
                // Room for the runs at once, counted first: grown by
                // doubling, a 10⁶-cycle move's were copied over and over.
                let changes = pulses.windows(2).filter(|w| w[0] != w[1]).count();
                runs.reserve(changes + 1);
                for &p in &pulses {
                    crate::program::push_cycle_to(runs, p);
                }
            },
            // An exact-size extension reserves room for the move at once
            // (amortised, as a push would): doubling on the way could leave
            // up to half of a long move's trajectory allocated and unused in
            // the program that is kept.
            || {
                trajectory.extend((0..samples.q.len()).map(|j| TrajectorySample {
                    t: t0 + (j + 1) as f64 * period,
                    q: samples.q[j],
                    lambda: on_path.then(|| samples.lambda[j]),
                }))
            },
        );
        if let Some(last) = m.samples.q.last() {
            self.q = *last;
        }
        self.encoder = encoder;
        self.program.moves.push(MoveRecord {
            profile: m.kind,
            start_cycle,
            cycles,
            planned_duration_s: m.planned_duration,
            duration_s: cycles as f64 * period,
            net_pulses: [0, 1, 2].map(|a| after[a] - before[a]),
            peak_pulses_per_cycle: peak_pulses,
            peak_joint_velocity: peak_v,
            peak_joint_acceleration: peak_a,
            dominance_switches: m.switches,
            cruise_peaks,
            energy_j: m.energy,
            speed_bounds: m.speed_bounds,
            blend: m.blend,
            cut_short: false,
        });
        Ok(self.program.moves.last().expect("just pushed"))
    }
}

/// Cycles from which a move's peaks are found, and its plan freed, on a
/// second thread while its pulses are counted.
const PARALLEL_APPEND_CYCLES: usize = 20_000;

/// A move's peak joint velocity and acceleration at the DDA instants, and a
/// cruise's in and out of its transients, from the pose `start` it leaves.
fn move_peaks(
    start: &[f64; 3],
    m: &Sampled<'_>,
    period: f64,
) -> ([f64; 3], [f64; 3], Option<CruisePeaks>) {
    let (peak_v, peak_a) = peaks(start, &m.samples.q, period, |_| true);
    let cruise_peaks = m.cruise_transients.map(|(start_end, stop_start)| {
        let in_transient = |c: usize| {
            let window = retime::acceleration_window(&m.samples, c);
            retime::bounds_acceleration(Some((start_end, stop_start)), window)
        };
        CruisePeaks {
            transient_acceleration: peaks(start, &m.samples.q, period, in_transient).1,
            cruising_acceleration: peaks(start, &m.samples.q, period, |c| !in_transient(c)).1,
            transients_m: [start_end, stop_start],
        }
    });
    (peak_v, peak_a, cruise_peaks)
}

/// The path a move runs on, and for a blended one the programmed segment
/// each of its segments replaces part of: errors name the segment the user
/// wrote. A failing cycle is located only when it fails, not every cycle in
/// advance (a search per cycle was 3 % of compiling a 10⁶-cycle raster).
#[derive(Clone, Copy)]
struct OnPath<'p> {
    path: &'p Path,
    origins: Option<&'p Vec<usize>>,
}

impl OnPath<'_> {
    /// The programmed segment of the path's segment `segment`.
    fn programmed(&self, segment: usize) -> usize {
        self.origins
            .map_or(segment, |o| o[segment.min(o.len() - 1)])
    }

    /// The programmed segment holding λ.
    fn segment_at(&self, lambda: f64) -> usize {
        self.programmed(self.path.locate(lambda).0)
    }
}

/// A planned move that [`MotionCompiler::sample_within_limits`] can retime.
trait Retime {
    fn timing(&self) -> &Timing;
    fn timing_mut(&mut self) -> &mut Timing;
    /// Where a cruise's transients end and begin.
    fn transients(&self) -> Option<(f64, f64)>;
    /// Slows the plan where `excess` says; false if it cannot retime locally.
    fn retime_locally(
        &mut self,
        path: &JointPath,
        limits: &MotionLimits,
        excess: &[Excess],
    ) -> Result<bool, Located>;
}

impl Retime for PlannedMove {
    fn timing(&self) -> &Timing {
        &self.timing
    }
    fn timing_mut(&mut self) -> &mut Timing {
        &mut self.timing
    }
    fn transients(&self) -> Option<(f64, f64)> {
        self.transients
    }
    fn retime_locally(
        &mut self,
        path: &JointPath,
        limits: &MotionLimits,
        excess: &[Excess],
    ) -> Result<bool, Located> {
        Ok(self.retime(path, limits, excess))
    }
}

/// A joint-space trapezoid is sampled within its limits by construction (a
/// finite difference averages it); should rounding say otherwise, it is
/// stretched as a whole.
impl Retime for goto::PlannedGoto {
    fn timing(&self) -> &Timing {
        &self.timing
    }
    fn timing_mut(&mut self) -> &mut Timing {
        &mut self.timing
    }
    fn transients(&self) -> Option<(f64, f64)> {
        None
    }
    fn retime_locally(
        &mut self,
        _: &JointPath,
        _: &MotionLimits,
        _: &[Excess],
    ) -> Result<bool, Located> {
        Ok(false)
    }
}

/// Peak |θ̇| and |θ̈| per joint from the DDA samples by finite differences,
/// counting the rest before and after the move; accelerations only where
/// `counted(c)` holds for the second difference ending at sample c (1-based,
/// n + 1 the rest after the last).
fn peaks(
    start: &[f64; 3],
    samples: &[[f64; 3]],
    period: f64,
    counted: impl Fn(usize) -> bool,
) -> ([f64; 3], [f64; 3]) {
    let mut v_peak = [0.0; 3];
    let mut a_peak = [0.0; 3];
    let mut prev_q = *start;
    let mut prev_v = [0.0; 3];
    for (c, q) in samples.iter().chain(samples.last()).enumerate() {
        for j in 0..3 {
            let v = (q[j] - prev_q[j]) / period;
            v_peak[j] = f64::max(v_peak[j], v.abs());
            if counted(c + 1) {
                a_peak[j] = f64::max(a_peak[j], ((v - prev_v[j]) / period).abs());
            }
            prev_v[j] = v;
        }
        prev_q = *q;
    }
    (v_peak, a_peak)
}
