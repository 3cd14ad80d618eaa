//! The path error at the tool: how far the executed wrist centre (forward
//! kinematics of the executed joints) is from the planned path, in mm. The
//! error counter says how many pulses an axis lags; this says what that does
//! to the weld seam.
//!
//! The planned path is the polyline through the planned wrist centre at the
//! DDA instants (at 15 ms and 100 mm/s its chords are 1.5 mm apart, and a
//! chord of a 50 mm arc is then within 0.006 mm of the arc).

use nalgebra::Vector3;

/// Planned samples either side of the same instant searched for the nearest
/// point: half a second at 15 ms, more than any lag that has not faulted.
const SEARCH: usize = 32;

/// For each executed wrist centre (mm) with the index of the planned
/// sample of the same instant (past the last: settling after the plan's
/// end): its distance to the nearest point of the planned polyline near
/// that instant, and its distance to the planned point of the same instant.
/// `planned(k)` is sample k of `count`, computed once per window (executed
/// samples may skip cycles, as a thinned trace does).
pub fn along(
    planned: impl Fn(usize) -> [f64; 3],
    count: usize,
    executed: impl Iterator<Item = (usize, [f64; 3])>,
) -> Vec<(f64, f64)> {
    let Some(last) = count.checked_sub(1) else {
        return Vec::new();
    };
    let point = |p: [f64; 3]| Vector3::new(p[0], p[1], p[2]);
    let mut window = Window::default();
    executed
        .map(|(i, e)| {
            let e = point(e);
            let here = i.min(last);
            let (lo, hi) = (here.saturating_sub(SEARCH), (here + SEARCH).min(last));
            window.cover(lo, hi, |k| point(planned(k)));
            let behind = (e - window.at(here)).norm();
            let off_path = (lo..hi.max(lo + 1))
                .map(|k| to_segment(e, window.at(k), window.at((k + 1).min(last))))
                .fold(behind, f64::min);
            (off_path, behind)
        })
        .collect()
}

/// The planned points `first..first + points.len()`, slid forward.
#[derive(Default)]
struct Window {
    first: usize,
    points: std::collections::VecDeque<Vector3<f64>>,
}

impl Window {
    /// Holds `lo..=hi` (both never decrease from one call to the next).
    fn cover(&mut self, lo: usize, hi: usize, point: impl Fn(usize) -> Vector3<f64>) {
        let end = self.first + self.points.len();
        if lo >= end || lo < self.first {
            self.points.clear();
            self.first = lo;
        }
        while self.first < lo {
            self.points.pop_front();
            self.first += 1;
        }
        for k in self.first + self.points.len()..=hi {
            self.points.push_back(point(k));
        }
    }

    fn at(&self, k: usize) -> Vector3<f64> {
        self.points[k - self.first]
    }
}

/// Distance from `p` to the segment `a`–`b`.
fn to_segment(p: Vector3<f64>, a: Vector3<f64>, b: Vector3<f64>) -> f64 {
    let ab = b - a;
    let len2 = ab.norm_squared();
    let s = if len2 > 0.0 {
        ((p - a).dot(&ab) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p - (a + s * ab)).norm()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagging_along_a_line_is_behind_the_plan_but_on_the_path() {
        // The plan runs along y at 1 mm per sample; the arm is 3 samples late
        // and 0.2 mm off to the side.
        let planned: Vec<[f64; 3]> = (0..50).map(|k| [0.0, f64::from(k), 0.0]).collect();
        let executed: Vec<[f64; 3]> = (0..50)
            .map(|k| [0.0, f64::from(k - 3).max(0.0), 0.2])
            .collect();
        let errors = along(
            |k| planned[k],
            planned.len(),
            executed.iter().copied().enumerate(),
        );
        let (off_path, behind) = errors[20];
        assert!((off_path - 0.2).abs() < 1e-12, "{off_path}");
        assert!((behind - (9.0f64 + 0.04).sqrt()).abs() < 1e-12, "{behind}");
    }

    #[test]
    fn settling_after_the_end_is_measured_from_the_end() {
        let planned = [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        let executed = [[0.0, 0.5, 0.0], [0.0, 0.9, 0.0], [0.0, 1.0, 0.1]];
        let errors = along(
            |k| planned[k],
            planned.len(),
            executed.iter().copied().enumerate(),
        );
        assert_eq!(errors.len(), 3);
        assert!((errors[2].0 - 0.1).abs() < 1e-12);
        assert!((errors[2].1 - 0.1).abs() < 1e-12);
    }

    #[test]
    fn nothing_planned_nothing_measured() {
        let none = |_| unreachable!("nothing planned");
        assert!(along(none, 0, [(0, [1.0, 2.0, 3.0])].into_iter()).is_empty());
    }
}
