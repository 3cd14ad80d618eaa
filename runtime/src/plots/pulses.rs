//! `pulses`: the pulse number sent for each DDA cycle, one panel per card
//! axis in use (the paper's Figs 6–7), with the card's maximum noted.

use super::DrawResult;
use super::series::Series;
use super::style::{self, Context};
use super::thin;
use plotters::coord::Shift;
use plotters::prelude::*;

pub fn size(data: &Series) -> (u32, u32) {
    let panels = data.axes.len().max(1) as u32;
    (
        style::WIDTH,
        style::HEIGHT.max(50 + style::PANEL_HEIGHT * panels),
    )
}

/// Draw the card's ±maximum as lines when the peak comes this close to it.
const NEAR_LIMIT: f64 = 0.6;

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let heading = format!(
        "Pulses per DDA cycle (T = {:.3} ms, {} cycles)",
        data.period_s * 1e3,
        data.cycles
    );
    let area = ctx.titled(root, &heading, &data.profile_names())?;
    if data.axes.is_empty() {
        let mut chart = style::chart(&area, (0.0, 1.0), (-1.0, 1.0), None)?;
        style::mesh(&mut chart, &ctx.font, "t (s)", "pulses per cycle")?;
        chart.draw_series(std::iter::once(Text::new(
            "no axis in use".to_string(),
            (0.4, 0.0),
            ctx.font.axis(),
        )))?;
        return Ok(());
    }
    let panels = area.split_evenly((data.axes.len(), 1));
    let x = style::time_axis(data.time_range(), 2.0 * data.period_s.max(1e-3));
    let max = f64::from(data.max_pulses);
    for (n, (&(axis, joint), panel)) in data.axes.iter().zip(&panels).enumerate() {
        // Each cycle's pulses hold from its start to its end: a step curve.
        let steps: Vec<(f64, f64)> = data
            .pulses
            .iter()
            .flat_map(|c| {
                let v = f64::from(c.pulses[axis]);
                [(c.span.0, v), (c.span.1, v)]
            })
            .collect();
        let peak = data
            .pulses
            .iter()
            .map(|c| c.pulses[axis].unsigned_abs())
            .max()
            .unwrap_or(0);
        let near = max > 0.0 && f64::from(peak) >= NEAR_LIMIT * max;
        let mut b = style::bounds(steps.iter().map(|p| p.1).chain([0.0]));
        if near {
            b = style::union(b, Some((-max, max)));
        }
        let y = style::padded(b, 0.08, 10.0);

        let drives = if joint > 0 {
            format!(" → joint {joint}")
        } else {
            String::new()
        };
        let caption = format!(
            "card axis {}{drives}: peak {peak} pulses/cycle, card max ±{}",
            axis + 1,
            data.max_pulses
        );
        let mut chart = style::chart(panel, x, y, Some((&caption, &ctx.font)))?;
        let x_desc = if n + 1 == data.axes.len() {
            "t (s)"
        } else {
            ""
        };
        style::mesh(
            &mut chart,
            &ctx.font,
            x_desc,
            &format!("axis {} (pulses)", axis + 1),
        )?;
        style::move_boundaries(&mut chart, &data.moves, &ctx.font, n == 0)?;
        let colour = style::AXIS_COLOURS[axis % style::AXIS_COLOURS.len()];
        let thinned = thin::for_chart(&chart, &steps);
        chart
            .draw_series(LineSeries::new(
                thinned.points().iter().copied(),
                colour.stroke_width(thinned.line_width()),
            ))?
            .label(format!("axis {} pulses", axis + 1))
            .legend(style::swatch(colour));
        if near {
            style::limit_lines(&mut chart, max, format!("card max ±{}", data.max_pulses))?;
        }
        let labels = if n == 0 {
            style::label_anchors(&data.moves, y)
        } else {
            Vec::new()
        };
        let curve = data
            .pulses
            .iter()
            .map(|c| (c.span.0, f64::from(c.pulses[axis])));
        let corner = style::free_corner(curve.chain(labels), x, y);
        style::legend(&mut chart, &ctx.font, corner)?;
    }
    Ok(())
}
