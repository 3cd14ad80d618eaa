//! Per-cycle records of bounded size, thinned as they are recorded: a run of
//! 10⁷ DDA cycles cannot keep every cycle's sample for its plots, and a
//! figure 1000 pixels wide could not show them anyway.
//!
//! Samples fall into buckets of consecutive cycles. A bucket keeps its first
//! and last sample and, per channel (an axis's error counter, a joint's
//! angle…), the sample with the lowest and the one with the highest value:
//! a single-cycle peak survives any thinning, and a curve drawn through the
//! kept samples in order joins its neighbours where it did. Buckets start
//! one cycle wide; when there are [`Thinning::new`]'s `buckets` of them,
//! neighbours merge pairwise and new buckets are twice as wide. Memory is
//! bounded by the bucket count whatever the number of cycles, and a record
//! shorter than the bucket count keeps every sample.

/// A sample with `C` values to keep the extremes of.
pub trait Channels<const C: usize>: Copy {
    /// Value of channel `c`; NaN is never an extreme.
    fn channel(&self, c: usize) -> f64;
}

/// One kept sample and the index (cycle) it was recorded at.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Kept<S> {
    index: u64,
    sample: S,
}

/// The samples a bucket of consecutive indices keeps.
#[derive(Debug, Clone)]
struct Bucket<S, const C: usize> {
    first: Kept<S>,
    last: Kept<S>,
    lowest: [Kept<S>; C],
    highest: [Kept<S>; C],
    /// Samples recorded into it.
    count: u64,
}

impl<S: Channels<C>, const C: usize> Bucket<S, C> {
    fn new(k: Kept<S>) -> Self {
        Bucket {
            first: k,
            last: k,
            lowest: [k; C],
            highest: [k; C],
            count: 1,
        }
    }

    /// Takes in a later sample, or the extremes of a later bucket.
    fn absorb(&mut self, later: &Bucket<S, C>) {
        for c in 0..C {
            if later.lowest[c].sample.channel(c) < self.lowest[c].sample.channel(c) {
                self.lowest[c] = later.lowest[c];
            }
            if later.highest[c].sample.channel(c) > self.highest[c].sample.channel(c) {
                self.highest[c] = later.highest[c];
            }
        }
        self.last = later.last;
        self.count += later.count;
    }

    /// Its kept samples, in index order, each once.
    fn emit(&self, out: &mut Vec<Kept<S>>) {
        let mut kept: Vec<Kept<S>> = [self.first, self.last]
            .into_iter()
            .chain(self.lowest)
            .chain(self.highest)
            .collect();
        kept.sort_by_key(|k| k.index);
        kept.dedup_by_key(|k| k.index);
        out.extend(kept);
    }
}

/// A bounded record of samples indexed by cycle, in increasing index order.
#[derive(Debug, Clone)]
pub struct Thinning<S, const C: usize> {
    /// Closed buckets, in index order.
    closed: Vec<Bucket<S, C>>,
    /// The bucket being filled.
    open: Option<Bucket<S, C>>,
    /// Samples per bucket: doubles when `closed` is full.
    width: u64,
    buckets: usize,
}

impl<S: Channels<C>, const C: usize> Thinning<S, C> {
    /// A record of at most about `buckets` buckets (at least 2).
    pub fn new(buckets: usize) -> Self {
        let buckets = buckets.max(2);
        // Never more than `buckets` closed: recording does not allocate,
        // which the real-time cycle loop relies on.
        Thinning {
            closed: Vec::with_capacity(buckets),
            open: None,
            width: 1,
            buckets,
        }
    }

    /// Records `sample` at `index` (after every index recorded before).
    pub fn push(&mut self, index: u64, sample: S) {
        let one = Bucket::new(Kept { index, sample });
        match &mut self.open {
            Some(b) => b.absorb(&one),
            None => self.open = Some(one),
        }
        if self.open.as_ref().is_some_and(|b| b.count >= self.width) {
            self.closed.extend(self.open.take());
            if self.closed.len() >= self.buckets {
                self.merge_pairs();
            }
        }
    }

    /// Halves the buckets, in place: each absorbs its right neighbour.
    fn merge_pairs(&mut self) {
        let half = self.closed.len().div_ceil(2);
        for i in 0..half {
            let mut left = self.closed[2 * i].clone();
            if let Some(right) = self.closed.get(2 * i + 1) {
                left.absorb(right);
            }
            self.closed[i] = left;
        }
        self.closed.truncate(half);
        self.width *= 2;
    }

    /// Whether samples were dropped.
    pub fn is_thinned(&self) -> bool {
        self.width > 1
    }

    /// The kept samples with their indices, in index order.
    pub fn kept(&self) -> Vec<(u64, S)> {
        let mut out = Vec::new();
        for b in self.closed.iter().chain(&self.open) {
            b.emit(&mut out);
        }
        out.into_iter().map(|k| (k.index, k.sample)).collect()
    }
}

/// Buckets a segment keeps at least: a move of a few seconds in a run of
/// hours still shows its shape (a goto's arc in the path figure).
pub const SEGMENT_BUCKETS: usize = 64;

