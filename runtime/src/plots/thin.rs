//! Long time series thinned to what the figure can show: a program of 10⁵
//! DDA cycles or more has many samples per pixel column, and drawing them all
//! makes SVGs of megabytes without showing more. Every time-series curve goes
//! through [`for_chart`], which keeps per pixel column the first, the lowest,
//! the highest and the last sample, so a single-cycle peak stays visible and
//! the curve still joins its neighbours where it did. The wrist-centre path
//! is not a function of x: [`for_view`] drops the samples closer than half a
//! pixel to the last one kept instead. The series of a long run arrive
//! already thinned as they were recorded ([`crate::thinning`], bounded
//! memory); this is the figure's own bound on what it draws.

use super::style::{Chart, LINE_WIDTH};
use plotters::prelude::DrawingBackend;
use std::borrow::Cow;

/// Samples kept per pixel column: first, lowest, highest, last.
const KEPT_PER_COLUMN: usize = 4;

/// `points` (ordered by x) thinned to the chart's plotting width.
pub fn for_chart<'p, DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    points: &'p [(f64, f64)],
) -> Thinned<'p> {
    let x = chart.x_range();
    let columns = chart.plotting_area().dim_in_pixel().0;
    Thinned(per_column(points, (x.start, x.end), columns))
}

/// A curve ready to draw: the samples kept, and whether any were dropped.
pub struct Thinned<'p>(Cow<'p, [(f64, f64)]>);

impl Thinned<'_> {
    pub fn points(&self) -> &[(f64, f64)] {
        &self.0
    }

    /// Whether samples were dropped, so that the curve is dense.
    pub fn is_thinned(&self) -> bool {
        matches!(self.0, Cow::Owned(_))
    }

    /// The stroke width. A thinned curve zigzags between each column's
    /// lowest and highest sample; drawn wider than a pixel, the bitmap
    /// backend's mitred joins at those turns spike far out of the chart. At
    /// four samples a column, one pixel fills the band anyway.
    pub fn line_width(&self) -> u32 {
        if self.is_thinned() { 1 } else { LINE_WIDTH }
    }
}

/// A long wrist-centre path without the samples closer than half a pixel to
/// the last one kept (the first and last are always kept).
pub fn for_view<'p, DB: DrawingBackend>(
    chart: &Chart<'_, DB>,
    points: &'p [(f64, f64)],
) -> Thinned<'p> {
    let (w, h) = chart.plotting_area().dim_in_pixel();
    if points.len() <= KEPT_PER_COLUMN * w.max(h) as usize {
        return Thinned(Cow::Borrowed(points));
    }
    let (x, y) = (chart.x_range(), chart.y_range());
    let per_px = (
        (x.end - x.start) / f64::from(w.max(1)),
        (y.end - y.start) / f64::from(h.max(1)),
    );
    Thinned(Cow::Owned(apart(points, per_px, 0.5)))
}

/// The samples at least `min_px` pixels from the previous one kept, with
/// `per_px` the units per pixel on each axis; the last sample always.
fn apart(points: &[(f64, f64)], per_px: (f64, f64), min_px: f64) -> Vec<(f64, f64)> {
    let mut kept: Vec<(f64, f64)> = Vec::new();
    for &p in points {
        let far = kept.last().is_none_or(|&(kx, ky)| {
            let (dx, dy) = ((p.0 - kx) / per_px.0, (p.1 - ky) / per_px.1);
            dx.hypot(dy) >= min_px
        });
        if far {
            kept.push(p);
        }
    }
    if let (Some(&last), Some(kept_last)) = (points.last(), kept.last_mut())
        && *kept_last != last
    {
        kept.push(last);
    }
    kept
}

/// `points`, ordered by x, with at most the first, lowest, highest and last
/// of those falling in each of `columns` equal columns of `x`, in their
/// original order. Short series come back untouched.
pub fn per_column(points: &[(f64, f64)], x: (f64, f64), columns: u32) -> Cow<'_, [(f64, f64)]> {
    let columns = columns.max(1) as usize;
    let span = x.1 - x.0;
    if points.len() <= KEPT_PER_COLUMN * columns || span.is_nan() || span <= 0.0 {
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
    fn a_path_keeps_points_half_a_pixel_apart_and_its_ends() {
        // 10 000 samples along a 100-pixel line, then a 1-pixel hook.
        let mut points: Vec<(f64, f64)> =
            (0..=10_000).map(|k| (f64::from(k) * 0.01, 0.0)).collect();
        points.push((100.0, 0.3));
        let kept = apart(&points, (1.0, 1.0), 0.5);
        assert!(kept.len() <= 202, "{}", kept.len());
        assert_eq!(kept.first(), points.first());
        assert_eq!(kept.last(), points.last());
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
