//! The lexer: logos for Rhai's tokens, then a pass that folds a number and
//! the unit after it into one quantity token.
//!
//! A word after a number (on the same line, spaces allowed between) is a unit
//! when it is a known unit name. A Rhai keyword or one of pmo's own words
//! (`cw`, `cruise`, `clamp`, …) never is, except `in`: the inch when no
//! operand follows it (`3 in list` is Rhai's `in`); any other word there is an
//! unknown unit (plain Rhai never has a name right after a number). A unit is
//! written without internal spaces: after `mm`, a directly attached `/s`,
//! `*s`, `^2` or `²` continues it, but only with a known unit name, so
//! `300 mm/w` is 300 mm divided by `w`.
//!
//! Lexing never stops at an error: bad characters and unterminated strings
//! become diagnostics and the rest is still lexed.

use crate::codes;
use crate::diagnostic::{Diagnostic, MAX_REPORTED};
use crate::span::Span;
use crate::token::{RawKind, Terminated, Tok, TokKind, is_keyword};
use crate::units;
use logos::Logos;

/// pmo's own words that may follow a number and are not units.
pub const MOTION_WORDS_AFTER_NUMBER: &[&str] = &[
    "cw",
    "ccw",
    "radius",
    "center",
    "via",
    "clamp",
    "blend",
    "max",
    "to",
    "cruise",
    "time_optimal",
    "constant_energy",
    "speed",
];

/// The lexer's result: every token (comments included) and what went wrong.
#[derive(Debug, Clone, Default)]
pub struct Lexed {
    pub tokens: Vec<Tok>,
    pub diagnostics: Vec<Diagnostic>,
}

#[derive(Debug, Clone, Copy)]
struct Raw {
    kind: RawKind,
    span: Span,
}

pub fn lex(source: &str) -> Lexed {
    let raws: Vec<Raw> = RawKind::lexer(source)
        .spanned()
        .map(|(kind, span)| Raw {
            // every char matches `.`, so logos has no error case left; keep one anyway
            kind: kind.unwrap_or(RawKind::Unknown),
            span: span.into(),
        })
        .collect();
    let mut out = Lexed::default();
    let mut i = 0;
    while i < raws.len() {
        let raw = raws[i];
        if matches!(raw.kind, RawKind::Int | RawKind::Float)
            && let Some(next) = fold_unit(source, &raws, i, &mut out.diagnostics)
        {
            let unit = Span::new(raws[i + 1].span.start, raws[next - 1].span.end);
            out.tokens.push(Tok {
                kind: TokKind::Quantity,
                span: raw.span.to(unit),
                unit,
            });
            i = next;
            continue;
        }
        out.tokens.push(Tok {
            kind: classify(source, raw, &mut out.diagnostics),
            span: raw.span,
            unit: Span::at(raw.span.end),
        });
        i += 1;
    }
    out
}

/// The plain token kind of a raw token, diagnosing the bad ones.
fn classify(source: &str, raw: Raw, diags: &mut Vec<Diagnostic>) -> TokKind {
    let text = raw.span.text(source);
    match raw.kind {
        RawKind::LineComment => TokKind::LineComment,
        RawKind::BlockComment(t) => {
            if t == Terminated::No {
                diags.push(Diagnostic::new(
                    &codes::UNTERMINATED_COMMENT,
                    Span::new(raw.span.start, raw.span.start + 2),
                    &[],
                ));
            }
            TokKind::BlockComment
        }
        RawKind::Int => TokKind::Int,
        RawKind::RadixInt => TokKind::RadixInt,
        RawKind::Float => TokKind::Float,
        RawKind::Str(t) | RawKind::Template(t) | RawKind::RawStr(t) => {
            if t == Terminated::No {
                let (close, hint) = match raw.kind {
                    RawKind::Str(_) => (
                        "\"",
                        " on the same line (end a line with `\\` to continue it)",
                    ),
                    RawKind::Template(_) => ("`", ""),
                    _ => ("\"#", " (as many `#` as it opened with)"),
                };
                let quote_len = text.find(['"', '`']).map_or(1, |q| q + 1);
                diags.push(Diagnostic::new(
                    &codes::UNTERMINATED_STRING,
                    Span::new(raw.span.start, raw.span.start + quote_len),
                    &[close, hint],
                ));
            }
            if matches!(raw.kind, RawKind::Template(_)) {
                TokKind::Template
            } else {
                TokKind::Str
            }
        }
        RawKind::Char => TokKind::Char,
        RawKind::BadChar => {
            diags.push(Diagnostic::new(&codes::BAD_CHAR_LITERAL, raw.span, &[]));
            TokKind::Error
        }
        RawKind::Ident => {
            if text.starts_with("__") {
                let suggestion = text.trim_start_matches('_');
                let suggestion = if suggestion.is_empty() {
                    "x"
                } else {
                    suggestion
                };
                diags.push(Diagnostic::new(
                    &codes::RESERVED_NAME,
                    raw.span,
                    &[text, suggestion],
                ));
            }
            if is_keyword(text) {
                TokKind::Keyword
            } else {
                TokKind::Ident
            }
        }
        RawKind::LParen => TokKind::LParen,
        RawKind::RParen => TokKind::RParen,
        RawKind::LBracket => TokKind::LBracket,
        RawKind::RBracket => TokKind::RBracket,
        RawKind::LBrace => TokKind::LBrace,
        RawKind::RBrace => TokKind::RBrace,
        RawKind::MapStart => TokKind::MapStart,
        RawKind::Comma => TokKind::Comma,
        RawKind::Semi => TokKind::Semi,
        RawKind::Colon => TokKind::Colon,
        RawKind::DoubleColon => TokKind::DoubleColon,
        RawKind::Dot => TokKind::Dot,
        RawKind::QuestionDot => TokKind::QuestionDot,
        RawKind::Pipe => TokKind::Pipe,
        RawKind::Minus => TokKind::Minus,
        RawKind::Star => TokKind::Star,
        RawKind::Slash => TokKind::Slash,
        RawKind::Caret => TokKind::Caret,
        RawKind::Eq => TokKind::Eq,
        RawKind::AssignOp => TokKind::AssignOp,
        RawKind::Op => TokKind::Op,
        RawKind::Unknown => {
            diags.push(Diagnostic::new(
                &codes::UNEXPECTED_CHARACTER,
                raw.span,
                &[&text.escape_debug().to_string()],
            ));
            TokKind::Error
        }
    }
}

