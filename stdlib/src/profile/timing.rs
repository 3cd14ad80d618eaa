//! A time law λ(t) along a sampled joint path.
//!
//! Every profile ends up as a speed on each interval between two path
//! samples: the path speed at its start and at its end, with constant path
//! acceleration in between (so λ is quadratic in t on the interval). This one
//! shape covers the paper's cruise formula (equal start and end speeds, jumps
//! at the nodes), the time-optimal profile (speeds from x = λ̇² at the nodes)
//! and the synchronised trapezoid of a joint-space move.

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

/// The time law of a whole move, interval by interval.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Timing {
    pub intervals: Vec<IntervalTiming>,
}

impl Timing {
    /// Builds the time law from per-interval (length, start speed, end speed).
    ///
    /// Returns the index of the first interval that cannot be traversed (both
    /// speeds zero, or a non-finite duration) as the error.
    pub fn from_speeds(
        lengths: impl Iterator<Item = f64>,
        speeds: impl Iterator<Item = (f64, f64)>,
    ) -> Result<Timing, usize> {
        let mut t = 0.0;
        let mut intervals = Vec::with_capacity(lengths.size_hint().0);
        for (k, (length, (v_start, v_end))) in lengths.zip(speeds).enumerate() {
            let duration = 2.0 * length / (v_start + v_end);
            if !(duration.is_finite() && duration > 0.0) {
                return Err(k);
            }
            intervals.push(IntervalTiming {
                t_start: t,
                duration,
                v_start,
                v_end,
            });
            t += duration;
        }
        Ok(Timing { intervals })
    }

    /// Runs the same path `factor` (≥ 1) times slower: every velocity is
    /// divided by it and every acceleration by its square.
    pub fn stretch(&mut self, factor: f64) {
        for iv in &mut self.intervals {
            iv.t_start *= factor;
            iv.duration *= factor;
            iv.v_start /= factor;
            iv.v_end /= factor;
        }
    }

    /// Total duration, seconds.
    pub fn duration(&self) -> f64 {
        self.intervals
            .last()
            .map_or(0.0, |last| last.t_start + last.duration)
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

    #[test]
    fn constant_acceleration_interval_covers_its_length() {
        let t = Timing::from_speeds([2.0].into_iter(), [(0.0, 2.0)].into_iter()).unwrap();
        assert_eq!(t.duration(), 2.0);
        let iv = t.intervals[0];
        assert!((iv.fraction_at(1.0) - 0.25).abs() < 1e-12);
        assert_eq!(iv.fraction_at(2.0), 1.0);
    }

    #[test]
    fn a_standstill_interval_is_reported() {
        let r = Timing::from_speeds([1.0, 1.0].into_iter(), [(1.0, 0.0), (0.0, 0.0)].into_iter());
        assert_eq!(r, Err(1));
    }
}
