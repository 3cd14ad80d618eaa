//! `velocity` and `acceleration`: each moving joint's θ̇(t) or θ̈(t) against
//! its ±vmax or ±amax, one panel per joint. Planned is the finite difference
//! of the planned angles at the DDA instants — what the card receives, where
//! pmo promises the limits hold; executed is the same of the arm's angles.
//! A user sees at a glance where a profile runs at a limit and by how much
//! the cruising part of `cruise` exceeds amax, instead of reading peaks.

use super::DrawResult;
use super::series::{JointRates, Series};
use super::style::{self, Context};
use super::thin;
use plotters::coord::Shift;
use plotters::prelude::*;
use pmo_stdlib::robot::MotionLimits;

/// Which derivative a figure shows.
#[derive(Debug, Clone, Copy)]
pub enum Rate {
    Velocity,
    Acceleration,
}

impl Rate {
    fn what(self) -> &'static str {
        match self {
            Rate::Velocity => "velocity",
            Rate::Acceleration => "acceleration",
        }
    }

    /// The axis label for joint `j` (0-based).
    fn symbol(self, j: usize) -> String {
        match self {
            Rate::Velocity => format!("dθ{}/dt", j + 1),
            Rate::Acceleration => format!("d²θ{}/dt²", j + 1),
        }
    }

    fn unit(self) -> &'static str {
        match self {
            Rate::Velocity => "rad/s",
            Rate::Acceleration => "rad/s²",
        }
    }

    fn limit_name(self) -> &'static str {
        match self {
            Rate::Velocity => "vmax",
            Rate::Acceleration => "amax",
        }
    }

    fn limit(self, limits: &MotionLimits, j: usize) -> Option<f64> {
        match self {
            Rate::Velocity => Some(limits.vmax[j]),
            Rate::Acceleration => limits.amax[j],
        }
    }

    fn samples(self, rates: &JointRates) -> &[(f64, [f64; 3])] {
        match self {
            Rate::Velocity => &rates.velocity,
            Rate::Acceleration => &rates.acceleration,
        }
    }
}

/// What "within the limit" allows for rounding, relative (DESIGN.md §3).
const LIMIT_TOLERANCE: f64 = 1e-6;

/// How far below the chart's top the cruise notes go, pixels: under the
/// move names.
const NOTE_DROP_PX: f64 = 18.0;

/// One panel per plotted joint, as the joint angles.
pub use super::joints::size;

pub fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    data: &Series,
    ctx: &Context,
    rate: Rate,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let joints = data.plotted_joints();
    let heading = format!("Joint {} at the DDA instants", rate.what());
    let area = ctx.titled(root, &heading, &data.profile_names())?;
    let panels = area.split_evenly((joints.len(), 1));
    let x = style::time_axis(data.time_range(), 2.0 * data.period_s.max(1e-3));
    let unit = rate.unit();
    for (n, (&j, panel)) in joints.iter().zip(&panels).enumerate() {
        let of_joint = |s: &[(f64, [f64; 3])]| -> Vec<(f64, f64)> {
            s.iter().map(|(t, v)| (*t, v[j])).collect()
        };
        let planned = of_joint(rate.samples(&data.planned_rates));
        let executed = data
            .executed_rates
            .as_ref()
            .map(|r| of_joint(rate.samples(r)));
        let limit = data.limits.as_ref().and_then(|l| rate.limit(l, j));
        let all = || planned.iter().chain(executed.iter().flatten()).copied();
        let peak = |p: &[(f64, f64)]| p.iter().map(|p| p.1.abs()).fold(0.0, f64::max);

        let mut caption = format!("joint {}: planned peak {:.3}", j + 1, peak(&planned));
        if let Some(e) = &executed {
            caption.push_str(&format!(", executed {:.3}", peak(e)));
        }
        caption.push_str(&format!(" {unit}"));
        caption.push_str(&match (limit, &data.limits) {
            (Some(l), _) => {
                let over = planned
                    .iter()
                    .filter(|p| p.1.abs() > l * (1.0 + LIMIT_TOLERANCE))
                    .count();
                let name = rate.limit_name();
                if over > 0 {
                    format!(" ({name} {l}); planned over {name} at {over} DDA instants")
                } else {
                    format!(" ({name} {l}); planned within it")
                }
            }
            (None, Some(_)) => format!("; no {} (velocity-limited only)", rate.limit_name()),
            (None, None) => "; limits not recorded in the program".into(),
        });

        let b = style::bounds(all().map(|p| p.1).chain([0.0]));
        let b = style::union(b, limit.map(|l| (-l, l)));
        let y = style::padded(b, 0.08, 1e-3);
        let mut chart = style::chart(panel, x, y, Some((&caption, &ctx.font)))?;
        let x_desc = if n + 1 == joints.len() { "t (s)" } else { "" };
        style::mesh(
            &mut chart,
            &ctx.font,
            x_desc,
            &format!("{} ({unit})", rate.symbol(j)),
        )?;
        style::move_boundaries(&mut chart, &data.moves, &ctx.font, n == 0)?;

        let thinned = thin::for_chart(&chart, &planned);
        chart
            .draw_series(LineSeries::new(
                thinned.points().iter().copied(),
                style::PLANNED.stroke_width(thinned.line_width()),
            ))?
            .label("planned (to the card)")
            .legend(style::swatch(style::PLANNED));
        if let Some(executed) = &executed {
            let thinned = thin::for_chart(&chart, executed);
            style::executed_curve(&mut chart, &thinned, "executed".into())?;
        }
        if let Some(l) = limit {
            style::limit_lines(&mut chart, l, format!("±{} {l} {unit}", rate.limit_name()))?;
        }
        let mut labels = if n == 0 {
            style::label_anchors(&data.moves, y)
        } else {
            Vec::new()
        };
        if let Rate::Acceleration = rate {
            labels.extend(cruise_notes(&mut chart, data, j, ctx)?);
        }
        let corner = style::free_corner(all().chain(labels), x, y);
        style::legend(&mut chart, &ctx.font, corner)?;
    }
    Ok(())
}

