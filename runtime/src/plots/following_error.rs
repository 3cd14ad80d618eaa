//! `following_error`: the card's error counter per axis over time, with the
//! counter's ±2047 range drawn when the error comes near it.

use super::DrawResult;
use super::series::Series;
use super::style::{self, Context, ERROR_COUNTER_LIMIT};
use plotters::coord::Shift;
use plotters::prelude::*;

pub fn size(_data: &Series) -> (u32, u32) {
    (style::WIDTH, style::HEIGHT)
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
    let errors = data.following_error.as_deref().unwrap_or(&[]);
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

    let area = ctx.titled(
        root,
        &ctx.heading(
            &format!("Following error (peak {peak} pulses)"),
            &data.profiles(),
        ),
    )?;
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
    let mut chart = style::chart(&area, x, y, None)?;
    style::mesh(&mut chart, &ctx.font, "t (s)", "error counter (pulses)")?;
    style::move_boundaries(&mut chart, &data.moves, &ctx.font, true)?;

    for &a in &axes {
        let colour = style::AXIS_COLOURS[a % style::AXIS_COLOURS.len()];
        let points = errors.iter().map(|(t, e)| (*t, f64::from(e[a])));
        chart
            .draw_series(LineSeries::new(
                points,
                colour.stroke_width(style::LINE_WIDTH),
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
    let corner = style::free_corner(all.chain(style::label_anchors(&data.moves, y)), x, y);
    style::legend(&mut chart, &ctx.font, corner)?;
    Ok(())
}
