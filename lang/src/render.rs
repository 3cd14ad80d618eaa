//! Rendering diagnostics for people, with miette, at the edge: the data in
//! [`crate::diagnostic`] knows nothing of it.
//!
//! miette is never handed the whole file: each diagnostic is drawn from an
//! [`Excerpt`], the lines around its spans with long lines cut to a window
//! around them. miette pads with `format!` widths, which panic past 65535
//! columns, and it scans its source from the start for every diagnostic;
//! the excerpt keeps both small whatever the file's size. The location in
//! the header (`name:line:column`) and the line numbers in the gutter are
//! the real ones, computed here from a [`LineIndex`] built once.

use crate::diagnostic::{Diagnostic, Severity};
use crate::line_index::LineIndex;
use crate::span::Span;
use miette::{
    GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, MietteError,
    MietteSpanContents, SourceCode, SourceSpan, SpanContents,
};

/// Lines longer than this many bytes are cut to a window.
const LONG_LINE: usize = 240;
/// Bytes of a cut line shown before the first span on it.
const WINDOW_BEFORE: usize = 60;

/// Renders `diagnostics` against the source they point into, with the source
/// line, caret spans, `name:line:column` and help. `color: false` gives
/// plain text (tests, logs, `NO_COLOR`).
pub fn render(diagnostics: &[Diagnostic], source_name: &str, source: &str, color: bool) -> String {
    let theme = if color {
        GraphicalTheme::unicode()
    } else {
        GraphicalTheme::unicode_nocolor()
    };
    let handler = GraphicalReportHandler::new_themed(theme)
        .with_width(100)
        .with_context_lines(1)
        .without_primary_span_start();
    let lines = LineIndex::new(source);
    let mut out = String::new();
    for d in diagnostics {
        let (line, column) = lines.line_col(source, d.span.start);
        let excerpt = Excerpt::new(d, source, &lines, format!("{source_name}:{line}:{column}"));
        let report = miette::Report::new(to_miette(d, &excerpt)).with_source_code(excerpt);
        let _ = handler.render_report(&mut out, report.as_ref());
    }
    out
}

fn to_miette(d: &Diagnostic, excerpt: &Excerpt) -> MietteDiagnostic {
    let mut m = MietteDiagnostic::new(d.message.clone())
        .with_code(d.code)
        .with_severity(match d.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        });
    let mut labels = vec![LabeledSpan::new_primary_with_span(
        None,
        excerpt.span(d.span),
    )];
    for l in &d.labels {
        labels.push(LabeledSpan::new_with_span(
            Some(l.message.clone()),
            excerpt.span(l.span),
        ));
    }
    m = m.with_labels(labels);
    if let Some(h) = &d.help {
        m = m.with_help(h.clone());
    }
    m
}

/// One source line as the excerpt shows it.
#[derive(Debug, Clone, Copy)]
struct Shown {
    /// The bytes of the source shown (within the line).
    from: usize,
    to: usize,
    /// Where source byte `from` is in the excerpt's text.
    at: usize,
}

/// The part of a source a diagnostic needs: from one line before its first
/// span to one line after its last, with the lines between the spans'
/// neighbourhoods left empty and long lines cut (`…` marks a cut).
struct Excerpt {
    name: String,
    text: String,
    /// 0-based source line of the excerpt's first line.
    first_line: usize,
    shown: Vec<Shown>,
}

impl Excerpt {
    fn new(d: &Diagnostic, source: &str, lines: &LineIndex, name: String) -> Self {
        let ends = |s: Span| [s.start.min(source.len()), s.end.min(source.len())];
        let mut points: Vec<usize> = ends(d.span)
            .into_iter()
            .chain(d.labels.iter().flat_map(|l| ends(l.span)))
            .collect();
        points.sort_unstable();
        let mut wanted: Vec<usize> = points
            .iter()
            .flat_map(|&p| {
                let l = lines.line_of(p);
                l.saturating_sub(1)..=(l + 1).min(lines.lines() - 1)
            })
            .collect();
        wanted.sort_unstable();
        wanted.dedup();
        let first_line = wanted[0];
        let last_line = wanted[wanted.len() - 1];
        let mut text = String::new();
        let mut shown = Vec::with_capacity(wanted.len());
        let mut next = wanted.iter().peekable();
        for line in first_line..=last_line {
            if next.next_if_eq(&&line).is_some() {
                let range = lines.line_range(source, line);
                let on_line = points.iter().copied().filter(|p| range.contains(p));
                let (from, to) = window(source, range.clone(), on_line.min());
                if from > range.start {
                    text.push('…');
                }
                shown.push(Shown {
                    from,
                    to,
                    at: text.len(),
                });
                text.push_str(&source[from..to]);
                if to < range.end {
                    text.push('…');
                }
            }
            if line < last_line {
                text.push('\n');
            }
        }
        // a caret at the end of the file needs a char to stand under
        if points.last() == Some(&source.len()) {
            text.push(' ');
        }
        Excerpt {
            name,
            text,
            first_line,
            shown,
        }
    }

