//! The outline of a script for editors: its settings blocks, paths, motion
//! statements, functions and variables with their spans, nested as written
//! (a move inside a function is the function's child), and where a name
//! used at some offset was defined.
//!
//! It reads the syntax tree only: no script runs, so the outline is there
//! while the script still has errors elsewhere.

use crate::parser::ast::{Ast, Code, Item, MotionKind, Piece};
use crate::span::Span;
use crate::token::TokKind;

/// What a symbol is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SymbolKind {
    /// `robot NAME { … }`
    Robot,
    /// `card NAME { … }`
    Card,
    /// `path NAME { … }`
    Path,
    /// A statement that moves the robot: `move`, `goto`, `line to … PROFILE`, `wait`, `home`.
    Motion,
    /// `fn NAME(…) { … }`
    Function,
    /// `let NAME = …;`
    Variable,
    /// `const NAME = …;`
    Constant,
}

impl SymbolKind {
    /// Whether a name of this kind can be used later (go to definition, completion).
    pub fn is_named_value(self) -> bool {
        matches!(
            self,
            SymbolKind::Path | SymbolKind::Function | SymbolKind::Variable | SymbolKind::Constant
        )
    }
}

/// One entry of the outline.
#[derive(Debug, Clone, PartialEq)]
pub struct Symbol {
    /// The name (`weld`), or for a motion statement its text (`move weld time_optimal`).
    pub name: String,
    pub kind: SymbolKind,
    /// The whole declaration or statement.
    pub span: Span,
    /// The name itself (the statement word for a motion statement).
    pub name_span: Span,
    /// Symbols written inside it (a function's moves and variables).
    pub children: Vec<Symbol>,
}

/// The outline of `source`, in source order.
pub fn outline(source: &str) -> Vec<Symbol> {
    let (ast, _) = crate::parser::parse(source);
    outline_of(&ast, source)
}

/// The outline of an already parsed `ast` of `source`.
pub fn outline_of(ast: &Ast, source: &str) -> Vec<Symbol> {
    let mut out = Vec::new();
    items(&ast.items, source, &mut out);
    out
}

/// Every symbol, children after their parent, in source order.
pub fn flatten(symbols: &[Symbol]) -> Vec<&Symbol> {
    let mut out = Vec::new();
    fn walk<'a>(s: &'a [Symbol], out: &mut Vec<&'a Symbol>) {
        for sym in s {
            out.push(sym);
            walk(&sym.children, out);
        }
    }
    walk(symbols, &mut out);
    out
}

/// Where the name at byte `offset` of `source` was defined: the latest
/// definition before it (a later `let` shadows an earlier one), or for a
/// function, wherever it is (functions are visible before their `fn`).
pub fn definition(source: &str, offset: usize) -> Option<Span> {
    let name = name_at(source, offset)?;
    definition_in(&outline(source), name.text(source), offset)
}

/// [`definition`] of `name` used at `offset`, in an outline already made.
pub fn definition_in(symbols: &[Symbol], name: &str, offset: usize) -> Option<Span> {
    let candidates: Vec<&Symbol> = flatten(symbols)
        .into_iter()
        .filter(|s| s.kind.is_named_value() && s.name == name)
        .collect();
    candidates
        .iter()
        .rev()
        .find(|s| s.name_span.start <= offset)
        .or_else(|| candidates.iter().find(|s| s.kind == SymbolKind::Function))
        .map(|s| s.name_span)
}

/// The identifier token at (or just before) byte `offset`.
pub fn name_at(source: &str, offset: usize) -> Option<Span> {
    crate::lexer::lex(source)
        .tokens
        .into_iter()
        .find(|t| t.kind == TokKind::Ident && t.span.start <= offset && offset <= t.span.end)
        .map(|t| t.span)
}

fn items(list: &[Item], source: &str, out: &mut Vec<Symbol>) {
    for item in list {
        match item {
            Item::Code(code) => pieces(code, source, out),
            Item::Motion(m) => {
                let word = Span::new(
                    m.span.start,
                    m.span.start + first_word_len(m.span.text(source)),
                );
                let symbol = |name: String, kind, name_span| Symbol {
                    name,
                    kind,
                    span: m.span,
                    name_span,
                    children: Vec::new(),
                };
                match &m.kind {
                    MotionKind::Settings(b) => {
                        let kind = if b.keyword.text == "card" {
                            SymbolKind::Card
                        } else {
                            SymbolKind::Robot
                        };
                        out.push(symbol(
                            format!("{} {}", b.keyword.text, b.name.text),
                            kind,
                            b.name.span,
                        ));
                    }
                    MotionKind::Path(p) => {
                        out.push(symbol(p.name.text.clone(), SymbolKind::Path, p.name.span));
                    }
                    MotionKind::Move { .. }
                    | MotionKind::Goto(_)
                    | MotionKind::GotoBy(_)
                    | MotionKind::Wait(_)
                    | MotionKind::Home
                    | MotionKind::Line {
                        profile: Some(_), ..
                    } => out.push(symbol(
                        statement_text(m.span.text(source)),
                        SymbolKind::Motion,
                        word,
                    )),
                    _ => {}
                }
            }
        }
    }
}