/// Chars that only mean something inside a unit: they lex as `Unknown`.
fn is_unit_letter(c: char) -> bool {
    c == '°' || c == 'µ' || c == 'μ'
}

fn is_superscript(c: char) -> bool {
    "⁰¹²³⁴⁵⁶⁷⁸⁹⁻".contains(c)
}

/// One unit factor starting at raw index `i`: a name made of adjacent word
/// pieces, with an optional attached exponent. Returns (name, index after).
fn factor<'s>(source: &'s str, raws: &[Raw], mut i: usize) -> Option<(&'s str, usize)> {
    let start = raws.get(i)?.span.start;
    let mut end = start;
    while let Some(r) = raws.get(i) {
        let text = r.span.text(source);
        let piece = match r.kind {
            RawKind::Ident => true,
            RawKind::Unknown => text.chars().all(is_unit_letter),
            // digits only continue a name that has started (`µ` `m`, not `2`)
            _ => false,
        };
        if !piece || r.span.start != end {
            break;
        }
        end = r.span.end;
        i += 1;
    }
    if end == start {
        return None;
    }
    let name = &source[start..end];
    // exponent: ^2, ^-2, or superscripts
    let adjacent = |k: usize, at: usize| raws.get(k).filter(|r| r.span.start == at);
    if let Some(c) = adjacent(i, end).filter(|r| r.kind == RawKind::Caret) {
        let mut k = i + 1;
        let mut at = c.span.end;
        if let Some(m) = adjacent(k, at).filter(|r| r.kind == RawKind::Minus) {
            at = m.span.end;
            k += 1;
        }
        if let Some(n) = adjacent(k, at).filter(|r| r.kind == RawKind::Int) {
            let _ = n;
            i = k + 1;
        }
    } else {
        while let Some(r) = adjacent(i, raws.get(i.wrapping_sub(1)).map_or(end, |p| p.span.end)) {
            if r.kind == RawKind::Unknown && r.span.text(source).chars().all(is_superscript) {
                i += 1;
            } else {
                break;
            }
        }
    }
    Some((name, i))
}

/// Can a token of this kind start an operand? After `3 in`, one makes
/// `in` Rhai's containment operator (`3 in list`); anything else (`;`,
/// `,`, `)`, an operator, `/s`) makes it the inch (`1 in`, `(2 in, 3 in)`).
fn starts_operand(kind: RawKind) -> bool {
    matches!(
        kind,
        RawKind::Ident
            | RawKind::Int
            | RawKind::RadixInt
            | RawKind::Float
            | RawKind::Str(_)
            | RawKind::Template(_)
            | RawKind::RawStr(_)
            | RawKind::Char
            | RawKind::LParen
            | RawKind::LBracket
            | RawKind::MapStart
    )
}

