//! Rendering diagnostics for people, with miette, at the edge: the data in
//! [`crate::diagnostic`] knows nothing of it.

use crate::diagnostic::{Diagnostic, Severity};
use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource};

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
        .with_context_lines(1);
    let mut out = String::new();
    for d in diagnostics {
        let report = to_miette(d, source.len());
        let report = miette::Report::new(report)
            .with_source_code(NamedSource::new(source_name, source.to_string()));
        let _ = handler.render_report(&mut out, report.as_ref());
    }
    out
}

fn clamp(span: crate::Span, len: usize) -> (usize, usize) {
    let start = span.start.min(len);
    let end = span.end.min(len).max(start);
    (start, end - start)
}

fn to_miette(d: &Diagnostic, len: usize) -> MietteDiagnostic {
    let mut m = MietteDiagnostic::new(d.message.clone())
        .with_code(d.code)
        .with_severity(match d.severity {
            Severity::Error => miette::Severity::Error,
            Severity::Warning => miette::Severity::Warning,
        });
    let mut labels = vec![LabeledSpan::new_primary_with_span(None, clamp(d.span, len))];
    for l in &d.labels {
        labels.push(LabeledSpan::new_with_span(
            Some(l.message.clone()),
            clamp(l.span, len),
        ));
    }
    m = m.with_labels(labels);
    if let Some(h) = &d.help {
        m = m.with_help(h.clone());
    }
    m
}
