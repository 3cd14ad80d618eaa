//! How a live session's [`Reply`] is shown: the one place its diagnostics
//! are drawn.
//!
//! The diagnostics' spans point into the text just submitted today. When
//! `Session` keeps a transcript (spans into every statement typed so far, so
//! an error in an earlier function points into that earlier statement),
//! [`answer`] is where `source` becomes `live.session().transcript()`.

use crate::live::Reply;

use super::answer::Answer;

/// The answer for `reply` to `source` (named `name` in the diagnostics).
pub fn answer(reply: &Reply, name: &str, source: &str, color: bool) -> Answer {
    let rendered = |color| pmo_lang::render(&reply.diagnostics, name, source, color);
    let mut body = reply.printed.join("\n");
    let diagnostics = rendered(color);
    if !body.is_empty() && !diagnostics.is_empty() {
        body.push('\n');
    }
    body.push_str(&diagnostics);
    let mut json = serde_json::to_value(reply).unwrap_or_default();
    if let Some(map) = json.as_object_mut() {
        map.insert(
            "rendered".into(),
            if color { rendered(false) } else { diagnostics }.into(),
        );
    }
    Answer {
        status: reply.status,
        headline: reply.headline.clone(),
        body,
        json,
        quit: false,
    }
}
