//! `speed`: the path speed λ̇ against the arc length λ, one panel per path
//! move, drawn over the planner's bounds: the velocity-limit curve
//! min_j θ̇max/|θ′_j| and, below it, the acceleration-feasible bound. Where
//! the profile touches a bound, a joint limit is what sets the speed. The
//! legend gives the energy a `constant_energy` move holds.

use super::DrawResult;
use super::series::{Series, SpeedCurve};
use super::style::{self, Context};
use super::thin;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

/// Path moves drawn, one panel each; a figure of more would be unreadable.
const MAX_PANELS: usize = 6;

/// The bounds can be far above the profile (where every joint barely turns);
/// the axis stops at this multiple of the profile's peak.
const BOUND_HEADROOM: f64 = 2.0;

/// Dash patterns of the two bounds, pixels.
const VELOCITY_LIMIT_DASH: (u32, u32) = (10, 5);
const FEASIBLE_DASH: (u32, u32) = (3, 3);

pub fn size(data: &Series) -> (u32, u32) {
    let panels = data.speed.len().clamp(1, MAX_PANELS) as u32;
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
    let area = ctx.titled(root, "Path speed along the path", &data.profile_names())?;
    let shown = &data.speed[..data.speed.len().min(MAX_PANELS)];
    let panels = area.split_evenly((shown.len().max(1), 1));
    let left_out = data.speed.len() - shown.len();
    for (n, (curve, panel)) in shown.iter().zip(&panels).enumerate() {
        let last = n + 1 == shown.len();
        let mut caption = format!("move {}: {}", curve.index, curve.profile.name());
        if last && left_out > 0 {
            caption.push_str(&format!(" (and {left_out} more path moves, not drawn)"));
        }
        let colour = style::MOVE_COLOURS[n % style::MOVE_COLOURS.len()];
        panel_of(panel, curve, colour, &caption, last, ctx)?;
    }
    Ok(())
}

fn panel_of<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    curve: &SpeedCurve,
    colour: RGBColor,
    caption: &str,
    x_desc: bool,
    ctx: &Context,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let lambdas = curve
        .points
        .iter()
        .map(|p| p.0)
        .chain(curve.bounds.iter().map(|b| b.0));
    let x = style::padded(style::bounds(lambdas.chain([0.0])), 0.02, 1.0);
    let peak = curve.points.iter().map(|p| p.1).fold(0.0, f64::max);
    let bound_peak = curve.bounds.iter().map(|b| b.1).fold(0.0, f64::max);
    let top = if peak > 0.0 {
        bound_peak.min(BOUND_HEADROOM * peak).max(peak)
    } else {
        bound_peak
    };
    // Speeds are never negative (λ only grows): the axis starts at 0.
    let y = (0.0, style::padded(Some((0.0, top)), 0.08, 1.0).1);
    let mut chart = style::chart(panel, x, y, Some((caption, &ctx.font)))?;
    let x_desc = if x_desc { "λ, arc length (mm)" } else { "" };
    style::mesh(&mut chart, &ctx.font, x_desc, "dλ/dt (mm/s)")?;

    // The bounds first, so that the profile is drawn over them; clamped to
    // the axis, where a bound above it runs along the top edge.
    let clamp = |v: f64| v.min(y.1);
    let velocity_limit: Vec<(f64, f64)> = curve.bounds.iter().map(|b| (b.0, clamp(b.1))).collect();
    let feasible: Vec<(f64, f64)> = curve.bounds.iter().map(|b| (b.0, clamp(b.2))).collect();
    bound(
        &mut chart,
        &velocity_limit,
        VELOCITY_LIMIT_DASH,
        "velocity-limit curve: min over joints of vmax/|dθ/dλ|",
    )?;
    if curve.bounds.iter().any(|b| b.2 < b.1) {
        bound(
            &mut chart,
            &feasible,
            FEASIBLE_DASH,
            "acceleration-feasible bound",
        )?;
    }

    let mut label = format!("move {}: {}", curve.index, curve.profile.name());
    if let Some(e) = curve.energy_j {
        label.push_str(&format!(", E = {} J", crate::summary::significant(e, 4)));
    }
    let thinned = thin::for_chart(&chart, &curve.points);
    chart
        .draw_series(LineSeries::new(
            thinned.points().iter().copied(),
            colour.stroke_width(thinned.line_width()),
        ))?
        .label(label)
        .legend(style::swatch(colour));

    let all = curve
        .points
        .iter()
        .copied()
        .chain(velocity_limit.iter().copied())
        .chain(feasible.iter().copied());
    let corner = style::free_corner(all, x, y);
    style::legend(&mut chart, &ctx.font, corner)
}

/// One of the planner's bounds, dashed grey, with its legend entry.
fn bound<DB: DrawingBackend>(
    chart: &mut style::Chart<'_, DB>,
    points: &[(f64, f64)],
    (dash, gap): (u32, u32),
    label: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    if points.is_empty() {
        return Ok(());
    }
    let line = style::GREY.stroke_width(style::LINE_WIDTH);
    chart
        .draw_series(DashedLineSeries::new(
            points.iter().copied(),
            dash,
            gap,
            line,
        ))?
        .label(label)
        .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + 24, y)], dash, gap, line));
    Ok(())
}
