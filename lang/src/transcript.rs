//! A session's transcript: every text it ran, one after another, and the
//! source map of each.
//!
//! A REPL translates each statement alone, but a function defined by one
//! statement runs in later ones: its errors must point into the statement
//! that defined it. So each entry is translated at its place in the
//! transcript ([`Origin`]), its span ids continue the previous entry's, and
//! [`Transcript::span`] resolves an id of any entry. Diagnostics are spans
//! into [`Transcript::text`]; for a single entry (a file) that is the file.

use crate::diagnostic::Diagnostic;
use crate::source_map::SourceMap;
use crate::span::Span;
use crate::translate::{Origin, Translation, translate_at};

/// One text a session ran.
#[derive(Debug, Clone, Default)]
pub struct Entry {
    /// Its bytes in the transcript.
    pub span: Span,
    /// Its translation's map (empty when it did not translate; its span ids
    /// still follow the previous entry's).
    pub map: SourceMap,
}

#[derive(Debug, Clone, Default)]
pub struct Transcript {
    text: String,
    entries: Vec<Entry>,
}

impl Transcript {
    /// Every text run so far, in order.
    pub fn text(&self) -> &str {
        &self.text
    }

    pub fn entries(&self) -> &[Entry] {
        &self.entries
    }

    /// The span id the next entry starts at.
    fn next_id(&self) -> usize {
        self.entries.last().map_or(0, |e| e.map.next_id())
    }

    /// Appends `source` as a new entry and translates it there; the entry
    /// stays whether it translated or not (its diagnostics point into it).
    pub fn translate(&mut self, source: &str) -> Result<Translation, Vec<Diagnostic>> {
        let at = Origin {
            offset: self.text.len(),
            first_id: self.next_id(),
        };
        self.text.push_str(source);
        let result = translate_at(source, at);
        let map = match &result {
            Ok(t) => t.map.clone(),
            Err(_) => SourceMap::starting_at(at.first_id),
        };
        self.entries.push(Entry {
            span: Span::new(at.offset, self.text.len()),
            map,
        });
        result
    }

    /// The entry holding byte `offset` of the transcript, and its index:
    /// where a diagnostic's span comes from (to show it against that
    /// entry's own text, as a REPL does for an earlier statement).
    pub fn entry_at(&self, offset: usize) -> Option<(usize, &Entry)> {
        let i = self.entries.partition_point(|e| e.span.end <= offset);
        match self.entries.get(i).filter(|e| e.span.start <= offset) {
            Some(e) => Some((i, e)),
            // The end of the transcript ("found the end of the file") is the last entry's.
            None => {
                let last = self.entries.len().checked_sub(1)?;
                let e = &self.entries[last];
                (e.span.end == offset).then_some((last, e))
            }
        }
    }

    /// The user span of span id `id`, whichever entry it belongs to.
    pub fn span(&self, id: usize) -> Option<Span> {
        let i = self.entries.partition_point(|e| e.map.first_id <= id);
        self.entries.get(i.checked_sub(1)?)?.map.span(id)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_follow_each_other_in_bytes_and_ids() {
        let mut t = Transcript::default();
        let a = t.translate("wait 1 s;\n").unwrap();
        assert!(t.translate("wait 2 x;\n").is_err());
        let c = t.translate("wait 3 s; wait 4 s;\n").unwrap();
        assert_eq!(a.map.first_id, 0);
        assert_eq!(c.map.first_id, 1);
        assert!(c.rhai.starts_with("__wait(1, "), "{}", c.rhai);
        assert_eq!(t.entries()[2].span, Span::new(20, 40));
        assert_eq!(t.span(0).unwrap().text(t.text()), "wait 1 s");
        assert_eq!(t.span(2).unwrap().text(t.text()), "wait 4 s");
        assert_eq!(t.span(3), None);
        assert_eq!(t.entry_at(0).map(|(i, _)| i), Some(0));
        assert_eq!(t.entry_at(10).map(|(i, _)| i), Some(1));
        assert_eq!(t.entry_at(39).map(|(i, _)| i), Some(2));
        // "found the end of the file" is at the end of the last entry.
        assert_eq!(t.entry_at(40).map(|(i, _)| i), Some(2));
        assert!(t.entry_at(41).is_none());
    }

    #[test]
    fn diagnostics_point_into_the_transcript() {
        let mut t = Transcript::default();
        t.translate("let a = 1;\n").unwrap();
        let d = t.translate("wait 5 msec;").unwrap_err();
        assert_eq!(d[0].span.text(t.text()), "msec");
    }
}
