//! `pmo repl`: the interactive REPL at the robot, and the same session as a
//! protocol for other programs.
//!
//! Every entry runs at once in one [`Live`] session (the card stays between
//! entries) and gets one [`Answer`]: a headline (`ok …`, `error[E…]: …`,
//! `fault: …`), then what the script printed and the rendered diagnostics.
//! At a terminal the entries come from a line editor (`helper`); otherwise
//! (or with `--json`) from standard input as whole entries (`piped`).
//! See docs/repl.md.

mod answer;
mod commands;
mod handler;
mod helper;
mod history;
mod interactive;
mod interrupt;
mod names;
mod piped;
mod progress;
mod render;
mod words;

pub use answer::Answer;
pub use handler::Handler;
pub use helper::ReplHelper;
pub use names::Names;
pub use piped::Entries;
pub use words::Words;

use std::io::IsTerminal;
use std::path::PathBuf;

use crate::live::{Live, LiveOptions, LiveTarget};

/// Exit code: a motion of the session stopped on a fault.
pub const EXIT_FAULT: i32 = 3;

/// What `pmo repl` was asked.
#[derive(Debug, Clone)]
pub struct ReplOptions {
    /// Run first, keeping its definitions.
    pub file: Option<PathBuf>,
    pub target: LiveTarget,
    pub limits: crate::engine::Limits,
    /// One JSON object per answer (and the piped protocol even at a terminal).
    pub json: bool,
}

/// Runs the REPL on the process's terminal or standard input; the exit code.
pub fn run(options: &ReplOptions) -> i32 {
    let interactive = !options.json && std::io::stdin().is_terminal();
    let color =
        interactive && std::io::stdout().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let live = Live::new(LiveOptions {
        target: options.target.clone(),
        limits: options.limits,
        ..LiveOptions::default()
    });
    let mut handler = Handler::new(live, color);
    let mut stdout = std::io::stdout();
    if let Some(file) = &options.file {
        let answer = handler.load(file);
        let text = if options.json {
            answer.json_line()
        } else {
            answer.text()
        };
        let _ = std::io::Write::write_all(&mut stdout, text.as_bytes());
    }
    let ended = if interactive {
        interactive::run(&mut handler, color)
    } else {
        interrupt::install_or_warn();
        piped::run(
            &mut handler,
            std::io::stdin().lock(),
            &mut stdout,
            options.json,
        )
        .or_else(|e| match e.kind() {
            // The reader went away: nobody is left to answer.
            std::io::ErrorKind::BrokenPipe => Ok(()),
            _ => Err(e.to_string()),
        })
    };
    match ended {
        Err(e) => {
            eprintln!("error: {e}");
            crate::cli::EXIT_USAGE
        }
        Ok(()) if handler.live().faulted() => EXIT_FAULT,
        Ok(()) => 0,
    }
}