/// If the number at `raws[n]` has a unit after it, returns the index of the
/// first raw token after the unit (diagnosing an unknown first name).
fn fold_unit(source: &str, raws: &[Raw], n: usize, diags: &mut Vec<Diagnostic>) -> Option<usize> {
    let num = raws[n];
    let first = raws.get(n + 1)?;
    let gap = &source[num.span.end..first.span.start];
    if !gap.chars().all(|c| c == ' ' || c == '\t') {
        return None;
    }
    let (name, mut next) = factor(source, raws, n + 1)?;
    let inch = name == "in" && !raws.get(next).is_some_and(|r| starts_operand(r.kind));
    if (is_keyword(name) && !inch) || MOTION_WORDS_AFTER_NUMBER.contains(&name) {
        return None;
    }
    let known = units::is_unit_name(name);
    if !known {
        let name_span = Span::new(first.span.start, first.span.start + name.len());
        // past the reported ones (see `diagnostic::cap`) only the count matters
        let help = match diags.len() < MAX_REPORTED {
            true => units::unknown_unit_help(name, None),
            false => String::new(),
        };
        diags.push(Diagnostic::new(
            &codes::UNKNOWN_UNIT,
            name_span,
            &[name, &help],
        ));
        return Some(next);
    }
    // attached `/unit`, `*unit`, `·unit` with known unit names
    while let Some(op) = raws.get(next) {
        let prev_end = raws[next - 1].span.end;
        let is_op = op.span.start == prev_end
            && match op.kind {
                RawKind::Slash | RawKind::Star => true,
                RawKind::Unknown => matches!(op.span.text(source), "·" | "⋅"),
                _ => false,
            };
        if !is_op {
            break;
        }
        match factor(source, raws, next + 1) {
            Some((name, after))
                if raws[next + 1].span.start == op.span.end && units::is_unit_name(name) =>
            {
                next = after;
            }
            _ => break,
        }
    }
    let unit = Span::new(first.span.start, raws[next - 1].span.end);
    if let Err(problem) = units::check_unit(unit.text(source)) {
        let message = match problem {
            units::UnitProblem::Unknown { unit, .. } => format!("unknown unit `{unit}`"),
            units::UnitProblem::Malformed(m) => m,
        };
        diags.push(Diagnostic::new(&codes::MALFORMED_UNIT, unit, &[&message]));
    }
    Some(next)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(src: &str) -> Vec<(TokKind, String)> {
        let l = lex(src);
        assert!(l.diagnostics.is_empty(), "{:?}", l.diagnostics);
        l.tokens
            .iter()
            .map(|t| (t.kind, t.text(src).to_string()))
            .collect()
    }

    fn units_of(src: &str) -> Vec<String> {
        let l = lex(src);
        l.tokens
            .iter()
            .filter(|t| t.kind == TokKind::Quantity)
            .map(|t| t.unit.text(src).to_string())
            .collect()
    }

    #[test]
    fn quantities_with_and_without_space() {
        assert_eq!(
            units_of("15 ms 300mm 0.5 rad/s 1 rad/s^2 2 J -149.09 mm 30° 5 µm 2 s^-2 3 m²"),
            [
                "ms", "mm", "rad/s", "rad/s^2", "J", "mm", "°", "µm", "s^-2", "m²"
            ]
        );
    }

    #[test]
    fn division_by_a_variable_is_not_a_unit() {
        let k = kinds("sin(s / 80 mm)");
        assert_eq!(k[2], (TokKind::Ident, "s".into()));
        assert_eq!(k[4], (TokKind::Quantity, "80 mm".into()));
        assert_eq!(units_of("300 mm/w"), ["mm"]);
        assert_eq!(units_of("40 mm/s + 2"), ["mm/s"]);
    }

    #[test]
    fn keywords_and_motion_words_are_never_units() {
        assert!(units_of("for i in 0..n {} radius 5 cw; x == 3 in y; 3 in [1]").is_empty());
    }

    #[test]
    fn in_after_a_number_is_the_inch_unless_an_operand_follows() {
        assert_eq!(
            units_of("let a = 1 in; (2 in, 3 in) 4 in/s 5 in + 1"),
            ["in", "in", "in", "in/s", "in"]
        );
        assert!(units_of("3 in list; 3 in (1, 2)").is_empty());
    }

    #[test]
    fn unknown_unit_is_diagnosed_with_suggestion() {
        let l = lex("let a = 300 mmm;");
        assert_eq!(l.diagnostics.len(), 1);
        assert_eq!(l.diagnostics[0].code, "E0301");
        assert_eq!(l.diagnostics[0].span, Span::new(12, 15));
    }

    #[test]
    fn unit_needs_same_line() {
        assert!(units_of("let a = 3\ns = 4").is_empty());
    }

    #[test]
    fn unterminated_things_are_diagnosed() {
        for (src, code) in [
            ("\"abc", "E0102"),
            ("`abc", "E0102"),
            ("/* a /* b */", "E0103"),
            ("#\"raw", "E0102"),
            ("''", "E0104"),
            ("a ¤ b", "E0101"),
        ] {
            let l = lex(src);
            assert_eq!(l.diagnostics.len(), 1, "{src}");
            assert_eq!(l.diagnostics[0].code, code, "{src}");
        }
    }

    #[test]
    fn numbers() {
        let k = kinds("0x240 1e3 1.5 0..n 1_000");
        assert_eq!(k[0].0, TokKind::RadixInt);
        assert_eq!(k[1].0, TokKind::Float);
        assert_eq!(k[2].0, TokKind::Float);
        assert_eq!(k[3].0, TokKind::Int);
        assert_eq!(k[4].0, TokKind::Op);
        assert_eq!(k[6].0, TokKind::Int);
    }
}
