//! The card's DDA clock and the sampling of a planned move at its cycles,
//! eqs (27)–(28).

use crate::joint_path::JointPath;
use crate::profile::Timing;
use crate::pulses::PulseError;
use serde::Serialize;

// The PCL-832's limits, the one place they are written: what `pmo check`
// accepts is what the driver, the simulator and the executor accept.

/// The PCL-832's DDA time base: the cycle is a whole number of these.
pub const PCL832_TICK: f64 = 0.511875e-3;
/// Largest pulse magnitude the PCL-832 takes in one cycle (12 bits).
pub const PCL832_MAX_PULSES: u32 = 4095;
/// Largest DDA time word the public driver accepts (2000 ms / tick); the
/// register is a word, but longer cycles were never tried on the card.
pub const PCL832_MAX_DIVISOR: u32 = 3907;
/// Largest axis gain (6 bits).
pub const PCL832_MAX_GAIN: u8 = 63;
/// The card decodes 32 consecutive ports (+0x00–+0x1F).
pub const PCL832_PORTS: u16 = 0x20;
/// I/O base addresses the card's jumpers can select (ISA I/O space above
/// the motherboard's ports), a multiple of [`PCL832_PORTS`].
pub const PCL832_BASE_RANGE: std::ops::RangeInclusive<u16> = 0x100..=0x3E0;

/// Whether `base` is an I/O base the card can have; otherwise the range, as text.
pub fn check_pcl832_base(base: u16) -> Result<(), String> {
    if PCL832_BASE_RANGE.contains(&base) && base.is_multiple_of(PCL832_PORTS) {
        Ok(())
    } else {
        Err(format!(
            "{:#x}–{:#x} in steps of {:#x}",
            PCL832_BASE_RANGE.start(),
            PCL832_BASE_RANGE.end(),
            PCL832_PORTS
        ))
    }
}

/// The DDA period the card really runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DdaClock {
    pub tick: f64,
    pub requested: f64,
    /// The DDA time word: `period = divisor × tick`.
    pub divisor: u32,
    pub period: f64,
}

impl DdaClock {
    /// The nearest period the card can do to `requested` (15 ms → 29 ticks = 14.844 ms).
    pub fn new(tick: f64, requested: f64) -> Result<Self, PulseError> {
        let bad = || PulseError::BadPeriod {
            requested,
            tick,
            min: tick,
            max: tick * f64::from(PCL832_MAX_DIVISOR),
        };
        if !(tick.is_finite() && tick > 0.0 && requested.is_finite() && requested > 0.0) {
            return Err(bad());
        }
        let ticks = (requested / tick).round();
        if ticks < 1.0 || ticks > f64::from(PCL832_MAX_DIVISOR) {
            return Err(bad());
        }
        let divisor = ticks as u32;
        Ok(DdaClock {
            tick,
            requested,
            divisor,
            period: f64::from(divisor) * tick,
        })
    }
}

/// Number of DDA cycles for a move of `duration` seconds: the smallest N with
/// N·T ≥ duration (eq (27) truncates and so ends short of the last point).
pub fn cycles_for(duration: f64, period: f64) -> u64 {
    if duration <= 0.0 {
        return 0;
    }
    // The 1e-9 keeps a duration of exactly N periods at N despite rounding.
    (duration / period - 1e-9).ceil().max(1.0) as u64
}

/// The planned state at the end of every DDA cycle of a move.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CycleSamples {
    /// θ1–θ3 at the end of cycles 1..=N; the last is exactly the path's end.
    pub q: Vec<[f64; 3]>,
    /// Path parameter at the same instants.
    pub lambda: Vec<f64>,
}

/// Samples `path` under `timing` at j·T, j = 1..=N (eq 28; between path
/// samples on the cubic of [`JointPath::interpolate`], not the paper's
/// straight line).
///
/// The time law is stretched by N·T/t ≥ 1 so that cycle N lands exactly on the
/// end: that lowers every velocity by the same factor and every acceleration
/// by its square, so no limit the plan respected can be broken by it.
pub fn sample(path: &JointPath, timing: &Timing, period: f64) -> CycleSamples {
    let duration = timing.duration();
    let n = cycles_for(duration, period) as usize;
    let mut out = CycleSamples {
        q: vec![[0.0; 3]; n],
        lambda: vec![0.0; n],
    };
    // A long move's second half of cycles on a second thread: each cycle
    // depends on the time law alone.
    let half = if n >= PARALLEL_CYCLES { n / 2 } else { n };
    let (q_low, q_high) = out.q.split_at_mut(half);
    let (l_low, l_high) = out.lambda.split_at_mut(half);
    let fill = |first, q, lambda| fill(path, timing, (duration, n), first, q, lambda);
    if q_high.is_empty() {
        fill(0, q_low, l_low);
    } else {
        crate::halves::both(|| fill(0, q_low, l_low), || fill(half, q_high, l_high));
    }
    out
}

