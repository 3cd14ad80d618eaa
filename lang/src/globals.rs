//! Letting functions read top-level values.
//!
//! Rhai functions cannot see variables defined outside them; they can read
//! top-level *constants* as `global::NAME`. DESIGN's `zigzag` reads `pitch`,
//! a top-level `let`. So: a top-level `let` (or `path`) that a function
//! reads and that is never reassigned or mutated anywhere becomes a `const`,
//! and the function's reads become `global::NAME`. A function reading a
//! top-level variable that *is* reassigned gets warning E0403 (its value at
//! call time would be ambiguous, and Rhai would fail with "variable not
//! found"). A top-level `const` needs no rewriting, only its reads:
//! functions see it as `global::NAME` too.

use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::parser::{
    ArcShape, Ast, Code, Item, MotionKind, Piece, Profile, ProfileArg, SettingValue,
};
use crate::span::Span;
use crate::token::TokKind;
use std::collections::{HashMap, HashSet};

#[derive(Debug, Default)]
pub struct Globals {
    /// Start of the top-level `let` token (or `path` statement) to emit as
    /// `const` (a `const` token here is left as it is).
    pub make_const: HashSet<usize>,
    /// Start of an identifier token inside a function to emit as `global::NAME`.
    pub global_refs: HashSet<usize>,
    pub warnings: Vec<Diagnostic>,
}

struct Decl {
    /// `let` token start, or `path` statement start
    at: usize,
    count: usize,
}

#[derive(Default)]
struct Acc {
    mutated: HashSet<String>,
    /// (function name, name, ident span)
    refs: Vec<(String, String, Span)>,
}

struct FnScope {
    name: String,
    locals: HashSet<String>,
}

pub fn analyse(ast: &Ast, source: &str) -> Globals {
    let mut decls: HashMap<String, Decl> = HashMap::new();
    let mut declare = |name: &str, at: usize| {
        decls
            .entry(name.to_string())
            .and_modify(|d| d.count += 1)
            .or_insert(Decl { at, count: 1 });
    };
    for item in &ast.items {
        match item {
            Item::Code(c) => {
                for w in c.pieces.windows(2) {
                    if let [Piece::Tok(kw), Piece::Tok(name)] = w
                        && kw.kind == TokKind::Keyword
                        && matches!(kw.text(source), "let" | "const")
                        && name.kind == TokKind::Ident
                    {
                        declare(name.text(source), kw.span.start);
                    }
                }
            }
            Item::Motion(m) => {
                if let MotionKind::Path(p) = &m.kind {
                    declare(&p.name.text, m.span.start);
                }
            }
        }
    }
    let mut acc = Acc::default();
    visit_items(&ast.items, None, source, &mut acc);

    let mut g = Globals::default();
    let mut warned = HashSet::new();
    for (func, name, span) in &acc.refs {
        let Some(decl) = decls.get(name) else {
            continue;
        };
        if decl.count == 1 && !acc.mutated.contains(name) {
            g.make_const.insert(decl.at);
            g.global_refs.insert(span.start);
        } else if warned.insert((func.clone(), name.clone())) {
            g.warnings.push(Diagnostic::new(
                &codes::FUNCTION_READS_OUTER_LET,
                *span,
                &[func, name],
            ));
        }
    }
    g
}

fn visit_items(items: &[Item], scope: Option<&FnScope>, src: &str, acc: &mut Acc) {
    for item in items {
        match item {
            Item::Code(c) => visit_code(c, scope, src, acc),
            Item::Motion(m) => match &m.kind {
                MotionKind::Settings(b) => {
                    for s in &b.settings {
                        if let SettingValue::Expr(c) = &s.value {
                            visit_code(c, scope, src, acc);
                        }
                    }
                }
                MotionKind::Path(p) => visit_items(&p.body, scope, src, acc),
                MotionKind::From(c)
                | MotionKind::Goto(c)
                | MotionKind::GotoBy(c)
                | MotionKind::Wait(c) => visit_code(c, scope, src, acc),
                MotionKind::Assign { setting, .. } => {
                    if let SettingValue::Expr(c) = &setting.value {
                        visit_code(c, scope, src, acc);
                    }
                }
                MotionKind::Line { to, profile, .. } => {
                    visit_code(to, scope, src, acc);
                    if let Some(p) = profile {
                        visit_profile(p, scope, src, acc);
                    }
                }
                MotionKind::Arc { to, shape } => {
                    visit_code(to, scope, src, acc);
                    match shape {
                        ArcShape::Radius { radius: c, .. }
                        | ArcShape::Center { center: c, .. }
                        | ArcShape::Via(c) => visit_code(c, scope, src, acc),
                    }
                }
                MotionKind::Move { target, profile } => {
                    visit_code(target, scope, src, acc);
                    visit_profile(profile, scope, src, acc);
                }
                MotionKind::Home => {}
            },
        }
    }
}

/// A profile's argument and its `blend` tolerance.
fn visit_profile(p: &Profile, scope: Option<&FnScope>, src: &str, acc: &mut Acc) {
    if let ProfileArg::Expr(c) = &p.arg {
        visit_code(c, scope, src, acc);
    }
    if let Some(b) = &p.blend {
        visit_code(&b.value, scope, src, acc);
    }
}

