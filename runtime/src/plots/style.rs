//! The look shared by all figures: palette, fonts, ranges, axes, legends and
//! the move boundaries.

use super::series::MoveSpan;
use super::thin::Thinned;
use super::{DrawResult, PlotError};
use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::FontDesc;

/// The PCL-832's error counter is 12-bit signed: it holds ±2047 pulses.
pub const ERROR_COUNTER_LIMIT: i32 = 2047;

/// Okabe–Ito, safe for the common colour-vision deficiencies.
pub const BLUE: RGBColor = RGBColor(0x00, 0x72, 0xB2);
pub const VERMILLION: RGBColor = RGBColor(0xD5, 0x5E, 0x00);
pub const GREEN: RGBColor = RGBColor(0x00, 0x9E, 0x73);
pub const ORANGE: RGBColor = RGBColor(0xE6, 0x9F, 0x00);
pub const PURPLE: RGBColor = RGBColor(0xCC, 0x79, 0xA7);
pub const SKY: RGBColor = RGBColor(0x56, 0xB4, 0xE9);
pub const GREY: RGBColor = RGBColor(0x70, 0x70, 0x70);

/// The planned curve's colour (also how tests find its polyline in the SVG).
pub const PLANNED: RGBColor = BLUE;
/// The executed curve's colour.
pub const EXECUTED: RGBColor = VERMILLION;
/// The programmed path under a blended one: thin, dashed, near black.
pub const PROGRAMMED: RGBColor = RGBColor(0x20, 0x20, 0x20);
/// Dash and gap of the programmed path, pixels.
pub const PROGRAMMED_DASH: (u32, u32) = (4, 3);

/// One colour per card axis 1..3.
pub const AXIS_COLOURS: [RGBColor; 3] = [GREEN, BLUE, ORANGE];
/// Colours for successive path moves.
pub const MOVE_COLOURS: [RGBColor; 5] = [BLUE, VERMILLION, GREEN, PURPLE, SKY];

/// Figure sizes, pixels.
pub const WIDTH: u32 = 1000;
pub const HEIGHT: u32 = 600;
/// Height of one panel in a stacked figure.
pub const PANEL_HEIGHT: u32 = 300;

pub const LINE_WIDTH: u32 = 2;
/// Dash and gap of executed curves, pixels.
pub const DASH: (u32, u32) = (8, 5);

/// The plots' font, compiled in: DejaVu Sans (free licence, in
/// `runtime/assets/DejaVuSans.LICENSE`) covers the Greek of θ and λ, and
/// carrying it means the plots need no system font or fontconfig, so a fresh
/// machine draws them as this one does.
static DEJAVU_SANS: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");
const FAMILY: &str = "pmo-dejavu-sans";

/// The font the plots' text is set in.
#[derive(Debug, Clone, Copy)]
pub struct Fonts {
    family: &'static str,
}

impl Fonts {
    /// Registers the embedded font (once per process) and checks that it lays
    /// out the plots' text, Greek and all: both backends measure text with it.
    pub fn find() -> Result<Self, PlotError> {
        static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
        let ok = *REGISTERED.get_or_init(|| {
            plotters::style::register_font(FAMILY, FontStyle::Normal, DEJAVU_SANS).is_ok()
        });
        let lays_out = ok
            && FontDesc::new(FontFamily::Name(FAMILY), 14.0, FontStyle::Normal)
                .box_size("θ2 λ mm ±")
                .is_ok();
        if lays_out {
            Ok(Fonts { family: FAMILY })
        } else {
            Err(PlotError::NoFont {
                tried: FAMILY.to_string(),
            })
        }
    }

    fn sized(&self, size: f64) -> TextStyle<'static> {
        FontDesc::new(FontFamily::Name(self.family), size, FontStyle::Normal).into()
    }

    pub fn title(&self) -> TextStyle<'static> {
        self.sized(22.0)
    }
    pub fn panel(&self) -> TextStyle<'static> {
        self.sized(17.0)
    }
    pub fn axis(&self) -> TextStyle<'static> {
        self.sized(16.0)
    }
    pub fn tick(&self) -> TextStyle<'static> {
        self.sized(13.0)
    }
    pub fn legend(&self) -> TextStyle<'static> {
        self.sized(14.0)
    }
    pub fn note(&self) -> TextStyle<'static> {
        self.sized(12.0).color(&GREY)
    }
}

/// What every figure is drawn with.
pub struct Context<'a> {
    pub title: &'a str,
    pub font: Fonts,
}

/// Space kept free either side of a figure title, pixels.
const TITLE_MARGIN: u32 = 12;

