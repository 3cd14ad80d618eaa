//! The real-time monitor: per cycle, how late the host woke after the boundary, how much slack
//! the load of the next cycle left, whether a boundary was missed, and the drift between the
//! card's clock and the PC's. Constant time and memory per cycle (no allocation in the loop).
//!
//! With a PC-clock deadline the boundary is the deadline. With the card's interrupt the
//! boundary is estimated as the lower envelope of the wake-ups on the card's measured period:
//! `b_k = min(woke_k, b_(k−1) + T_card)`, since a wake-up never precedes its interrupt; the
//! card's period is fitted (least squares, online) over the run, which is also the drift, and
//! held within the drift tolerance of the nominal period while the fit is young.

use std::time::Instant;

use super::histogram::Histogram;
use super::report::{FaultKind, Lateness, TimingSource};
use crate::driver::{Boundary, BoundaryClock};

/// Default bound on the drift between the PC clock and the card's crystal, ppm: two ±50 ppm
/// crystals.
pub const DEFAULT_CLOCK_TOLERANCE_PPM: f64 = 100.0;

/// Cycles of wake-ups before the fitted period replaces the nominal one.
const FIT_AFTER: u64 = 16;

/// The cycle index against wake-up time, fitted online (Welford: no cancellation over hours).
#[derive(Debug, Default)]
struct PeriodFit {
    n: u64,
    mean_k: f64,
    mean_t: f64,
    s_kk: f64,
    s_kt: f64,
}

impl PeriodFit {
    fn add(&mut self, k: f64, t: f64) {
        self.n += 1;
        let dk = k - self.mean_k;
        self.mean_k += dk / self.n as f64;
        self.mean_t += (t - self.mean_t) / self.n as f64;
        self.s_kk += dk * (k - self.mean_k);
        self.s_kt += dk * (t - self.mean_t);
    }

    fn slope(&self) -> Option<f64> {
        (self.n >= FIT_AFTER && self.s_kk > 0.0).then(|| self.s_kt / self.s_kk)
    }
}

/// The monitor of one run.
#[derive(Debug)]
pub(super) struct CycleTiming {
    period_s: f64,
    tolerance_ppm: f64,
    wake: Histogram,
    slack: Histogram,
    source: TimingSource,
    ended: u64,
    first: Option<Instant>,
    boundary: Option<Instant>,
    fit: PeriodFit,
    wake_sum: f64,
    wake_max: f64,
    min_slack: f64,
    late: u64,
    elapsed_s: f64,
    /// `elapsed_s` when the period fit started (the span's start, or the last resync).
    fit_from_s: f64,
    drift_budget_s: Option<f64>,
}

impl CycleTiming {
    pub(super) fn new(period_s: f64, tolerance_ppm: f64) -> Self {
        CycleTiming {
            period_s,
            tolerance_ppm,
            wake: Histogram::default(),
            slack: Histogram::default(),
            source: TimingSource::None,
            ended: 0,
            first: None,
            boundary: None,
            fit: PeriodFit::default(),
            wake_sum: 0.0,
            wake_max: 0.0,
            min_slack: f64::INFINITY,
            late: 0,
            elapsed_s: 0.0,
            fit_from_s: 0.0,
            drift_budget_s: None,
        }
    }

    /// The DDA (re)started: a new span of cycles with its own count, start and period (the
    /// drift is fitted, and the PC clock's drift bounded, over the latest span).
    pub(super) fn restart(&mut self, period_s: f64) {
        self.period_s = period_s;
        self.ended = 0;
        self.first = None;
        self.boundary = None;
        self.fit = PeriodFit::default();
        self.elapsed_s = 0.0;
        self.fit_from_s = 0.0;
    }

    /// After a counted missed cycle: the card ran out of cycles and the late load restarted
    /// it, so its boundaries moved; estimate them (and fit the period) afresh.
    pub(super) fn resync(&mut self) {
        self.first = None;
        self.boundary = None;
        self.fit = PeriodFit::default();
        self.fit_from_s = self.elapsed_s;
    }

