//! Runtime failures as lang [`Diagnostic`]s: a pmo function's
//! [`ScriptError`] points at its statement through the span id; Rhai's own
//! errors (parse errors, undefined names, sandbox limits) carry a position in
//! the generated code, which the [`SourceMap`] turns back into a user span.
//! In a session the code that failed may be a function an earlier entry
//! defined: [`Maps`] reads each position through the map of its entry.
//! Every code and its wording come from [`pmo_lang::codes`]. Messages made
//! here pass through `readable`: no generated `__` name, no 300-digit number.

use pmo_lang::codes::{self, ErrorCode};
use pmo_lang::user_words::{short_numbers, user_words};
use pmo_lang::{Diagnostic, SourceMap, Span, Transcript};
use rhai::{EvalAltResult, ParseError, ParseErrorType, Position};
use std::collections::HashMap;

use crate::engine::{Limits, ScriptError};

/// The source maps a failure is read through: the session's transcript
/// (every span id), the entry whose code the position is in, and the entry
/// that defined each function (Rhai positions inside a function are in the
/// generated code of the entry that defined it).
#[derive(Debug, Clone, Copy)]
pub struct Maps<'a> {
    pub transcript: &'a Transcript,
    /// Index of the entry being run.
    pub entry: usize,
    /// Function name → index of the entry that defined it last.
    pub functions: &'a HashMap<String, usize>,
}

impl<'a> Maps<'a> {
    fn map(&self) -> Option<&'a SourceMap> {
        self.transcript.entries().get(self.entry).map(|e| &e.map)
    }

    /// The maps for the body of function `name`.
    fn in_function(self, name: &str) -> Self {
        Maps {
            entry: self.functions.get(name).copied().unwrap_or(self.entry),
            ..self
        }
    }
}

/// The user span of a Rhai position, if it has one.
fn user_span(pos: Position, maps: &Maps) -> Option<Span> {
    maps.map()?
        .user_span(pos.line()?, pos.position().unwrap_or(1))
}

/// Text from Rhai or the motion maths, in the user's words.
fn readable(text: &str) -> String {
    short_numbers(&user_words(text))
}

/// A diagnostic whose arguments may quote Rhai (and so generated names).
fn diag(code: &ErrorCode, span: Span, args: &[&str]) -> Diagnostic {
    let args: Vec<String> = args.iter().map(|a| readable(a)).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    Diagnostic::new(code, span, &args)
}

/// A pmo function's error: at its span id (of any entry of `transcript`),
/// else at `fallback`.
pub fn from_script_error(e: &ScriptError, transcript: &Transcript, fallback: Span) -> Diagnostic {
    let span = e
        .span_id
        .and_then(|id| transcript.span(id))
        .unwrap_or(fallback);
    Diagnostic {
        code: e.code.code,
        severity: e.code.severity,
        message: readable(&e.message()),
        span,
        labels: Vec::new(),
        help: e.help_text().map(|h| readable(&h)),
    }
}

