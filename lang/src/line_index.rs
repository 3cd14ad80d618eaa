//! Line starts of a text, so that the line:column of many offsets costs a
//! binary search each instead of a scan from the start (a file with 10⁵
//! diagnostics must not take 10⁵ scans).

/// The UTF-8 byte-order mark some editors put at the start of a file.
pub const BOM: char = '\u{feff}';

/// The byte offset of every line start of a text.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> Self {
        LineIndex {
            starts: std::iter::once(0)
                .chain(text.match_indices('\n').map(|(i, _)| i + 1))
                .collect(),
        }
    }

    /// How many lines the text has (an empty text has one).
    pub fn lines(&self) -> usize {
        self.starts.len()
    }

    /// The 0-based line holding byte `at`.
    pub fn line_of(&self, at: usize) -> usize {
        self.starts.partition_point(|&s| s <= at) - 1
    }

    /// Byte range of 0-based `line` in `text`, without its `\n` (and
    /// without a byte-order mark that starts the text: editors hide it).
    pub fn line_range(&self, text: &str, line: usize) -> std::ops::Range<usize> {
        let start = match line {
            0 if text.starts_with(BOM) => BOM.len_utf8(),
            _ => self.starts[line],
        };
        let end = self
            .starts
            .get(line + 1)
            .map_or(text.len(), |&next| next - 1);
        start..end
    }

    /// 1-based line and 1-based char column of byte `byte` of `text`
    /// (clamped to the text, and to the char boundary at or before it).
    pub fn line_col(&self, text: &str, byte: usize) -> (usize, usize) {
        let mut byte = byte.min(text.len());
        while !text.is_char_boundary(byte) {
            byte -= 1;
        }
        let line = self.line_of(byte);
        let start = self.line_range(text, line).start.min(byte);
        let col = text[start..byte].chars().count() + 1;
        (line + 1, col)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_and_columns() {
        let s = "ab\nµx y\n";
        let l = LineIndex::new(s);
        assert_eq!(l.lines(), 3);
        assert_eq!(l.line_col(s, 0), (1, 1));
        assert_eq!(l.line_col(s, 3), (2, 1));
        assert_eq!(l.line_col(s, 5), (2, 2));
        assert_eq!(l.line_col(s, 4), (2, 1));
        assert_eq!(l.line_col(s, 100), (3, 1));
        assert_eq!(l.line_range(s, 1), 3..8);
        assert_eq!(l.line_range(s, 2), 9..9);
    }

    #[test]
    fn a_byte_order_mark_takes_no_column() {
        let s = "\u{feff}ab\nc";
        let l = LineIndex::new(s);
        assert_eq!(l.line_col(s, 0), (1, 1));
        assert_eq!(l.line_col(s, 3), (1, 1));
        assert_eq!(l.line_col(s, 4), (1, 2));
        assert_eq!(l.line_col(s, 6), (2, 1));
    }
}
