//! Plain Rhai: token runs with quantities, points and nested blocks picked
//! out. Depth is handled by recursion, so a stop condition only ever sees
//! depth-0 tokens of the expression being read.

use super::{Code, Ctx, Group, Item, Parser, Piece, Point, Quantity};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use crate::token::{Tok, TokKind};
use pmo_stdlib::units::Dim;

/// Does this piece end an operand (so a following `-` is binary and a
/// following `(` is a call)?
fn ends_operand(piece: &Piece, source: &str) -> bool {
    match piece {
        Piece::Tok(t) => {
            t.kind.ends_operand()
                || (t.kind == TokKind::Keyword
                    && matches!(t.text(source), "true" | "false" | "this"))
        }
        Piece::Quantity(_) | Piece::Point(_) | Piece::Parens(_) | Piece::Brackets(_) => true,
        Piece::Block(_) => false,
    }
}

fn piece_span(piece: &Piece) -> Span {
    match piece {
        Piece::Tok(t) => t.span,
        Piece::Quantity(q) => q.span,
        Piece::Point(p) => p.span,
        Piece::Parens(g) | Piece::Brackets(g) => g.span,
        Piece::Block(g) => g.span,
    }
}

impl Code {
    fn push(&mut self, piece: Piece) {
        let s = piece_span(&piece);
        self.span = if self.pieces.is_empty() {
            s
        } else {
            self.span.to(s)
        };
        self.pieces.push(piece);
    }

    pub(crate) fn ends_operand(&self, source: &str) -> bool {
        self.pieces.last().is_some_and(|p| ends_operand(p, source))
    }
}

impl<'s> Parser<'s> {
    /// One plain statement: up to and including a depth-0 `;`, or up to a
    /// `}` (not included), or just after a `{ … }` block (a statement may
    /// start there).
    pub(crate) fn plain_statement(&mut self, ctx: Ctx) -> Code {
        let mut code = Code::default();
        while let Some(t) = self.peek() {
            match t.kind {
                TokKind::Semi => {
                    self.bump();
                    code.push(Piece::Tok(t));
                    break;
                }
                TokKind::RBrace | TokKind::RParen | TokKind::RBracket => break,
                _ => {}
            }
            let block = matches!(t.kind, TokKind::LBrace | TokKind::MapStart);
            self.piece(&mut code, ctx);
            if block && t.kind == TokKind::LBrace && self.motion_starts_here(ctx) {
                break;
            }
        }
        code
    }

    /// An expression: pieces until a depth-0 `;`, a closer, the end, or a
    /// token for which `stop` says so.
    pub(crate) fn code(&mut self, ctx: Ctx, stop: &dyn Fn(&Parser) -> bool) -> Code {
        let mut code = Code::default();
        while let Some(t) = self.peek() {
            if matches!(
                t.kind,
                TokKind::Semi | TokKind::RBrace | TokKind::RParen | TokKind::RBracket
            ) || stop(self)
            {
                break;
            }
            self.piece(&mut code, ctx);
        }
        code
    }

