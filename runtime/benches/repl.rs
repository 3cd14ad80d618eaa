//! What one keystroke costs the REPL's line editor helper (highlight,
//! completion, history hint) with a 1000-entry history. (Reply times are
//! benches/live.rs.)

use criterion::{Criterion, criterion_group, criterion_main};
use pmo_runtime::engine::PmoEngine;
use pmo_runtime::repl::{Names, ReplHelper, Words};
use rustyline::Context;
use rustyline::completion::Completer;
use rustyline::highlight::Highlighter;
use rustyline::hint::Hinter;
use rustyline::history::{DefaultHistory, History};

/// The line being typed: a motion statement with quantities and a comment.
const LINE: &str = "line to (450 mm, 300 mm) speed 20 mm/s; // along the weld ti";

fn history() -> DefaultHistory {
    let mut h = DefaultHistory::with_config(
        &rustyline::Config::builder()
            .max_history_size(2000)
            .unwrap()
            .build(),
    );
    for i in 0..1000 {
        let entry = match i % 4 {
            0 => format!("goto ({} mm, 300 mm);", 300 + i % 200),
            1 => format!("let v{i} = {i} mm / 2;"),
            2 => format!("card pcl832 {{ axis 2 {{ gain {}; }} }}", i % 64),
            _ => format!("line to ({} mm, 320 mm) speed 5 mm/s;", 400 + i % 100),
        };
        h.add(&entry).unwrap();
    }
    h
}

fn keystroke(c: &mut Criterion) {
    let mut helper = ReplHelper::new(Words::new(&PmoEngine::new()), true);
    let engine = PmoEngine::new();
    let mut session = pmo_runtime::session::Session::new(&engine);
    let lets: String = (0..1000)
        .map(|i| format!("let v{i} = {i} mm / 2;\n"))
        .collect();
    session.run(&lets).unwrap();
    helper.names = Names::of(&session);
    let history = history();
    let ctx = Context::new(&history);
    let pos = LINE.len();
    let mut g = c.benchmark_group("keystroke (1000-entry history)");
    g.bench_function("highlight", |b| {
        b.iter(|| helper.highlight(LINE, pos).len())
    });
    g.bench_function("complete", |b| {
        b.iter(|| helper.complete(LINE, pos, &ctx).unwrap())
    });
    g.bench_function("hint", |b| b.iter(|| helper.hint(LINE, pos, &ctx)));
    g.bench_function("all three", |b| {
        b.iter(|| {
            (
                helper.highlight(LINE, pos).len(),
                helper.complete(LINE, pos, &ctx).unwrap().1.len(),
                helper.hint("goto (3", 7, &ctx),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, keystroke);
criterion_main!(benches);
