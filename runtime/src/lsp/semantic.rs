//! Semantic tokens: lang's highlighter, the same classes the REPL colours,
//! as LSP's relative encoding. A token over several lines (a block comment,
//! a template string) is split per line, for clients without multi-line
//! token support.

use lsp_types::{SemanticToken, SemanticTokenType, SemanticTokensLegend};
use pmo_lang::TokenClass;

use super::document::{Document, Encoding};

/// The token types, in legend order. `motion` and `unit` are pmo's own;
/// the VS Code extension declares them as kinds of `keyword` and `type`.
const TYPES: &[&str] = &[
    "keyword", "motion", "number", "unit", "string", "comment", "operator", "variable",
];

pub fn legend() -> SemanticTokensLegend {
    SemanticTokensLegend {
        token_types: TYPES.iter().map(|t| SemanticTokenType::new(t)).collect(),
        token_modifiers: Vec::new(),
    }
}

fn type_index(class: TokenClass) -> u32 {
    let name = match class {
        TokenClass::Keyword => "keyword",
        TokenClass::MotionKeyword => "motion",
        TokenClass::Number | TokenClass::Quantity => "number",
        TokenClass::Unit => "unit",
        TokenClass::String => "string",
        TokenClass::Comment => "comment",
        TokenClass::Operator => "operator",
        TokenClass::Identifier => "variable",
    };
    TYPES.iter().position(|t| *t == name).unwrap_or(0) as u32
}

/// Every token of `doc`, encoded.
pub fn tokens(doc: &Document, enc: Encoding) -> Vec<SemanticToken> {
    let mut out = Vec::new();
    let (mut line, mut col) = (0u32, 0u32);
    for (span, class) in pmo_lang::highlight(&doc.text) {
        let mut start = span.start;
        while start < span.end {
            let p = doc.position(start, enc);
            let line_end = doc.line_end(p.line as usize).min(span.end);
            let end = doc.position(line_end, enc);
            let length = end.character.saturating_sub(p.character);
            if length > 0 {
                let delta_line = p.line - line;
                let delta_start = if delta_line == 0 {
                    p.character - col
                } else {
                    p.character
                };
                out.push(SemanticToken {
                    delta_line,
                    delta_start,
                    length,
                    token_type: type_index(class),
                    token_modifiers_bitset: 0,
                });
                (line, col) = (p.line, p.character);
            }
            let next = p.line as usize + 1;
            if next >= doc.lines() {
                break;
            }
            start = doc.line_start(next).max(start + 1);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_positions_and_split_comments() {
        let doc = Document::new("move a cruise; /* x\ny */ wait 1 ms;".into(), 1);
        let t = tokens(&doc, Encoding::Utf16);
        let abs: Vec<(u32, u32, u32, &str)> = t
            .iter()
            .scan((0, 0), |(l, c), t| {
                *l += t.delta_line;
                *c = if t.delta_line == 0 {
                    *c + t.delta_start
                } else {
                    t.delta_start
                };
                Some((*l, *c, t.length, TYPES[t.token_type as usize]))
            })
            .collect();
        assert_eq!(abs[0], (0, 0, 4, "motion"));
        assert!(abs.contains(&(0, 15, 4, "comment")), "{abs:?}");
        assert!(abs.contains(&(1, 0, 4, "comment")), "{abs:?}");
        assert!(abs.contains(&(1, 5, 4, "motion")), "{abs:?}");
        assert!(abs.contains(&(1, 10, 1, "number")), "{abs:?}");
        assert!(abs.contains(&(1, 12, 2, "unit")), "{abs:?}");
    }
}
