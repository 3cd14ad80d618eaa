//! The protocol for other programs (standard input not a terminal, or
//! `--json`): no prompt, no colour, no line editor. Lines are gathered into
//! whole entries as the line editor would (until [`pmo_lang::is_complete`]);
//! a line starting with `:` is a command. Each entry gets one answer: a
//! headline line and its indented body, or one JSON object per line.

use std::io::{self, BufRead, Write};

use super::handler::Handler;

/// Gathers lines into whole entries.
#[derive(Debug, Default)]
pub struct Entries {
    pending: String,
}

impl Entries {
    /// Adds one line (without its newline); an entry when it completes one.
    pub fn push(&mut self, line: &str) -> Option<String> {
        if self.pending.is_empty() && line.trim_start().starts_with(':') {
            return Some(line.to_string());
        }
        self.pending.push_str(line);
        if pmo_lang::is_complete(&self.pending) {
            return Some(std::mem::take(&mut self.pending));
        }
        self.pending.push('\n');
        None
    }

    /// What is left at the end of the input (it gets its error).
    pub fn finish(&mut self) -> Option<String> {
        let rest = std::mem::take(&mut self.pending);
        (!rest.trim().is_empty()).then_some(rest)
    }
}

/// Answers every entry of `input` on `out` until the input ends or `:quit`.
pub fn run(
    handler: &mut Handler,
    input: impl BufRead,
    out: &mut impl Write,
    json: bool,
) -> io::Result<()> {
    let mut entries = Entries::default();
    let mut lines = input.lines();
    loop {
        let entry = match lines.next() {
            Some(line) => {
                let line = line?;
                match entries.push(line.strip_suffix('\r').unwrap_or(&line)) {
                    Some(entry) => entry,
                    None => continue,
                }
            }
            None => match entries.finish() {
                Some(entry) => entry,
                None => return Ok(()),
            },
        };
        let Some(answer) = handler.handle(&entry) else {
            continue;
        };
        let text = if json {
            answer.json_line()
        } else {
            answer.text()
        };
        out.write_all(text.as_bytes())?;
        out.flush()?;
        if answer.quit {
            return Ok(());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Entries;

    #[test]
    fn lines_gather_into_whole_entries() {
        let mut e = Entries::default();
        assert_eq!(e.push("let a = 1;").as_deref(), Some("let a = 1;"));
        assert_eq!(e.push("path p {"), None);
        assert_eq!(e.push("  from (1 mm, 2 mm);"), None);
        assert_eq!(
            e.push("}").as_deref(),
            Some("path p {\n  from (1 mm, 2 mm);\n}")
        );
        assert_eq!(e.push(":status").as_deref(), Some(":status"));
        assert_eq!(e.push("goto (1 mm,"), None);
        assert_eq!(e.finish().as_deref(), Some("goto (1 mm,\n"));
        assert_eq!(e.finish(), None);
    }
}
