//! `following_error`: how far the execution fell behind, twice over. Above,
//! the path error at the tool in mm (the executed wrist centre against the
//! planned path, see [`super::path_error`]); below, the card's error counter
//! per axis in pulses, with the counter's ±2047 range drawn when the error
//! comes near it. Either panel is left out when the trace lacks its data.

use super::DrawResult;
use super::series::{PathErrorSample, Series};
use super::style::{self, Context, ERROR_COUNTER_LIMIT};
use super::thin;
use plotters::coord::Shift;
use plotters::prelude::*;

pub fn size(data: &Series) -> (u32, u32) {
    let panels = panels(data) as u32;
    (
        style::WIDTH,
        style::HEIGHT.max(50 + style::PANEL_HEIGHT * panels),
    )
}

fn panels(data: &Series) -> usize {
    usize::from(data.path_error.is_some()) + usize::from(data.following_error.is_some())
}

/// Draw the counter's range when the error reaches this fraction of it.
const NEAR_LIMIT: f64 = 0.5;

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let area = ctx.titled(root, "Following error", &data.profile_names())?;
    let areas = area.split_evenly((panels(data).max(1), 1));
    let mut areas = areas.iter();
    if let Some(errors) = &data.path_error
        && let Some(panel) = areas.next()
    {
        path_error_panel(panel, data, errors, ctx)?;
    }
    if let Some(errors) = &data.following_error
        && let Some(panel) = areas.next()
    {
        counter_panel(panel, data, errors, ctx, data.path_error.is_none())?;
    }
    Ok(())
}

/// The executed wrist centre's distance to the planned path, mm, with the
/// peak distance to the plan of the same instant in the caption.
fn path_error_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    data: &Series,
    errors: &[PathErrorSample],
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let off_path: Vec<(f64, f64)> = errors.iter().map(|e| (e.t, e.off_path)).collect();
    let peak = |v: &mut dyn Iterator<Item = f64>| v.fold(0.0, f64::max);
    let caption = format!(
        "at the wrist centre: off the path peak {:.3} mm (behind the plan at the same instant: \
         peak {:.3} mm)",
        peak(&mut errors.iter().map(|e| e.off_path)),
        peak(&mut errors.iter().map(|e| e.behind))
    );
    let x = style::time_axis(data.time_range(), 2.0 * data.period_s.max(1e-3));
    // The lag along the path is many times the distance off it, and only
    // the latter spoils the seam: it alone sets the axis, the lag is noted.
    let y = style::padded(
        style::bounds(off_path.iter().map(|p| p.1).chain([0.0])),
        0.08,
        1e-3,
    );
    let y = (0.0, y.1);
    let mut chart = style::chart(panel, x, y, Some((&caption, &ctx.font)))?;
    let x_desc = if data.following_error.is_none() {
        "t (s)"
    } else {
        ""
    };
    style::mesh(&mut chart, &ctx.font, x_desc, "path error (mm)")?;
    style::move_boundaries(&mut chart, &data.moves, &ctx.font, true)?;
    let thinned = thin::for_chart(&chart, &off_path);
    chart
        .draw_series(LineSeries::new(
            thinned.points().iter().copied(),
            style::EXECUTED.stroke_width(thinned.line_width()),
        ))?
        .label("executed: distance to the planned path")
        .legend(style::swatch(style::EXECUTED));
    let corner = style::free_corner(
        off_path
            .iter()
            .copied()
            .chain(style::label_anchors(&data.moves, y)),
        x,
        y,
    );
    style::legend(&mut chart, &ctx.font, corner)
}
/// The card's error counter per axis, pulses.
fn counter_panel<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    data: &Series,
    errors: &[(f64, [i32; 3])],
    ctx: &Context,
    labels: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let axes: Vec<usize> = if data.axes.is_empty() {
        (0..3).collect()
    } else {
        data.axes.iter().map(|&(a, _)| a).collect()
    };
    let peak = errors
        .iter()
        .flat_map(|(_, e)| axes.iter().map(|&a| e[a].unsigned_abs()))
        .max()
        .unwrap_or(0);
    let limit = f64::from(ERROR_COUNTER_LIMIT);
    let near = f64::from(peak) >= NEAR_LIMIT * limit;

    let caption = format!("on the card: error counter, peak {peak} pulses");
    let x = style::time_axis(data.time_range(), 2.0 * data.period_s.max(1e-3));
    let b = style::bounds(
        errors
            .iter()
            .flat_map(|(_, e)| axes.iter().map(|&a| f64::from(e[a])))
            .chain([0.0]),
    );
    let b = if near {
        style::union(b, Some((-limit, limit)))
    } else {
        b
    };
    let y = style::padded(b, 0.08, 4.0);
    let mut chart = style::chart(panel, x, y, Some((&caption, &ctx.font)))?;
    style::mesh(&mut chart, &ctx.font, "t (s)", "error counter (pulses)")?;
    style::move_boundaries(&mut chart, &data.moves, &ctx.font, labels)?;

    for &a in &axes {
        let colour = style::AXIS_COLOURS[a % style::AXIS_COLOURS.len()];
        let points: Vec<(f64, f64)> = errors.iter().map(|(t, e)| (*t, f64::from(e[a]))).collect();
        let thinned = thin::for_chart(&chart, &points);
        chart
            .draw_series(LineSeries::new(
                thinned.points().iter().copied(),
                colour.stroke_width(thinned.line_width()),
            ))?
            .label(format!("axis {}", a + 1))
            .legend(style::swatch(colour));
    }
    if near {
        style::limit_lines(
            &mut chart,
            limit,
            format!("counter range ±{ERROR_COUNTER_LIMIT}"),
        )?;
    }
    let all = errors
        .iter()
        .flat_map(|(t, e)| axes.iter().map(move |&a| (*t, f64::from(e[a]))));
    let anchors = if labels {
        style::label_anchors(&data.moves, y)
    } else {
        Vec::new()
    };
    let corner = style::free_corner(all.chain(anchors), x, y);
    style::legend(&mut chart, &ctx.font, corner)
}