    /// One boundary `b`, the next cycle's load having finished at `loaded`; a fault when the
    /// load came after the boundary, a boundary was missed, or the PC clock's drift could
    /// have cost a cycle.
    pub(super) fn record(&mut self, loaded: Instant, b: Boundary) -> Result<(), FaultKind> {
        let jump = b.ended.saturating_sub(self.ended).max(1);
        self.ended = b.ended;
        // When the host meant to wake, and when the card's cycle ended.
        let (due, at, drifts) = match b.clock {
            BoundaryClock::Simulated => return Ok(()),
            BoundaryClock::Deadline { due, phase, drifts } => {
                self.source = TimingSource::PcClock;
                (due, due.checked_sub(phase).unwrap_or(due), drifts)
            }
            BoundaryClock::Interrupt => {
                self.source = TimingSource::Interrupt;
                match self.interrupt_boundary(jump, b.woke) {
                    Some(at) => (at, at, false),
                    // The span's first interrupt: nothing to estimate its instant from yet.
                    None => return Ok(()),
                }
            }
        };
        let wake = b.woke.saturating_duration_since(due).as_secs_f64();
        let slack = signed_s(at, loaded);
        self.wake.record(wake);
        self.wake_sum += wake;
        self.wake_max = self.wake_max.max(wake);
        self.min_slack = self.min_slack.min(slack);
        self.elapsed_s += jump as f64 * self.period_s;
        if jump > 1 || slack < 0.0 {
            self.late += 1;
            let late_s = if slack < 0.0 {
                -slack
            } else {
                (jump - 1) as f64 * self.period_s
            };
            return Err(FaultKind::MissedCycle { late_s });
        }
        self.slack.record(slack);
        if drifts {
            // Loads land mid-cycle on the card; the worst drift so far may not eat the half
            // period left after the worst wake-up.
            let budget = self.period_s / 2.0 - self.wake_max;
            self.drift_budget_s = Some(budget);
            if self.elapsed_s * self.tolerance_ppm * 1e-6 >= budget {
                return Err(FaultKind::ClockDrift {
                    elapsed_s: self.elapsed_s,
                    tolerance_ppm: self.tolerance_ppm,
                    budget_s: budget,
                });
            }
        }
        Ok(())
    }

    /// The estimated instant of this interrupt's boundary (`None` for a span's first).
    fn interrupt_boundary(&mut self, jump: u64, woke: Instant) -> Option<Instant> {
        let first = *self.first.get_or_insert(woke);
        self.fit.add(
            self.ended as f64,
            woke.saturating_duration_since(first).as_secs_f64(),
        );
        let at = self.boundary.map(|b| {
            let predicted =
                b + std::time::Duration::from_secs_f64(self.card_period() * jump as f64);
            predicted.min(woke)
        });
        self.boundary = Some(at.unwrap_or(woke));
        at
    }

    /// The card's period as fitted, within the drift tolerance of the nominal one: a fit over
    /// few, noisy wake-ups may not bend the envelope further than the crystals can.
    fn card_period(&self) -> f64 {
        let bound = self.period_s * self.tolerance_ppm * 1e-6;
        self.fit.slope().map_or(self.period_s, |p| {
            p.clamp(self.period_s - bound, self.period_s + bound)
        })
    }

    /// The report of the run so far.
    pub(super) fn report(&self) -> Lateness {
        let n = self.wake.report().count;
        let drift_ppm = match (self.source, self.fit.slope()) {
            (TimingSource::Interrupt, Some(p)) => Some((p / self.period_s - 1.0) * 1e6),
            _ => None,
        };
        Lateness {
            cycles: n,
            max_s: self.wake_max,
            mean_s: if n > 0 { self.wake_sum / n as f64 } else { 0.0 },
            late_count: self.late,
            min_margin_s: if self.min_slack.is_finite() {
                self.min_slack
            } else {
                0.0
            },
            source: self.source,
            wake: self.wake.report(),
            slack: self.slack.report(),
            drift_ppm,
            drift_s: drift_ppm.map(|ppm| ppm * 1e-6 * (self.elapsed_s - self.fit_from_s)),
            drift_budget_s: self.drift_budget_s,
            realtime: Default::default(),
        }
    }
}

/// `a − b`, s, signed.
fn signed_s(a: Instant, b: Instant) -> f64 {
    a.saturating_duration_since(b).as_secs_f64() - b.saturating_duration_since(a).as_secs_f64()
}
