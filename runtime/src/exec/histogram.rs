//! A latency histogram that records in constant time and memory: no allocation per sample, so
//! the cycle loop can record into it (the bins are allocated, and touched, before the loop).
//!
//! Bins are log-linear over nanoseconds, 128 per power of two: a percentile is exact to 1/128
//! (0.8 %: 0.1 ms on a 15 ms slack, 1 µs on a 100 µs wake-up), reported as its bin's upper
//! bound (never optimistic); the maximum is exact.

use serde::{Deserialize, Serialize};

const SUB_BITS: u32 = 7;
const SUB: usize = 1 << SUB_BITS;
/// Up to 2^43 ns ≈ 2.4 h per sample; longer ones land in the last bin (37 kB of bins).
const BINS: usize = (44 - SUB_BITS as usize) * SUB;

/// Samples of a duration, binned.
#[derive(Debug, Clone)]
pub struct Histogram {
    counts: Box<[u64]>,
    count: u64,
    max_ns: u64,
}

impl Default for Histogram {
    fn default() -> Self {
        let mut counts = vec![0u64; BINS].into_boxed_slice();
        // Zeroed memory may be mapped lazily: write it now, not on the first slow sample.
        counts.iter_mut().for_each(|c| *c = std::hint::black_box(0));
        Histogram {
            counts,
            count: 0,
            max_ns: 0,
        }
    }
}

fn bin(ns: u64) -> usize {
    if ns < SUB as u64 {
        return ns as usize;
    }
    let e = 63 - ns.leading_zeros();
    let m = (ns >> (e - SUB_BITS)) as usize & (SUB - 1);
    (((e - SUB_BITS + 1) as usize) * SUB + m).min(BINS - 1)
}

/// The smallest value of bin `i`, ns.
fn lower(i: usize) -> u64 {
    if i < SUB {
        return i as u64;
    }
    let e = (i / SUB) as u32 + SUB_BITS - 1;
    ((SUB + i % SUB) as u64) << (e - SUB_BITS)
}

impl Histogram {
    /// Records one sample of `seconds` (negative counts as 0).
    pub fn record(&mut self, seconds: f64) {
        let ns = (seconds.max(0.0) * 1e9) as u64;
        self.counts[bin(ns)] += 1;
        self.count += 1;
        self.max_ns = self.max_ns.max(ns);
    }

    /// The `q` quantile (0–1), s: the upper bound of its bin, at most the maximum.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0;
        for (i, &c) in self.counts.iter().enumerate() {
            seen += c;
            if seen >= rank {
                return lower(i + 1).min(self.max_ns) as f64 * 1e-9;
            }
        }
        self.max_ns as f64 * 1e-9
    }

    /// The report's plain-data form.
    pub fn report(&self) -> LatencyHistogram {
        LatencyHistogram {
            count: self.count,
            p50_s: self.quantile(0.5),
            p99_s: self.quantile(0.99),
            p999_s: self.quantile(0.999),
            max_s: self.max_ns as f64 * 1e-9,
            bins: self
                .counts
                .iter()
                .enumerate()
                .filter(|(_, c)| **c > 0)
                .map(|(i, &c)| (lower(i + 1) as f64 * 1e-9, c))
                .collect(),
        }
    }
}

/// How far down a bin reaches: a bin holds values from its upper bound × this.
pub const BIN_LOWER_RATIO: f64 = SUB as f64 / (SUB + 1) as f64;

/// A histogram as reports carry it.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct LatencyHistogram {
    /// Samples.
    pub count: u64,
    /// Median, s.
    pub p50_s: f64,
    /// 99th percentile, s.
    pub p99_s: f64,
    /// 99.9th percentile, s.
    pub p999_s: f64,
    /// Largest sample, s.
    pub max_s: f64,
    /// Non-empty bins as (upper bound s, samples), ascending.
    pub bins: Vec<(f64, u64)>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bins_are_ordered_and_tight() {
        for ns in [0u64, 1, 127, 128, 129, 1000, 12_345, 1_000_000, 15_000_000] {
            let i = bin(ns);
            assert!(lower(i) <= ns && ns < lower(i + 1), "{ns} in bin {i}");
            assert!(lower(i + 1) - lower(i) <= ns / SUB as u64 + 1, "{ns}");
        }
    }

    #[test]
    fn quantiles_within_a_bin() {
        let mut h = Histogram::default();
        for us in 1..=1000 {
            h.record(us as f64 * 1e-6);
        }
        let r = h.report();
        assert_eq!(r.count, 1000);
        assert!(
            (r.p50_s / 500e-6 - 1.0).abs() < 1.0 / SUB as f64,
            "{}",
            r.p50_s
        );
        assert!(r.p99_s >= 990e-6 && r.p99_s <= 1000e-6, "{}", r.p99_s);
        assert!((r.max_s - 1000e-6).abs() < 1e-12);
        assert_eq!(r.bins.iter().map(|b| b.1).sum::<u64>(), 1000);
        assert_eq!(Histogram::default().report().p999_s, 0.0);
    }
}
