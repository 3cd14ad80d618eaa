//! The line handler: one whole entry in (a statement, several, or a
//! `:command`), one [`Answer`] out. Both front ends (the line editor and the
//! piped protocol) go through it, so they answer alike.

use std::path::Path;

use pmo_lang::lexer::lex;

use super::answer::Answer;
use super::names::Names;
use super::{commands, interrupt, render};
use crate::live::Live;

/// How diagnostics name the text typed at the REPL.
const TYPED: &str = "repl";

pub struct Handler {
    live: Live,
    /// What each entry of the session's transcript is called in diagnostics.
    entry_names: Vec<String>,
    /// Colour in rendered diagnostics.
    color: bool,
}

impl Handler {
    pub fn new(live: Live, color: bool) -> Self {
        Handler {
            live,
            entry_names: Vec::new(),
            color,
        }
    }

    /// Answers one entry; `None` for one with nothing to run (blank, comments only).
    pub fn handle(&mut self, entry: &str) -> Option<Answer> {
        if entry.trim_start().starts_with(':') {
            return Some(commands::run(self, entry));
        }
        if lex(entry).tokens.iter().all(|t| t.is_trivia()) {
            return None;
        }
        Some(self.submit(TYPED, entry))
    }

    /// Runs a file's text in the session (`:load`, `pmo repl FILE`).
    pub fn load(&mut self, path: &Path) -> Answer {
        match std::fs::read(path) {
            Ok(bytes) => self.submit(
                &path.display().to_string(),
                &String::from_utf8_lossy(&bytes),
            ),
            Err(e) => Answer::failure(format!("error: cannot read {}: {e}", path.display())),
        }
    }

    /// Runs `text` with Ctrl-C holding its motion.
    fn submit(&mut self, name: &str, text: &str) -> Answer {
        let live = &mut self.live;
        let reply = interrupt::while_running(live.stop_request(), || live.submit(text));
        let entries = self.live.session().entries().len();
        self.entry_names.resize(entries, TYPED.to_string());
        if let Some(last) = self.entry_names.last_mut() {
            *last = name.to_string();
        }
        render::answer(&reply, &self.live, &self.entry_names, self.color)
    }

    /// Card safe and closed, a new session, no names.
    pub fn reset(&mut self) {
        self.live.reset();
        self.entry_names.clear();
    }

    pub fn live(&self) -> &Live {
        &self.live
    }

    pub fn live_mut(&mut self) -> &mut Live {
        &mut self.live
    }

    /// The names the session has defined, for completion.
    pub fn names(&self) -> Names {
        Names::of(self.live.session())
    }
}
