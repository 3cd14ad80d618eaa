//! Diagnostics as plain data (Pomsky-style): no rendering here, see
//! [`crate::render`]. Wording comes from the one table in [`crate::codes`].

use crate::codes::{self, ErrorCode};
use crate::line_index::LineIndex;
use crate::span::Span;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// A secondary span with its own message.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Label {
    pub span: Span,
    pub message: String,
}

#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Diagnostic {
    pub code: &'static str,
    pub severity: Severity,
    pub message: String,
    /// The primary span, in the user's source.
    pub span: Span,
    pub labels: Vec<Label>,
    pub help: Option<String>,
}

impl Diagnostic {
    /// A diagnostic for `code` at `span`; `args` fill both the message and
    /// the help template. An empty help is dropped.
    pub fn new(code: &ErrorCode, span: Span, args: &[&str]) -> Self {
        Diagnostic {
            code: code.code,
            severity: code.severity,
            message: code.message(args),
            span,
            labels: Vec::new(),
            help: code.help(args).filter(|h| !h.is_empty()),
        }
    }

    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Self {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    pub fn with_help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// Moves the span and the labels' spans `offset` bytes on.
    pub fn shift(&mut self, offset: usize) {
        self.span = self.span.shifted(offset);
        for l in &mut self.labels {
            l.span = l.span.shifted(offset);
        }
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// 1-based line and 1-based char column of byte offset `byte` in `source`
/// (clamped to the text, and to the char boundary at or before it). For
/// many offsets into one text, build a [`LineIndex`] once.
pub fn line_col(source: &str, byte: usize) -> (usize, usize) {
    LineIndex::new(source).line_col(source, byte)
}

/// How many diagnostics are reported; the rest are counted in one summary.
pub const MAX_REPORTED: usize = 100;

/// The first [`MAX_REPORTED`] of `diagnostics` (in order), then one E0215
/// that counts the rest, at the first one left out: ten thousand copies
/// of one mistake help nobody and cost time to draw. The summary is a
/// warning when everything it stands for is.
pub fn cap(mut diagnostics: Vec<Diagnostic>) -> Vec<Diagnostic> {
    if diagnostics.len() <= MAX_REPORTED {
        return diagnostics;
    }
    let rest = diagnostics.split_off(MAX_REPORTED);
    let errors = rest.iter().filter(|d| d.is_error()).count();
    let mut summary = Diagnostic::new(
        &codes::TOO_MANY_DIAGNOSTICS,
        rest[0].span,
        &[
            &rest.len().to_string(),
            &errors.to_string(),
            &(rest.len() - errors).to_string(),
        ],
    );
    if errors == 0 {
        summary.severity = Severity::Warning;
    }
    diagnostics.push(summary);
    diagnostics
}

/// The JSON form for `--json`: the diagnostic plus line:column of its span.
#[derive(Debug, Clone, Serialize)]
pub struct LocatedDiagnostic<'a> {
    #[serde(flatten)]
    pub diagnostic: &'a Diagnostic,
    pub file: &'a str,
    pub line: usize,
    pub column: usize,
    pub end_line: usize,
    pub end_column: usize,
}

/// `diagnostics` as a JSON array for editors and CI.
pub fn to_json(diagnostics: &[Diagnostic], file: &str, source: &str) -> String {
    let lines = LineIndex::new(source);
    let located: Vec<LocatedDiagnostic> = diagnostics
        .iter()
        .map(|d| {
            let (line, column) = lines.line_col(source, d.span.start);
            let (end_line, end_column) = lines.line_col(source, d.span.end);
            LocatedDiagnostic {
                diagnostic: d,
                file,
                line,
                column,
                end_line,
                end_column,
            }
        })
        .collect();
    serde_json::to_string_pretty(&located).unwrap_or_else(|_| "[]".to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_col_counts_chars() {
        let s = "ab\nµx y";
        assert_eq!(line_col(s, 0), (1, 1));
        assert_eq!(line_col(s, 3), (2, 1));
        assert_eq!(line_col(s, 5), (2, 2)); // after the two-byte µ
        assert_eq!(line_col(s, 4), (2, 1)); // inside µ: clamped back
        assert_eq!(line_col(s, 100), (2, 5));
    }

    #[test]
    fn many_diagnostics_are_capped_with_a_count() {
        let d = |i: usize, code: &ErrorCode| Diagnostic::new(code, Span::at(i), &["x", "y"]);
        let many: Vec<_> = (0..250)
            .map(|i| d(i, &codes::UNEXPECTED_CHARACTER))
            .collect();
        let capped = cap(many);
        assert_eq!(capped.len(), MAX_REPORTED + 1);
        let summary = capped.last().unwrap();
        assert_eq!(summary.code, "E0215");
        assert_eq!(summary.span, Span::at(100));
        assert!(
            summary.message.starts_with("150 more"),
            "{}",
            summary.message
        );
        assert!(summary.is_error());
        let warnings: Vec<_> = (0..101).map(|i| d(i, &codes::DUPLICATE_SETTING)).collect();
        assert!(!cap(warnings).last().unwrap().is_error());
    }

    #[test]
    fn json_has_code_span_and_position() {
        let src = "let a = 1;\nwait 5 msec;";
        let d = crate::translate(src).unwrap_err();
        let json: serde_json::Value = serde_json::from_str(&to_json(&d, "x.pmo", src)).unwrap();
        assert_eq!(json[0]["code"], "E0301");
        assert_eq!(json[0]["severity"], "error");
        assert_eq!(json[0]["line"], 2);
        assert_eq!(json[0]["column"], 8);
        assert_eq!(json[0]["span"]["start"], 18);
        assert_eq!(json[0]["help"], "did you mean `ms`?");
    }
}
