//! Runtime failures as lang [`Diagnostic`]s: a pmo function's
//! [`ScriptError`] points at its statement through the span id; Rhai's own
//! errors (parse errors, undefined names, sandbox limits) carry a position in
//! the generated code, which the [`SourceMap`] turns back into a user span.
//! Every code and its wording come from [`pmo_lang::codes`]. Messages made
//! here pass through [`readable`]: no generated `__` name, no 300-digit number.

use pmo_lang::codes::{self, ErrorCode};
use pmo_lang::user_words::{short_numbers, user_words};
use pmo_lang::{Diagnostic, SourceMap, Span};
use rhai::{EvalAltResult, ParseError, ParseErrorType, Position};

use crate::engine::{Limits, ScriptError};

/// The user span of a Rhai position, if it has one.
fn user_span(pos: Position, map: &SourceMap) -> Option<Span> {
    map.user_span(pos.line()?, pos.position().unwrap_or(1))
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

/// A pmo function's error: at its span id, else at `fallback`.
pub fn from_script_error(e: &ScriptError, map: &SourceMap, fallback: Span) -> Diagnostic {
    let span = e.span_id.and_then(|id| map.span(id)).unwrap_or(fallback);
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
pub fn from_eval(e: &EvalAltResult, map: &SourceMap, limits: &Limits, whole: Span) -> Diagnostic {
    let at = |pos: Position| user_span(pos, map).unwrap_or(whole);
    if let Some(se) = ScriptError::from_rhai(e) {
        return from_script_error(&se, map, innermost_span(e, map).unwrap_or(whole));
    }
    let text = |e: &EvalAltResult| {
        let s = e.to_string();
        match s.rfind(" (line ") {
            Some(i) => s[..i].to_string(),
            None => s,
        }
    };
    match e {
        EvalAltResult::ErrorInFunctionCall(_, _, inner, pos) => {
            let d = from_eval(inner, map, limits, at(*pos));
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
fn innermost_span(e: &EvalAltResult, map: &SourceMap) -> Option<Span> {
    match e {
        EvalAltResult::ErrorInFunctionCall(_, _, inner, pos) => {
            innermost_span(inner, map).or_else(|| user_span(*pos, map))
        }
        other => user_span(other.position(), map),
    }
}

/// What Rhai found at `pos` of the generated code, quoted: the word or
/// symbol there (`` `=` ``), "the end of the file", or "something else".
fn found_at(pos: Position, map: &SourceMap) -> String {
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
pub fn from_parse(e: &ParseError, map: &SourceMap, limits: &Limits, whole: Span) -> Diagnostic {
    let span = user_span(e.1, map).unwrap_or(whole);
    match &*e.0 {
        ParseErrorType::MissingToken(token, what) => diag(
            &codes::EXPECTED,
            span,
            &[&format!("`{token}`"), &found_at(e.1, map), what],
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
