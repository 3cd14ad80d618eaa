//! The plots `pmo run` writes (DESIGN.md §5), after the paper's figures:
//! the wrist-centre path (Fig. 3), θ2(t) and θ3(t) (Figs 4–5), pulses per
//! cycle per axis (Figs 6–7), plus what a user would otherwise read from
//! numbers: joint velocity and acceleration against their limits, the
//! following error at the tool (mm) and on the card (pulses), and the path
//! speed under the planner's bounds.
//!
//! Each figure is drawn once per backend: always SVG, and PNG when asked. The
//! inputs are the compiled [`PulseProgram`] (the plan) and, when something was
//! executed, a [`RunTrace`] (what happened); the caller adapts the card's or
//! the simulator's record to it.

mod following_error;
mod joint_rates;
mod joints;
pub mod latency;
mod path;
mod path_error;
mod pulses;
mod series;
mod speed;
mod style;
mod thin;
mod title;

use crate::exec::Traces;
use joint_rates::Rate;
use plotters::coord::Shift;
use plotters::prelude::*;
use pmo_stdlib::program::PulseProgram;
use std::path::{Path, PathBuf};

pub use style::ERROR_COUNTER_LIMIT;

/// Buckets of cycles a plotted series keeps at most ([`crate::thinning`]):
/// thinned, between 2048 and 4096, two or more per pixel column of a
/// figure 1000 pixels wide, where each shows its extremes. `pmo run` thins
/// its traces to the same.
pub const PLOT_BUCKETS: usize = 4096;

/// What was executed, if anything. `None` fields give plan-only plots.
#[derive(Debug, Clone, Copy, Default)]
pub struct RunTrace<'a> {
    /// Measured or simulated θ1..θ3 (rad) at the end of each cycle: entry `k`
    /// belongs with `program.trajectory[k + 1]` (unless `cycles` says).
    pub actual_q: Option<&'a [[f64; 3]]>,
    /// The card's error counter per card axis (index = axis − 1) at the end of
    /// each cycle, pulses.
    pub following_error: Option<&'a [[i32; 3]]>,
    /// A thinned trace's cycle of each entry ([`Traces::cycles`]).
    pub cycles: Option<&'a [u64]>,
    /// A thinned trace's executed joint rates ([`Traces::joint_rates`]).
    pub joint_rates: Option<&'a [[[f64; 3]; 2]]>,
}

impl<'a> RunTrace<'a> {
    /// The traces an execution recorded, whole or thinned.
    pub fn of(traces: &'a Traces) -> Self {
        RunTrace {
            actual_q: Some(&traces.joint_angles),
            following_error: Some(&traces.error),
            cycles: Some(&traces.cycles)
                .filter(|c| !c.is_empty())
                .map(|c| &c[..]),
            joint_rates: Some(&traces.joint_rates)
                .filter(|r| !r.is_empty())
                .map(|r| &r[..]),
        }
    }
}

/// Where and how to write the plots.
#[derive(Debug, Clone)]
pub struct PlotOptions {
    /// Folder for the files; created when missing.
    pub dir: PathBuf,
    /// Also write a PNG beside each SVG.
    pub png: bool,
    /// Shown in every figure's title, e.g. the script's file name.
    pub title: String,
}

/// Why the plots could not be written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A figure's file could not be written.
    #[error("cannot write plots to {}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The plotting library failed on a figure.
    #[error("drawing {} failed: {message}", path.display())]
    Drawing {
        /// The figure's file.
        path: PathBuf,
        /// The plotting library's error.
        message: String,
    },
    /// The font compiled into pmo for the figures' text did not load.
    #[error("the plots' embedded font {tried} could not be loaded (a corrupt build?)")]
    NoFont {
        /// The font that was tried.
        tried: String,
    },
}

/// A drawing failure inside one figure; the dispatcher adds the file name.
#[derive(Debug)]
pub(crate) struct DrawError(String);

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for DrawError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        DrawError(e.to_string())
    }
}

