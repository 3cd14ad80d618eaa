//! The numbers the figures draw, derived once from the program and the trace.

use super::{PLOT_BUCKETS, RunTrace, path_error};
use crate::thinning::{Channels, Segmented, Thinning};
use pmo_stdlib::kinematics::Puma560;
use pmo_stdlib::program::{AXES, CruisePeaks, ProfileKind, PulseProgram};
use pmo_stdlib::robot::MotionLimits;

/// One move's place on the time axis.
#[derive(Debug, Clone)]
pub struct MoveSpan {
    pub profile: ProfileKind,
    /// The move's samples among the kept planned ones (`t`, `planned_wc`): `first..=last`.
    pub first: usize,
    pub last: usize,
    pub start_t: f64,
    pub end_t: f64,
    /// `cruise` with acceleration limits: the transients' peaks apart from
    /// the cruising part's.
    pub cruise_peaks: Option<CruisePeaks>,
}

/// The path speed along one path move: (λ mm, dλ/dt mm/s) per cycle.
#[derive(Debug, Clone)]
pub struct SpeedCurve {
    pub index: usize,
    pub profile: ProfileKind,
    pub points: Vec<(f64, f64)>,
    /// The planner's bounds along the path: (λ mm, velocity-limit curve
    /// mm/s, acceleration-feasible bound mm/s); empty when not recorded.
    pub bounds: Vec<(f64, f64, f64)>,
    /// `constant_energy`: the kinetic energy held, J.
    pub energy_j: Option<f64>,
}

/// Finite differences of joint angles θ1..θ3 sampled at the DDA instants:
/// what the card receives, or what the arm did.
#[derive(Debug, Clone, Default)]
pub struct JointRates {
    /// θ̇ (rad/s) between consecutive samples, at the middle of the interval.
    pub velocity: Vec<(f64, [f64; 3])>,
    /// θ̈ (rad/s²) at every sample with a neighbour on both sides.
    pub acceleration: Vec<(f64, [f64; 3])>,
}

/// How far the executed wrist centre is from the plan at one instant, mm.
#[derive(Debug, Clone, Copy)]
pub struct PathErrorSample {
    pub t: f64,
    /// Distance to the nearest point of the planned path.
    pub off_path: f64,
    /// Distance to where the plan is at the same instant (includes the lag
    /// along the path).
    pub behind: f64,
}

/// Everything the figures need, in plot units (s, deg, mm, pulses).
#[derive(Debug, Clone)]
pub struct Series {
    pub period_s: f64,
    pub cycles: usize,
    pub max_pulses: u32,
    /// Planned sample times, s (cycle 0 and the end of every cycle, or those
    /// kept of a long program).
    pub t: Vec<f64>,
    /// Planned θ1..θ3, degrees, at `t`.
    pub planned_deg: Vec<[f64; 3]>,
    /// Executed θ1..θ3, degrees, with the times they belong to (starting at the
    /// planned start, where execution starts).
    pub actual: Option<Vec<(f64, [f64; 3])>>,
    /// Planned wrist centre, mm (x, y, z), at `t`.
    pub planned_wc: Vec<[f64; 3]>,
    /// Executed wrist centre, mm.
    pub actual_wc: Option<Vec<[f64; 3]>>,
    /// Planned joint velocity and acceleration at the DDA instants.
    pub planned_rates: JointRates,
    /// Executed joint velocity and acceleration.
    pub executed_rates: Option<JointRates>,
    /// Executed wrist centre against the planned path.
    pub path_error: Option<Vec<PathErrorSample>>,
    /// The joint limits the program was planned for, if it records them.
    pub limits: Option<MotionLimits>,
    /// Joints (0-based) whose planned or executed angle changes.
    pub moving_joints: Vec<usize>,
    /// Card axes in use (0-based), in card-axis order, and the joint each drives (1-based).
    pub axes: Vec<(usize, u8)>,
    /// Pulses per cycle per card axis (index = axis − 1), with each cycle's span.
    pub pulses: Vec<CyclePulses>,
    /// Error counter per card axis per cycle, with the cycle-end times.
    pub following_error: Option<Vec<(f64, [i32; AXES])>>,
    pub moves: Vec<MoveSpan>,
    pub speed: Vec<SpeedCurve>,
    /// The programmed path of every move that blends its corners, mm
    /// (x, y, z): the corners as written, under the blended plan.
    pub programmed: Vec<Vec<[f64; 3]>>,
    /// The planned samples were thinned: a curve through them turns back
    /// between each bucket's extremes, where a wide bitmap stroke's mitred
    /// joins spike out (see [`super::thin::Thinned::line_width`]).
    pub thinned: bool,
}