/// A record cut into segments (the moves), each thinned on its own with its
/// share of the buckets by length, at least [`SEGMENT_BUCKETS`]: buckets
/// never straddle two moves, so a short move is not merged away into a long
/// one's buckets. Memory is bounded by the total buckets plus
/// [`SEGMENT_BUCKETS`] per segment, whatever the number of samples.
#[derive(Debug, Clone)]
pub struct Segmented<S, const C: usize> {
    /// Segments still to come: (first index, buckets), in index order.
    next: std::collections::VecDeque<(u64, usize)>,
    current: Thinning<S, C>,
    done: Vec<(u64, S)>,
    thinned: bool,
}

impl<S: Channels<C>, const C: usize> Segmented<S, C> {
    /// Segments starting at the indices `starts` (increasing), over `total`
    /// indices, sharing `buckets`.
    pub fn new(starts: &[u64], total: u64, buckets: usize) -> Self {
        let total = total.max(1) as f64;
        let mut next: std::collections::VecDeque<(u64, usize)> = starts
            .iter()
            .enumerate()
            .map(|(i, &start)| {
                let end = starts.get(i + 1).map_or(total as u64, |&e| e);
                let share = (buckets as f64 * end.saturating_sub(start) as f64 / total).ceil();
                (start, (share as usize).max(SEGMENT_BUCKETS))
            })
            .collect();
        // Before the first segment, or without any: a segment of its own.
        let first = match next.front() {
            Some(&(0, b)) => {
                next.pop_front();
                b
            }
            Some(_) => SEGMENT_BUCKETS,
            None => buckets,
        };
        Segmented {
            next,
            current: Thinning::new(first),
            done: Vec::new(),
            thinned: false,
        }
    }

    /// Records `sample` at `index` (after every index recorded before).
    pub fn push(&mut self, index: u64, sample: S) {
        while let Some(&(start, buckets)) = self.next.front()
            && index >= start
        {
            self.next.pop_front();
            let finished = std::mem::replace(&mut self.current, Thinning::new(buckets));
            self.thinned |= finished.is_thinned();
            self.done.extend(finished.kept());
        }
        self.current.push(index, sample);
    }

    /// Whether samples were dropped.
    pub fn is_thinned(&self) -> bool {
        self.thinned || self.current.is_thinned()
    }

    /// The kept samples with their indices, in index order.
    pub fn kept(&self) -> Vec<(u64, S)> {
        let mut out = self.done.clone();
        out.extend(self.current.kept());
        out
    }
}

impl<const C: usize> Channels<C> for [f64; C] {
    fn channel(&self, c: usize) -> f64 {
        self[c]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_short_record_keeps_every_sample() {
        let mut t = Thinning::<[f64; 1], 1>::new(100);
        for k in 0..99 {
            t.push(k, [k as f64]);
        }
        assert!(!t.is_thinned());
        let kept = t.kept();
        assert_eq!(kept.len(), 99);
        assert!(kept.iter().enumerate().all(|(i, (k, _))| *k == i as u64));
    }

    #[test]
    fn ten_million_samples_keep_a_bounded_few_and_every_extreme() {
        let mut t = Thinning::<[f64; 2], 2>::new(1024);
        let n = 10_000_000u64;
        let (up, down) = (7_654_321, 1_234_567);
        for k in 0..n {
            let wave = (k as f64 * 1e-4).sin();
            let a = if k == up { 50.0 } else { wave };
            let b = if k == down { -50.0 } else { -wave };
            t.push(k, [a, b]);
        }
        assert!(t.is_thinned());
        let kept = t.kept();
        assert!(kept.len() <= 6 * 1024, "{}", kept.len());
        assert!(kept.contains(&(up, [50.0, -(up as f64 * 1e-4).sin()])));
        assert!(kept.iter().any(|&(k, s)| k == down && s[1] == -50.0));
        assert_eq!(kept.first().map(|k| k.0), Some(0));
        assert_eq!(kept.last().map(|k| k.0), Some(n - 1));
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0));
        // The troughs and crests of the wave, not only the spikes.
        let lowest = kept.iter().map(|k| k.1[0]).fold(f64::INFINITY, f64::min);
        assert!(lowest < -0.9999, "{lowest}");
    }

    #[test]
    fn a_short_segment_keeps_its_samples_beside_a_long_one() {
        // 100 samples, then 10⁶, then 100: the short ones are kept whole.
        let starts = [0, 100, 1_000_100];
        let n = 1_000_200;
        let mut t = Segmented::<[f64; 1], 1>::new(&starts, n, 1024);
        for k in 0..n {
            t.push(k, [(k as f64 * 1e-3).sin()]);
        }
        assert!(t.is_thinned());
        let kept = t.kept();
        assert!(
            kept.len() <= 4 * (1024 + 3 * SEGMENT_BUCKETS),
            "{}",
            kept.len()
        );
        for short in [0..100, 1_000_100..n] {
            assert_eq!(kept.iter().filter(|(k, _)| short.contains(k)).count(), 100);
        }
        assert!(kept.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn nan_is_never_kept_as_an_extreme() {
        let mut t = Thinning::<[f64; 1], 1>::new(2);
        for k in 0..64 {
            t.push(k, [if k == 10 { f64::NAN } else { 1.0 }]);
        }
        assert!(t.kept().iter().all(|(k, _)| *k != 10));
    }
}