/// Any error of running the generated code.
pub fn from_eval(e: &EvalAltResult, maps: &Maps, limits: &Limits, whole: Span) -> Diagnostic {
    let at = |pos: Position| user_span(pos, maps).unwrap_or(whole);
    if let Some(se) = ScriptError::from_rhai(e) {
        let fallback = innermost_span(e, maps).unwrap_or(whole);
        return from_script_error(&se, maps.transcript, fallback);
    }
    let text = |e: &EvalAltResult| {
        let s = e.to_string();
        match s.rfind(" (line ") {
            Some(i) => s[..i].to_string(),
            None => s,
        }
    };
    match e {
        EvalAltResult::ErrorInFunctionCall(name, _, inner, pos) => {
            let d = from_eval(inner, &maps.in_function(name), limits, at(*pos));
            if inner.position().is_none() {
                Diagnostic {
                    span: at(*pos),
                    ..d
                }
            } else {
                d
            }
        }
        EvalAltResult::ErrorTooManyOperations(pos) => diag(
            &codes::TOO_MANY_OPERATIONS,
            at(*pos),
            &[&limits.max_operations.to_string()],
        ),
        EvalAltResult::ErrorStackOverflow(pos) => diag(
            &codes::CALL_DEPTH,
            at(*pos),
            &[&limits.max_call_levels.to_string()],
        ),
        EvalAltResult::ErrorDataTooLarge(what, pos) => {
            let limit = if what.contains("rray") {
                format!("{} elements", limits.max_array_size)
            } else if what.contains("ap") {
                format!("{} entries", limits.max_map_size)
            } else {
                format!("{} bytes", limits.max_string_size)
            };
            diag(&codes::DATA_TOO_LARGE, at(*pos), &[what, &limit])
        }
        EvalAltResult::ErrorVariableNotFound(name, pos) => diag(
            &codes::UNDEFINED_NAME,
            at(*pos),
            &[
                name,
                "define it with `let` (or `path NAME { ... }`) before this line",
            ],
        ),
        EvalAltResult::ErrorFunctionNotFound(sig, pos) => {
            let name = sig
                .split(' ')
                .next()
                .unwrap_or(sig)
                .split('(')
                .next()
                .unwrap_or(sig);
            let help = if name.starts_with("__") {
                "a pmo statement got a value of the wrong kind here (see docs/translation.md)"
                    .to_string()
            } else {
                format!("define `fn {name}(...)` or check the number and kinds of the arguments")
            };
            diag(&codes::UNKNOWN_FUNCTION, at(*pos), &[sig, &help])
        }
        EvalAltResult::ErrorModuleNotFound(name, pos) => diag(
            &codes::NOT_PERMITTED,
            at(*pos),
            &[&format!("importing the module `{name}`")],
        ),
        EvalAltResult::ErrorTerminated(_, pos) => diag(&codes::INTERRUPTED, at(*pos), &[]),
        EvalAltResult::ErrorRuntime(v, pos) => diag(
            &codes::SCRIPT_ERROR,
            at(*pos),
            &[&format!("the script threw: {v}")],
        ),
        other => diag(&codes::SCRIPT_ERROR, at(other.position()), &[&text(other)]),
    }
}

/// The position of the innermost call in a chain of function-call errors.
fn innermost_span(e: &EvalAltResult, maps: &Maps) -> Option<Span> {
    match e {
        EvalAltResult::ErrorInFunctionCall(name, _, inner, pos) => {
            innermost_span(inner, &maps.in_function(name)).or_else(|| user_span(*pos, maps))
        }
        other => user_span(other.position(), maps),
    }
}

/// What Rhai found at `pos` of the generated code, quoted: the word or
/// symbol there (`` `=` ``), "the end of the file", or "something else".
fn found_at(pos: Position, maps: &Maps) -> String {
    let Some(map) = maps.map() else {
        return "something else".into();
    };
    let at = pos
        .line()
        .and_then(|line| map.generated_offset(line, pos.position().unwrap_or(1)));
    let Some(rest) = at.and_then(|at| map.generated().get(at..)) else {
        return "something else".into();
    };
    let word = |c: char| c.is_alphanumeric() || c == '_';
    let token: String = match rest.chars().next() {
        None => return "the end of the file".into(),
        Some(c) if word(c) => rest.chars().take_while(|&c| word(c)).take(24).collect(),
        Some(_) => rest
            .chars()
            .take_while(|&c| !c.is_whitespace() && !word(c))
            .take(3)
            .collect(),
    };
    match token.is_empty() {
        true => "something else".into(),
        false => format!("`{token}`"),
    }
}

/// A Rhai parse error of the generated code (lang catches most syntax
/// errors first; what remains is plain-Rhai syntax lang passes through).
pub fn from_parse(e: &ParseError, maps: &Maps, limits: &Limits, whole: Span) -> Diagnostic {
    let span = user_span(e.1, maps).unwrap_or(whole);
    match &*e.0 {
        ParseErrorType::MissingToken(token, what) => diag(
            &codes::EXPECTED,
            span,
            &[&format!("`{token}`"), &found_at(e.1, maps), what],
        ),
        ParseErrorType::ExprTooDeep => diag(
            &codes::DATA_TOO_LARGE,
            span,
            &[
                "an expression's nesting",
                &format!("{} levels", limits.max_expr_depth),
            ],
        ),
        ParseErrorType::VariableUndefined(name) => diag(
            &codes::UNDEFINED_NAME,
            span,
            &[
                name,
                "define it with `let` (or `path NAME { ... }`) before this line",
            ],
        ),
        other => diag(
            &codes::SCRIPT_ERROR,
            span,
            &[&format!("syntax error: {other}")],
        ),
    }
}
