//! Where the dominant joint changes along a path.

use crate::joint_path::JointPath;
use crate::program::DominanceSwitch;
use crate::robot::MotionLimits;
use std::ops::Range;

/// Relative margin a new joint must lead by before a switch is reported, so
/// that two joints running neck and neck do not report a switch per sample.
const HYSTERESIS: f64 = 1e-6;

/// Intervals from which [`switches`] shares the work with a second thread.
const PARALLEL_INTERVALS: usize = 40_000;

/// The arc lengths where another joint becomes the one at its velocity limit (eq 24).
///
/// A long path's second half is scanned on another thread from a guess (no
/// joint dominant yet), then scanned again from the first half's dominant
/// joint until both scans have the same one: from there on they find the
/// same switches, so the result is one pass's. They agree at the first
/// interval whose leader leads by the margin, usually the first of the half.
pub fn switches(path: &JointPath, limits: &MotionLimits) -> Vec<DominanceSwitch> {
    let n = path.intervals();
    let scan = |intervals: Range<usize>| {
        let mut dominant = None;
        let found: Vec<(usize, DominanceSwitch)> = intervals
            .filter_map(|k| step(path, limits, k, &mut dominant).map(|s| (k, s)))
            .collect();
        (found, dominant)
    };
    if n < PARALLEL_INTERVALS {
        return scan(0..n).0.into_iter().map(|(_, s)| s).collect();
    }
    let m = n / 2;
    let ((low, mut dominant), (high, _)) = crate::halves::both(|| scan(0..m), || scan(m..n));
    let mut out: Vec<DominanceSwitch> = low.into_iter().map(|(_, s)| s).collect();
    let mut guessed = None;
    for k in m..n {
        out.extend(step(path, limits, k, &mut dominant));
        step(path, limits, k, &mut guessed);
        if dominant == guessed {
            out.extend(high.iter().filter(|(at, _)| *at > k).map(|(_, s)| *s));
            break;
        }
    }
    out
}

/// Interval `k` after `dominant`: the switch it makes, if any.
fn step(
    path: &JointPath,
    limits: &MotionLimits,
    k: usize,
    dominant: &mut Option<usize>,
) -> Option<DominanceSwitch> {
    let d = path.delta(k);
    let t = [0, 1, 2].map(|j| d[j].abs() / limits.vmax[j]);
    let lead = (0..3).fold(0, |best, j| if t[j] > t[best] { j } else { best });
    match *dominant {
        None if t[lead] > 0.0 => *dominant = Some(lead),
        Some(c) if lead != c && t[lead] > t[c] * (1.0 + HYSTERESIS) => {
            *dominant = Some(lead);
            return Some(DominanceSwitch {
                lambda: path.lambda[k],
                from_joint: c as u8 + 1,
                to_joint: lead as u8 + 1,
            });
        }
        _ => {}
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a path long enough for two threads the switches are one pass's,
    /// where the second half begins in a tie that its scan alone resolves
    /// the other way (joints 1 and 3 equal: it would take joint 1 as the
    /// dominant one, and report the switch after the tie as from joint 1).
    #[test]
    fn switches_found_in_halves_are_those_of_one_pass() {
        let n = 2 * PARALLEL_INTERVALS + 11;
        let m = n / 2;
        let leaders = |k: usize| match k {
            k if k < 1000 => vec![0],
            k if k < m => vec![2],
            k if k < m + 10 => vec![0, 2],
            k if k < m + 500 => vec![1],
            _ => vec![0],
        };
        let mut q = vec![[0.0; 3]];
        for k in 0..n {
            let mut step = [1e-4; 3];
            for j in leaders(k) {
                step[j] = 2e-4;
            }
            let last = q[k];
            q.push([0, 1, 2].map(|j| last[j] + step[j]));
        }
        let path = JointPath {
            lambda: (0..=n).map(|i| i as f64 * 1e-4).collect(),
            segment: vec![0; n + 1],
            corners: Vec::new(),
            q,
        };
        let limits = MotionLimits {
            vmax: [1.0; 3],
            amax: [None; 3],
        };
        let found = switches(&path, &limits);
        let mut dominant = None;
        let one: Vec<_> = (0..n)
            .filter_map(|k| step(&path, &limits, k, &mut dominant))
            .collect();
        assert_eq!(found, one);
        let at = |s: &DominanceSwitch| (s.from_joint, s.to_joint);
        assert_eq!(
            one.iter().map(at).collect::<Vec<_>>(),
            [(1, 3), (3, 2), (2, 1)]
        );
        assert_eq!(one[1].lambda, path.lambda[m + 10]);
    }
}
