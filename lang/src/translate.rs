//! Translation of a parsed script into plain Rhai, per docs/translation.md.
//!
//! Plain tokens are copied with the whitespace and comments between them, so
//! they stay on their source line; rewritten constructs are generated text
//! mapped to the user span they came from. Tokens a rewrite consumes (like
//! `robot puma560 {`) leave only their newlines behind.

use crate::diagnostic::Diagnostic;
use crate::generated::Generated;
use crate::globals::{self, Globals};
use crate::hoist::Hoists;
use crate::lexer::lex;
use crate::parser::{
    ArcShape, Ast, Code, Item, Motion, MotionKind, Piece, Profile, ProfileArg, Setting,
    SettingValue, SettingsBlock, parse,
    settings::{BLOCKS, BlockSpec},
};
use crate::source_map::SourceMap;
use crate::span::Span;
use crate::token::{Tok, TokKind};

/// A translated script: Rhai source, the map back to the user's text, and
/// the warnings found on the way.
#[derive(Debug, Clone)]
pub struct Translation {
    pub rhai: String,
    pub map: SourceMap,
    pub warnings: Vec<Diagnostic>,
}

/// Where a translated text sits in a longer one (a session's transcript):
/// its byte offset, and the first span id it may use.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Origin {
    pub offset: usize,
    pub first_id: usize,
}

/// Lexes, parses and translates `source`. Any error-severity diagnostic
/// makes it `Err` with every diagnostic found (warnings included).
pub fn translate(source: &str) -> Result<Translation, Vec<Diagnostic>> {
    translate_at(source, Origin::default())
}

/// [`translate`] for a text placed at `at`: every span (of the diagnostics
/// and of the source map) is `at.offset` bytes on, and span ids start at
/// `at.first_id`, so the entries of a session never share an id.
pub fn translate_at(source: &str, at: Origin) -> Result<Translation, Vec<Diagnostic>> {
    let (ast, mut diags) = parse(source);
    let globals = globals::analyse(&ast, source);
    diags.extend(globals.warnings.iter().cloned());
    diags.sort_by_key(|d| (d.span.start, d.span.end));
    let mut diags = crate::diagnostic::cap(diags);
    for d in &mut diags {
        d.shift(at.offset);
    }
    if diags.iter().any(Diagnostic::is_error) {
        return Err(diags);
    }
    let (rhai, mut map) = emit_at(source, &ast, &globals, at.first_id);
    map.shift(at.offset);
    Ok(Translation {
        rhai,
        map,
        warnings: diags,
    })
}

/// Emits the Rhai for an already parsed script (errors or not: it never
/// panics, but the output of an erroneous tree is not meant to run).
pub fn emit(source: &str, ast: &Ast, globals: &Globals) -> (String, SourceMap) {
    emit_at(source, ast, globals, 0)
}

/// [`emit`] with span ids from `first_id` on.
fn emit_at(source: &str, ast: &Ast, globals: &Globals, first_id: usize) -> (String, SourceMap) {
    let all = lex(source).tokens;
    let mut e = Emitter {
        src: source,
        all,
        next_tok: 0,
        out: Generated::for_source(source),
        cursor: 0,
        map: SourceMap::starting_at(first_id),
        globals,
        last_code: None,
        repeated: 0,
        hoisted: Hoists::default(),
        in_fn: 0,
    };
    e.items(&ast.items);
    e.gap(source.len());
    let mut map = e.map;
    let (prelude, entries) = e.hoisted.prelude();
    map.prepend(prelude.len(), &entries);
    let rhai = prelude + &e.out.text;
    map.finish(&rhai);
    (rhai, map)
}

struct Emitter<'s, 'g> {
    src: &'s str,
    /// Every token of the source, comments included, for copying gaps.
    all: Vec<Tok>,
    next_tok: usize,
    out: Generated,
    /// Bytes of the source before this have been emitted or dropped.
    cursor: usize,
    map: SourceMap,
    globals: &'g Globals,
    /// The last char of emitted code (not of copied trivia).
    last_code: Option<char>,
    /// How many blocks or closures around the current piece: their code
    /// may run many times, so their quantities are hoisted.
    repeated: usize,
    hoisted: Hoists,
    /// How many function bodies around the current piece.
    in_fn: usize,
}

