//! `pmo lsp` on a 5000-line script, measured as an editor sees it: the
//! release `pmo lsp` process over pipes, each figure a round trip. The
//! same requests on fig3 (38 lines) are the baseline of the same run.
//!
//! "check" is an edit until its diagnostics arrive: the debounce
//! (`pmo_runtime::lsp::DEBOUNCE`, 150 ms) plus the whole compile of the
//! document; "compile" is that compile alone, in this process.

#[path = "../tests/lsp_client/mod.rs"]
mod lsp_client;

use criterion::{Criterion, criterion_group, criterion_main};
use lsp_client::{Client, position};
use pmo_runtime::compile::{CompileOptions, compile};
use serde_json::json;

/// fig3's robot and card, then passes (a path of a line and an arc, a goto
/// to its start and a time-optimal move) until the script has 5000 lines.
fn script_of_lines(lines: usize) -> String {
    let fig3 = include_str!("../../examples/fig3.pmo");
    let mut s = fig3.split("path weld").next().unwrap().to_string();
    let mut i = 0;
    while s.lines().count() < lines {
        let (y, z) = (150 + (i % 10) * 10, 350 - (i % 7) * 5);
        s.push_str(&format!(
            "// pass {i}\npath pass{i} {{\n    from ({y} mm, {z} mm);\n    line to ({} mm, {z} mm);\n    arc to ({} mm, {} mm) radius 50 mm cw;\n}}\ngoto pass{i}.start;\nmove pass{i} time_optimal;\n",
            y + 200,
            y + 250,
            z - 50
        ));
        i += 1;
    }
    s
}

fn bench_document(c: &mut Criterion, name: &str, text: &str) {
    let uri = format!("untitled:{name}");
    let (mut client, _) = Client::initialized(&[]);
    client.open(&uri, 1, text);
    let first = client.diagnostics(&uri, 1);
    assert!(first.iter().all(|d| d["severity"] != 1), "{first:?}");
    let last_move = text.rfind("move ").unwrap();
    let quantity = text.rfind(" mm").unwrap() - 1;
    let mut group = c.benchmark_group(format!("lsp {name} ({} lines)", text.lines().count()));
    group.sample_size(10);
    group.bench_function("compile", |b| {
        b.iter(|| compile(text, &CompileOptions::default()).unwrap())
    });
    let mut version = 1;
    group.bench_function("check", |b| {
        b.iter(|| {
            version += 1;
            client.notify(
                "textDocument/didChange",
                json!({ "textDocument": { "uri": uri, "version": version }, "contentChanges": [{ "text": text }] }),
            );
            client.diagnostics(&uri, version)
        })
    });
    let at = |offset| json!({ "textDocument": { "uri": uri }, "position": position(text, offset) });
    group.bench_function("hover on a move", |b| {
        b.iter(|| client.request("textDocument/hover", at(last_move)))
    });
    group.bench_function("hover on a quantity", |b| {
        b.iter(|| client.request("textDocument/hover", at(quantity)))
    });
    group.bench_function("completion", |b| {
        b.iter(|| client.request("textDocument/completion", at(last_move + 3)))
    });
    group.bench_function("document symbols", |b| {
        b.iter(|| {
            client.request(
                "textDocument/documentSymbol",
                json!({ "textDocument": { "uri": uri } }),
            )
        })
    });
    group.bench_function("semantic tokens", |b| {
        b.iter(|| {
            client.request(
                "textDocument/semanticTokens/full",
                json!({ "textDocument": { "uri": uri } }),
            )
        })
    });
    group.finish();
    // The hover shows the move's figures once the check is in.
    let h = client.request("textDocument/hover", at(last_move));
    assert!(
        h["contents"]["value"]
            .as_str()
            .unwrap()
            .contains("DDA cycles"),
        "{h}"
    );
    assert_eq!(client.shut_down().code(), Some(0));
}

fn benches(c: &mut Criterion) {
    bench_document(c, "fig3", include_str!("../../examples/fig3.pmo"));
    bench_document(c, "passes", &script_of_lines(5000));
}

criterion_group!(lsp, benches);
criterion_main!(lsp);
