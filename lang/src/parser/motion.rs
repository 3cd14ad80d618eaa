//! Motion statements: `robot`, `card`, `path`, `from`, `line`, `arc`,
//! `move`, `goto`, `wait`, `home`, and the assignment form of settings
//! (`card.dda = E;`, see [`super::settings_assign`]).

use super::{
    ArcShape, Blend, Code, Ctx, Motion, MotionKind, Name, Parser, PathDecl, Piece, Profile,
    ProfileArg,
};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use crate::suggest;
use crate::token::{Tok, TokKind};
use pmo_stdlib::units::Dim;

/// The words that start a motion statement.
pub const STATEMENT_WORDS: &[&str] = &[
    "robot", "card", "path", "from", "line", "arc", "move", "goto", "wait", "home",
];

/// The velocity profiles a `move` takes.
pub const PROFILES: &[&str] = &["cruise", "time_optimal", "constant_energy", "speed"];

/// The first depth-0 piece of `code` that starts an operand right after
/// another operand ended.
pub(crate) fn first_adjacent(code: &Code) -> Option<Span> {
    let mut prev_operand = false;
    for piece in &code.pieces {
        let (starts, span) = match piece {
            // a keyword after an operand (`wait 1 s if …`) starts the next statement
            Piece::Tok(t) => (t.kind.is_atom() || t.kind == TokKind::Keyword, t.span),
            Piece::Quantity(q) => (q.minus.is_none(), q.span),
            Piece::Point(p) => (true, p.span),
            _ => (false, Span::default()),
        };
        if prev_operand && starts {
            return Some(span);
        }
        prev_operand = match piece {
            Piece::Tok(t) => t.kind.ends_operand(),
            Piece::Block(_) => false,
            _ => true,
        };
    }
    None
}

/// Which statement a word at a statement start begins.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    Settings,
    Path,
    From,
    Line,
    Arc,
    Move,
    Goto,
    Wait,
    Home,
    Assign,
}

/// Can `t` start the expression after a statement word? (`wait -1 s;`
/// too: a negative value gets its error from the statement, not "`wait` is
/// not defined".)
fn starts_operand(t: Tok) -> bool {
    t.kind.is_atom() || matches!(t.kind, TokKind::LParen | TokKind::Minus)
}

impl<'s> Parser<'s> {
    fn is_ident(&self, t: Option<Tok>, word: Option<&str>) -> bool {
        t.is_some_and(|t| t.kind == TokKind::Ident && word.is_none_or(|w| self.text(t) == w))
    }

    /// The statement the current token starts, judged by its shape.
    pub(crate) fn motion_shape(&self, ctx: Ctx) -> Option<Shape> {
        let t = self.peek()?;
        if t.kind != TokKind::Ident {
            return None;
        }
        let next = self.peek_at(1);
        let shape = match self.text(t) {
            "robot" | "card" if self.assignment_ahead() => Shape::Assign,
            "robot" | "card"
                if self.is_ident(next, None)
                    && self.peek_at(2).is_some_and(|t| t.kind == TokKind::LBrace) =>
            {
                Shape::Settings
            }
            "path"
                if self.is_ident(next, None)
                    && self.peek_at(2).is_some_and(|t| t.kind == TokKind::LBrace) =>
            {
                Shape::Path
            }
            "from" if ctx.in_path && next.is_some_and(starts_operand) => Shape::From,
            // `line by`: two names side by side are never Rhai
            "line" if self.is_ident(next, Some("to")) || self.is_ident(next, Some("by")) => {
                Shape::Line
            }
            "arc" if self.is_ident(next, Some("to")) => Shape::Arc,
            "move" if next.is_some_and(starts_operand) => {
                if next.is_some_and(|n| n.kind == TokKind::LParen) && !self.word_after_parens(1) {
                    return None;
                }
                Shape::Move
            }
            // `goto` is reserved in Rhai, so it can only be the motion statement:
            // a missing target is then our E0209, not Rhai's reserved-word error.
            "goto" => Shape::Goto,
            "wait" if next.is_some_and(starts_operand) => Shape::Wait,
            "home" if next.is_none_or(|n| n.kind == TokKind::Semi) => Shape::Home,
            _ => return None,
        };
        Some(shape)
    }