/// Angles that differ by less than this (rad) count as not moving.
const STILL_RAD: f64 = 1e-9;

impl Series {
    /// The figures' numbers; the wrist centre from the kinematics the program
    /// was planned with (its `dh` overrides), else the paper's Table 1.
    /// Every per-cycle series goes through [`Thinning`] as it is derived:
    /// short programs keep every DDA instant, long ones a bounded few.
    pub fn new(program: &PulseProgram, trace: &RunTrace) -> Self {
        let default_robot = Puma560::default();
        let kinematics = program
            .header
            .robot
            .as_ref()
            .map_or(&default_robot, |r| &r.kinematics);
        let period_s = program.header.period_s;
        let cycles = usize::try_from(program.cycles()).unwrap_or(usize::MAX);
        let traj = &program.trajectory;
        // The time of the end of cycle k (1-based), from the plan when it has it.
        let cycle_end = |k: usize| traj.get(k).map_or(k as f64 * period_s, |s| s.t);

        let starts: Vec<u64> = program.moves.iter().map(|m| m.start_cycle).collect();
        let mut planned =
            Segmented::<PlannedPoint, 6>::new(&starts, traj.len() as u64, PLOT_BUCKETS);
        for (k, s) in traj.iter().enumerate() {
            let point = PlannedPoint {
                t: s.t,
                deg: s.q.map(f64::to_degrees),
                wc: wc_mm(kinematics, &s.q),
            };
            planned.push(k as u64, point);
        }
        let thinned = planned.is_thinned();
        let planned = planned.kept();
        let t: Vec<f64> = planned.iter().map(|(_, p)| p.t).collect();
        let planned_deg: Vec<[f64; 3]> = planned.iter().map(|(_, p)| p.deg).collect();
        let planned_wc: Vec<[f64; 3]> = planned.iter().map(|(_, p)| p.wc).collect();
        // Where trajectory sample k landed among the kept ones.
        let kept_at = |k: usize| planned.partition_point(|(i, _)| *i < k as u64);

        let mut pulses = Thinning::<CyclePulses, 3>::new(PLOT_BUCKETS);
        for (k, p) in program.pulses().enumerate() {
            let span = (cycle_end(k), cycle_end(k + 1));
            pulses.push(k as u64, CyclePulses { span, pulses: p });
        }
        let pulses: Vec<CyclePulses> = pulses.kept().into_iter().map(|(_, c)| c).collect();

        // Trace sample i ends cycle `cycle(i)`: trajectory sample cycle(i) + 1.
        let traced = |i: usize| {
            trace
                .cycles
                .and_then(|c| c.get(i))
                .map_or(i, |&c| c as usize)
                + 1
        };
        let actual_rad: Option<Vec<(usize, f64, [f64; 3])>> = trace.actual_q.map(|q| {
            traj.first()
                .map(|s| (0, s.t, s.q))
                .into_iter()
                .chain(q.iter().enumerate().map(|(i, q)| {
                    let k = traced(i);
                    (k, cycle_end(k), *q)
                }))
                .collect()
        });
        let actual_wc: Option<Vec<[f64; 3]>> = actual_rad
            .as_ref()
            .map(|a| a.iter().map(|(_, _, q)| wc_mm(kinematics, q)).collect());
        let planned_rates = JointRates::of(traj.iter().map(|s| (s.t, s.q)));
        let executed_rates = match (trace.joint_rates, &actual_rad) {
            (Some(rates), Some(_)) if !rates.is_empty() => Some(JointRates {
                velocity: (0..rates.len())
                    .map(|i| (cycle_end(traced(i)), rates[i][0]))
                    .collect(),
                acceleration: (0..rates.len())
                    .map(|i| (cycle_end(traced(i)), rates[i][1]))
                    .collect(),
            }),
            (_, Some(a)) => Some(JointRates::of(a.iter().map(|&(_, t, q)| (t, q)))),
            (_, None) => None,
        };
        let path_error = actual_rad.as_ref().zip(actual_wc.as_ref()).map(|(a, wc)| {
            let planned_wc = |k: usize| wc_mm(kinematics, &traj[k].q);
            let executed = a.iter().zip(wc).map(|((k, _, _), wc)| (*k, *wc));
            a.iter()
                .zip(path_error::along(planned_wc, traj.len(), executed))
                .map(|((_, t, _), (off_path, behind))| PathErrorSample {
                    t: *t,
                    off_path,
                    behind,
                })
                .collect()
        });
        let actual = actual_rad.as_ref().map(|a| {
            a.iter()
                .map(|(_, t, q)| (*t, q.map(f64::to_degrees)))
                .collect()
        });

        let moving_joints = (0..3)
            .filter(|&j| {
                let planned = planned_deg.iter().map(|q| q[j].to_radians());
                let executed = actual_rad.iter().flatten().map(|(_, _, q)| q[j]);
                spread(planned.chain(executed)) > STILL_RAD
            })
            .collect();

        let mut axes: Vec<(usize, u8)> = program
            .header
            .axes
            .iter()
            .filter(|a| (1..=AXES as u8).contains(&a.axis))
            .map(|a| (usize::from(a.axis - 1), a.joint))
            .collect();
        if axes.is_empty() {
            axes = (0..AXES)
                .filter(|&a| pulses.iter().any(|p| p.pulses[a] != 0))
                .map(|a| (a, 0))
                .collect();
        }

        let following_error = trace.following_error.map(|e| {
            e.iter()
                .enumerate()
                .map(|(i, e)| (cycle_end(traced(i)), *e))
                .collect()
        });

        let moves = program
            .moves
            .iter()
            .map(|m| {
                let (first, last) = (m.start_cycle as usize, (m.start_cycle + m.cycles) as usize);
                MoveSpan {
                    profile: m.profile,
                    first: kept_at(first),
                    last: kept_at(last),
                    start_t: cycle_end(first),
                    end_t: cycle_end(last),
                    cruise_peaks: m.cruise_peaks,
                }
            })
            .collect();

        let speed = speed_curves(program);
        let programmed = program
            .moves
            .iter()
            .filter_map(|m| m.blend.as_ref())
            .filter(|b| !b.programmed.is_empty())
            .map(|b| b.programmed.iter().map(|p| p.map(|c| c * 1e3)).collect())
            .collect();

        Series {
            period_s,
            cycles,
            max_pulses: program.header.max_pulses_per_cycle,
            t,
            planned_deg,
            actual,
            planned_wc,
            actual_wc,
            planned_rates,
            executed_rates,
            path_error,
            limits: program.header.robot.as_ref().map(|r| r.limits),
            moving_joints,
            axes,
            pulses,
            following_error,
            moves,
            speed,
            programmed,
            thinned,
        }
    }

