//! `pmo repl` at a real pseudo-terminal, as a person uses it: complete a
//! word with Tab, type a multi-line path, move, make an error and see the
//! caret under the text typed, change a gain and see it in `:status`,
//! Ctrl-C a long move and see where it held, quit with Ctrl-D.

#![cfg(unix)]

use std::process::Command;
use std::time::Duration;

use expectrl::process::unix::WaitStatus;
use expectrl::session::OsSession as Session;
use expectrl::{Expect, Regex};

const PROMPT: &str = "pmo> ";

fn spawn(history_dir: &std::path::Path) -> Session {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_pmo"));
    cmd.arg("repl")
        .env("NO_COLOR", "1")
        .env("TERM", "xterm")
        .env("XDG_DATA_HOME", history_dir);
    let mut s = Session::spawn(cmd).expect("spawn pmo repl in a pty");
    // Generous: a debug build on a shared machine.
    s.set_expect_timeout(Some(Duration::from_secs(90)));
    s.expect(PROMPT).expect("the prompt");
    s
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("pmo-repl-pty-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Types `line` and Enter; the answer (headline to the next prompt).
fn enter(s: &mut Session, line: &str) -> String {
    s.send(line).unwrap();
    s.send("\r").unwrap();
    answer(s, line)
}

/// The next answer: from its headline (the editor redraws the prompt as
/// keys are typed, so a prompt alone does not mean an answer came) to the
/// next prompt; without carriage returns. A headline starts a line, or
/// follows the escape that cleared the spinner's line.
fn answer(s: &mut Session, after: &str) -> String {
    let head = s
        .expect(Regex("(?m)(?:^|\x1b\\[2K)((?:ok|error|fault)[^\r\n]*)"))
        .unwrap_or_else(|e| panic!("after {after:?}: {e}"));
    let headline = String::from_utf8_lossy(head.get(1).unwrap_or_default()).into_owned();
    let rest = s
        .expect(PROMPT)
        .unwrap_or_else(|e| panic!("after {after:?}: {e}"));
    (headline + &String::from_utf8_lossy(rest.before())).replace('\r', "")
}

/// Ctrl-D at the prompt: pmo ends with `code`.
fn quit(mut s: Session, code: i32) {
    s.send("\x04").unwrap();
    let status = s.get_process().wait().unwrap();
    assert!(
        matches!(status, WaitStatus::Exited(_, c) if c == code),
        "{status:?}"
    );
}

#[test]
fn a_session_at_the_terminal() {
    let history = temp_dir("session");
    let mut s = spawn(&history);

    // Tab completes `go` to `goto`: the move runs.
    s.send("go").unwrap();
    s.send("\t").unwrap();
    let out = enter(&mut s, " (400 mm, 300 mm);");
    assert!(out.starts_with("ok goto "), "{out}");

    // A path over several lines: Enter inside the block continues it.
    s.send("path p {\r").unwrap();
    s.send("  from (400 mm, 300 mm);\r").unwrap();
    s.send("  line to (450 mm, 300 mm);\r").unwrap();
    let out = enter(&mut s, "}");
    assert!(out.starts_with("ok\n"), "{out}");
    let out = enter(&mut s, "move p speed 20 mm/s;");
    assert!(out.starts_with("ok speed "), "{out}");

    // An error: the headline, then the caret under the word typed.
    let out = enter(&mut s, "let b = nope;");
    assert!(out.starts_with("error[E0404]"), "{out}");
    let lines: Vec<&str> = out.lines().collect();
    let source = lines
        .iter()
        .position(|l| l.contains("│ let b = nope;"))
        .unwrap_or_else(|| panic!("{out}"));
    let word = lines[source]
        .find("nope")
        .map(|b| lines[source][..b].chars().count());
    let caret = lines[source + 1].chars().position(|c| c == '─');
    assert_eq!(word, caret, "{out}");

    // A gain changed between moves shows in :status.
    let out = enter(&mut s, "card pcl832 { axis 2 { gain 16; } }");
    assert!(out.starts_with("ok\n"), "{out}");
    let out = enter(&mut s, ":status");
    assert!(out.contains("axis 2: 16"), "{out}");

    // Ctrl-C at the prompt clears the line: `:card` alone runs.
    s.send("let zz = ").unwrap();
    s.send("\x03").unwrap();
    // The new prompt, on a line of its own (the editor also redraws the
    // prompt as keys are typed); keys sent before it would be dropped.
    s.expect(Regex("\n[^\n]*pmo> ")).unwrap();
    let out = enter(&mut s, ":card");
    assert!(out.contains("gain 16;"), "{out}");

    quit(s, 0);
    let saved = std::fs::read_to_string(history.join("pmo/history")).unwrap();
    assert!(saved.contains(":status"), "the history is saved: {saved}");
}

#[test]
fn ctrl_c_holds_a_long_move_where_it_is() {
    let mut s = spawn(&temp_dir("hold"));
    let out = enter(&mut s, "goto (300 mm, 300 mm);");
    assert!(out.starts_with("ok goto"), "{out}");
    // 300 mm at 2 mm/s: 150 s of motion, seconds to simulate in a debug
    // build; once it has run 2 s, the spinner counts its cycles.
    s.send("line to (600 mm, 300 mm) speed 2 mm/s;\r").unwrap();
    s.expect("DDA cycles").unwrap();
    s.send("\x03").unwrap();
    let out = answer(&mut s, "Ctrl-C");
    assert!(out.starts_with("ok held: "), "{out}");
    assert!(out.contains("stopped at θ = ("), "{out}");
    // The session goes on from where the arm stopped, short of the end.
    let out = enter(&mut s, ":status");
    let wrist = out
        .lines()
        .find(|l| l.contains("wrist"))
        .unwrap_or_else(|| panic!("{out}"));
    assert!(!wrist.contains("600.000 mm"), "{wrist}");
    assert!(out.contains("DDA stopped"), "{out}");
    quit(s, 0);
}

#[test]
fn a_history_that_cannot_be_saved_is_a_warning() {
    // A data directory under a regular file: the history's folder cannot be made.
    let blocker = temp_dir("nohistory").join("file");
    std::fs::write(&blocker, "").unwrap();
    let mut s = spawn(&blocker);
    s.send("let a = 1;\r").unwrap();
    s.expect("warning: cannot save the history").unwrap();
    let out = answer(&mut s, "let a = 1;");
    assert!(out.starts_with("ok"), "{out}");
    // said once; the REPL goes on
    s.send("a\r").unwrap();
    let head = s.expect(Regex("(?m)^ok 1")).unwrap();
    let before = String::from_utf8_lossy(head.before()).into_owned();
    assert!(!before.contains("warning"), "{before}");
    s.expect(PROMPT).unwrap();
    quit(s, 0);
}
