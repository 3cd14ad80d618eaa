//! What a script prints with `print` and `debug`, kept for the caller.
//!
//! A script has no terminal: its engine's print callbacks append lines here,
//! and the session hands them back after each run (`pmo run`/`check`/
//! `compile` show them on stderr, the REPL under its reply). The sandbox
//! bounds them: a script printing in a loop keeps the first
//! [`MAX_LINES`] lines or [`MAX_BYTES`] bytes of a run, and one last line
//! says how many were left out.

use std::sync::{Arc, Mutex};

/// Lines one run keeps.
pub const MAX_LINES: usize = 1000;
/// Bytes one run keeps (a longer line is cut at a char boundary).
pub const MAX_BYTES: usize = 64 << 10;
/// How `debug` output is marked.
pub const DEBUG_PREFIX: &str = "[debug] ";

#[derive(Debug, Default)]
struct Lines {
    kept: Vec<String>,
    bytes: usize,
    dropped: usize,
}

/// The output sink one engine prints into; clones share it.
#[derive(Debug, Clone, Default)]
pub struct Printed(Arc<Mutex<Lines>>);

impl Printed {
    /// Appends `text`, one line per `\n`-separated part, within the bounds.
    /// Once they are reached a print costs no more than a count, however
    /// long its text.
    pub fn push(&self, text: &str) {
        let mut l = self.0.lock().unwrap_or_else(|p| p.into_inner());
        if l.kept.len() >= MAX_LINES || l.bytes >= MAX_BYTES {
            l.dropped += 1;
            return;
        }
        for line in text.split('\n') {
            let room = MAX_BYTES.saturating_sub(l.bytes);
            if l.kept.len() >= MAX_LINES || room == 0 {
                l.dropped += 1;
                continue;
            }
            let mut cut = line.len().min(room);
            while !line.is_char_boundary(cut) {
                cut -= 1;
            }
            l.bytes += cut.max(1);
            l.kept.push(line[..cut].to_string());
            if cut < line.len() {
                l.dropped += 1;
            }
        }
    }

    /// The lines printed since the last call, and a note if some were left out.
    pub fn take(&self) -> Vec<String> {
        let mut l = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let dropped = std::mem::take(&mut l.dropped);
        l.bytes = 0;
        let mut lines = std::mem::take(&mut l.kept);
        if dropped > 0 {
            lines.push(format!(
                "[output cut: {dropped} more prints, lines or parts of lines not shown; a run keeps {MAX_LINES} lines, {} KiB]",
                MAX_BYTES >> 10
            ));
        }
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lines_are_split_bounded_and_cut_once() {
        let p = Printed::default();
        p.push("a\nb");
        assert_eq!(p.take(), ["a", "b"]);
        for i in 0..MAX_LINES + 5 {
            p.push(&i.to_string());
        }
        let lines = p.take();
        assert_eq!(lines.len(), MAX_LINES + 1);
        assert!(lines[MAX_LINES].contains("5 more prints"), "{lines:?}");
        p.push(&"µ".repeat(MAX_BYTES));
        let lines = p.take();
        assert_eq!(lines[0].len(), MAX_BYTES);
        assert_eq!(lines.len(), 2);
        assert!(p.take().is_empty());
    }
}
