//! The line editor's helper: colours from `lang`'s highlighter, completion
//! of [`Words`] and the session's names, multi-line entries while
//! [`pmo_lang::is_complete`] says the text is open, hints from history.

use std::borrow::Cow;

use pmo_lang::TokenClass;
use rustyline::completion::Completer;
use rustyline::highlight::{CmdKind, Highlighter};
use rustyline::hint::{Hinter, HistoryHinter};
use rustyline::validate::{ValidationContext, ValidationResult, Validator};
use rustyline::{Context, Helper};

use super::names::Names;
use super::words::Words;

pub struct ReplHelper {
    words: Words,
    /// The session's names, refreshed after every entry.
    pub names: Names,
    /// ANSI colours (a terminal, and `NO_COLOR` unset).
    color: bool,
    hinter: HistoryHinter,
}

impl ReplHelper {
    pub fn new(words: Words, color: bool) -> Self {
        ReplHelper {
            words,
            names: Names::default(),
            color,
            hinter: HistoryHinter::new(),
        }
    }
}

impl Helper for ReplHelper {}

impl Completer for ReplHelper {
    type Candidate = String;

    fn complete(
        &self,
        line: &str,
        pos: usize,
        _ctx: &Context<'_>,
    ) -> rustyline::Result<(usize, Vec<String>)> {
        Ok(self.words.complete(line, pos, &self.names))
    }
}

impl Hinter for ReplHelper {
    type Hint = String;

    fn hint(&self, line: &str, pos: usize, ctx: &Context<'_>) -> Option<String> {
        self.hinter.hint(line, pos, ctx)
    }
}

impl Validator for ReplHelper {
    fn validate(&self, ctx: &mut ValidationContext) -> rustyline::Result<ValidationResult> {
        let input = ctx.input();
        Ok(
            if input.trim_start().starts_with(':') || pmo_lang::is_complete(input) {
                ValidationResult::Valid(None)
            } else {
                ValidationResult::Incomplete
            },
        )
    }
}

impl Highlighter for ReplHelper {
    fn highlight<'l>(&self, line: &'l str, _pos: usize) -> Cow<'l, str> {
        if !self.color {
            return Cow::Borrowed(line);
        }
        Cow::Owned(colour(line))
    }

    fn highlight_hint<'h>(&self, hint: &'h str) -> Cow<'h, str> {
        if !self.color {
            return Cow::Borrowed(hint);
        }
        Cow::Owned(format!("\x1b[2m{hint}\x1b[0m"))
    }

    /// Every edit may change a word's class (`line` becomes a motion keyword
    /// once `to` follows), so the whole line is drawn again; cursor moves change nothing.
    fn highlight_char(&self, _line: &str, _pos: usize, kind: CmdKind) -> bool {
        self.color && kind != CmdKind::MoveCursor
    }
}

/// `line` with ANSI colours by token class; text between tokens is kept as is.
pub fn colour(line: &str) -> String {
    let mut out = String::with_capacity(line.len() * 2);
    let mut at = 0;
    for (span, class) in pmo_lang::highlight(line) {
        let (Some(gap), Some(text)) = (line.get(at..span.start), line.get(span.start..span.end))
        else {
            continue;
        };
        out.push_str(gap);
        match ansi(class) {
            Some(code) => {
                out.push_str(code);
                out.push_str(text);
                out.push_str("\x1b[0m");
            }
            None => out.push_str(text),
        }
        at = span.end;
    }
    out.push_str(line.get(at..).unwrap_or_default());
    out
}

fn ansi(class: TokenClass) -> Option<&'static str> {
    match class {
        TokenClass::Keyword => Some("\x1b[35m"),
        TokenClass::MotionKeyword => Some("\x1b[1;34m"),
        TokenClass::Number | TokenClass::Quantity => Some("\x1b[36m"),
        TokenClass::Unit => Some("\x1b[32m"),
        TokenClass::String => Some("\x1b[33m"),
        TokenClass::Comment => Some("\x1b[2m"),
        TokenClass::Operator | TokenClass::Identifier => None,
    }
}

#[cfg(test)]
mod tests {
    use super::colour;

    #[test]
    fn colours_keep_the_text() {
        for line in [
            "goto (400 mm, 300 mm); // go",
            "let s = \"é{\"; 3 °",
            "",
            "\"open",
        ] {
            let coloured = colour(line);
            let plain = coloured
                .split("\x1b[")
                .enumerate()
                .map(|(i, part)| {
                    if i == 0 {
                        part
                    } else {
                        part.split_once('m').map_or("", |p| p.1)
                    }
                })
                .collect::<String>();
            assert_eq!(plain, line);
        }
        assert!(colour("goto (1 mm, 2 mm);").contains("\x1b[1;34mgoto\x1b[0m"));
    }
}
