//! How a live session's [`Reply`] is shown: the one place its diagnostics
//! are drawn.
//!
//! The diagnostics' spans point into the session's transcript (every entry
//! typed or loaded so far), so an error inside a function defined by an
//! earlier entry points into that entry. Each diagnostic is drawn against
//! the text of the entry it points into, with that entry's own line numbers
//! and name (`repl`, or the file a `:load` read).

use pmo_lang::{Diagnostic, Label, Span};

use crate::live::{Live, Reply};

use super::answer::Answer;

/// The answer for `reply`; `names[i]` names the session's entry i.
pub fn answer(reply: &Reply, live: &Live, names: &[String], color: bool) -> Answer {
    let rendered = |color| diagnostics(&reply.diagnostics, live, names, color);
    let mut body = reply.printed.join("\n");
    let drawn = rendered(color);
    if !body.is_empty() && !drawn.is_empty() {
        body.push('\n');
    }
    body.push_str(&drawn);
    let mut json = serde_json::to_value(reply).unwrap_or_default();
    if let Some(map) = json.as_object_mut() {
        map.insert(
            "rendered".into(),
            if color { rendered(false) } else { drawn }.into(),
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

/// Every diagnostic drawn against its own entry.
fn diagnostics(all: &[Diagnostic], live: &Live, names: &[String], color: bool) -> String {
    let session = live.session();
    let transcript = session.transcript();
    let mut out = String::new();
    for d in all {
        let Some((index, entry)) = session.entry_at(d.span.start) else {
            out.push_str(&pmo_lang::render(
                std::slice::from_ref(d),
                "repl",
                transcript,
                color,
            ));
            continue;
        };
        let at = entry.span;
        let text = transcript.get(at.start..at.end).unwrap_or_default();
        let name = names.get(index).map_or("repl", String::as_str);
        let local = rebased(d, at);
        out.push_str(&pmo_lang::render(
            std::slice::from_ref(&local),
            name,
            text,
            color,
        ));
    }
    out
}

/// `d` with its spans relative to the entry at `at` (clamped into it).
fn rebased(d: &Diagnostic, at: Span) -> Diagnostic {
    let shift = |s: Span| {
        let start = s.start.clamp(at.start, at.end) - at.start;
        let end = s.end.clamp(at.start, at.end) - at.start;
        Span::new(start, end.max(start))
    };
    Diagnostic {
        span: shift(d.span),
        labels: d
            .labels
            .iter()
            .map(|l| Label {
                span: shift(l.span),
                message: l.message.clone(),
            })
            .collect(),
        ..d.clone()
    }
}
