//! `joints`: θ(t) in degrees for each moving joint, planned solid and
//! executed dashed, one panel per joint (the paper's Figs 4–5), with the move
//! boundaries marked.

use super::DrawResult;
use super::series::Series;
use super::style::{self, Context};
use super::thin;
use plotters::coord::Shift;
use plotters::prelude::*;

pub fn size(data: &Series) -> (u32, u32) {
    let panels = data.plotted_joints().len() as u32;
    (
        style::WIDTH,
        style::HEIGHT.max(50 + style::PANEL_HEIGHT * panels),
    )
}

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let joints = data.plotted_joints();
    let area = ctx.titled(root, "Joint angles", &data.profile_names())?;
    let panels = area.split_evenly((joints.len(), 1));
    let x = style::time_axis(data.time_range(), 2.0 * data.period_s.max(1e-3));
    for (n, (&j, panel)) in joints.iter().zip(&panels).enumerate() {
        let name = format!("θ{}", j + 1);
        let planned: Vec<(f64, f64)> = data
            .t
            .iter()
            .zip(&data.planned_deg)
            .map(|(t, q)| (*t, q[j]))
            .collect();
        let executed: Option<Vec<(f64, f64)>> = data
            .actual
            .as_ref()
            .map(|a| a.iter().map(|(t, q)| (*t, q[j])).collect());
        let all = || planned.iter().chain(executed.iter().flatten()).copied();
        let y = style::padded(style::bounds(all().map(|p| p.1)), 0.08, 1.0);

        let caption = format!("{name}(t), joint {}", j + 1);
        let mut chart = style::chart(panel, x, y, Some((&caption, &ctx.font)))?;
        let x_desc = if n + 1 == joints.len() { "t (s)" } else { "" };
        style::mesh(&mut chart, &ctx.font, x_desc, &format!("{name} (deg)"))?;
        style::move_boundaries(&mut chart, &data.moves, &ctx.font, n == 0)?;

        let thinned = thin::for_chart(&chart, &planned);
        chart
            .draw_series(LineSeries::new(
                thinned.points().iter().copied(),
                style::PLANNED.stroke_width(thinned.line_width()),
            ))?
            .label(format!("{name} planned"))
            .legend(style::swatch(style::PLANNED));
        if let Some(executed) = &executed {
            let thinned = thin::for_chart(&chart, executed);
            style::executed_curve(&mut chart, &thinned, format!("{name} executed"))?;
        }
        let labels = if n == 0 {
            style::label_anchors(&data.moves, y)
        } else {
            Vec::new()
        };
        let corner = style::free_corner(all().chain(labels), x, y);
        style::legend(&mut chart, &ctx.font, corner)?;
    }
    Ok(())
}
