//! Recording the per-cycle traces of a run: every cycle ([`Traces`] as
//! embedders index it), or thinned as recorded ([`crate::thinning`]) so
//! that a run of 10⁷ cycles keeps a bounded few for its plots. Thinned, the
//! executed joint rates are taken here from every cycle's angles: the
//! differences of kept samples, cycles apart, would not be rates.

use super::Traces;
use crate::thinning::{Channels, Segmented};
use pmo_stdlib::program::PulseProgram;

/// One cycle's record: error counters, executed angles (NaN when the card
/// cannot report them), and the angles' backward differences over the
/// cycle's period (NaN before two, resp. three, cycles).
#[derive(Debug, Clone, Copy)]
pub(super) struct Sample {
    error: [i32; 3],
    q: [f64; 3],
    v: [f64; 3],
    a: [f64; 3],
}

impl Channels<12> for Sample {
    fn channel(&self, c: usize) -> f64 {
        match c / 3 {
            0 => f64::from(self.error[c]),
            1 => self.q[c - 3],
            2 => self.v[c - 6],
            _ => self.a[c - 9],
        }
    }
}

/// Where [`TraceRecorder::record`] puts a cycle.
pub(crate) enum TraceRecorder {
    Off,
    Every(Traces),
    Thinned {
        thinning: Box<Segmented<Sample, 12>>,
        /// The previous cycle's record, for the differences.
        previous: Option<Sample>,
        /// Cycles recorded.
        cycle: u64,
        /// Whether the card reported angles.
        angles: bool,
    },
}

impl TraceRecorder {
    /// Off, every cycle, or thinned to about `buckets` buckets of cycles,
    /// shared by the moves of `program` that start in `cycles` (the run's
    /// program cycles; settling follows them). Every cycle is recorded into
    /// room for `reserve` cycles (with angles if the card reports them), so
    /// that the cycle loop does not allocate before a hold outruns the plan.
    pub fn new(
        (record, buckets): (bool, Option<usize>),
        program: &PulseProgram,
        cycles: &std::ops::Range<u64>,
        settle: u32,
        (reserve, angles): (usize, bool),
    ) -> Self {
        match (record, buckets) {
            (false, _) => TraceRecorder::Off,
            (true, None) => TraceRecorder::Every(Traces {
                error: Vec::with_capacity(reserve),
                joint_angles: Vec::with_capacity(if angles { reserve } else { 0 }),
                ..Traces::default()
            }),
            (true, Some(n)) => TraceRecorder::Thinned {
                thinning: Box::new(Segmented::new(
                    &move_starts(program, cycles),
                    cycles.end.saturating_sub(cycles.start) + u64::from(settle),
                    n,
                )),
                previous: None,
                cycle: 0,
                angles: false,
            },
        }
    }

    /// Records the cycle that just ran for `period` seconds.
    pub fn record(&mut self, error: [i32; 3], q: Option<[f64; 3]>, period: f64) {
        match self {
            TraceRecorder::Off => {}
            TraceRecorder::Every(t) => {
                t.error.push(error);
                t.joint_angles.extend(q);
            }
            TraceRecorder::Thinned {
                thinning,
                previous,
                cycle,
                angles,
            } => {
                *angles |= q.is_some();
                let q = q.unwrap_or([f64::NAN; 3]);
                let (v, a) = match previous {
                    Some(p) => {
                        let v = std::array::from_fn(|j| (q[j] - p.q[j]) / period);
                        (v, std::array::from_fn(|j| (v[j] - p.v[j]) / period))
                    }
                    None => ([f64::NAN; 3], [f64::NAN; 3]),
                };
                let sample = Sample { error, q, v, a };
                thinning.push(*cycle, sample);
                *previous = Some(sample);
                *cycle += 1;
            }
        }
    }

    /// The traces recorded.
    pub fn finish(self) -> Traces {
        match self {
            TraceRecorder::Off => Traces::default(),
            TraceRecorder::Every(t) => t,
            TraceRecorder::Thinned {
                thinning, angles, ..
            } => {
                let kept = thinning.kept();
                let mut t = Traces {
                    error: kept.iter().map(|(_, s)| s.error).collect(),
                    cycles: kept.iter().map(|(k, _)| *k).collect(),
                    ..Traces::default()
                };
                if angles {
                    t.joint_angles = kept.iter().map(|(_, s)| s.q).collect();
                    t.joint_rates = kept.iter().map(|(_, s)| [s.v, s.a]).collect();
                }
                t
            }
        }
    }
}

/// The run's cycle (0 = its first) at which each move starting in `cycles` starts.
fn move_starts(program: &PulseProgram, cycles: &std::ops::Range<u64>) -> Vec<u64> {
    program
        .moves
        .iter()
        .filter(|m| cycles.contains(&m.start_cycle))
        .map(|m| m.start_cycle - cycles.start)
        .collect()
}
