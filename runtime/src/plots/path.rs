//! `path`: the wrist-centre path, planned vs executed, at equal scale on both
//! axes (the paper's Fig. 3). A planar program shows the (y, z) plane; when
//! joint 1 moves, the side view (y, z) and the top view (x, y) side by side.

use super::series::{Series, is_path_move};
use super::style::{self, Context, Fonts};
use super::thin;
use super::{DrawError, DrawResult};
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

pub fn size(data: &Series) -> (u32, u32) {
    if data.is_spatial() {
        (style::WIDTH + 300, style::HEIGHT)
    } else {
        (style::WIDTH, style::HEIGHT)
    }
}

/// Which coordinates (0 = x, 1 = y, 2 = z) a view plots, and their names.
struct View {
    h: usize,
    v: usize,
    h_desc: &'static str,
    v_desc: &'static str,
}

const SIDE: View = View {
    h: 1,
    v: 2,
    h_desc: "y (mm)",
    v_desc: "z (mm)",
};
const TOP: View = View {
    h: 0,
    v: 1,
    h_desc: "x (mm)",
    v_desc: "y (mm)",
};

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    if data.is_spatial() {
        let area = ctx.titled(
            root,
            "Wrist-centre path, two projections",
            &data.profile_names(),
        )?;
        let panels = area.split_evenly((1, 2));
        let side = panels[0].titled("side view: (y, z)", ctx.font.panel())?;
        view(&side, data, &ctx.font, &SIDE)?;
        let top = panels[1].titled("top view: (x, y)", ctx.font.panel())?;
        view(&top, data, &ctx.font, &TOP)
    } else {
        let area = ctx.titled(
            root,
            "Wrist-centre path in the (y, z) plane",
            &data.profile_names(),
        )?;
        view(&area, data, &ctx.font, &SIDE)
    }
}

fn view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    data: &Series,
    fonts: &Fonts,
    view: &View,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let project = |p: &[f64; 3]| (p[view.h], p[view.v]);
    let planned: Vec<(f64, f64)> = data.planned_wc.iter().map(project).collect();
    let executed: Option<Vec<(f64, f64)>> = data
        .actual_wc
        .as_ref()
        .map(|a| a.iter().map(project).collect());
    let programmed: Vec<Vec<(f64, f64)>> = data
        .programmed
        .iter()
        .map(|m| m.iter().map(project).collect())
        .collect();
    let all = || {
        planned
            .iter()
            .chain(executed.iter().flatten())
            .chain(programmed.iter().flatten())
    };
    let h = style::bounds(all().map(|p| p.0));
    let v = style::bounds(all().map(|p| p.1));

    // Equal scale: widen the narrower range to the plotting area's aspect.
    let (h, v) = (style::padded(h, 0.06, 10.0), style::padded(v, 0.06, 10.0));
    let (w_px, h_px) = style::chart(area, h, v, None)?
        .plotting_area()
        .dim_in_pixel();
    let (h, v) = equal_aspect(h, v, f64::from(w_px.max(1)), f64::from(h_px.max(1)));

    let mut chart = style::chart(area, h, v, None)?;
    style::mesh(&mut chart, fonts, view.h_desc, view.v_desc)?;

    // The whole plan, every DDA instant, thin; the path moves over it thick,
    // so that the joint moves (goto) to and between paths stand apart.
    let path_moves: Vec<&[(f64, f64)]> = data
        .moves
        .iter()
        .filter(|m| is_path_move(m.profile))
        .filter_map(|m| planned.get(m.first..=m.last.min(planned.len().saturating_sub(1))))
        .collect();
    let underlay = chart.draw_series(LineSeries::new(
        thin::for_view(&chart, &planned).points().iter().copied(),
        style::GREY.stroke_width(1),
    ))?;
    if path_moves.len() < data.moves.len() {
        underlay
            .label("planned joint move (goto)")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], style::GREY));
    }
    // The corners as programmed, under the blended path: where the plan
    // cuts a corner, its tip shows beside it.
    for (n, corners) in programmed.iter().enumerate() {
        let thinned = thin::for_view(&chart, corners);
        let drawn = chart.draw_series(DashedLineSeries::new(
            thinned.points().iter().copied(),
            style::PROGRAMMED_DASH.0,
            style::PROGRAMMED_DASH.1,
            style::PROGRAMMED.stroke_width(1),
        ))?;
        if n == 0 {
            drawn.label("programmed").legend(|(x, y)| {
                DashedPathElement::new(
                    vec![(x, y), (x + 24, y)],
                    style::PROGRAMMED_DASH.0,
                    style::PROGRAMMED_DASH.1,
                    style::PROGRAMMED.stroke_width(1),
                )
            });
        }
    }
    for (n, segment) in path_moves.iter().enumerate() {
        let thinned = thin::for_view(&chart, segment);
        let width = if data.thinned {
            1
        } else {
            style::LINE_WIDTH + 1
        };
        let drawn = chart.draw_series(LineSeries::new(
            thinned.points().iter().copied(),
            style::PLANNED.stroke_width(width),
        ))?;
        if n == 0 {
            drawn
                .label("planned path")
                .legend(style::swatch(style::PLANNED));
        }
    }
    if let Some(executed) = &executed {
        let thinned = thin::for_view(&chart, executed);
        style::executed_curve(&mut chart, &thinned, "executed".into())?;
    }
    if let (Some(&start), Some(&end)) = (planned.first(), planned.last()) {
        chart
            .draw_series(std::iter::once(Circle::new(start, 6, BLACK.filled())))?
            .label("program start")
            .legend(|(x, y)| Circle::new((x + 12, y), 5, BLACK.filled()));
        chart
            .draw_series(std::iter::once(TriangleMarker::new(
                end,
                8,
                style::VERMILLION.filled(),
            )))?
            .label("program end")
            .legend(|(x, y)| TriangleMarker::new((x + 12, y), 7, style::VERMILLION.filled()));
    }
    let corner = style::free_corner(all().copied(), h, v);
    style::legend(&mut chart, fonts, corner)?;
    Ok::<(), DrawError>(())
}

/// Ranges with the same units per pixel on both axes, each centred on its own.
fn equal_aspect(h: (f64, f64), v: (f64, f64), w_px: f64, h_px: f64) -> ((f64, f64), (f64, f64)) {
    let scale = ((h.1 - h.0) / w_px).max((v.1 - v.0) / h_px);
    let widen = |r: (f64, f64), px: f64| {
        let mid = 0.5 * (r.0 + r.1);
        (mid - 0.5 * scale * px, mid + 0.5 * scale * px)
    };
    (widen(h, w_px), widen(v, h_px))
}
