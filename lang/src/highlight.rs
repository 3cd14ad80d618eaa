//! Token classes for editors: one pass of the lexer, no parsing beyond
//! telling motion keywords from plain names by their place and shape.

use crate::lexer::lex;
use crate::parser::{STATEMENT_WORDS, VALUES_AT_HAND};
use crate::span::Span;
use crate::token::TokKind;
use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TokenClass {
    Keyword,
    MotionKeyword,
    Number,
    /// The number part of a quantity (`300` in `300 mm`).
    Quantity,
    /// The unit part of a quantity (`mm`).
    Unit,
    String,
    Comment,
    Operator,
    Identifier,
}

/// Words that are motion keywords where a statement starts or inside a
/// motion statement (`to`, `radius`, profiles, settings' words are
/// highlighted as motion keywords only in that position).
pub const MOTION_WORDS: &[&str] = &[
    "to",
    "by",
    "radius",
    "center",
    "via",
    "cw",
    "ccw",
    "cruise",
    "time_optimal",
    "constant_energy",
    "speed",
    "clamp",
    "blend",
];

/// Classes for every token of `source`, in order; spans never overlap.
pub fn highlight(source: &str) -> Vec<(Span, TokenClass)> {
    let tokens = lex(source).tokens;
    let mut out = Vec::with_capacity(tokens.len());
    let mut statement_start = true;
    let mut in_motion = false;
    for (i, t) in tokens.iter().enumerate() {
        let text = t.text(source);
        let class = match t.kind {
            TokKind::LineComment | TokKind::BlockComment => {
                out.push((t.span, TokenClass::Comment));
                continue;
            }
            TokKind::Int | TokKind::RadixInt | TokKind::Float => TokenClass::Number,
            TokKind::Quantity => {
                let number = source[t.span.start..t.unit.start].trim_end();
                out.push((
                    Span::new(t.span.start, t.span.start + number.len()),
                    TokenClass::Quantity,
                ));
                out.push((t.unit, TokenClass::Unit));
                statement_start = false;
                continue;
            }
            TokKind::Str | TokKind::Template | TokKind::Char => TokenClass::String,
            TokKind::Keyword => TokenClass::Keyword,
            TokKind::Ident => {
                let next = tokens[i + 1..].iter().find(|n| !n.is_trivia());
                let next_text = next.map(|n| n.text(source));
                let motion_start = statement_start
                    && STATEMENT_WORDS.contains(&text)
                    && !matches!(
                        next.map(|n| n.kind),
                        Some(TokKind::Eq | TokKind::AssignOp | TokKind::Dot | TokKind::LBracket)
                    )
                    && (!matches!(text, "line" | "arc")
                        || next_text == Some("to")
                        || (text == "line" && next_text == Some("by")));
                let member = i
                    .checked_sub(1)
                    .and_then(|j| tokens[..=j].iter().rev().find(|p| !p.is_trivia()));
                let member =
                    member.is_some_and(|p| matches!(p.kind, TokKind::Dot | TokKind::QuestionDot));
                if motion_start {
                    // inside a `robot`/`card` block the words are settings
                    // (`blend 0.5 mm;` is the robot's default tolerance)
                    in_motion = !matches!(text, "robot" | "card");
                    TokenClass::MotionKeyword
                } else if in_motion && MOTION_WORDS.contains(&text) {
                    TokenClass::MotionKeyword
                } else if VALUES_AT_HAND.contains(&text) && !member {
                    // pmo's values: `here`, `joints`
                    TokenClass::MotionKeyword
                } else {
                    TokenClass::Identifier
                }
            }
            TokKind::Error => TokenClass::Identifier,
            _ => TokenClass::Operator,
        };
        statement_start = matches!(t.kind, TokKind::Semi | TokKind::LBrace | TokKind::RBrace);
        if t.kind == TokKind::Semi {
            in_motion = false;
        }
        out.push((t.span, class));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn classes(src: &str) -> Vec<(&str, TokenClass)> {
        highlight(src)
            .into_iter()
            .map(|(s, c)| (s.text(src), c))
            .collect()
    }

    #[test]
    fn motion_words_by_position() {
        let c = classes("line to (1 mm, 2 mm) speed 3 mm/s; let line = 1; // hi");
        assert_eq!(c[0], ("line", TokenClass::MotionKeyword));
        assert_eq!(c[1], ("to", TokenClass::MotionKeyword));
        assert_eq!(c[3], ("1", TokenClass::Quantity));
        assert_eq!(c[4], ("mm", TokenClass::Unit));
        assert!(c.contains(&("speed", TokenClass::MotionKeyword)));
        assert!(c.contains(&("let", TokenClass::Keyword)));
        assert!(c.contains(&("line", TokenClass::Identifier)));
        assert_eq!(c.last().unwrap(), &("// hi", TokenClass::Comment));
    }

    #[test]
    fn blend_is_a_motion_word_in_a_move_and_a_setting_in_the_robot_block() {
        let c = classes("move p time_optimal blend 1 mm;");
        assert!(c.contains(&("blend", TokenClass::MotionKeyword)), "{c:?}");
        let c = classes("robot puma560 { blend 1 mm; } let blend = 2;");
        assert!(!c.contains(&("blend", TokenClass::MotionKeyword)), "{c:?}");
    }

    #[test]
    fn relative_moves_and_values_at_hand() {
        let c = classes("line by (1 mm, 2 mm) speed 3 mm/s; goto by joints; let a = m.here;");
        assert_eq!(c[1], ("by", TokenClass::MotionKeyword));
        assert!(c.contains(&("joints", TokenClass::MotionKeyword)));
        assert_eq!(c[c.len() - 2], ("here", TokenClass::Identifier));
    }
}
