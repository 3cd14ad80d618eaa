//! Hover: a quantity's value in SI beside the units written; a path's
//! length, segments and corners; the moves a statement made (duration,
//! DDA cycles, peak joint velocity). Quantities are read from the text
//! alone; paths and moves from the last check of this very version.

use pmo_lang::Span;
use pmo_lang::token::{Tok, TokKind};
use pmo_stdlib::units::{fmt_number, parse_unit};

use crate::facts::{Facts, MotionFact, PathFact};

/// The hover text (Markdown) at byte `offset` of `text` (lexed into
/// `tokens`), and the span it is about.
pub fn hover(
    text: &str,
    tokens: &[Tok],
    offset: usize,
    facts: Option<&Facts>,
) -> Option<(String, Span)> {
    let token = tokens
        .iter()
        .find(|t| t.span.start <= offset && offset < t.span.end.max(t.span.start + 1))?;
    let mut parts = Vec::new();
    let mut span = token.span;
    if token.kind == TokKind::Quantity {
        parts.extend(quantity(text, token.span, token.unit));
    }
    if let Some(facts) = facts {
        if token.kind == TokKind::Ident
            && let Some(p) = facts.path(token.text(text))
        {
            parts.push(path(p));
        }
        let made = facts.motions_at(offset);
        if let Some(first) = made.first() {
            parts.push(motions(&made));
            if parts.len() == 1 {
                span = first.span;
            }
        }
    }
    (!parts.is_empty()).then(|| (parts.join("\n\n---\n\n"), span))
}

/// `300 mm`: `= 0.3 m (length)`.
fn quantity(text: &str, span: Span, unit: Span) -> Option<String> {
    let number: f64 = text[span.start..unit.start]
        .trim()
        .replace('_', "")
        .parse()
        .ok()?;
    let written = unit.text(text);
    let one = parse_unit(written).ok()?;
    let si = one.dim.si_unit();
    let value = fmt_number(number * one.value);
    let kind = one.dim.name();
    let si = if si.is_empty() {
        String::new()
    } else {
        format!(" {si}")
    };
    Some(format!(
        "`{} {written}` = **{value}{si}** ({kind})",
        fmt_number(number)
    ))
}

fn path(p: &PathFact) -> String {
    let plural = |n: usize, one: &str| format!("{n} {one}{}", if n == 1 { "" } else { "s" });
    format!(
        "path `{}`: **{} mm** long, {}, {}",
        p.name,
        fmt_number(p.length_m * 1e3),
        plural(p.segments, "segment"),
        plural(p.corners, "corner"),
    )
}

fn motions(made: &[&MotionFact]) -> String {
    let line = |m: &MotionFact| {
        let r = &m.record;
        let deg = |v: &[f64; 3]| {
            v.iter()
                .map(|x| format!("{:.1}", x.to_degrees()))
                .collect::<Vec<_>>()
                .join(", ")
        };
        format!(
            "{}: **{:.3} s**, {} DDA cycles, peak joint velocity ({}) °/s",
            r.profile.name(),
            r.duration_s,
            r.cycles,
            deg(&r.peak_joint_velocity),
        )
    };
    match made {
        [one] => line(one),
        many => {
            let total: f64 = many.iter().map(|m| m.record.duration_s).sum();
            let mut out = format!(
                "{} moves from this statement, {total:.3} s in all:",
                many.len()
            );
            for m in many {
                out.push_str("\n- ");
                out.push_str(&line(m));
            }
            out
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantities_in_si_and_as_written() {
        let at = |s: &str, needle: &str| {
            let tokens = pmo_lang::lexer::lex(s).tokens;
            hover(s, &tokens, s.find(needle).unwrap(), None).map(|h| h.0)
        };
        assert_eq!(
            at("let a = 300 mm;", "300").as_deref(),
            Some("`300 mm` = **0.3 m** (length)")
        );
        let h = at("let w = 30 deg/s;", "deg").unwrap();
        assert!(h.contains("0.523598776 rad/s"), "{h}");
        let h = at("let a = 1 rad/s^2;", "1 rad").unwrap();
        assert!(h.starts_with("`1 rad/s^2` = **1 rad/s^2**"), "{h}");
        assert_eq!(at("let a = 3;", "3"), None);
        assert_eq!(hover("", &[], 0, None), None);
    }
}
