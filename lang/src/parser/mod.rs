//! The parser: finds motion statements where a statement starts and keeps
//! everything else as plain Rhai token runs, with quantities, points and
//! nested blocks picked out so translation can rewrite them.
//!
//! Statement starts are: the start of the file, after `;`, after `{` and
//! after `}`. A word there is a motion keyword only when the tokens after it
//! have the shape its statement needs (`line to`, `path NAME {`, …), so
//! `let line = 3; line = line + 1;` is plain Rhai.
//!
//! Errors never stop the parse: a bad motion statement is diagnosed and
//! skipped to its `;` (or the `}` that closes its block).

pub mod ast;
mod at_hand;
mod code;
mod motion;
pub mod settings;
mod settings_assign;
mod settings_block;

use crate::codes;
use crate::diagnostic::{Diagnostic, MAX_REPORTED};
use crate::lexer::lex;
use crate::span::Span;
use crate::token::{Tok, TokKind};
use crate::units;
pub use ast::*;
pub use motion::STATEMENT_WORDS;
use pmo_stdlib::units::Dim;

/// Names pmo gives values the script reads but never defines: `here` (the
/// wrist centre where the robot is) and `joints` (its joint angles).
pub const VALUES_AT_HAND: &[&str] = &["here", "joints"];

/// How deep brackets and blocks may nest (`(`, `[`, `{`, `#{`, points,
/// `path` bodies, all counted together). The parser, the globals analysis
/// and translation recurse once per level; this bound, checked before each
/// descent, keeps them well inside a 2 MB thread stack in a debug build
/// (Rust's default for spawned threads, where the REPL and embedders run).
/// Rhai's own expression depth limit is of the same order, so a script this
/// deep is far past anything a person writes.
pub const MAX_NESTING: usize = 64;

/// Parses a whole script. The diagnostics include the lexer's.
pub fn parse(source: &str) -> (Ast, Vec<Diagnostic>) {
    let lexed = lex(source);
    let tokens: Vec<Tok> = lexed
        .tokens
        .into_iter()
        .filter(|t| !t.is_trivia())
        .collect();
    let mut p = Parser {
        source,
        tokens,
        pos: 0,
        depth: 0,
        lexer_diags: lexed.diagnostics.len(),
        diags: lexed.diagnostics,
    };
    let items = p.items(Ctx::TOP);
    p.diags.extend(at_hand::check(&p.tokens, source));
    let ast = Ast {
        items,
        span: Span::new(0, source.len()),
    };
    let mut diags = p.diags;
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    (ast, diags)
}

/// Where the parser is: inside a `path` body, `from`/`line`/`arc` build it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Ctx {
    pub in_path: bool,
    pub top: bool,
}

impl Ctx {
    pub const TOP: Ctx = Ctx {
        in_path: false,
        top: true,
    };
}

pub(crate) struct Parser<'s> {
    pub source: &'s str,
    pub tokens: Vec<Tok>,
    pub pos: usize,
    /// Groups entered and not yet left (see [`MAX_NESTING`]).
    pub depth: usize,
    /// `diags[..lexer_diags]` are the lexer's, in source order.
    pub lexer_diags: usize,
    pub diags: Vec<Diagnostic>,
}

impl<'s> Parser<'s> {
    pub fn peek(&self) -> Option<Tok> {
        self.tokens.get(self.pos).copied()
    }

    pub fn peek_at(&self, n: usize) -> Option<Tok> {
        self.tokens.get(self.pos + n).copied()
    }

    pub fn at(&self, kind: TokKind) -> bool {
        self.peek().is_some_and(|t| t.kind == kind)
    }