    /// Whether joint 1 moves, so that the path leaves a vertical plane.
    pub fn is_spatial(&self) -> bool {
        self.moving_joints.contains(&0)
    }

    /// The joints to draw θ(t) for: those that move, else θ2 and θ3.
    pub fn plotted_joints(&self) -> Vec<usize> {
        if self.moving_joints.is_empty() {
            vec![1, 2]
        } else {
            self.moving_joints.clone()
        }
    }

    /// Time span of the program and of what was executed (settling included), s.
    pub fn time_range(&self) -> (f64, f64) {
        let first = self.t.first().copied().unwrap_or(0.0);
        let executed = self.actual.iter().flatten().map(|(t, _)| *t);
        let errors = self.following_error.iter().flatten().map(|(t, _)| *t);
        let last = self
            .t
            .iter()
            .copied()
            .chain(executed)
            .chain(errors)
            .filter(|t| t.is_finite())
            .fold(first + self.cycles as f64 * self.period_s, f64::max);
        (first, last)
    }

    /// The moves' profile names in program order, for titles.
    pub fn profile_names(&self) -> Vec<&'static str> {
        self.moves.iter().map(|m| m.profile.name()).collect()
    }
}

impl JointRates {
    /// Differences over the samples' own time steps (uniform on a DDA clock,
    /// where θ̈ is the usual (θ₊ − 2θ + θ₋)/T²), taken over consecutive
    /// samples as they come and thinned only then.
    fn of(samples: impl Iterator<Item = (f64, [f64; 3])>) -> Self {
        let slope = |(ta, qa): (f64, [f64; 3]), (tb, qb): (f64, [f64; 3])| {
            let dt = tb - ta;
            (dt > 0.0).then(|| {
                (
                    0.5 * (ta + tb),
                    std::array::from_fn(|j| (qb[j] - qa[j]) / dt),
                )
            })
        };
        let mut velocity = Thinning::<Timed, 3>::new(PLOT_BUCKETS);
        let mut acceleration = Thinning::<Timed, 3>::new(PLOT_BUCKETS);
        let mut before: Option<(f64, [f64; 3])> = None;
        let mut last: Option<(f64, [f64; 3])> = None;
        for (k, s) in samples.enumerate() {
            if let Some(l) = last {
                if let Some(v) = slope(l, s) {
                    velocity.push(k as u64, Timed(v));
                }
                let second = before.and_then(|b| {
                    let (ta, va) = slope(b, l)?;
                    let (tb, vb) = slope(l, s)?;
                    let dt = tb - ta;
                    Some((l.0, std::array::from_fn(|j| (vb[j] - va[j]) / dt)))
                });
                if let Some(a) = second {
                    acceleration.push(k as u64, Timed(a));
                }
            }
            (before, last) = (last, Some(s));
        }
        let times = |t: Thinning<Timed, 3>| t.kept().into_iter().map(|(_, s)| s.0).collect();
        JointRates {
            velocity: times(velocity),
            acceleration: times(acceleration),
        }
    }
}

