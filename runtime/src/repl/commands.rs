//! The REPL's `:commands`: looking at the card and the robot, loading a
//! file, saving what the last move sent, starting over.

use std::path::{Path, PathBuf};

use serde_json::json;

use super::answer::Answer;
use super::handler::Handler;

/// One command: its name (without `:`), its argument and what it does.
pub struct CommandSpec {
    pub name: &'static str,
    pub argument: &'static str,
    pub help: &'static str,
}

/// Every command, in the order `:help` lists them.
pub const COMMANDS: &[CommandSpec] = &[
    CommandSpec {
        name: "help",
        argument: "",
        help: "this list",
    },
    CommandSpec {
        name: "load",
        argument: "FILE",
        help: "run a file, keeping its definitions",
    },
    CommandSpec {
        name: "status",
        argument: "",
        help: "joint angles, wrist, gains, DDA period, error counters, card state",
    },
    CommandSpec {
        name: "plot",
        argument: "[DIR]",
        help: "write the plots of the last move (default repl-plots/)",
    },
    CommandSpec {
        name: "program",
        argument: "[FILE]",
        help: "show the last move's pulse program as JSON, or save it to FILE",
    },
    CommandSpec {
        name: "card",
        argument: "",
        help: "the card and robot settings in force",
    },
    CommandSpec {
        name: "reset",
        argument: "",
        help: "card safe and closed, a new session",
    },
    CommandSpec {
        name: "quit",
        argument: "",
        help: "leave (also Ctrl-D)",
    },
];

/// Where `:plot` writes without a DIR.
pub const DEFAULT_PLOT_DIR: &str = "repl-plots";

/// Runs the command line `line` (`:name args`).
pub fn run(handler: &mut Handler, line: &str) -> Answer {
    let line = line.trim();
    let body = line.strip_prefix(':').unwrap_or(line);
    let (name, arg) = match body.split_once(char::is_whitespace) {
        Some((n, a)) => (n, a.trim()),
        None => (body, ""),
    };
    let arg = (!arg.is_empty()).then_some(arg);
    match name {
        "help" => Answer::command("help", help(), json!(null)),
        "load" => match arg {
            Some(file) => handler.load(Path::new(file)),
            None => Answer::failure("error: `:load` needs a FILE"),
        },
        "status" => {
            let status = handler.live_mut().status();
            Answer::command("status", status.to_string(), json!(status))
        }
        "card" => {
            let settings = handler.live().settings();
            Answer::command("card", settings.to_string(), json!(settings))
        }
        "plot" => {
            let dir = PathBuf::from(arg.unwrap_or(DEFAULT_PLOT_DIR));
            match handler.live().write_plots(&dir) {
                Ok(files) => {
                    let list: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
                    Answer::command("plot", list.join("\n"), json!(list))
                }
                Err(e) => Answer::failure(format!("error: {e}")),
            }
        }
        "program" => program(handler, arg.map(Path::new)),
        "reset" => {
            handler.reset();
            Answer::command("reset", String::new(), json!(null))
        }
        "quit" | "q" | "exit" => Answer::quit(),
        _ => Answer::failure(format!(
            "error: unknown command `:{name}`; the commands are {}",
            COMMANDS
                .iter()
                .map(|c| format!(":{}", c.name))
                .collect::<Vec<_>>()
                .join(", ")
        )),
    }
}

fn help() -> String {
    let mut text: Vec<String> = COMMANDS
        .iter()
        .map(|c| {
            format!(
                ":{:<16} {}",
                format!("{} {}", c.name, c.argument).trim_end(),
                c.help
            )
        })
        .collect();
    text.push("Anything else is pmo: each statement runs at once. Ctrl-C during a move holds it (twice: stops at once).".into());
    text.join("\n")
}

/// `:program [FILE]`: the last move's program, printed or saved whole or not at all.
fn program(handler: &Handler, file: Option<&Path>) -> Answer {
    let Some(program) = handler.live().last_program() else {
        return Answer::failure("error: nothing has moved yet");
    };
    let text = program.to_json();
    match file {
        None => Answer::command("program", text, json!(null)),
        Some(file) => match write_atomically(file, &text) {
            Ok(()) => Answer::command(
                "program",
                format!("wrote {}", file.display()),
                json!(file.display().to_string()),
            ),
            Err(e) => Answer::failure(format!("error: cannot write {}: {e}", file.display())),
        },
    }
}

/// Writes a temporary file beside `path` and renames it over `path`, so a
/// reader never sees half a program.
fn write_atomically(path: &Path, text: &str) -> std::io::Result<()> {
    let name = path
        .file_name()
        .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::InvalidInput, "not a file name"))?;
    let tmp = path.with_file_name(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    std::fs::write(&tmp, text)
        .and_then(|()| std::fs::rename(&tmp, path))
        .inspect_err(|_| {
            let _ = std::fs::remove_file(&tmp);
        })
}