/// Cycles from which [`sample`] shares the work with a second thread.
const PARALLEL_CYCLES: usize = 20_000;

/// Cycles `first + 1 ..= first + q.len()` of the `n` of a move lasting
/// `duration` into `q` and `lambda`; the last of all is the path's end.
fn fill(
    path: &JointPath,
    timing: &Timing,
    (duration, n): (f64, usize),
    first: usize,
    q: &mut [[f64; 3]],
    lambda: &mut [f64],
) {
    let t_first = duration * (first + 1) as f64 / n as f64;
    let mut intervals = timing.intervals_before(path, t_first);
    let mut current = intervals.next();
    for (slot, (q, l)) in q.iter_mut().zip(lambda).enumerate() {
        let j = first + slot + 1;
        let t = duration * j as f64 / n as f64;
        let Some((mut k, mut iv)) = current.filter(|_| j < n) else {
            *q = *path.q.last().expect("a planned path has samples");
            *l = path.length();
            continue;
        };
        while iv.t_start + iv.duration < t {
            let Some(next) = intervals.next() else { break };
            (k, iv) = next;
            current = Some(next);
        }
        let f = iv.fraction_at(t - iv.t_start);
        *q = path.interpolate(k, f);
        *l = path.lambda[k] + f * path.interval_length(k);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A long move's cycles sampled on two threads are those of one pass
    /// over them, bit for bit, and end exactly at the path's end: the second
    /// half starting from a checkpoint of the law's times, and for a
    /// stretched law from the start.
    #[test]
    fn cycles_sampled_in_halves_are_those_of_one_pass() {
        let n = 5000;
        let lambda: Vec<f64> = (0..=n).map(|i| i as f64 * 1e-3).collect();
        let path = JointPath {
            q: lambda.iter().map(|&l| [l.sin(), l * l, 0.0]).collect(),
            segment: vec![0; lambda.len()],
            corners: Vec::new(),
            lambda,
        };
        // Accelerating from rest, then at 0.02 m/s: about 2.5·10⁵ cycles of 1 ms.
        let x = (0..=n).map(|i| (i as f64 * 1e-4).min(4e-4)).collect();
        let timing = Timing::from_nodes(&path, x).unwrap();
        let mut stretched = timing.clone();
        stretched.stretch(1.25);
        for timing in [timing, stretched] {
            let halves = sample(&path, &timing, 1e-3);
            let cycles = halves.q.len();
            assert!(cycles >= 2 * PARALLEL_CYCLES, "{cycles} cycles");
            let mut one = CycleSamples {
                q: vec![[0.0; 3]; cycles],
                lambda: vec![0.0; cycles],
            };
            fill(
                &path,
                &timing,
                (timing.duration(), cycles),
                0,
                &mut one.q,
                &mut one.lambda,
            );
            assert_eq!(halves, one);
            assert_eq!(halves.lambda.last(), Some(&path.length()));
        }
    }

    #[test]
    fn fifteen_ms_is_29_ticks() {
        let c = DdaClock::new(PCL832_TICK, 15e-3).unwrap();
        assert_eq!(c.divisor, 29);
        assert!((c.period - 14.844375e-3).abs() < 1e-12);
    }

    #[test]
    fn impossible_periods_are_errors() {
        assert!(DdaClock::new(PCL832_TICK, 0.0).is_err());
        assert!(DdaClock::new(PCL832_TICK, 0.1e-3).is_err());
        assert!(DdaClock::new(PCL832_TICK, 100.0).is_err());
        // The driver's largest word is the largest `check` accepts.
        assert!(DdaClock::new(PCL832_TICK, 3907.0 * PCL832_TICK).is_ok());
        assert!(DdaClock::new(PCL832_TICK, 3908.0 * PCL832_TICK).is_err());
        assert!(DdaClock::new(PCL832_TICK, f64::NAN).is_err());
    }

    #[test]
    fn whole_periods_are_not_rounded_up() {
        assert_eq!(cycles_for(3.0 * 0.015, 0.015), 3);
        assert_eq!(cycles_for(3.0001 * 0.015, 0.015), 4);
        assert_eq!(cycles_for(0.0, 0.015), 0);
    }
}
