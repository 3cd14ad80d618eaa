//! What the REPL shows for one entry, in both of its forms: text (one
//! headline, then the body indented by two spaces, so a reader tells
//! replies apart by their first column) and one JSON object.

use serde_json::{Value, json};

use crate::live::ReplyStatus;

#[derive(Debug, Clone)]
pub struct Answer {
    pub status: ReplyStatus,
    /// `ok …`, `error…` or `fault: …`: the one line that answers first.
    pub headline: String,
    /// What the script printed, then rendered diagnostics or a command's output.
    pub body: String,
    /// The JSON form (`--json`): an object with at least `status` and `headline`.
    pub json: Value,
    /// The entry was `:quit`.
    pub quit: bool,
}

impl Answer {
    /// A command that worked; `data` is its structured result for JSON.
    pub fn command(name: &str, output: String, data: Value) -> Self {
        Answer {
            status: ReplyStatus::Ok,
            headline: "ok".into(),
            json: json!({
                "status": ReplyStatus::Ok,
                "headline": "ok",
                "command": name,
                "output": output,
                "data": data,
            }),
            body: output,
            quit: false,
        }
    }

    /// A command that could not do what it was asked; `headline` says why.
    pub fn failure(headline: impl Into<String>) -> Self {
        let headline = headline.into();
        Answer {
            status: ReplyStatus::Error,
            json: json!({ "status": ReplyStatus::Error, "headline": headline }),
            headline,
            body: String::new(),
            quit: false,
        }
    }

    pub fn quit() -> Self {
        Answer {
            quit: true,
            ..Answer::command("quit", String::new(), Value::Null)
        }
    }

    /// The text form, ending with a newline.
    pub fn text(&self) -> String {
        let mut out = format!("{}\n", self.headline.replace('\n', " "));
        for line in self.body.lines() {
            if line.trim().is_empty() {
                out.push('\n');
            } else {
                out.push_str("  ");
                out.push_str(line);
                out.push('\n');
            }
        }
        out
    }

    /// The JSON form: one line.
    pub fn json_line(&self) -> String {
        format!("{}\n", self.json)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_lines_are_indented_under_one_headline() {
        let a = Answer::command("x", "first\n\nsecond".into(), Value::Null);
        assert_eq!(a.text(), "ok\n  first\n\n  second\n");
        assert!(!a.json_line().trim_end().contains('\n'));
    }
}