impl Context<'_> {
    /// Draws the title "<what> — <script> (<moves' profiles>)", fitted to the
    /// figure's width (see [`super::title`]), and returns the area below it.
    pub fn titled<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        what: &str,
        moves: &[&str],
    ) -> Result<DrawingArea<DB, Shift>, super::DrawError>
    where
        DB::ErrorType: 'static,
    {
        let style = self.font.title();
        let max_px = root.dim_in_pixel().0.saturating_sub(2 * TITLE_MARGIN);
        let width = |s: &str| {
            root.estimate_text_size(s, &style)
                .map_or(u32::MAX, |(w, _)| w)
        };
        let mut area = root.clone();
        for line in super::title::fit(what, self.title, moves, max_px, width) {
            area = area.titled(&line, style.clone())?;
        }
        Ok(area)
    }
}

pub type Chart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Smallest and largest finite value, if any.
pub fn bounds(values: impl IntoIterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .into_iter()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A range around `bounds` with `frac` of its span added each side; a
/// degenerate or missing range becomes one of width `min_span` around it.
pub fn padded(bounds: Option<(f64, f64)>, frac: f64, min_span: f64) -> (f64, f64) {
    let (lo, hi) = bounds.unwrap_or((0.0, 0.0));
    let span = hi - lo;
    if span < min_span {
        let mid = 0.5 * (lo + hi);
        (mid - 0.5 * min_span, mid + 0.5 * min_span)
    } else {
        (lo - frac * span, hi + frac * span)
    }
}

/// The time axis: the span given, or one of `min_span` from its start.
pub fn time_axis((lo, hi): (f64, f64), min_span: f64) -> (f64, f64) {
    if hi - lo < min_span {
        (lo, lo + min_span)
    } else {
        (lo, hi)
    }
}

/// The union of two optional bounds.
pub fn union(a: Option<(f64, f64)>, b: Option<(f64, f64)>) -> Option<(f64, f64)> {
    bounds(a.into_iter().chain(b).flat_map(|(lo, hi)| [lo, hi]))
}

/// A 2-D chart of `x` × `y` in `area` with the shared margins.
pub fn chart<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    x: (f64, f64),
    y: (f64, f64),
    caption: Option<(&str, &Fonts)>,
) -> Result<Chart<'a, DB>, super::DrawError>
where
    DB::ErrorType: 'static,
{
    let mut builder = ChartBuilder::on(area);
    builder
        .margin_top(8)
        .margin_bottom(4)
        .margin_left(10)
        .margin_right(24)
        .x_label_area_size(46)
        .y_label_area_size(72);
    if let Some((text, fonts)) = caption {
        let style = fonts.panel();
        let max_px = area.dim_in_pixel().0.saturating_sub(2 * TITLE_MARGIN);
        let width = |s: &str| {
            area.estimate_text_size(s, &style)
                .map_or(u32::MAX, |(w, _)| w)
        };
        builder.caption(super::title::cut(text, max_px, &width), style.clone());
    }
    Ok(builder.build_cartesian_2d(x.0..x.1, y.0..y.1)?)
}

/// Axes, grid and labels: about 10 ticks on x and 8 on y.
pub fn mesh<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    fonts: &Fonts,
    x_desc: &str,
    y_desc: &str,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_mesh()
        .x_labels(10)
        .y_labels(8)
        .max_light_lines(1)
        .light_line_style(BLACK.mix(0.04))
        .bold_line_style(BLACK.mix(0.12))
        .axis_style(BLACK.mix(0.7))
        .label_style(fonts.tick())
        .axis_desc_style(fonts.axis())
        .x_label_formatter(&tick_label)
        .y_label_formatter(&tick_label)
        .x_desc(x_desc)
        .y_desc(y_desc)
        .draw()?;
    Ok(())
}

/// A tick value without trailing zeros: 400, 2.5, 0.125.
pub fn tick_label(v: &f64) -> String {
    let s = format!("{v:.3}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The legend, in a box, where it hides least.
pub fn legend<'a, DB: DrawingBackend + 'a>(
    chart: &mut Chart<'a, DB>,
    fonts: &Fonts,
    position: SeriesLabelPosition,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    chart
        .configure_series_labels()
        .position(position)
        .margin(10)
        .background_style(WHITE.mix(0.88))
        .border_style(BLACK.mix(0.35))
        .label_font(fonts.legend())
        .draw()?;
    Ok(())
}

/// A solid legend swatch.
pub fn swatch(colour: RGBColor) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 24, y)], colour.stroke_width(LINE_WIDTH))
}

/// A dashed legend swatch.
pub fn dashed_swatch(
    colour: RGBColor,
) -> impl Fn((i32, i32)) -> DashedPathElement<std::vec::IntoIter<(i32, i32)>, u32> {
    move |(x, y)| {
        DashedPathElement::new(
            vec![(x, y), (x + 24, y)],
            DASH.0,
            DASH.1,
            colour.stroke_width(LINE_WIDTH),
        )
    }
}

