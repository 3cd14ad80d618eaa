//! Long time series thinned to what the figure can show: a program of 10⁵
//! DDA cycles or more has many samples per pixel column, and drawing them all
//! makes SVGs of megabytes without showing more. Every time-series curve goes
//! through [`for_chart`], which keeps per pixel column the first, the lowest,
//! the highest and the last sample, so a single-cycle peak stays visible and
//! the curve still joins its neighbours where it did.

use super::style::Chart;
use plotters::prelude::DrawingBackend;
use std::borrow::Cow;

/// Samples kept per pixel column: first, lowest, highest, last.
const KEPT_PER_COLUMN: usize = 4;

/// `points` (ordered by x) thinned to the chart's plotting width.
pub fn for_chart<'p, DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    points: &'p [(f64, f64)],
) -> Cow<'p, [(f64, f64)]> {
    let x = chart.x_range();
    let columns = chart.plotting_area().dim_in_pixel().0;
    per_column(points, (x.start, x.end), columns)
}

/// `points`, ordered by x, with at most the first, lowest, highest and last
/// of those falling in each of `columns` equal columns of `x`, in their
/// original order. Short series come back untouched.
pub fn per_column(points: &[(f64, f64)], x: (f64, f64), columns: u32) -> Cow<'_, [(f64, f64)]> {
    let columns = columns.max(1) as usize;
    let span = x.1 - x.0;
    if points.len() <= KEPT_PER_COLUMN * columns || !(span > 0.0) {
        return Cow::Borrowed(points);
    }
    let column = |px: f64| {
        (((px - x.0) / span * columns as f64).floor()).clamp(0.0, (columns - 1) as f64) as usize
    };

    let mut kept = Vec::with_capacity(KEPT_PER_COLUMN * columns);
    let mut run: Option<Run> = None;
    for (i, &(px, py)) in points.iter().enumerate() {
        if !(px.is_finite() && py.is_finite()) {
            continue;
        }
        let c = column(px);
        match &mut run {
            Some(r) if r.column == c => r.add(i, py),
            _ => {
                if let Some(r) = run.take() {
                    r.emit(points, &mut kept);
                }
                run = Some(Run::new(c, i, py));
            }
        }
    }
    if let Some(r) = run {
        r.emit(points, &mut kept);
    }
    Cow::Owned(kept)
}

/// The samples of one pixel column seen so far, by index.
struct Run {
    column: usize,
    first: usize,
    lowest: (usize, f64),
    highest: (usize, f64),
    last: usize,
}

impl Run {
    fn new(column: usize, i: usize, y: f64) -> Self {
        Run {
            column,
            first: i,
            lowest: (i, y),
            highest: (i, y),
            last: i,
        }
    }

    fn add(&mut self, i: usize, y: f64) {
        if y < self.lowest.1 {
            self.lowest = (i, y);
        }
        if y > self.highest.1 {
            self.highest = (i, y);
        }
        self.last = i;
    }

    fn emit(&self, points: &[(f64, f64)], out: &mut Vec<(f64, f64)>) {
        let mut indices = [self.first, self.lowest.0, self.highest.0, self.last];
        indices.sort_unstable();
        let mut previous = None;
        for i in indices {
            if previous != Some(i) {
                out.push(points[i]);
                previous = Some(i);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_single_cycle_spike_in_a_million_stays_visible() {
        let n = 1_000_000;
        let spike = 654_321;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let y = if k == spike {
                    1500.0
                } else {
                    (k as f64 * 1e-3).sin()
                };
                (k as f64 * 0.015, y)
            })
            .collect();
        let x = (0.0, n as f64 * 0.015);
        let thinned = per_column(&points, x, 900);
        assert!(thinned.len() <= 4 * 900, "{}", thinned.len());
        assert!(thinned.contains(&points[spike]), "the spike is kept");
        // So are the troughs and crests, the ends, and the order.
        let lowest = thinned.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
        assert!(lowest < -0.999_99, "{lowest}");
        assert_eq!(thinned.first(), points.first());
        assert_eq!(thinned.last(), points.last());
        assert!(thinned.windows(2).all(|w| w[0].0 < w[1].0));
    }

    #[test]
    fn short_series_are_untouched() {
        let points: Vec<(f64, f64)> = (0..400).map(|k| (f64::from(k), 0.0)).collect();
        assert!(matches!(
            per_column(&points, (0.0, 400.0), 100),
            Cow::Borrowed(_)
        ));
    }

    #[test]
    fn a_step_curve_keeps_both_edges_of_each_step() {
        // Pulses per cycle drawn as steps: (t_k, v), (t_k+1, v) per cycle.
        let steps: Vec<(f64, f64)> = (0..100_000)
            .flat_map(|k| {
                let v = if k == 50_000 { -7.0 } else { 3.0 };
                [(f64::from(k), v), (f64::from(k + 1), v)]
            })
            .collect();
        let thinned = per_column(&steps, (0.0, 100_000.0), 1000);
        assert!(thinned.iter().any(|p| p.1 == -7.0));
        assert!(thinned.len() <= 4000);
    }
}
