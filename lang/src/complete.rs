//! Whether a text typed at the REPL is ready to run, or the user is still
//! inside a block, a bracket, a string or a comment and the next line belongs
//! to it.
//!
//! Decided on the lexer's tokens, not on characters: a `{` inside a string or
//! a comment opens nothing. Anything that is not visibly open is complete,
//! even a statement without its `;`: it is submitted and gets its error,
//! rather than leaving the user at a continuation prompt wondering why. So is
//! a text with an error more lines cannot mend (a stray `)`, a `"` string cut
//! by the end of its line).

use crate::codes;
use crate::lexer::{Lexed, lex};
use crate::token::{Tok, TokKind};

/// False while a `{`/`#{`, `(` or `[` is open, a block comment or a
/// backtick/raw string runs to the end of `text`, or a `"` string ends the
/// text with a `\` line continuation; true otherwise.
///
/// ```
/// assert!(!pmo_lang::is_complete("path p {"));
/// assert!(pmo_lang::is_complete("let s = \"{\";"));
/// assert!(pmo_lang::is_complete("goto (1 mm, 2 mm)")); // no `;`: its error comes on submit
/// ```
pub fn is_complete(text: &str) -> bool {
    let lexed = lex(text);
    if cut_string(text, &lexed) {
        return true;
    }
    let mut open: Vec<TokKind> = Vec::new();
    for t in &lexed.tokens {
        match t.kind {
            TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                open.push(t.kind)
            }
            TokKind::RParen | TokKind::RBracket | TokKind::RBrace => {
                let opener = open.pop();
                // A stray or crossed closer: more lines cannot mend it.
                if !closes(opener, t.kind) {
                    return true;
                }
            }
            _ => {}
        }
    }
    open.is_empty() && !open_literal(text, &lexed)
}

/// Whether `closer` closes `opener` (`#{` is closed by `}`).
fn closes(opener: Option<TokKind>, closer: TokKind) -> bool {
    matches!(
        (opener, closer),
        (Some(TokKind::LParen), TokKind::RParen)
            | (Some(TokKind::LBracket), TokKind::RBracket)
            | (Some(TokKind::LBrace | TokKind::MapStart), TokKind::RBrace)
    )
}

/// The token that an unterminated-string or -comment diagnostic is about.
fn unterminated(lexed: &Lexed) -> impl Iterator<Item = &Tok> {
    lexed
        .diagnostics
        .iter()
        .filter(|d| {
            d.code == codes::UNTERMINATED_STRING.code || d.code == codes::UNTERMINATED_COMMENT.code
        })
        .filter_map(|d| lexed.tokens.iter().find(|t| t.span.start == d.span.start))
}

/// A `"` string that a newline ended unterminated: an error already.
fn cut_string(text: &str, lexed: &Lexed) -> bool {
    unterminated(lexed).any(|t| t.span.end < text.len() && t.text(text).starts_with('"'))
}

/// Whether the text ends inside a string or comment that the next line continues.
fn open_literal(text: &str, lexed: &Lexed) -> bool {
    unterminated(lexed).any(|t| {
        let s = t.text(text);
        if t.span.end < text.len() {
            return false;
        }
        match t.kind {
            // A `"` string continues on the next line only after a `\`
            // that is not itself escaped.
            TokKind::Str if s.starts_with('"') => {
                s.chars().rev().take_while(|&c| c == '\\').count() % 2 == 1
            }
            _ => true,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::is_complete;

    #[test]
    fn open_brackets_continue() {
        for text in [
            "path p {",
            "path p {\n from (1 mm, 2 mm);\n line to (3 mm, 4 mm);",
            "goto (1 mm,",
            "let a = [1, 2,",
            "let m = #{ a: 1,",
            "fn f(x) { if x > 1 { x",
        ] {
            assert!(!is_complete(text), "{text:?}");
        }
    }

    #[test]
    fn closed_or_unmendable_is_complete() {
        for text in [
            "",
            "   \n",
            "goto (1 mm, 2 mm);",
            "path p {\n from (1 mm, 2 mm);\n}",
            "goto (1 mm, 2 mm)",
            "let m = #{ a: 1 };",
            "x)",
            "let a = (1];",
            "{ ) ",
            "let s = \"abc\ndef\");",
        ] {
            assert!(is_complete(text), "{text:?}");
        }
    }

    #[test]
    fn brackets_in_strings_and_comments_open_nothing() {
        assert!(is_complete(r#"let s = "{[(";"#));
        assert!(is_complete("let c = '{';"));
        assert!(is_complete("// { open?\nlet x = 1;"));
        assert!(is_complete("/* { ( */ let x = 1;"));
        assert!(!is_complete("let s = \"}\"; path p {"));
    }

    #[test]
    fn open_strings_and_comments_continue() {
        assert!(!is_complete("/* a comment"));
        assert!(!is_complete("/* outer /* inner */ still open"));
        assert!(!is_complete("let t = `line one"));
        assert!(!is_complete("let r = #\"raw"));
        assert!(!is_complete("let s = \"continued \\"));
        // an escaped backslash ends nothing: the string is just unterminated
        assert!(is_complete("let s = \"ends \\\\"));
        assert!(is_complete("let s = \"no continuation"));
    }

    proptest::proptest! {
        #[test]
        fn never_panics(text in "\\PC{0,80}") {
            let _ = is_complete(&text);
        }

        #[test]
        fn never_panics_on_pmo_like_text(text in "[{}()\\[\\]#\"`'/*\\\\ \na-z0-9;]{0,60}") {
            let _ = is_complete(&text);
        }
    }
}