/// An executed curve (thinned for the chart): dashed in the executed
/// colour, next to the solid plan. A thinned curve is drawn solid and thin:
/// its dashes would be shorter than its samples' spacing, and each dash is an
/// element of its own in the SVG.
pub fn executed_curve<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    curve: &Thinned<'_>,
    label: String,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let stroke = EXECUTED.stroke_width(curve.line_width());
    let points = curve.points().iter().copied();
    let drawn = if curve.is_thinned() {
        chart.draw_series(LineSeries::new(points, stroke))?
    } else {
        chart.draw_series(DashedLineSeries::new(points, DASH.0, DASH.1, stroke))?
    };
    drawn.label(label).legend(dashed_swatch(EXECUTED));
    Ok(())
}

/// Dashed grey lines at ±`limit` across the chart, with one legend entry:
/// the card's pulse maximum, the error counter's range.
pub fn limit_lines<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    limit: f64,
    label: String,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let x = chart.x_range();
    for l in [-limit, limit] {
        chart.draw_series(DashedLineSeries::new(
            [(x.start, l), (x.end, l)],
            6,
            4,
            GREY.stroke_width(1),
        ))?;
    }
    chart
        .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())?
        .label(label)
        .legend(dashed_swatch(GREY));
    Ok(())
}

/// Move boundaries closer than this on average (pixels) would only hatch
/// the chart: a program of hundreds of moves gets none.
const MIN_BOUNDARY_GAP_PX: f64 = 6.0;

/// Light vertical lines at the move boundaries; with `label`, the profile's
/// name at the top of each move wide enough to hold it.
pub fn move_boundaries<DB: DrawingBackend>(
    chart: &mut Chart<'_, DB>,
    moves: &[MoveSpan],
    fonts: &Fonts,
    label: bool,
) -> DrawResult
where
    DB::ErrorType: 'static,
{
    let width_px = chart.plotting_area().dim_in_pixel().0.max(1) as f64;
    if moves.is_empty() || moves.len() as f64 * MIN_BOUNDARY_GAP_PX > width_px {
        return Ok(());
    }
    let (x_range, y_range) = (chart.x_range(), chart.y_range());
    let (y0, y1) = (y_range.start, y_range.end);
    let edges = moves
        .iter()
        .map(|m| m.start_t)
        .chain(moves.last().map(|m| m.end_t))
        .filter(|t| *t > x_range.start && *t < x_range.end);
    chart.draw_series(
        edges.map(|t| PathElement::new(vec![(t, y0), (t, y1)], GREY.mix(0.45).stroke_width(1))),
    )?;
    if label {
        let per_px = (x_range.end - x_range.start) / width_px;
        let top = y1 - (y1 - y0) * 0.02;
        for m in moves {
            let name = m.profile.name();
            let needed = (name.len() as f64 * 7.5 + 10.0) * per_px;
            if m.end_t - m.start_t >= needed {
                chart.draw_series(std::iter::once(Text::new(
                    name.to_string(),
                    (m.start_t + 4.0 * per_px, top),
                    fonts.note(),
                )))?;
            }
        }
    }
    Ok(())
}

/// Where [`move_boundaries`] puts its labels, as points for [`free_corner`]
/// (weighted: a hidden label is worse than a few hidden samples).
pub fn label_anchors(moves: &[MoveSpan], y: (f64, f64)) -> Vec<(f64, f64)> {
    moves
        .iter()
        .flat_map(|m| std::iter::repeat_n((m.start_t, y.1), 25))
        .collect()
}

/// The legend corner that covers fewest of `points` (upper right on ties).
pub fn free_corner(
    points: impl IntoIterator<Item = (f64, f64)>,
    x: (f64, f64),
    y: (f64, f64),
) -> SeriesLabelPosition {
    // Legend box about a quarter wide and a third high, in chart fractions.
    let (w, h) = (0.3, 0.35);
    let mut counts = [0usize; 4]; // UR, UL, LR, LL
    let (sx, sy) = (
        (x.1 - x.0).max(f64::MIN_POSITIVE),
        (y.1 - y.0).max(f64::MIN_POSITIVE),
    );
    for (px, py) in points {
        let (fx, fy) = ((px - x.0) / sx, (py - y.0) / sy);
        let right = fx >= 1.0 - w;
        let left = fx <= w;
        let upper = fy >= 1.0 - h;
        let lower = fy <= h;
        counts[0] += usize::from(right && upper);
        counts[1] += usize::from(left && upper);
        counts[2] += usize::from(right && lower);
        counts[3] += usize::from(left && lower);
    }
    let best = (0..4).min_by_key(|&i| counts[i]).unwrap_or(0);
    [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ][best]
        .clone()
}
