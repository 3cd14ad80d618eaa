//! An open document: its text, version and line starts, edits applied as
//! the editor sends them, and positions converted between byte offsets
//! (what lang's spans are) and LSP's line/character in the negotiated
//! encoding (UTF-16 code units unless the client offers UTF-8).

use std::cell::OnceCell;

use lsp_types::{Position, Range, TextDocumentContentChangeEvent};
use pmo_lang::Span;
use pmo_lang::outline::Symbol;
use pmo_lang::token::Tok;

/// How a position's `character` counts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    Utf8,
    Utf16,
}

impl Encoding {
    fn width(self, c: char) -> usize {
        match self {
            Encoding::Utf8 => c.len_utf8(),
            Encoding::Utf16 => c.len_utf16(),
        }
    }
}

/// An open document. Its tokens and outline are made on the first request
/// that needs them after an edit and kept until the next (on 5000 lines a
/// parse is 5 ms, and an editor asks for symbols, tokens and hovers in a row).
#[derive(Debug, Clone)]
pub struct Document {
    pub text: String,
    pub version: i32,
    line_starts: Vec<usize>,
    tokens: OnceCell<Vec<Tok>>,
    outline: OnceCell<Vec<Symbol>>,
}

impl Document {
    pub fn new(text: String, version: i32) -> Self {
        let mut d = Document {
            text,
            version,
            line_starts: Vec::new(),
            tokens: OnceCell::new(),
            outline: OnceCell::new(),
        };
        d.index();
        d
    }

    fn index(&mut self) {
        self.tokens = OnceCell::new();
        self.outline = OnceCell::new();
        self.line_starts = std::iter::once(0)
            .chain(self.text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
    }

    /// The text's tokens, comments included.
    pub fn tokens(&self) -> &[Tok] {
        self.tokens
            .get_or_init(|| pmo_lang::lexer::lex(&self.text).tokens)
    }

    /// The text's outline ([`pmo_lang::outline`]).
    pub fn outline(&self) -> &[Symbol] {
        self.outline
            .get_or_init(|| pmo_lang::outline::outline(&self.text))
    }

    /// Applies one change (a range replaced, or the whole text). Ranges out
    /// of the text are clamped to it, a reversed one is read forwards: an
    /// editor's mistake costs a wrong character, never the server.
    pub fn apply(&mut self, change: TextDocumentContentChangeEvent, enc: Encoding) {
        match change.range {
            None => self.text = change.text,
            Some(r) => {
                let (a, b) = (self.offset(r.start, enc), self.offset(r.end, enc));
                let (a, b) = (a.min(b), a.max(b));
                self.text.replace_range(a..b, &change.text);
            }
        }
        self.index();
    }

    /// The byte offset of `p`: a line past the end is the end of the text,
    /// a character past the end of its line is the end of the line, one
    /// inside a character is that character's start.
    pub fn offset(&self, p: Position, enc: Encoding) -> usize {
        let Some(&start) = self.line_starts.get(p.line as usize) else {
            return self.text.len();
        };
        let end = self.line_end(p.line as usize);
        let mut units = 0;
        for (i, c) in self.text[start..end].char_indices() {
            let w = enc.width(c);
            if units + w > p.character as usize {
                return start + i;
            }
            units += w;
        }
        end
    }

    /// The position of byte `offset` (rounded down to a character).
    pub fn position(&self, offset: usize, enc: Encoding) -> Position {
        let mut offset = offset.min(self.text.len());
        while !self.text.is_char_boundary(offset) {
            offset -= 1;
        }
        let line = self.line_starts.partition_point(|&s| s <= offset) - 1;
        let start = self.line_starts[line];
        let character = self.text[start..offset]
            .chars()
            .map(|c| enc.width(c))
            .sum::<usize>();
        Position::new(line as u32, character as u32)
    }

    pub fn range(&self, span: Span, enc: Encoding) -> Range {
        Range::new(self.position(span.start, enc), self.position(span.end, enc))
    }

    /// Byte where line `line` ends, before its newline.
    pub fn line_end(&self, line: usize) -> usize {
        self.line_starts
            .get(line + 1)
            .map_or(self.text.len(), |&next| next - 1)
    }

    pub fn lines(&self) -> usize {
        self.line_starts.len()
    }

    pub fn line_start(&self, line: usize) -> usize {
        self.line_starts[line]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn utf16_counts_surrogate_pairs_twice() {
        let d = Document::new("a😀b\nµx".into(), 1);
        assert_eq!(d.offset(Position::new(0, 3), Encoding::Utf16), 5);
        assert_eq!(d.offset(Position::new(0, 2), Encoding::Utf16), 1);
        assert_eq!(d.position(5, Encoding::Utf16), Position::new(0, 3));
        assert_eq!(d.position(5, Encoding::Utf8), Position::new(0, 5));
        assert_eq!(d.offset(Position::new(1, 1), Encoding::Utf16), 9);
        assert_eq!(d.offset(Position::new(1, 99), Encoding::Utf16), 10);
        assert_eq!(d.offset(Position::new(7, 0), Encoding::Utf16), 10);
    }

    #[test]
    fn edits_out_of_range_or_reversed_are_clamped() {
        let mut d = Document::new("let x = 1;\n".into(), 1);
        let change = |r: Range, t: &str| TextDocumentContentChangeEvent {
            range: Some(r),
            range_length: None,
            text: t.into(),
        };
        d.apply(
            change(Range::new(Position::new(0, 9), Position::new(0, 8)), "2"),
            Encoding::Utf16,
        );
        assert_eq!(d.text, "let x = 2;\n");
        d.apply(
            change(Range::new(Position::new(5, 0), Position::new(9, 9)), "x;"),
            Encoding::Utf16,
        );
        assert_eq!(d.text, "let x = 2;\nx;");
        assert_eq!(d.lines(), 2);
    }

    proptest! {
        #[test]
        fn position_and_offset_round_trip(text in "[a-zµ😀\n ]{0,40}", at in 0usize..60) {
            let d = Document::new(text.clone(), 1);
            for enc in [Encoding::Utf8, Encoding::Utf16] {
                let mut at = at.min(text.len());
                while !text.is_char_boundary(at) { at -= 1; }
                prop_assert_eq!(d.offset(d.position(at, enc), enc), at);
            }
        }
    }
}