    pub fn text(&self, t: Tok) -> &'s str {
        t.span.text(self.source)
    }

    /// Is the current token the identifier `word`?
    pub fn at_word(&self, word: &str) -> bool {
        self.peek()
            .is_some_and(|t| t.kind == TokKind::Ident && self.text(t) == word)
    }

    /// Is the current token one of these identifiers?
    pub fn at_any_word(&self, words: &[&str]) -> bool {
        self.peek()
            .is_some_and(|t| t.kind == TokKind::Ident && words.contains(&self.text(t)))
    }

    pub fn bump(&mut self) -> Tok {
        let t = self.tokens[self.pos];
        self.pos += 1;
        t
    }

    pub fn eat(&mut self, kind: TokKind) -> Option<Tok> {
        if self.at(kind) {
            Some(self.bump())
        } else {
            None
        }
    }

    /// End of the input, for "expected X here" at the end.
    pub fn eof_span(&self) -> Span {
        Span::at(self.source.len())
    }

    /// The current token's span, or the end of the file.
    pub fn here(&self) -> Span {
        self.peek().map_or(self.eof_span(), |t| t.span)
    }

    /// End of the previous token.
    pub fn prev_end(&self) -> usize {
        // `pos` may stand past the last token after recovery at the end.
        self.tokens[..self.pos.min(self.tokens.len())]
            .last()
            .map_or(0, |t| t.span.end)
    }

    /// "`;`", "the end of the file": what was found instead.
    pub fn found(&self) -> String {
        match self.peek() {
            None => "the end of the file".to_string(),
            Some(t) => {
                let text = self.text(t);
                let short: String = text.chars().take(24).collect();
                if short.len() < text.len() {
                    format!("`{short}…`")
                } else {
                    format!("`{short}`")
                }
            }
        }
    }

    pub fn error(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// `code` is a value of dimension `dim` (a point's coordinate is a
    /// length, `wait`'s argument a time): the unknown units of its terms
    /// (quantities not multiplied or divided) get suggestions of that
    /// dimension, when there are any.
    pub fn expect_dimension(&mut self, code: &Code, dim: Dim) {
        let pieces = &code.pieces;
        for (i, piece) in pieces.iter().enumerate() {
            let Piece::Quantity(q) = piece else { continue };
            let scaled = |p: Option<&Piece>| matches!(p, Some(Piece::Tok(t)) if matches!(t.kind, TokKind::Star | TokKind::Slash));
            if scaled(i.checked_sub(1).and_then(|j| pieces.get(j))) || scaled(pieces.get(i + 1)) {
                continue;
            }
            // past the reported ones (see `diagnostic::cap`) only the count matters
            let reported = self.lexer_diags.min(MAX_REPORTED);
            let at = self.diags[..reported].partition_point(|d| d.span.start < q.unit.start);
            let Some(d) = self.diags[at..reported]
                .iter_mut()
                .take_while(|d| d.span.start == q.unit.start)
                .find(|d| d.code == codes::UNKNOWN_UNIT.code)
            else {
                continue;
            };
            let name = d.span.text(self.source);
            if !units::suggest_units(name, Some(dim)).is_empty() {
                d.help = Some(units::unknown_unit_help(name, Some(dim)));
            }
        }
    }

    /// Enters the group that `open` (just consumed) opens. Past
    /// [`MAX_NESTING`] the group is diagnosed and skipped, without
    /// recursion, to its matching closer; then `false`. A `true` must be
    /// paired with [`Parser::leave`].
    pub fn enter(&mut self, open: Tok) -> bool {
        if self.depth < MAX_NESTING {
            self.depth += 1;
            return true;
        }
        let text = self.text(open);
        self.error(Diagnostic::new(
            &codes::TOO_DEEPLY_NESTED,
            open.span,
            &[text, &MAX_NESTING.to_string()],
        ));
        let mut depth = 1usize;
        while let Some(t) = self.peek() {
            self.pos += 1;
            match t.kind {
                TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                    depth += 1
                }
                TokKind::RParen | TokKind::RBracket | TokKind::RBrace => {
                    depth -= 1;
                    if depth == 0 {
                        break;
                    }
                }
                _ => {}
            }
        }
        false
    }

    /// Leaves a group [`Parser::enter`] entered.
    pub fn leave(&mut self) {
        self.depth -= 1;
    }

    /// Skips to the end of the current statement: past a depth-0 `;`, or up
    /// to (not past) the `}` that closes the enclosing block.
    pub fn recover(&mut self) {
        let mut depth = 0usize;
        while let Some(t) = self.peek() {
            match t.kind {
                TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                    depth += 1
                }
                TokKind::RParen | TokKind::RBracket | TokKind::RBrace if depth > 0 => depth -= 1,
                TokKind::RBrace => return,
                TokKind::Semi if depth == 0 => {
                    self.pos += 1;
                    return;
                }
                _ => {}
            }
            self.pos += 1;
        }
    }

    /// Statements until the `}` of the enclosing block (not consumed) or the
    /// end of the input.
    pub fn items(&mut self, ctx: Ctx) -> Vec<Item> {
        let mut items = Vec::new();
        while let Some(t) = self.peek() {
            match t.kind {
                TokKind::RBrace if !ctx.top => break,
                TokKind::RBrace | TokKind::RParen | TokKind::RBracket => {
                    let text = self.text(t);
                    let open = match text {
                        "}" => "{",
                        ")" => "(",
                        _ => "[",
                    };
                    self.error(Diagnostic::new(
                        &codes::UNMATCHED_CLOSE,
                        t.span,
                        &[text, open],
                    ));
                    self.pos += 1;
                    continue;
                }
                _ => {}
            }
            if let Some(result) = self.motion(ctx) {
                if let Ok(m) = result {
                    items.push(Item::Motion(m));
                }
                continue;
            }
            let code = self.plain_statement(ctx);
            if code.is_empty() {
                // a closer the plain parser refuses: avoid looping forever
                self.pos += 1;
            } else {
                items.push(Item::Code(code));
            }
        }
        items
    }

    /// A diagnostic at the current position for a statement missing its `;`.
    /// Returns the `;` if there is one; a `}` that closes the block ends
    /// the statement too (as in Rhai). The end of the file does not: a
    /// statement cut short there (a truncated file, a REPL entry typed
    /// half) is reported at its end.
    pub fn end_of_statement(&mut self, what: &str) -> Result<Option<Tok>, ()> {
        if let Some(semi) = self.eat(TokKind::Semi) {
            return Ok(Some(semi));
        }
        if self.at(TokKind::RBrace) {
            return Ok(None);
        }
        if self.peek().is_none() {
            let end = Span::at(self.prev_end());
            self.error(Diagnostic::new(
                &codes::MISSING_SEMICOLON,
                end,
                &[what, "the end of the file"],
            ));
            return Err(());
        }
        let found = self.found();
        self.error(Diagnostic::new(
            &codes::MISSING_SEMICOLON,
            self.here(),
            &[what, &found],
        ));
        self.recover();
        Err(())
    }
}