    /// `move (…) WORD`: is there a word right after the group at `offset`?
    fn word_after_parens(&self, offset: usize) -> bool {
        let mut depth = 0usize;
        let mut i = self.pos + offset;
        while let Some(t) = self.tokens.get(i) {
            match t.kind {
                TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                    depth += 1
                }
                TokKind::RParen | TokKind::RBracket | TokKind::RBrace => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        return self
                            .tokens
                            .get(i + 1)
                            .is_some_and(|t| t.kind == TokKind::Ident);
                    }
                }
                TokKind::Semi => return false,
                _ => {}
            }
            i += 1;
        }
        false
    }

    /// A motion statement at the current token: `None` if there is none,
    /// `Some(Err)` if there was one and it was diagnosed and skipped.
    pub(crate) fn motion(&mut self, ctx: Ctx) -> Option<Result<Motion, ()>> {
        let shape = self.motion_shape(ctx)?;
        let start = self.here().start;
        let result = match shape {
            Shape::Settings => self.settings_block().map(MotionKind::Settings),
            Shape::Path => self.path(ctx),
            Shape::From => {
                let kw = self.bump();
                self.required(
                    ctx,
                    kw,
                    "the start point",
                    "for example `from (150 mm, 350 mm);`",
                    &|_| false,
                )
                .map(MotionKind::From)
            }
            Shape::Line => self.line(ctx),
            Shape::Arc => self.arc(ctx),
            Shape::Move => self.move_(ctx),
            // `goto by;` is a goto to a variable named `by`
            Shape::Goto
                if self.is_ident(self.peek_at(1), Some("by"))
                    && self.peek_at(2).is_some_and(starts_operand) =>
            {
                let kw = self.bump();
                self.bump(); // by
                self.required(
                    ctx,
                    kw,
                    "joint increments or an offset",
                    "for example `goto by (0 deg, 5 deg, 0 deg);` or `goto by (10 mm, 0 mm);`",
                    &|_| false,
                )
                .map(MotionKind::GotoBy)
            }
            Shape::Goto => {
                let kw = self.bump();
                self.required(
                    ctx,
                    kw,
                    "a point or a path end",
                    "for example `goto weld.start;`",
                    &|_| false,
                )
                .map(MotionKind::Goto)
            }
            Shape::Wait => {
                let kw = self.bump();
                let duration =
                    self.required(ctx, kw, "a duration", "for example `wait 500 ms;`", &|_| {
                        false
                    });
                if let Ok(d) = &duration {
                    self.expect_dimension(d, Dim::TIME);
                }
                duration.map(MotionKind::Wait)
            }
            Shape::Home => {
                self.bump();
                Ok(MotionKind::Home)
            }
            Shape::Assign => return Some(self.setting_assignment(start)),
        };
        let Ok(kind) = result else {
            self.recover();
            return Some(Err(()));
        };
        let what = match shape {
            Shape::Settings | Shape::Path => {
                // a block: `;` after it is optional
                let semi = self.eat(TokKind::Semi);
                let end = self.prev_end();
                return Some(Ok(Motion {
                    kind,
                    span: Span::new(start, end),
                    semi,
                }));
            }
            Shape::From => "from",
            Shape::Line => "line",
            Shape::Arc => "arc",
            Shape::Move => "move",
            Shape::Goto => "goto",
            Shape::Wait => "wait",
            Shape::Home => "home",
            Shape::Assign => unreachable!("returned above"),
        };
        let end = self.prev_end();
        let semi = self.end_of_statement(what).ok()?;
        Some(Ok(Motion {
            kind,
            span: Span::new(start, end),
            semi,
        }))
    }

    /// An expression that must not be empty, after keyword `kw`.
    fn required(
        &mut self,
        ctx: Ctx,
        kw: Tok,
        what: &str,
        help: &str,
        stop: &dyn Fn(&Parser) -> bool,
    ) -> Result<Code, ()> {
        let code = self.code(ctx, stop);
        if code.is_empty() {
            let kw_text = self.text(kw).to_string();
            let found = self.found();
            self.error(
                Diagnostic::new(
                    &codes::MISSING_EXPRESSION,
                    self.here(),
                    &[what, &kw_text, help],
                )
                .with_label(kw.span, format!("found {found} after this")),
            );
            return Err(());
        }
        if !matches!(self.text(kw), "move" | "to" | "by" | "radius" | "center") {
            self.no_adjacent_operands(&code, kw)?;
        }
        Ok(code)
    }

    /// Two operands side by side (`wait 5 ms wait 6 ms`) are never Rhai:
    /// almost always a `;` is missing between two statements.
    pub(crate) fn no_adjacent_operands(&mut self, code: &Code, kw: Tok) -> Result<(), ()> {
        if let Some(span) = first_adjacent(code) {
            let what = self.text(kw).to_string();
            let found = format!(
                "`{}`",
                span.text(self.source).chars().take(24).collect::<String>()
            );
            self.error(
                Diagnostic::new(&codes::MISSING_SEMICOLON, span, &[&what, &found])
                    .with_label(kw.span, "this statement"),
            );
            return Err(());
        }
        Ok(())
    }

    fn name(&mut self) -> Name {
        let t = self.bump();
        Name {
            text: self.text(t).to_string(),
            span: t.span,
        }
    }

    fn path(&mut self, ctx: Ctx) -> Result<MotionKind, ()> {
        self.bump(); // path
        let name = self.name();
        let open = self.bump(); // {
        if !self.enter(open) {
            return Ok(MotionKind::Path(PathDecl {
                name,
                body: Vec::new(),
                open,
                close: None,
            }));
        }
        let body = self.block_items(Ctx {
            in_path: true,
            ..ctx
        });
        self.leave();
        let close = self.eat(TokKind::RBrace);
        if close.is_none() {
            self.error(Diagnostic::new(
                &codes::UNCLOSED_DELIMITER,
                open.span,
                &["{", "}"],
            ));
        }
        Ok(MotionKind::Path(PathDecl {
            name,
            body,
            open,
            close,
        }))
    }

    fn line(&mut self, ctx: Ctx) -> Result<MotionKind, ()> {
        let kw = self.bump();
        let to_kw = self.bump();
        let relative = self.text(to_kw) == "by";
        let (what, help) = match (relative, ctx.in_path) {
            (false, _) => ("the end point", "for example `line to (450 mm, 350 mm);`"),
            (true, true) => ("an offset", "for example `line by (10 mm, 0 mm);`"),
            (true, false) => (
                "an offset",
                "for example `line by (10 mm, 0 mm) speed 5 mm/s;`",
            ),
        };
        let to = self.required(ctx, to_kw, what, help, &|p| p.at_any_word(PROFILES))?;
        if ctx.in_path {
            if self.at_any_word(PROFILES) {
                let prof = self.profile(ctx, kw)?;
                self.error(
                    Diagnostic::new(&codes::PROFILE_IN_PATH, prof.span, &[&prof.name.text])
                        .with_label(kw.span, "this segment is part of a path"),
                );
                return Err(());
            }
            // `line to P line to Q;`: no profile ends P, so a missing `;` shows here
            self.no_adjacent_operands(&to, kw)?;
            return Ok(MotionKind::Line {
                to,
                profile: None,
                relative,
            });
        }
        let what = if relative { "line by" } else { "line to" };
        let profile = self.profile_after(ctx, kw, what, &to)?;
        Ok(MotionKind::Line {
            to,
            profile: Some(profile),
            relative,
        })
    }

    fn arc(&mut self, ctx: Ctx) -> Result<MotionKind, ()> {
        const SHAPE_WORDS: &[&str] = &["radius", "center", "via", "cw", "ccw"];
        let kw = self.bump();
        let to_kw = self.bump();
        let to = self.required(
            ctx,
            to_kw,
            "the end point",
            "for example `arc to (666.5 mm, 225 mm) radius 250 mm cw;`",
            &|p| p.at_any_word(SHAPE_WORDS) || p.at_any_word(PROFILES),
        )?;
        if let Some(span) = first_adjacent(&to) {
            let found = format!("`{}`", span.text(self.source));
            let word = span.text(self.source).to_string();
            let mut d = Diagnostic::new(&codes::ARC_KIND, span, &[&found])
                .with_label(kw.span, "in this arc");
            if let Some(s) = suggest::did_you_mean(&word, &["radius", "center", "via"]) {
                d = d.with_help(format!("did you mean `{s}`?"));
            }
            self.error(d);
            return Err(());
        }
        let shape = if self.at_word("radius") || self.at_word("center") {
            let word = self.bump();
            let is_radius = self.text(word) == "radius";
            let (what, help) = if is_radius {
                ("a radius", "for example `radius 250 mm cw`")
            } else {
                (
                    "the centre point",
                    "for example `center (450 mm, 100 mm) ccw`",
                )
            };
            let value = self.required(ctx, word, what, help, &|p| {
                p.at_any_word(&["cw", "ccw"]) || p.at_any_word(PROFILES)
            })?;
            if let Some(span) = first_adjacent(&value) {
                let word = span.text(self.source).to_string();
                let mut d = Diagnostic::new(&codes::ARC_DIRECTION, span, &[&format!("`{word}`")])
                    .with_label(kw.span, "in this arc");
                if let Some(s) = suggest::did_you_mean(&word, &["cw", "ccw"]) {
                    d = d.with_help(format!("did you mean `{s}`?"));
                }
                self.error(d);
                return Err(());
            }
            if is_radius {
                self.expect_dimension(&value, Dim::LENGTH);
            }
            let dir = self.direction()?;
            if is_radius {
                ArcShape::Radius { radius: value, dir }
            } else {
                ArcShape::Center { center: value, dir }
            }
        } else if self.at_word("via") {
            let word = self.bump();
            let via = self.required(
                ctx,
                word,
                "a point on the arc",
                "for example `via (500 mm, 300 mm)`",
                &|p| p.at_any_word(PROFILES),
            )?;
            ArcShape::Via(via)
        } else {
            let found = self.found();
            self.error(
                Diagnostic::new(&codes::ARC_KIND, self.here(), &[&found])
                    .with_label(kw.span, "in this arc"),
            );
            return Err(());
        };
        if !ctx.in_path {
            self.error(Diagnostic::new(
                &codes::SEGMENT_OUTSIDE_PATH,
                kw.span,
                &["arc"],
            ));
            return Err(());
        }
        if self.at_any_word(PROFILES) {
            let prof = self.profile(ctx, kw)?;
            self.error(Diagnostic::new(
                &codes::PROFILE_IN_PATH,
                prof.span,
                &[&prof.name.text],
            ));
            return Err(());
        }
        Ok(MotionKind::Arc { to, shape })
    }

    fn direction(&mut self) -> Result<Name, ()> {
        if self.at_any_word(&["cw", "ccw"]) {
            return Ok(self.name());
        }
        let found = self.found();
        let mut d = Diagnostic::new(&codes::ARC_DIRECTION, self.here(), &[&found]);
        if let Some(t) = self.peek().filter(|t| t.kind == TokKind::Ident)
            && let Some(s) = suggest::did_you_mean(self.text(t), &["cw", "ccw"])
        {
            d = d.with_help(format!("did you mean `{s}`?"));
        }
        self.error(d);
        Err(())
    }

    fn move_(&mut self, ctx: Ctx) -> Result<MotionKind, ()> {
        let kw = self.bump();
        let target = self.required(
            ctx,
            kw,
            "the path to move along",
            "for example `move weld cruise;`",
            &|p| p.at_any_word(PROFILES),
        )?;
        let profile = self.profile_after(ctx, kw, "move", &target)?;
        Ok(MotionKind::Move { target, profile })
    }

    /// The profile after an expression: present, misspelt (two operands
    /// side by side, the second a word), or missing.
    /// `what` names the statement in messages (`move`, `line to`, `line by`).
    fn profile_after(
        &mut self,
        ctx: Ctx,
        kw: Tok,
        what: &str,
        target: &Code,
    ) -> Result<Profile, ()> {
        if self.at_any_word(PROFILES) {
            return self.profile(ctx, kw);
        }
        // `move weld cruse;`: the target swallowed the misspelt profile word
        let mut prev_operand = false;
        for piece in &target.pieces {
            if let Piece::Tok(t) = piece
                && t.kind == TokKind::Ident
                && prev_operand
            {
                let word = self.text(*t).to_string();
                if STATEMENT_WORDS.contains(&word.as_str()) {
                    // `line to P cruise` forgotten, then the next statement
                    self.error(
                        Diagnostic::new(
                            &codes::MISSING_SEMICOLON,
                            t.span,
                            &[what, &format!("`{word}`")],
                        )
                        .with_label(kw.span, "this statement"),
                    );
                    return Err(());
                }
                if word == "blend" {
                    // `move weld blend 1 mm;`: the tolerance without a profile
                    let end = self.tokens[..self.pos]
                        .iter()
                        .rev()
                        .find(|x| x.span.end <= t.span.start)
                        .map_or(kw.span.end, |x| x.span.end);
                    self.error(
                        Diagnostic::new(
                            &codes::MISSING_PROFILE,
                            Span::new(kw.span.start, end),
                            &[what],
                        )
                        .with_label(Span::at(end), "expected a profile here, before `blend`"),
                    );
                    return Err(());
                }
                let help = suggest::help_for(&word, PROFILES, "the profiles are");
                self.error(
                    Diagnostic::new(&codes::UNKNOWN_PROFILE, t.span, &[&word, &help])
                        .with_label(kw.span, format!("in this `{what}`")),
                );
                return Err(());
            }
            prev_operand = match piece {
                Piece::Tok(t) => t.kind.ends_operand(),
                Piece::Block(_) => false,
                _ => true,
            };
        }
        let span = kw.span.to(target.span);
        self.error(
            Diagnostic::new(&codes::MISSING_PROFILE, span, &[what]).with_label(
                Span::at(target.span.end),
                format!("expected a profile here, found {}", self.found()),
            ),
        );
        Err(())
    }

    /// Is the current token the word `blend` ending the expression before
    /// it (the previous token ends an operand, so `blend` cannot continue
    /// it: `speed 40 mm/s blend 1 mm`, `speed |s| f(s) blend 1 mm`)?
    fn at_blend(&self) -> bool {
        self.at_word("blend")
            && self.pos > 0
            && self
                .tokens
                .get(self.pos - 1)
                .is_some_and(|t| t.kind.ends_operand() || t.kind == TokKind::RBrace)
    }

    /// A profile word and its argument, then `clamp` and `blend T`, each
    /// at most once and in either order.
    fn profile(&mut self, ctx: Ctx, kw: Tok) -> Result<Profile, ()> {
        let _ = kw;
        let word = self.bump();
        let name = Name {
            text: self.text(word).to_string(),
            span: word.span,
        };
        // the argument runs to `;`, a depth-0 `clamp`, or a `blend` after an
        // operand (`speed blend` alone reads a variable named `blend`)
        let start = self.pos;
        let arg_ends = move |p: &Parser| p.at_word("clamp") || (p.pos > start && p.at_blend());
        let arg = match name.text.as_str() {
            "constant_energy" if self.at_word("max") => ProfileArg::Max(self.bump().span),
            "constant_energy" => ProfileArg::Expr(self.required(
                ctx,
                word,
                "an energy",
                "for example `constant_energy 2 J` or `constant_energy max`",
                &arg_ends,
            )?),
            "speed" => ProfileArg::Expr(self.required(
                ctx,
                word,
                "a path speed",
                "for example `speed 40 mm/s` or `speed |s| 40 mm/s + s / 1 s`",
                &arg_ends,
            )?),
            _ => ProfileArg::None,
        };
        let mut clamp = None;
        let mut blend = None;
        loop {
            if clamp.is_none() && self.at_word("clamp") {
                clamp = Some(self.bump().span);
            } else if blend.is_none() && self.at_word("blend") {
                let word = self.bump();
                let value = self.required(
                    ctx,
                    word,
                    "a tolerance",
                    "for example `blend 0.5 mm` (`blend 0 mm`: exact stops at the corners)",
                    &|p| p.at_word("clamp"),
                )?;
                self.expect_dimension(&value, Dim::LENGTH);
                blend = Some(Box::new(Blend {
                    word: word.span,
                    value,
                }));
            } else {
                break;
            }
        }
        let span = Span::new(word.span.start, self.prev_end());
        Ok(Profile {
            name,
            arg,
            clamp,
            blend,
            span,
        })
    }
}