impl Emitter<'_, '_> {
    /// Copies the source from the cursor to `to` (a token start): whitespace
    /// and comments verbatim, other tokens reduced to their newlines.
    fn gap(&mut self, to: usize) {
        if to <= self.cursor {
            return;
        }
        while self.next_tok < self.all.len() && self.all[self.next_tok].span.end <= self.cursor {
            self.next_tok += 1;
        }
        let mut at = self.cursor;
        while at < to {
            let tok = self
                .all
                .get(self.next_tok)
                .copied()
                .filter(|t| t.span.start < to);
            let (ws_end, tok) = match tok {
                Some(t) if t.span.start >= at => (t.span.start, Some(t)),
                Some(t) => (at, Some(t)), // a token already partly emitted
                None => (to, None),
            };
            self.out.trivia(&self.src[at..ws_end]);
            at = ws_end;
            if let Some(t) = tok {
                let end = t.span.end.min(to);
                let text = &self.src[at.max(t.span.start)..end];
                if t.is_trivia() {
                    self.out.trivia(text);
                } else {
                    self.out.dropped(text);
                }
                at = end;
                if t.span.end <= to {
                    self.next_tok += 1;
                }
            }
        }
        self.cursor = to;
    }

    /// Generated text standing for user span `user`.
    fn put(&mut self, text: &str, user: Span) {
        let generated = self.out.code(text);
        self.map.add_entry(generated, user);
        if let Some(c) = text.trim_end().chars().last() {
            self.last_code = Some(c);
        }
    }

    /// Drops the source up to `to`, keeping only its newlines (so lines stay
    /// where they were; a dropped line comment cannot swallow generated code).
    fn skip(&mut self, to: usize) {
        if to <= self.cursor {
            return;
        }
        self.out.dropped(&self.src[self.cursor..to]);
        self.cursor = to;
    }

    /// A source token, verbatim.
    fn tok(&mut self, t: Tok) {
        self.gap(t.span.start);
        let text = t.text(self.src);
        if t.kind == TokKind::Keyword
            && text == "let"
            && self.globals.make_const.contains(&t.span.start)
        {
            self.put("const", t.span);
        } else if t.kind == TokKind::Ident && self.globals.global_refs.contains(&t.span.start) {
            self.put(&format!("global::{text}"), t.span);
        } else {
            self.put(text, t.span);
        }
        self.cursor = self.cursor.max(t.span.end);
    }

    /// Consumes the user span `span` as generated `text`.
    fn replace(&mut self, span: Span, text: &str) {
        self.gap(span.start);
        self.put(text, span);
        self.skip(span.end);
    }

    fn items(&mut self, items: &[Item]) {
        for item in items {
            match item {
                Item::Code(c) => self.code(c),
                Item::Motion(m) => self.motion(m),
            }
        }
    }

    fn code(&mut self, c: &Code) {
        let before = self.repeated;
        for (i, p) in c.pieces.iter().enumerate() {
            // the body of a closure `|s| …` runs at every call
            if matches!(p, Piece::Tok(t) if t.kind == TokKind::Pipe) {
                self.repeated = before + 1;
            }
            let fn_body = matches!(p, Piece::Block(_)) && is_fn_head(&c.pieces[..i], self.src);
            self.in_fn += usize::from(fn_body);
            self.piece(p);
            self.in_fn -= usize::from(fn_body);
        }
        self.repeated = before;
    }

    fn piece(&mut self, p: &Piece) {
        match p {
            Piece::Tok(t) => self.tok(*t),
            Piece::Quantity(q) => {
                let number = q.number.text(self.src).trim();
                let number = if number.contains(['.', 'e', 'E']) {
                    number.to_string()
                } else {
                    format!("{number}.0")
                };
                let minus = if q.minus.is_some() { "-" } else { "" };
                let unit = q.unit.text(self.src);
                let call = format!("__q({minus}{number}, {})", rhai_string(unit));
                // function bodies keep their calls: they would read a hoisted
                // constant as `global::NAME`, which Rhai resolves only among
                // the constants of the run that calls them, and a REPL calls a
                // function in later runs than the one that defined it
                let text = match (self.repeated, self.in_fn) {
                    (1.., 0) => self.hoisted.reference(call, q.span),
                    _ => call,
                };
                self.replace(q.span, &text);
            }
            Piece::Point(pt) => {
                self.replace(pt.open.span, "__pt(");
                for (i, c) in pt.coords.iter().enumerate() {
                    self.code(c);
                    if let Some(comma) = pt.commas.get(i) {
                        self.tok(*comma);
                    }
                }
                match pt.close {
                    Some(t) => self.tok(t),
                    None => self.put(")", Span::at(pt.span.end)),
                }
            }
            Piece::Parens(g) | Piece::Brackets(g) => {
                self.tok(g.open);
                self.code(&g.body);
                if let Some(t) = g.close {
                    self.tok(t);
                }
            }
            Piece::Block(g) => {
                self.tok(g.open);
                self.repeated += 1;
                self.items(&g.body);
                self.repeated -= 1;
                if let Some(t) = g.close {
                    self.tok(t);
                }
            }
        }
    }

