//! The REPL at a terminal: the line editor, a prompt, colours.

use std::io::Write;
use std::path::PathBuf;

use rustyline::Editor;
use rustyline::config::{CompletionType, Config};
use rustyline::error::ReadlineError;
use rustyline::history::DefaultHistory;

use super::handler::Handler;
use super::helper::ReplHelper;
use super::words::Words;
use crate::engine::PmoEngine;

const PROMPT: &str = "pmo> ";

/// Reads and answers entries until Ctrl-D or `:quit`; `Err` when the terminal failed.
pub fn run(handler: &mut Handler, color: bool) -> Result<(), String> {
    let config = Config::builder()
        .completion_type(CompletionType::List)
        .auto_add_history(false)
        .max_history_size(10_000)
        .map_err(|e| e.to_string())?
        .build();
    let mut editor: Editor<ReplHelper, DefaultHistory> =
        Editor::with_config(config).map_err(|e| e.to_string())?;
    let mut helper = ReplHelper::new(Words::new(&PmoEngine::new()), color);
    // A FILE given to `pmo repl` ran already: its names complete from the start.
    helper.names = handler.names();
    editor.set_helper(Some(helper));
    super::interrupt::install_or_warn();
    let history = History::open(&mut editor);
    loop {
        match editor.readline(PROMPT) {
            Ok(entry) => {
                if !entry.trim().is_empty() {
                    history.add(&mut editor, &entry);
                }
                let spinner = super::progress::Spinner::start(handler.live().progress());
                let answer = handler.handle(&entry);
                drop(spinner);
                let Some(answer) = answer else {
                    continue;
                };
                let mut stdout = std::io::stdout().lock();
                let _ = stdout.write_all(answer.text().as_bytes());
                let _ = stdout.flush();
                if let Some(helper) = editor.helper_mut() {
                    helper.names = handler.names();
                }
                if answer.quit {
                    return Ok(());
                }
            }
            Err(ReadlineError::Interrupted) => continue,
            Err(ReadlineError::Eof) => return Ok(()),
            Err(e) => return Err(e.to_string()),
        }
    }
}

/// The history file, loaded at start and saved after every entry; a
/// failure to save it is said once and does not stop the REPL.
struct History {
    file: Option<PathBuf>,
    warned: std::cell::Cell<bool>,
}

impl History {
    fn open(editor: &mut Editor<ReplHelper, DefaultHistory>) -> History {
        let file = super::history::path();
        if let Some(f) = &file {
            // A first session has no history yet.
            let _ = editor.load_history(f);
        }
        History {
            file,
            warned: std::cell::Cell::new(false),
        }
    }

    fn add(&self, editor: &mut Editor<ReplHelper, DefaultHistory>, entry: &str) {
        let _ = editor.add_history_entry(entry);
        let Some(file) = &self.file else { return };
        let saved = file
            .parent()
            .map_or(Ok(()), std::fs::create_dir_all)
            .map_err(ReadlineError::from)
            .and_then(|()| editor.save_history(file));
        if let Err(e) = saved
            && !self.warned.replace(true)
        {
            eprintln!(
                "warning: cannot save the history to {}: {e}",
                file.display()
            );
        }
    }
}
