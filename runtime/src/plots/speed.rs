//! `speed`: the path speed dλ/dt against the arc length λ for each path move,
//! from consecutive planned samples over the DDA period.

use super::DrawResult;
use super::series::Series;
use super::style::{self, Context};
use plotters::coord::Shift;
use plotters::prelude::*;

pub fn size(_data: &Series) -> (u32, u32) {
    (style::WIDTH, style::HEIGHT)
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let area = ctx.titled(
        root,
        &ctx.heading("Path speed along the path", &data.profiles()),
    )?;
    let all = || data.speed.iter().flat_map(|c| c.points.iter().copied());
    let x = style::padded(style::bounds(all().map(|p| p.0).chain([0.0])), 0.02, 1.0);
    let y = style::padded(style::bounds(all().map(|p| p.1).chain([0.0])), 0.08, 1.0);
    // Speeds are never negative (λ only grows): the axis starts at 0.
    let y = (0.0, y.1);
    let mut chart = style::chart(&area, x, y, None)?;
    style::mesh(&mut chart, &ctx.font, "λ, arc length (mm)", "dλ/dt (mm/s)")?;
    for (n, curve) in data.speed.iter().enumerate() {
        let colour = style::MOVE_COLOURS[n % style::MOVE_COLOURS.len()];
        chart
            .draw_series(LineSeries::new(
                curve.points.iter().copied(),
                colour.stroke_width(style::LINE_WIDTH),
            ))?
            .label(format!("move {}: {}", curve.index, curve.profile.name()))
            .legend(style::swatch(colour));
    }
    let corner = style::free_corner(all(), x, y);
    style::legend(&mut chart, &ctx.font, corner)?;
    Ok(())
}