fn is_tok(p: Option<&Piece>, kinds: &[TokKind]) -> bool {
    matches!(p, Some(Piece::Tok(t)) if kinds.contains(&t.kind))
}

fn visit_code(code: &Code, scope: Option<&FnScope>, src: &str, acc: &mut Acc) {
    let pieces = &code.pieces;
    let mut i = 0;
    while i < pieces.len() {
        // fn NAME(params) { body }
        if let (
            Some(Piece::Tok(kw)),
            Some(Piece::Tok(name)),
            Some(Piece::Parens(params)),
            Some(Piece::Block(body)),
        ) = (
            pieces.get(i),
            pieces.get(i + 1),
            pieces.get(i + 2),
            pieces.get(i + 3),
        ) && kw.kind == TokKind::Keyword
            && kw.text(src) == "fn"
        {
            let mut locals = HashSet::new();
            for p in &params.body.pieces {
                if let Piece::Tok(t) = p
                    && t.kind == TokKind::Ident
                {
                    locals.insert(t.text(src).to_string());
                }
            }
            collect_locals_items(&body.body, src, &mut locals);
            let scope = FnScope {
                name: name.text(src).to_string(),
                locals,
            };
            visit_items(&body.body, Some(&scope), src, acc);
            i += 4;
            continue;
        }
        match &pieces[i] {
            Piece::Tok(t) if t.kind == TokKind::Ident => {
                let name = t.text(src);
                let prev = i.checked_sub(1).and_then(|j| pieces.get(j));
                let next = pieces.get(i + 1);
                let member = is_tok(
                    prev,
                    &[TokKind::Dot, TokKind::QuestionDot, TokKind::DoubleColon],
                );
                if !member {
                    let assigned = is_tok(next, &[TokKind::Eq, TokKind::AssignOp])
                        || matches!(next, Some(Piece::Brackets(_)))
                        || (is_tok(next, &[TokKind::Dot, TokKind::QuestionDot])
                            && (matches!(pieces.get(i + 3), Some(Piece::Parens(_)))
                                || is_tok(pieces.get(i + 3), &[TokKind::Eq, TokKind::AssignOp])));
                    let declared = matches!(prev, Some(Piece::Tok(k))
                        if k.kind == TokKind::Keyword && matches!(k.text(src), "let" | "const"));
                    if assigned && !declared {
                        acc.mutated.insert(name.to_string());
                    }
                    let call = matches!(next, Some(Piece::Parens(_)));
                    let path_or_key = is_tok(next, &[TokKind::DoubleColon, TokKind::Colon]);
                    if let Some(s) = scope
                        && !call
                        && !path_or_key
                        && !s.locals.contains(name)
                    {
                        acc.refs.push((s.name.clone(), name.to_string(), t.span));
                    }
                }
            }
            Piece::Tok(_) | Piece::Quantity(_) => {}
            Piece::Point(p) => {
                for c in &p.coords {
                    visit_code(c, scope, src, acc);
                }
            }
            Piece::Parens(g) | Piece::Brackets(g) => visit_code(&g.body, scope, src, acc),
            Piece::Block(g) => visit_items(&g.body, scope, src, acc),
        }
        i += 1;
    }
}

/// Names a function body declares: `let`/`const` names, `for` variables,
/// closure parameters, `catch (e)`, and `path` names.
fn collect_locals_items(items: &[Item], src: &str, out: &mut HashSet<String>) {
    for item in items {
        match item {
            Item::Code(c) => collect_locals_code(c, src, out),
            Item::Motion(m) => {
                if let MotionKind::Path(p) = &m.kind {
                    out.insert(p.name.text.clone());
                    collect_locals_items(&p.body, src, out);
                }
            }
        }
    }
}

fn collect_locals_code(code: &Code, src: &str, out: &mut HashSet<String>) {
    let mut in_pipes = false;
    let mut declare_next = false;
    for p in &code.pieces {
        match p {
            Piece::Tok(t) => {
                let text = t.text(src);
                if t.kind == TokKind::Ident && (declare_next || in_pipes) {
                    out.insert(text.to_string());
                }
                declare_next =
                    t.kind == TokKind::Keyword && matches!(text, "let" | "const" | "for");
                if t.kind == TokKind::Pipe {
                    in_pipes = !in_pipes;
                }
            }
            Piece::Parens(g) if declare_next || in_pipes => {
                for q in &g.body.pieces {
                    if let Piece::Tok(t) = q
                        && t.kind == TokKind::Ident
                    {
                        out.insert(t.text(src).to_string());
                    }
                }
                declare_next = false;
            }
            Piece::Point(pt) if declare_next => {
                // `for (x, i) in …` parses as a point
                for c in &pt.coords {
                    for q in &c.pieces {
                        if let Piece::Tok(t) = q
                            && t.kind == TokKind::Ident
                        {
                            out.insert(t.text(src).to_string());
                        }
                    }
                }
                declare_next = false;
            }
            Piece::Parens(g) | Piece::Brackets(g) => {
                declare_next = false;
                collect_locals_code(&g.body, src, out);
            }
            Piece::Point(pt) => {
                for c in &pt.coords {
                    collect_locals_code(c, src, out);
                }
            }
            Piece::Block(g) => {
                declare_next = false;
                collect_locals_items(&g.body, src, out);
            }
            Piece::Quantity(_) => declare_next = false,
        }
    }
}