/// Under each `cruise` move wide enough to hold it, joint `j`'s peak
/// acceleration in the transients (bounded by amax) apart from the cruising
/// part's (which the paper's method does not bound). Returns where the notes
/// are, for the legend to keep clear of them.
fn cruise_notes<DB: DrawingBackend>(
    chart: &mut style::Chart<'_, DB>,
    data: &Series,
    j: usize,
    ctx: &Context,
) -> Result<Vec<(f64, f64)>, super::DrawError>
where
    DB::ErrorType: 'static,
{
    let (x, y) = (chart.x_range(), chart.y_range());
    let (w_px, h_px) = chart.plotting_area().dim_in_pixel();
    let per_px = (x.end - x.start) / f64::from(w_px.max(1));
    let per_px_y = (y.end - y.start) / f64::from(h_px.max(1));
    // Below the move's name (see style::move_boundaries), on a light box
    // that keeps it legible over the curves and limit lines.
    let top = y.end - NOTE_DROP_PX * per_px_y;
    let mut anchors = Vec::new();
    for m in &data.moves {
        let Some(peaks) = m.cruise_peaks else {
            continue;
        };
        let (t, c) = (
            peaks.transient_acceleration[j],
            peaks.cruising_acceleration[j],
        );
        let wide = format!("transients peak {t:.3}, cruising {c:.3} rad/s² (not bounded)");
        let short = format!("transients {t:.2} / cruising {c:.2}");
        let room = (m.end_t - m.start_t) / per_px - 8.0;
        let fitting = [wide, short].into_iter().find_map(|text| {
            let (w, h) = chart
                .plotting_area()
                .estimate_text_size(&text, &ctx.font.note())
                .ok()?;
            (f64::from(w) <= room).then_some((text, f64::from(w), f64::from(h)))
        });
        if let Some((text, w, h)) = fitting {
            let at = (m.start_t + 4.0 * per_px, top);
            let corner = (at.0 + (w + 4.0) * per_px, at.1 - (h + 4.0) * per_px_y);
            chart.draw_series(std::iter::once(Rectangle::new(
                [(at.0 - 2.0 * per_px, at.1), corner],
                WHITE.mix(0.85).filled(),
            )))?;
            chart.draw_series(std::iter::once(Text::new(
                text,
                (at.0, at.1 - 2.0 * per_px_y),
                ctx.font.note(),
            )))?;
            // Along the note's width, so that the legend avoids the note
            // where it is, no more.
            anchors
                .extend((0..=10).map(|k| (at.0 + (corner.0 - at.0) * f64::from(k) / 10.0, at.1)));
        }
    }
    Ok(anchors)
}