    /// Ends a generated statement: the user's `;` if written, else one of ours.
    fn semi(&mut self, semi: Option<Tok>, at: Span) {
        match semi {
            Some(t) => self.tok(t),
            None => self.put(";", Span::at(at.end)),
        }
    }

    fn motion(&mut self, m: &Motion) {
        let id = self.map.add_span(m.span);
        let span = m.span;
        match &m.kind {
            MotionKind::Settings(b) => self.settings(b, id, span),
            MotionKind::Path(p) => {
                let kw = if self.globals.make_const.contains(&span.start) {
                    "const"
                } else {
                    "let"
                };
                let head = format!(
                    "let __path = __path_new({id}, {});",
                    rhai_string(&p.name.text)
                );
                self.replace(Span::new(span.start, p.open.span.end), &head);
                self.items(&p.body);
                let close = p.close.map_or(Span::at(span.end), |t| t.span);
                self.gap(close.start);
                let sep = if matches!(self.last_code, Some(';' | '}' | '{')) {
                    ""
                } else {
                    "; "
                };
                self.put(
                    &format!("{sep}{kw} {} = __path.__finish({id});", p.name.text),
                    close,
                );
                self.skip(span.end);
            }
            MotionKind::From(p) => {
                self.call_head(span, &format!("__path.__from({id}, "), p);
                self.code(p);
                self.put(")", span);
                self.semi(m.semi, span);
            }
            MotionKind::Line {
                to,
                profile: None,
                relative,
            } => {
                let func = if *relative { "__line_by" } else { "__line" };
                self.call_head(span, &format!("__path.{func}({id}, "), to);
                self.code(to);
                self.put(")", span);
                self.semi(m.semi, span);
            }
            MotionKind::Line {
                to,
                profile: Some(profile),
                relative,
            } => {
                let kind = if *relative { "line_by" } else { "line" };
                let head = format!("__move({id}, __segment_path({id}, \"{kind}\", ");
                self.call_head(span, &head, to);
                self.code(to);
                self.put(")", span);
                self.profile(profile, span);
                self.semi(m.semi, span);
            }
            MotionKind::Arc { to, shape } => {
                let func = match shape {
                    ArcShape::Radius { .. } => "__arc_radius",
                    ArcShape::Center { .. } => "__arc_center",
                    ArcShape::Via(_) => "__arc_via",
                };
                self.call_head(span, &format!("__path.{func}({id}, "), to);
                self.code(to);
                match shape {
                    ArcShape::Radius { radius: c, dir } | ArcShape::Center { center: c, dir } => {
                        self.put(", ", span);
                        self.skip(c.span.start);
                        self.code(c);
                        self.put(&format!(", {}", rhai_string(&dir.text)), dir.span);
                        self.skip(dir.span.end);
                    }
                    ArcShape::Via(c) => {
                        self.put(", ", span);
                        self.skip(c.span.start);
                        self.code(c);
                    }
                }
                self.put(")", span);
                self.semi(m.semi, span);
            }
            MotionKind::Move { target, profile } => {
                self.call_head(span, &format!("__move({id}, "), target);
                self.code(target);
                self.profile(profile, span);
                self.semi(m.semi, span);
            }
            MotionKind::Goto(c) | MotionKind::GotoBy(c) | MotionKind::Wait(c) => {
                let f = match m.kind {
                    MotionKind::Goto(_) => "__goto",
                    MotionKind::GotoBy(_) => "__goto_by",
                    _ => "__wait",
                };
                self.call_head(span, &format!("{f}({id}, "), c);
                self.code(c);
                self.put(")", span);
                self.semi(m.semi, span);
            }
            MotionKind::Home => {
                self.replace(
                    Span::new(span.start, span.start + 4),
                    &format!("__home({id})"),
                );
                self.semi(m.semi, span);
            }
            MotionKind::Assign { keyword, setting } => {
                if let Some(spec) = BLOCKS.iter().find(|s| s.keyword == keyword.text) {
                    self.setting(spec, setting, id);
                }
                self.skip(span.end);
            }
        }
    }

