//! A time law λ(t) along a sampled joint path.
//!
//! Every profile ends up as a speed on each interval between two path
//! samples: the path speed at its start and at its end, with constant path
//! acceleration in between (so λ is quadratic in t on the interval). This one
//! shape covers the paper's cruise formula (equal start and end speeds, jumps
//! at the nodes), the time-optimal profile (speeds from x = λ̇² at the nodes)
//! and the synchronised trapezoid of a joint-space move.
//!
//! The law keeps one number per sample, not the interval's start time and
//! duration beside its two speeds: on a long move it is held while the whole
//! path is, and 32 bytes a sample were a third of a 10⁷-sample compile's
//! peak (issue 14). Times are summed as the intervals are walked.

use crate::joint_path::JointPath;

/// The time law of one interval between path samples `k` and `k + 1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IntervalTiming {
    /// Time at the start of the interval, seconds from the start of the move.
    pub t_start: f64,
    /// Duration of the interval, seconds (> 0).
    pub duration: f64,
    /// Path speed λ̇ at the start of the interval, m/s (or 1/s for a joint move).
    pub v_start: f64,
    /// Path speed at the end of the interval.
    pub v_end: f64,
}

/// The speeds a time law is made of.
#[derive(Debug, Clone, PartialEq)]
enum Speeds {
    /// x = λ̇² at every node, continuous across it: what the time-optimal
    /// planner solves for, so its solution is the law itself, not a copy.
    Nodes(Vec<f64>),
    /// λ̇ on each interval, constant over it and jumping at the nodes (eq 24).
    Intervals(Vec<f64>),
}

/// The time law of a whole move.
#[derive(Debug, Clone, PartialEq)]
pub struct Timing {
    speeds: Speeds,
    /// Every speed is divided by this (≥ 1): [`Timing::stretch`].
    slowdown: f64,
    /// Total duration, seconds (as stretched).
    duration: f64,
    /// The start time of every [`CHECKPOINT_INTERVALS`]th interval before
    /// any stretch, summed as [`Timing::intervals`] sums it: where a walk
    /// from the middle of a long move starts without walking to there.
    checkpoints: Vec<f64>,
}

/// Intervals between two of a law's [`Timing::checkpoints`]: 8 bytes per
/// this many samples.
const CHECKPOINT_INTERVALS: usize = 1024;

impl Default for Timing {
    fn default() -> Self {
        Timing {
            speeds: Speeds::Intervals(Vec::new()),
            slowdown: 1.0,
            duration: 0.0,
            checkpoints: Vec::new(),
        }
    }
}

impl Timing {
    /// The law with x = λ̇² at every node of `path` (negative values, from
    /// rounding, are rest).
    ///
    /// Returns the index of the first interval that cannot be traversed (both
    /// speeds zero, or a non-finite duration) as the error, with `x` back.
    pub fn from_nodes(path: &JointPath, x: Vec<f64>) -> Result<Timing, (usize, Vec<f64>)> {
        Self::new(path, Speeds::Nodes(x)).map_err(|(k, s)| match s {
            Speeds::Nodes(x) => (k, x),
            Speeds::Intervals(_) => unreachable!("built from nodes"),
        })
    }

    /// The law with λ̇ = `speed[k]` all along interval `k` of `path`.
    pub fn from_interval_speeds(path: &JointPath, speed: Vec<f64>) -> Result<Timing, usize> {
        Self::new(path, Speeds::Intervals(speed)).map_err(|(k, _)| k)
    }

    fn new(path: &JointPath, speeds: Speeds) -> Result<Timing, (usize, Speeds)> {
        let mut law = Timing {
            speeds,
            slowdown: 1.0,
            duration: 0.0,
            checkpoints: Vec::with_capacity(path.intervals() / CHECKPOINT_INTERVALS + 1),
        };
        let (mut t, n) = (0.0, path.intervals());
        for first in (0..n).step_by(CHECKPOINT_INTERVALS) {
            law.checkpoints.push(t);
            for k in first..(first + CHECKPOINT_INTERVALS).min(n) {
                let (a, b) = law.speeds_of(k);
                let duration = 2.0 * path.interval_length(k) / (a + b);
                if !(duration.is_finite() && duration > 0.0) {
                    return Err((k, law.speeds));
                }
                t += duration;
            }
        }
        law.duration = t;
        Ok(law)
    }

    /// Takes the node values back for a re-solve. Only a law never
    /// stretched is re-solved: a stretch slows a whole move once local
    /// retiming is over.
    pub fn into_nodes(self) -> Option<Vec<f64>> {
        debug_assert_eq!(self.slowdown, 1.0, "a stretched law is not re-solved");
        match self.speeds {
            Speeds::Nodes(x) => Some(x),
            Speeds::Intervals(_) => None,
        }
    }

    /// (start, end) speed of interval `k` before any stretch.
    fn speeds_of(&self, k: usize) -> (f64, f64) {
        match &self.speeds {
            Speeds::Nodes(x) => (x[k].max(0.0).sqrt(), x[k + 1].max(0.0).sqrt()),
            Speeds::Intervals(v) => (v[k], v[k]),
        }
    }