pub(crate) type DrawResult = Result<(), DrawError>;

/// Writes the figures for `program` (and `trace`, if anything ran) into
/// `opts.dir`: `path`, `joints`, `velocity`, `acceleration`, `pulses`,
/// `following_error` (when the trace has executed angles or error counters)
/// and `speed` (when the program has a path move), as `.svg` and, with
/// `opts.png`, `.png`. Returns the files written, in that order. The wrist
/// centre is computed with the robot the program records (its `dh`
/// overrides), else the paper's Table 1.
pub fn write_plots(
    program: &PulseProgram,
    trace: &RunTrace,
    opts: &PlotOptions,
) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(&opts.dir).map_err(|source| PlotError::Io {
        path: opts.dir.clone(),
        source,
    })?;
    let font = style::Fonts::find()?;
    let data = series::Series::new(program, trace);
    let ctx = style::Context {
        title: &opts.title,
        font,
    };

    let mut figures: Vec<(&str, (u32, u32), Figure)> = vec![
        ("path", path::size(&data), Figure::Path),
        ("joints", joints::size(&data), Figure::Joints),
        (
            "velocity",
            joint_rates::size(&data),
            Figure::Rate(Rate::Velocity),
        ),
        (
            "acceleration",
            joint_rates::size(&data),
            Figure::Rate(Rate::Acceleration),
        ),
        ("pulses", pulses::size(&data), Figure::Pulses),
    ];
    if data.following_error.is_some() || data.path_error.is_some() {
        figures.push((
            "following_error",
            following_error::size(&data),
            Figure::FollowingError,
        ));
    }
    if !data.speed.is_empty() {
        figures.push(("speed", speed::size(&data), Figure::Speed));
    }

    let mut written = Vec::new();
    for (name, size, figure) in figures {
        let svg = opts.dir.join(format!("{name}.svg"));
        {
            let root = SVGBackend::new(&svg, size).into_drawing_area();
            draw_file(&svg, &root, figure, &data, &ctx)?;
        }
        check_written(&svg)?;
        written.push(svg);
        if opts.png {
            let png = opts.dir.join(format!("{name}.png"));
            {
                let root = BitMapBackend::new(&png, size).into_drawing_area();
                draw_file(&png, &root, figure, &data, &ctx)?;
            }
            check_written(&png)?;
            written.push(png);
        }
    }
    Ok(written)
}

#[derive(Debug, Clone, Copy)]
enum Figure {
    Path,
    Joints,
    Rate(Rate),
    Pulses,
    FollowingError,
    Speed,
}

fn draw_file<DB: DrawingBackend>(
    file: &Path,
    root: &DrawingArea<DB, Shift>,
    figure: Figure,
    data: &series::Series,
    ctx: &style::Context,
) -> Result<(), PlotError>
where
    DB::ErrorType: 'static,
{
    let drawn = root
        .fill(&WHITE)
        .map_err(DrawError::from)
        .and_then(|()| match figure {
            Figure::Path => path::draw(root, data, ctx),
            Figure::Joints => joints::draw(root, data, ctx),
            Figure::Rate(rate) => joint_rates::draw(root, data, ctx, rate),
            Figure::Pulses => pulses::draw(root, data, ctx),
            Figure::FollowingError => following_error::draw(root, data, ctx),
            Figure::Speed => speed::draw(root, data, ctx),
        })
        .and_then(|()| root.present().map_err(DrawError::from));
    drawn.map_err(|DrawError(message)| PlotError::Drawing {
        path: file.to_path_buf(),
        message,
    })
}

/// Backends report some write failures only by leaving no file behind.
fn check_written(file: &Path) -> Result<(), PlotError> {
    std::fs::metadata(file)
        .map(|_| ())
        .map_err(|source| PlotError::Io {
            path: file.to_path_buf(),
            source,
        })
}
