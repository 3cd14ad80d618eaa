//! `latency`: the real-time histograms of a run, wake-up lateness above and slack below
//! (counts on a log scale, so the rare late cycles that matter stay visible), each with its
//! p50 / p99 / p99.9 / max in the caption.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::style::{self, Context};
use super::{DrawError, DrawResult, PlotError};
use crate::exec::histogram::BIN_LOWER_RATIO;
use crate::exec::{LatencyHistogram, Lateness};

/// Draws `lateness` into the SVG file `path`.
pub fn write(lateness: &Lateness, path: &Path) -> Result<(), PlotError> {
    let ctx = Context {
        title: "",
        font: style::Fonts::find()?,
    };
    {
        let root =
            SVGBackend::new(path, (style::WIDTH, 50 + 2 * style::PANEL_HEIGHT)).into_drawing_area();
        draw(&root, lateness, &ctx).map_err(|DrawError(message)| PlotError::Drawing {
            path: path.to_path_buf(),
            message,
        })?;
    }
    std::fs::metadata(path)
        .map(|_| ())
        .map_err(|source| PlotError::Io {
            path: path.to_path_buf(),
            source,
        })
}

fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    l: &Lateness,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let area = root.titled("Real-time timing per DDA cycle", ctx.font.title())?;
    let panels = area.split_evenly((2, 1));
    panel(
        &panels[0],
        "wake-up lateness after the boundary",
        &l.wake,
        style::VERMILLION,
        ctx,
    )?;
    panel(
        &panels[1],
        "slack: time left after loading the next cycle",
        &l.slack,
        style::BLUE,
        ctx,
    )?;
    root.present()?;
    Ok(())
}

fn panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    what: &str,
    h: &LatencyHistogram,
    colour: RGBColor,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let us = |s: f64| s * 1e6;
    let x_max = us(h.bins.last().map_or(1e-6, |b| b.0)).max(1.0) * 1.05;
    let y_max = h.bins.iter().map(|b| b.1).max().unwrap_or(1).max(1) as f64 * 2.0;
    let caption = format!(
        "{what}: {} cycles, p50 {:.1} µs, p99 {:.1} µs, p99.9 {:.1} µs, max {:.1} µs",
        h.count,
        us(h.p50_s),
        us(h.p99_s),
        us(h.p999_s),
        us(h.max_s)
    );
    let mut chart = ChartBuilder::on(area)
        .caption(caption, ctx.font.panel())
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..x_max, (0.5..y_max).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("µs")
        .y_desc("cycles")
        .label_style(ctx.font.tick())
        .axis_desc_style(ctx.font.axis())
        .draw()?;
    chart.draw_series(h.bins.iter().map(|&(upper, n)| {
        let x1 = us(upper);
        Rectangle::new(
            [(x1 * BIN_LOWER_RATIO, 0.5), (x1, n as f64)],
            colour.filled(),
        )
    }))?;
    Ok(())
}
