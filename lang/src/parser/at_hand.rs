//! `here` and `joints` are values pmo gives every script (the wrist centre
//! and the joint angles where the robot is, see docs/language.md): a script
//! may read them anywhere but never define or assign them (E0406), so the
//! names mean the same in every statement, function and REPL entry.

use super::VALUES_AT_HAND;
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::token::{Tok, TokKind};

/// What each name stands for, in messages.
fn meaning(name: &str) -> &'static str {
    match name {
        "here" => "wrist centre where the robot is",
        _ => "joint angles where the robot is",
    }
}

/// Where does the token at `i` bind or assign a name?
fn binds(tokens: &[Tok], i: usize, source: &str) -> bool {
    let prev = i.checked_sub(1).map(|j| tokens[j]);
    let next = tokens.get(i + 1);
    let word = |t: Option<Tok>, w: &[&str]| {
        t.is_some_and(|t| {
            matches!(t.kind, TokKind::Keyword | TokKind::Ident) && w.contains(&t.text(source))
        })
    };
    let member = prev.is_some_and(|p| {
        matches!(
            p.kind,
            TokKind::Dot | TokKind::QuestionDot | TokKind::DoubleColon
        )
    });
    if member {
        return false;
    }
    // `let here`, `const here`, `fn here(`, `path here {`, `catch (here)`
    if word(prev, &["let", "const", "fn", "path"]) {
        return true;
    }
    if next.is_some_and(|n| matches!(n.kind, TokKind::Eq | TokKind::AssignOp)) {
        return true;
    }
    // parameters: back to the nearest `(` or `|` that opens a list of names
    let mut j = i;
    while j > 0 {
        j -= 1;
        let t = tokens[j];
        match t.kind {
            TokKind::Ident | TokKind::Comma => continue,
            TokKind::LParen => {
                let before = j.checked_sub(1).map(|k| tokens[k]);
                let fn_params = before.is_some_and(|b| b.kind == TokKind::Ident)
                    && word(j.checked_sub(2).map(|k| tokens[k]), &["fn"]);
                return fn_params || word(before, &["for", "catch"]);
            }
            TokKind::Pipe => {
                // a closure's `|a, b|` opens where no operand ends before it
                let before = j.checked_sub(1).map(|k| tokens[k]);
                return !before.is_some_and(|b| b.kind.ends_operand());
            }
            _ => return word(Some(t), &["for"]) && j + 1 == i,
        }
    }
    false
}

/// E0406 for every place `tokens` (without trivia) define or assign a value at hand.
pub(crate) fn check(tokens: &[Tok], source: &str) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        let text = t.text(source);
        if t.kind == TokKind::Ident && VALUES_AT_HAND.contains(&text) && binds(tokens, i, source) {
            out.push(Diagnostic::new(
                &codes::VALUE_AT_HAND,
                t.span,
                &[text, meaning(text)],
            ));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    fn flagged(src: &str) -> usize {
        let (_, d) = crate::parse(src);
        d.iter().filter(|d| d.code == "E0406").count()
    }

    #[test]
    fn definitions_and_assignments_are_refused() {
        for src in [
            "let here = 1;",
            "const joints = 1;",
            "fn here() { 1 }",
            "fn f(a, here) { a }",
            "let f = |here| here;",
            "let g = |a, joints| a;",
            "for here in 0..3 {}",
            "for (x, here) in [] {}",
            "here = 3;",
            "joints += 1;",
            "path here { from (1 mm, 2 mm); line to (3 mm, 2 mm); }",
            "try { 1 } catch (here) { 2 }",
        ] {
            assert_eq!(flagged(src), 1, "{src}");
        }
    }

    #[test]
    fn reads_are_fine() {
        for src in [
            "goto here;",
            "let p = here; let q = joints;",
            "let m = #{ here: 1 }; m.here = 2; m.joints;",
            "let a = f(here, joints);",
            "let b = x || here;",
            "if here.y > 1 mm { print(here) }",
            "for i in here.y.value_in(\"mm\") {}",
        ] {
            assert_eq!(flagged(src), 0, "{src}");
        }
    }
}