/// `fn`, `let` and `const` in a run of plain Rhai, and what blocks inside hold.
fn pieces(code: &Code, source: &str, out: &mut Vec<Symbol>) {
    let p = &code.pieces;
    let mut i = 0;
    while i < p.len() {
        match &p[i] {
            Piece::Tok(t) if t.kind == TokKind::Keyword => {
                let word = t.text(source);
                let name = match p.get(i + 1) {
                    Some(Piece::Tok(n)) if n.kind == TokKind::Ident => Some(*n),
                    _ => None,
                };
                if let (Some(name), true) = (name, matches!(word, "fn" | "let" | "const")) {
                    let (kind, end, children) = if word == "fn" {
                        let body = p[i + 2..].iter().take(2).find_map(|q| match q {
                            Piece::Block(b) => Some(b),
                            _ => None,
                        });
                        let mut children = Vec::new();
                        if let Some(b) = body {
                            items(&b.body, source, &mut children);
                        }
                        let end = body.map_or(name.span.end, |b| b.span.end);
                        (SymbolKind::Function, end, children)
                    } else {
                        let end = p[i + 2..]
                            .iter()
                            .find_map(|q| match q {
                                Piece::Tok(s) if s.kind == TokKind::Semi => Some(s.span.end),
                                _ => None,
                            })
                            .unwrap_or(name.span.end);
                        let kind = if word == "let" {
                            SymbolKind::Variable
                        } else {
                            SymbolKind::Constant
                        };
                        (kind, end, Vec::new())
                    };
                    out.push(Symbol {
                        name: name.text(source).to_string(),
                        kind,
                        span: Span::new(t.span.start, end),
                        name_span: name.span,
                        children,
                    });
                    // A function's body was walked for its children.
                    if word == "fn" {
                        i += 2;
                        while i < p.len() && !matches!(p[i], Piece::Block(_)) {
                            i += 1;
                        }
                        i += 1;
                        continue;
                    }
                }
            }
            Piece::Block(b) => items(&b.body, source, out),
            Piece::Parens(g) | Piece::Brackets(g) => pieces(&g.body, source, out),
            _ => {}
        }
        i += 1;
    }
}

/// A statement's text on one line, without its `;`, at most 60 characters.
fn statement_text(text: &str) -> String {
    let one_line = text
        .trim_end_matches(';')
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ");
    match one_line.char_indices().nth(60) {
        Some((at, _)) => format!("{}…", &one_line[..at]),
        None => one_line,
    }
}

fn first_word_len(text: &str) -> usize {
    text.find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(text.len())
}

#[cfg(test)]
mod tests {
    use super::*;

    const SCRIPT: &str = "robot puma560 { elbow up; }
path weld { from (0 mm, 400 mm); line to (100 mm, 400 mm); }
let v = 40 mm/s;
const N = 3;
fn pass(p) {
    let half = v / 2;
    move p speed half;
}
goto weld.start;
move weld time_optimal;
pass(weld);
";

    #[test]
    fn outlines_blocks_paths_motion_functions_and_variables() {
        let o = outline(SCRIPT);
        let top: Vec<(&str, SymbolKind)> = o.iter().map(|s| (s.name.as_str(), s.kind)).collect();
        assert_eq!(
            top,
            [
                ("robot puma560", SymbolKind::Robot),
                ("weld", SymbolKind::Path),
                ("v", SymbolKind::Variable),
                ("N", SymbolKind::Constant),
                ("pass", SymbolKind::Function),
                ("goto weld.start", SymbolKind::Motion),
                ("move weld time_optimal", SymbolKind::Motion),
            ]
        );
        let pass = &o[4];
        let children: Vec<&str> = pass.children.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(children, ["half", "move p speed half"]);
        assert_eq!(pass.span.text(SCRIPT).lines().last(), Some("}"));
        assert_eq!(o[1].name_span.text(SCRIPT), "weld");
        assert_eq!(o[2].span.text(SCRIPT), "let v = 40 mm/s;");
        assert_eq!(o[6].name_span.text(SCRIPT), "move");
    }

    #[test]
    fn definitions_of_paths_functions_and_variables() {
        let at = |needle: &str, nth: usize| {
            SCRIPT
                .match_indices(needle)
                .nth(nth)
                .map(|(i, _)| i + 1)
                .unwrap()
        };
        let def = |offset| definition(SCRIPT, offset).map(|s| (s.start, s.text(SCRIPT)));
        let weld_decl = SCRIPT.find("weld").unwrap();
        assert_eq!(def(at("weld", 2)), Some((weld_decl, "weld")));
        let v_decl = SCRIPT.find("v =").unwrap();
        assert_eq!(def(at("v /", 0) - 1), Some((v_decl, "v")));
        let pass_decl = SCRIPT.find("pass").unwrap();
        assert_eq!(def(at("pass(weld)", 0)), Some((pass_decl, "pass")));
        // A name nobody defined, and a place that is not a name.
        assert_eq!(def(SCRIPT.find("elbow").unwrap()), None);
        assert_eq!(def(SCRIPT.find("400").unwrap()), None);
    }

    #[test]
    fn a_later_let_shadows_an_earlier_one() {
        let s = "let a = 1;\nlet b = a;\nlet a = 2;\nlet c = a;";
        let second = s.rfind("let a").unwrap() + 4;
        assert_eq!(
            definition(s, s.rfind("= a").unwrap() + 2).map(|x| x.start),
            Some(second)
        );
        assert_eq!(
            definition(s, s.find("= a").unwrap() + 2).map(|x| x.start),
            Some(4)
        );
    }

    #[test]
    fn broken_scripts_still_outline() {
        for s in [
            "path p {",
            "fn f(",
            "let",
            "let x",
            "move",
            "robot { ",
            "fn f() { let y = (;",
        ] {
            let _ = outline(s);
            let _ = definition(s, s.len());
        }
        assert_eq!(outline("path p { from (0 mm, 0 mm);")[0].name, "p");
    }
}