/// A planned DDA instant: its time, angles (deg) and wrist centre (mm).
#[derive(Debug, Clone, Copy)]
struct PlannedPoint {
    t: f64,
    deg: [f64; 3],
    wc: [f64; 3],
}

impl Channels<6> for PlannedPoint {
    fn channel(&self, c: usize) -> f64 {
        if c < 3 { self.deg[c] } else { self.wc[c - 3] }
    }
}

/// One DDA cycle's pulses per card axis and its start and end times, s.
#[derive(Debug, Clone, Copy)]
pub struct CyclePulses {
    pub span: (f64, f64),
    pub pulses: [i32; AXES],
}

impl Channels<3> for CyclePulses {
    fn channel(&self, c: usize) -> f64 {
        f64::from(self.pulses[c])
    }
}

/// (λ mm, dλ/dt mm/s) at one DDA instant of a path move.
#[derive(Debug, Clone, Copy)]
struct SpeedPoint((f64, f64));

impl Channels<1> for SpeedPoint {
    fn channel(&self, _: usize) -> f64 {
        self.0.1
    }
}

/// A time and three values at it.
#[derive(Debug, Clone, Copy)]
struct Timed((f64, [f64; 3]));

impl Channels<3> for Timed {
    fn channel(&self, c: usize) -> f64 {
        self.0.1[c]
    }
}

fn wc_mm(kinematics: &Puma560, q: &[f64; 3]) -> [f64; 3] {
    let p = kinematics.wrist_centre(q);
    [p.x * 1e3, p.y * 1e3, p.z * 1e3]
}

fn spread(values: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if hi >= lo { hi - lo } else { 0.0 }
}

pub fn is_path_move(profile: ProfileKind) -> bool {
    matches!(
        profile,
        ProfileKind::Cruise
            | ProfileKind::TimeOptimal
            | ProfileKind::ConstantEnergy
            | ProfileKind::Speed
    )
}

/// dλ/dt by finite differences over consecutive samples of each path move.
fn speed_curves(program: &PulseProgram) -> Vec<SpeedCurve> {
    let traj = &program.trajectory;
    let mut curves = Vec::new();
    for (index, m) in program.moves.iter().enumerate() {
        if !is_path_move(m.profile) {
            continue;
        }
        let first = m.start_cycle as usize;
        let last = ((m.start_cycle + m.cycles) as usize).min(traj.len().saturating_sub(1));
        let mut points = Thinning::<SpeedPoint, 1>::new(PLOT_BUCKETS);
        for k in first + 1..=last {
            let (a, b) = (&traj[k - 1], &traj[k]);
            // The move's first sample ends the move before it; there the
            // robot is at this path's start, λ = 0.
            let la = if k == first + 1 {
                0.0
            } else {
                a.lambda.unwrap_or(0.0)
            };
            let Some(lb) = b.lambda else { continue };
            let dt = if b.t > a.t {
                b.t - a.t
            } else {
                program.header.period_s
            };
            if dt > 0.0 && lb >= la {
                let v = (lb - la) / dt;
                if v.is_finite() {
                    points.push(k as u64, SpeedPoint((0.5 * (la + lb) * 1e3, v * 1e3)));
                }
            }
        }
        let points: Vec<(f64, f64)> = points.kept().into_iter().map(|(_, p)| p.0).collect();
        if !points.is_empty() {
            curves.push(SpeedCurve {
                index: index + 1,
                profile: m.profile,
                points,
                bounds: m
                    .speed_bounds
                    .iter()
                    .map(|b| (b.lambda * 1e3, b.velocity_limit * 1e3, b.feasible * 1e3))
                    .collect(),
                energy_j: m.energy_j,
            });
        }
    }
    curves
}