    /// `HEAD` in place of the statement's keywords, up to its first expression.
    fn call_head(&mut self, span: Span, head: &str, first: &Code) {
        self.gap(span.start);
        self.put(head, span);
        self.skip(first.span.start.max(span.start));
    }

    /// `, "PROFILE", ARG, CLAMP, BLEND)`. `clamp` and `blend T` may come in
    /// either order; CLAMP is generated text, so it goes before BLEND's
    /// expression whatever the order, and the source is still copied once,
    /// front to back.
    fn profile(&mut self, p: &Profile, stmt: Span) {
        self.put(&format!(", {}, ", rhai_string(&p.name.text)), p.name.span);
        self.skip(p.name.span.end);
        match &p.arg {
            ProfileArg::None => self.put("()", p.name.span),
            ProfileArg::Max(s) => self.replace(*s, "\"max\""),
            ProfileArg::Expr(c) => {
                self.skip(c.span.start);
                self.code(c);
            }
        }
        let clamp = if p.clamp.is_some() { "true" } else { "false" };
        self.put(&format!(", {clamp}, "), p.clamp.unwrap_or(stmt));
        match &p.blend {
            Some(b) => {
                self.skip(b.value.span.start);
                self.code(&b.value);
            }
            None => self.put("()", stmt),
        }
        if let Some(c) = p.clamp {
            self.skip(c.end);
        }
        if let Some(b) = &p.blend {
            self.skip(b.value.span.end);
        }
        self.put(")", stmt);
    }

    fn settings(&mut self, b: &SettingsBlock, id: usize, span: Span) {
        let spec = BLOCKS.iter().find(|s| s.keyword == b.keyword.text);
        let Some(spec) = spec else { return };
        let head = format!("{}({id}, {});", spec.open_call, rhai_string(&b.name.text));
        self.replace(Span::new(span.start, b.open.span.end), &head);
        for s in &b.settings {
            let sid = self.map.add_span(s.span);
            self.setting(spec, s, sid);
        }
        if let Some(close) = b.close {
            self.skip(close.span.end);
        }
        self.skip(span.end);
    }

    /// One setting's call, `sid` its span id.
    fn setting(&mut self, spec: &BlockSpec, s: &Setting, sid: usize) {
        let head = match &s.group {
            None => format!("{}({sid}, {}, ", spec.set_call, rhai_string(&s.key)),
            Some((g, index)) => {
                let call = spec.group(&g.text).map_or("__set", |g| g.call);
                format!(
                    "{call}({sid}, {}, {}, ",
                    index.text(self.src),
                    rhai_string(&s.key)
                )
            }
        };
        self.gap(s.name.span.start);
        self.put(&head, s.name.span);
        match &s.value {
            SettingValue::Expr(c) => {
                self.skip(c.span.start);
                self.code(c);
            }
            SettingValue::Word(w) => {
                self.skip(w.span.start);
                self.put(&rhai_string(&w.text), w.span);
                self.skip(w.span.end);
            }
            SettingValue::Flag => {
                self.skip(s.name.span.end);
                self.put("true", s.name.span);
            }
        }
        self.put(")", s.span);
        self.semi(s.semi, s.span);
    }
}

/// Do `pieces` end with `fn NAME(params)`, so that a block after them is a
/// function body?
fn is_fn_head(pieces: &[Piece], src: &str) -> bool {
    matches!(pieces, [.., Piece::Tok(kw), Piece::Tok(_), Piece::Parens(_)]
        if kw.kind == TokKind::Keyword && kw.text(src) == "fn")
}

/// A Rhai string literal for `text`.
fn rhai_string(text: &str) -> String {
    let mut s = String::with_capacity(text.len() + 2);
    s.push('"');
    for c in text.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '\n' => s.push_str("\\n"),
            c => s.push(c),
        }
    }
    s.push('"');
    s
}