    /// Where source byte `at` is in the excerpt (clamped to what is shown).
    fn offset(&self, at: usize) -> usize {
        let i = self.shown.partition_point(|s| s.from <= at);
        match self.shown.get(i.wrapping_sub(1)) {
            Some(s) => s.at + at.clamp(s.from, s.to) - s.from,
            None => 0,
        }
    }

    /// A source span as a miette span into the excerpt.
    fn span(&self, span: Span) -> SourceSpan {
        let start = self.offset(span.start);
        let end = self.offset(span.end).max(start);
        (start, end - start).into()
    }
}

/// The bytes of the line `range` to show: all of a short line, else a
/// window starting a little before `first_point` (or the line start), on
/// char boundaries.
fn window(
    source: &str,
    range: std::ops::Range<usize>,
    first_point: Option<usize>,
) -> (usize, usize) {
    if range.len() <= LONG_LINE {
        return (range.start, range.end);
    }
    let floor = |mut b: usize| {
        while !source.is_char_boundary(b) {
            b -= 1;
        }
        b
    };
    let anchor = first_point.unwrap_or(range.start);
    let from = floor(anchor.saturating_sub(WINDOW_BEFORE).max(range.start));
    let to = floor((from + LONG_LINE).min(range.end));
    (from, to)
}

impl SourceCode for Excerpt {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        before: usize,
        after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let c = self.text.read_span(span, before, after)?;
        Ok(Box::new(MietteSpanContents::new_named(
            self.name.clone(),
            c.data(),
            *c.span(),
            c.line() + self.first_line,
            c.column(),
            c.line_count(),
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::codes;

    fn one(span: Span) -> Vec<Diagnostic> {
        vec![Diagnostic::new(&codes::UNEXPECTED_CHARACTER, span, &["¤"])]
    }

    #[test]
    fn a_short_file_renders_whole_lines_at_the_real_place() {
        let src = "let a = 1;\nlet b = ¤;\nlet c = 3;\n";
        let r = render(&one(Span::new(19, 21)), "x.pmo", src, false);
        assert!(r.contains("[x.pmo:2:9]"), "{r}");
        assert!(r.contains(" 2 │ let b = ¤;"), "{r}");
        assert!(r.contains(" 3 │ let c = 3;"), "{r}");
    }

    #[test]
    fn a_very_long_line_is_cut_around_the_span() {
        let src = format!("{}¤ rest\n", " ".repeat(70_000));
        let r = render(&one(Span::new(70_000, 70_002)), "x.pmo", &src, false);
        assert!(r.contains("[x.pmo:1:70001]"), "{r}");
        assert!(r.contains("…"), "{r}");
        assert!(r.lines().all(|l| l.chars().count() < 400), "{r}");
    }

    #[test]
    fn lines_far_down_keep_their_numbers() {
        let src = "x\n".repeat(80_000) + "¤\n";
        let at = 160_000;
        let r = render(&one(Span::new(at, at + 2)), "x.pmo", &src, false);
        assert!(r.contains("[x.pmo:80001:1]"), "{r}");
        assert!(r.contains("80001 │ ¤"), "{r}");
    }

    #[test]
    fn labels_far_apart_show_both_places() {
        let src = "a\n".repeat(1000) + "¤";
        let d = one(Span::new(2000, 2002))
            .remove(0)
            .with_label(Span::new(0, 1), "first here");
        let r = render(&[d], "x.pmo", &src, false);
        assert!(r.contains(" 1 │ a"), "{r}");
        assert!(r.contains("1001 │ ¤"), "{r}");
        assert!(r.len() < 2000, "{r}");
    }
}