    /// Reads one piece at the current token and appends it.
    fn piece(&mut self, code: &mut Code, ctx: Ctx) {
        let t = self.bump();
        let after_operand = code.ends_operand(self.source);
        // `for (x, i) in …` binds names: not a point
        let after_for = matches!(code.pieces.last(),
            Some(Piece::Tok(k)) if k.kind == TokKind::Keyword && k.text(self.source) == "for");
        match t.kind {
            TokKind::Quantity => code.push(Piece::Quantity(Quantity {
                minus: None,
                number: Span::new(t.span.start, t.unit.start),
                unit: t.unit,
                span: t.span,
            })),
            TokKind::Minus if !after_operand && self.at(TokKind::Quantity) => {
                let q = self.bump();
                code.push(Piece::Quantity(Quantity {
                    minus: Some(t),
                    number: Span::new(q.span.start, q.unit.start),
                    unit: q.unit,
                    span: t.span.to(q.span),
                }));
            }
            TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                if self.enter(t) {
                    let piece = self.group(t, after_operand || after_for, ctx);
                    self.leave();
                    code.push(piece);
                } else {
                    code.push(Piece::Tok(t));
                }
            }
            // closure parameters `|a, b|`: keep their commas away from point detection
            TokKind::Pipe if !after_operand => {
                code.push(Piece::Tok(t));
                while let Some(n) = self.peek() {
                    if matches!(
                        n.kind,
                        TokKind::Semi | TokKind::LBrace | TokKind::RBrace | TokKind::RParen
                    ) {
                        break;
                    }
                    self.bump();
                    code.push(Piece::Tok(n));
                    if n.kind == TokKind::Pipe {
                        break;
                    }
                }
            }
            _ => code.push(Piece::Tok(t)),
        }
    }

    /// The group `open` starts: parens or a point, brackets, or a block.
    fn group(&mut self, open: Tok, is_call: bool, ctx: Ctx) -> Piece {
        match open.kind {
            TokKind::LParen => self.parens(open, is_call, ctx),
            TokKind::LBracket => {
                let (body, close) = self.delimited(open, TokKind::RBracket, ctx);
                let span = close.map_or(open.span.to(body.span), |c| open.span.to(c.span));
                Piece::Brackets(Group {
                    open,
                    body,
                    close,
                    span,
                })
            }
            _ => {
                let body = self.items(Ctx { top: false, ..ctx });
                let close = self.eat(TokKind::RBrace);
                if close.is_none() {
                    self.unclosed(open, "}");
                }
                let end = close.map_or(self.prev_end().max(open.span.end), |c| c.span.end);
                Piece::Block(Group {
                    open,
                    body,
                    close,
                    span: Span::new(open.span.start, end),
                })
            }
        }
    }

    fn unclosed(&mut self, open: Tok, close: &str) {
        let text = self.text(open);
        self.error(Diagnostic::new(
            &codes::UNCLOSED_DELIMITER,
            open.span,
            &[text, close],
        ));
    }

    /// Comma-separated codes up to `close`; returns the body as one Code
    /// (commas included) and the closer.
    fn delimited(&mut self, open: Tok, close: TokKind, ctx: Ctx) -> (Code, Option<Tok>) {
        let (coords, commas, closer) = self.comma_list(open, close, ctx);
        let mut body = Code::default();
        let mut commas = commas.into_iter();
        for c in coords {
            for p in c.pieces {
                body.push(p);
            }
            if let Some(comma) = commas.next() {
                body.push(Piece::Tok(comma));
            }
        }
        (body, closer)
    }

    fn comma_list(
        &mut self,
        open: Tok,
        close: TokKind,
        ctx: Ctx,
    ) -> (Vec<Code>, Vec<Tok>, Option<Tok>) {
        let mut coords = Vec::new();
        let mut commas = Vec::new();
        let inner = Ctx { top: false, ..ctx };
        loop {
            coords.push(self.code(inner, &|p| p.at(TokKind::Comma)));
            match self.eat(TokKind::Comma) {
                Some(c) => commas.push(c),
                None => break,
            }
        }
        let closer = self.eat(close);
        if closer.is_none() {
            let want = if close == TokKind::RParen { ")" } else { "]" };
            self.unclosed(open, want);
        }
        (coords, commas, closer)
    }

    /// `( … )`: a point when it has a top-level comma and is not a call.
    fn parens(&mut self, open: Tok, is_call: bool, ctx: Ctx) -> Piece {
        let (mut coords, commas, close) = self.comma_list(open, TokKind::RParen, ctx);
        let end = close.map_or(self.prev_end().max(open.span.end), |c| c.span.end);
        let span = Span::new(open.span.start, end);
        if is_call || commas.is_empty() {
            let mut body = Code::default();
            let mut commas = commas.into_iter();
            for c in coords {
                for p in c.pieces {
                    body.push(p);
                }
                if let Some(comma) = commas.next() {
                    body.push(Piece::Tok(comma));
                }
            }
            return Piece::Parens(Group {
                open,
                body,
                close,
                span,
            });
        }
        // a trailing comma `(a, b,)` adds no coordinate
        if coords.len() > 1 && coords.last().is_some_and(Code::is_empty) {
            coords.pop();
        }
        for c in &coords {
            self.expect_dimension(c, Dim::LENGTH);
        }
        if !(2..=3).contains(&coords.len()) {
            self.error(Diagnostic::new(
                &codes::POINT_ARITY,
                span,
                &[&coords.len().to_string()],
            ));
        }
        Piece::Point(Point {
            open,
            coords,
            commas,
            close,
            span,
        })
    }

    /// Would a motion statement start at the current token? (Used after a
    /// `{ … }` inside plain code, where a new statement may begin.)
    pub(crate) fn motion_starts_here(&self, ctx: Ctx) -> bool {
        self.motion_shape(ctx).is_some()
    }

    /// Items of a `{ … }` body (used by `path`).
    pub(crate) fn block_items(&mut self, ctx: Ctx) -> Vec<Item> {
        self.items(Ctx { top: false, ..ctx })
    }
}