    /// Number of intervals the law covers.
    pub fn len(&self) -> usize {
        match &self.speeds {
            Speeds::Nodes(x) => x.len().saturating_sub(1),
            Speeds::Intervals(v) => v.len(),
        }
    }

    /// Whether the law covers no interval (a move that stays where it is).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Interval by interval along `path` (the path it was planned on), with
    /// each one's start time summed on the way.
    pub fn intervals<'a>(
        &'a self,
        path: &'a JointPath,
    ) -> impl Iterator<Item = IntervalTiming> + 'a {
        self.walk(path, 0, 0.0).map(|(_, iv)| iv)
    }

    /// (k, interval k) of [`Self::intervals`], from an interval that starts
    /// before `t` (seconds) on: a long move's second half of DDA cycles
    /// starts there, the same numbers without the walk from the start that
    /// was a tenth of its sampling. A stretched law walks from the start
    /// (its times are summed from stretched speeds).
    pub fn intervals_before<'a>(
        &'a self,
        path: &'a JointPath,
        t: f64,
    ) -> impl Iterator<Item = (usize, IntervalTiming)> + 'a {
        let unstretched = self.slowdown == 1.0;
        let before = match unstretched {
            true => self
                .checkpoints
                .partition_point(|&c| c < t)
                .saturating_sub(1),
            false => 0,
        };
        let t0 = self.checkpoints.get(before).copied().unwrap_or(0.0);
        self.walk(
            path,
            before * CHECKPOINT_INTERVALS,
            if unstretched { t0 } else { 0.0 },
        )
    }

    /// (k, interval k) from interval `first`, which starts at `t0`.
    fn walk<'a>(
        &'a self,
        path: &'a JointPath,
        first: usize,
        t0: f64,
    ) -> impl Iterator<Item = (usize, IntervalTiming)> + 'a {
        let mut t = t0;
        (first..self.len()).map(move |k| {
            let (a, b) = self.speeds_of(k);
            let (v_start, v_end) = (a / self.slowdown, b / self.slowdown);
            let duration = 2.0 * path.interval_length(k) / (v_start + v_end);
            let iv = IntervalTiming {
                t_start: t,
                duration,
                v_start,
                v_end,
            };
            t += duration;
            (k, iv)
        })
    }

    /// Runs the same path `factor` (≥ 1) times slower: every velocity is
    /// divided by it and every acceleration by its square.
    pub fn stretch(&mut self, factor: f64) {
        self.slowdown *= factor;
        self.duration *= factor;
    }

    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        self.duration
    }
}

impl IntervalTiming {
    /// Fraction of the interval's length covered `tau` seconds after its start.
    pub fn fraction_at(&self, tau: f64) -> f64 {
        let tau = tau.clamp(0.0, self.duration);
        let covered =
            self.v_start * tau + (self.v_end - self.v_start) * tau * tau / (2.0 * self.duration);
        let length = 0.5 * (self.v_start + self.v_end) * self.duration;
        (covered / length).clamp(0.0, 1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(lengths: &[f64]) -> JointPath {
        let mut lambda = vec![0.0];
        for l in lengths {
            lambda.push(lambda.last().unwrap() + l);
        }
        JointPath {
            q: lambda.iter().map(|&l| [l, 0.0, 0.0]).collect(),
            segment: vec![0; lambda.len()],
            corners: Vec::new(),
            lambda,
        }
    }

    #[test]
    fn constant_acceleration_interval_covers_its_length() {
        let path = line(&[2.0]);
        let t = Timing::from_nodes(&path, vec![0.0, 4.0]).unwrap();
        assert_eq!(t.duration(), 2.0);
        let iv = t.intervals(&path).next().unwrap();
        assert_eq!((iv.v_start, iv.v_end), (0.0, 2.0));
        assert!((iv.fraction_at(1.0) - 0.25).abs() < 1e-12);
        assert_eq!(iv.fraction_at(2.0), 1.0);
    }

    #[test]
    fn a_standstill_interval_is_reported() {
        let path = line(&[1.0, 1.0]);
        let r = Timing::from_nodes(&path, vec![1.0, 0.0, 0.0]);
        assert_eq!(r.map_err(|(k, _)| k), Err(1));
        assert_eq!(Timing::from_interval_speeds(&path, vec![1.0, 0.0]), Err(1));
    }

    /// A stretch slows every interval alike, and the start times add up to
    /// the duration.
    #[test]
    fn a_stretch_divides_every_speed() {
        let path = line(&[1.0, 2.0, 1.0]);
        let mut t = Timing::from_interval_speeds(&path, vec![1.0, 2.0, 0.5]).unwrap();
        assert_eq!(t.duration(), 4.0);
        t.stretch(2.0);
        let ivs: Vec<_> = t.intervals(&path).collect();
        assert_eq!(ivs[1].v_start, 1.0);
        assert_eq!(ivs[2].t_start, 4.0);
        let end = ivs[2].t_start + ivs[2].duration;
        assert_eq!(end, t.duration());
    }
}
