//! From generated Rhai back to the user's `.pmo` text.
//!
//! Two tables: the **span ids** (the integers the generated code passes as
//! the first argument of every `__` call, so a runtime error in a `__`
//! function can point at its statement or segment) and a token-level map
//! from byte ranges of the generated text to user spans (so a Rhai error's
//! line:column can be turned back into a user span).

use crate::span::Span;
use serde::Serialize;

/// One stretch of generated text and the user text it came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct MapEntry {
    /// Byte range in the generated code.
    pub generated: Span,
    /// Byte range in the user's source.
    pub user: Span,
}

#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SourceMap {
    /// Span id → user span.
    pub spans: Vec<Span>,
    /// Sorted by `generated.start`, non-overlapping.
    pub entries: Vec<MapEntry>,
    /// Byte offsets of line starts in the generated code.
    line_starts: Vec<usize>,
    #[serde(skip)]
    generated: String,
}

impl SourceMap {
    /// The user span of span id `id` (the first argument of a `__` call).
    pub fn span(&self, id: usize) -> Option<Span> {
        self.spans.get(id).copied()
    }

    pub(crate) fn add_span(&mut self, span: Span) -> usize {
        self.spans.push(span);
        self.spans.len() - 1
    }

    pub(crate) fn add_entry(&mut self, generated: Span, user: Span) {
        if generated.is_empty() {
            return;
        }
        self.entries.push(MapEntry { generated, user });
    }

    pub(crate) fn finish(&mut self, generated: &str) {
        self.generated = generated.to_string();
        self.line_starts = std::iter::once(0)
            .chain(generated.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
    }

    /// The byte offset in the generated code of a Rhai position (1-based
    /// line, 1-based char column), clamped to its line.
    pub fn generated_offset(&self, line: usize, column: usize) -> Option<usize> {
        let start = *self.line_starts.get(line.checked_sub(1)?)?;
        let end = self
            .line_starts
            .get(line)
            .map_or(self.generated.len(), |&next| next - 1);
        let text = &self.generated[start..end];
        let col = column.saturating_sub(1);
        Some(text.char_indices().nth(col).map_or(end, |(i, _)| start + i))
    }

    /// The user span for a Rhai error position (1-based line, 1-based char
    /// column in the generated code): the entry containing it, else the next
    /// entry on the same line, else the nearest entry before it.
    pub fn user_span(&self, line: usize, column: usize) -> Option<Span> {
        let off = self.generated_offset(line, column)?;
        let i = self.entries.partition_point(|e| e.generated.start <= off);
        // entries[..i] start at or before off
        if i > 0 && off < self.entries[i - 1].generated.end {
            return Some(self.entries[i - 1].user);
        }
        let line_end = self
            .line_starts
            .get(line)
            .copied()
            .unwrap_or(self.generated.len());
        if let Some(next) = self.entries.get(i).filter(|e| e.generated.start < line_end) {
            return Some(next.user);
        }
        if i > 0 {
            return Some(self.entries[i - 1].user);
        }
        self.entries.first().map(|e| e.user)
    }

    /// The generated code this map belongs to.
    pub fn generated(&self) -> &str {
        &self.generated
    }
}
