//! From generated Rhai back to the user's `.pmo` text.
//!
//! Two tables: the **span ids** (the integers the generated code passes as
//! the first argument of every `__` call, so a runtime error in a `__`
//! function can point at its statement or segment) and a token-level map
//! from byte ranges of the generated text to user spans (so a Rhai error's
//! line:column can be turned back into a user span).

use crate::line_index::LineIndex;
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
    /// The span id of `spans[0]`: a session numbers the ids of all its
    /// entries in one sequence, so an id names one statement of the session.
    pub first_id: usize,
    /// Span id − `first_id` → user span.
    pub spans: Vec<Span>,
    /// Sorted by `generated.start`, non-overlapping.
    pub entries: Vec<MapEntry>,
    /// Line starts of the generated code.
    #[serde(skip)]
    lines: LineIndex,
    #[serde(skip)]
    generated: String,
}

impl SourceMap {
    /// An empty map whose span ids start at `first_id`.
    pub fn starting_at(first_id: usize) -> Self {
        SourceMap {
            first_id,
            ..SourceMap::default()
        }
    }

    /// The user span of span id `id` (the first argument of a `__` call).
    pub fn span(&self, id: usize) -> Option<Span> {
        self.spans.get(id.checked_sub(self.first_id)?).copied()
    }

    /// The span id after the last one of this map.
    pub fn next_id(&self) -> usize {
        self.first_id + self.spans.len()
    }

    pub(crate) fn add_span(&mut self, span: Span) -> usize {
        self.spans.push(span);
        self.next_id() - 1
    }

    /// Moves every user span `offset` bytes on: the entry's text starts
    /// there in the session's transcript.
    pub(crate) fn shift(&mut self, offset: usize) {
        for s in &mut self.spans {
            *s = s.shifted(offset);
        }
        for e in &mut self.entries {
            e.user = e.user.shifted(offset);
        }
    }

    pub(crate) fn add_entry(&mut self, generated: Span, user: Span) {
        if generated.is_empty() {
            return;
        }
        self.entries.push(MapEntry { generated, user });
    }

    /// Makes room for `len` bytes of generated text before everything mapped
    /// so far, mapped by `entries` (generated span, user span).
    pub(crate) fn prepend(&mut self, len: usize, entries: &[(Span, Span)]) {
        let shifted = self.entries.iter().map(|e| MapEntry {
            generated: Span::new(e.generated.start + len, e.generated.end + len),
            user: e.user,
        });
        self.entries = entries
            .iter()
            .map(|&(generated, user)| MapEntry { generated, user })
            .chain(shifted)
            .collect();
    }

    pub(crate) fn finish(&mut self, generated: &str) {
        self.generated = generated.to_string();
        self.lines = LineIndex::new(generated);
    }

    /// The byte offset in the generated code of a Rhai position (1-based
    /// line, 1-based char column), clamped to its line. Positions are
    /// unique: [`crate::generated`] keeps lines and columns inside Rhai's u16.
    pub fn generated_offset(&self, line: usize, column: usize) -> Option<usize> {
        let line = line.checked_sub(1).filter(|&l| l < self.lines.lines())?;
        let range = self.lines.line_range(&self.generated, line);
        let text = &self.generated[range.clone()];
        let col = column.saturating_sub(1);
        Some(
            text.char_indices()
                .nth(col)
                .map_or(range.end, |(i, _)| range.start + i),
        )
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
        let line_end = self.lines.line_range(&self.generated, line - 1).end;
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
