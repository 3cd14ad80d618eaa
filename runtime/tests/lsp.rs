//! `pmo lsp` spoken to as an editor does: initialize, open a document with
//! an error, see the diagnostic at its range, fix it and see it cleared
//! (but for the warning `pmo check` gives too),
//! hover over a quantity, a path and a move, complete a setting, jump to a
//! path's definition, list the symbols, shut down cleanly. The figures the
//! hovers show are checked against an in-process compile of the same text.

mod lsp_client;

use lsp_client::{Client, at, range_of};
use pmo_runtime::compile::{CompileOptions, compile};
use serde_json::{Value, json};

const URI: &str = "file:///work/weld.pmo";

fn fig3() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fig3.pmo")).unwrap()
}

fn text_at(c: &mut Client, uri: &str, position: Value) -> Value {
    c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": uri }, "position": position }),
    )
}

fn hover_text(v: &Value) -> String {
    v["contents"]["value"]
        .as_str()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn an_editor_session_from_initialize_to_exit() {
    let good = fig3();
    let statement = "line to (450 mm, 350 mm)";
    let broken_statement = "line to (450 mm, 350)";
    let broken = good.replacen(statement, broken_statement, 1);

    let (mut c, init) = Client::initialized(&[]);
    let caps = &init["capabilities"];
    assert_eq!(caps["positionEncoding"], "utf-16");
    for cap in [
        "hoverProvider",
        "definitionProvider",
        "documentSymbolProvider",
    ] {
        assert_eq!(caps[cap], true, "{cap}: {caps}");
    }
    assert!(caps["completionProvider"].is_object());
    assert!(caps["semanticTokensProvider"]["legend"]["tokenTypes"].is_array());

    // An error: the diagnostic covers the statement, with its code and help.
    c.open(URI, 1, &broken);
    let d = c.diagnostics(URI, 1);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["range"], range_of(&broken, broken_statement, 0));
    assert_eq!(d[0]["code"], "E0505");
    assert_eq!(d[0]["severity"], 1);
    let message = d[0]["message"].as_str().unwrap();
    assert!(
        message.contains("must be a length") && message.contains("help:"),
        "{message}"
    );

    // Fixed by an incremental edit: the diagnostics are cleared.
    let unit_at = broken.find(broken_statement).unwrap() + broken_statement.len() - 1;
    let p = lsp_client::position(&broken, unit_at);
    c.notify(
        "textDocument/didChange",
        json!({
            "textDocument": { "uri": URI, "version": 2 },
            "contentChanges": [{ "range": { "start": p, "end": p }, "text": " mm" }],
        }),
    );
    // What is left is fig3's own warning, as `pmo check` gives it.
    let d = c.diagnostics(URI, 2);
    let codes: Vec<&str> = d.iter().map(|d| d["code"].as_str().unwrap()).collect();
    assert_eq!(codes, ["E0802"], "{d:?}");
    assert_eq!(d[0]["severity"], 2);
    assert_eq!(d[0]["range"], range_of(&good, "dda 15 ms", 0));

    // The same text compiled here: what the hovers must say.
    let reference = compile(&good, &CompileOptions::default()).unwrap();
    let weld = reference.facts.path("weld").unwrap();
    let cruise = reference
        .facts
        .motions
        .iter()
        .find(|m| m.record.profile.name() == "cruise")
        .unwrap();

    let h = text_at(&mut c, URI, at(&good, "250 mm", 0, 1));
    assert_eq!(hover_text(&h), "`250 mm` = **0.25 m** (length)");
    assert_eq!(h["range"], range_of(&good, "250 mm", 0));

    let h = hover_text(&text_at(&mut c, URI, at(&good, "move weld cruise", 0, 1)));
    assert!(
        h.contains(&format!("cruise: **{:.3} s**", cruise.record.duration_s)),
        "{h}"
    );
    assert!(
        h.contains(&format!("{} DDA cycles", cruise.record.cycles)),
        "{h}"
    );
    assert!(h.contains("peak joint velocity"), "{h}");

    let h = hover_text(&text_at(&mut c, URI, at(&good, "move weld cruise", 0, 6)));
    assert!(
        h.contains(&format!(
            "path `weld`: **{}",
            pmo_stdlib::units::fmt_number(weld.length_m * 1e3)
        )),
        "{h}"
    );
    assert!(
        h.contains(&format!(
            "{} segments, {} corners",
            weld.segments, weld.corners
        )),
        "{h}"
    );
    // fig3's arcs are tangent to its lines: no corner.
    assert_eq!((weld.segments, weld.corners), (4, 0));

    // Go to the path's definition from the move.
    let def = c.request(
        "textDocument/definition",
        json!({ "textDocument": { "uri": URI }, "position": at(&good, "move weld", 0, 6) }),
    );
    assert_eq!(def["uri"], URI);
    assert_eq!(def["range"]["start"], at(&good, "path weld", 0, 5));
    assert_eq!(def["range"]["end"], at(&good, "path weld", 0, 9));

    // The outline.
    let symbols = c.request(
        "textDocument/documentSymbol",
        json!({ "textDocument": { "uri": URI } }),
    );
    let names: Vec<&str> = symbols
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    for name in [
        "robot puma560",
        "card pcl832",
        "weld",
        "goto weld.start",
        "move weld cruise",
    ] {
        assert!(names.contains(&name), "{name} in {names:?}");
    }

    // Semantic tokens: five numbers per token, the first a motion keyword.
    let tokens = c.request(
        "textDocument/semanticTokens/full",
        json!({ "textDocument": { "uri": URI } }),
    );
    let data = tokens["data"].as_array().unwrap();
    assert!(data.len() > 100 && data.len() % 5 == 0);

    // Completion of a partial setting in a card axis and in a robot joint.
    let partial = "card pcl832 {\n    axis 2 { joint 2; ge";
    c.open("untitled:partial", 1, partial);
    let items = c.request(
        "textDocument/completion",
        json!({ "textDocument": { "uri": "untitled:partial" }, "position": lsp_client::position(partial, partial.len()) }),
    );
    let labels: Vec<&str> = items
        .as_array()
        .unwrap()
        .iter()
        .map(|i| i["label"].as_str().unwrap())
        .collect();
    assert!(labels.contains(&"gear"), "{labels:?}");
    assert!(
        !labels.contains(&"vmax") && !labels.contains(&"goto"),
        "{labels:?}"
    );
    let item = items
        .as_array()
        .unwrap()
        .iter()
        .find(|i| i["label"] == "gear")
        .unwrap();
    assert_eq!(
        item["textEdit"]["range"]["start"],
        lsp_client::position(partial, partial.len() - 2)
    );

    // Names defined above the cursor, and units after a number.
    let names_doc = "let pitch = 8 mm;\npath seam { from (0 mm, 400 mm); line to (pi";
    c.open("untitled:names", 1, names_doc);
    let items = c.request(
        "textDocument/completion",
        json!({ "textDocument": { "uri": "untitled:names" }, "position": lsp_client::position(names_doc, names_doc.len()) }),
    );
    assert!(
        items
            .as_array()
            .unwrap()
            .iter()
            .any(|i| i["label"] == "pitch" && i["kind"] == 6),
        "{items}"
    );

    assert_eq!(c.shut_down().code(), Some(0));
}

#[test]
fn closing_a_document_clears_its_diagnostics() {
    let (mut c, _) = Client::initialized(&[]);
    c.open("untitled:x", 7, "goto (300 mm, 300);");
    assert_eq!(c.diagnostics("untitled:x", 7).len(), 1);
    c.notify(
        "textDocument/didClose",
        json!({ "textDocument": { "uri": "untitled:x" } }),
    );
    let m = c.wait_for(|m| m["params"]["uri"] == "untitled:x" && m["params"]["version"].is_null());
    assert_eq!(m["params"]["diagnostics"], json!([]));
    assert_eq!(c.shut_down().code(), Some(0));
}

#[test]
fn a_check_made_stale_by_an_edit_is_stopped() {
    // No operation limit and a minute of time: only the interrupt ends version 1.
    let (mut c, _) = Client::initialized(&["--max-operations", "0", "--timeout", "60"]);
    c.open("untitled:loop", 1, "let i = 0;\nloop { i += 1; }");
    std::thread::sleep(std::time::Duration::from_millis(500));
    let started = std::time::Instant::now();
    c.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": "untitled:loop", "version": 2 }, "contentChanges": [{ "text": "goto (300 mm, 300);" }] }),
    );
    // The editor's requests are answered while a check runs.
    let h = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": "untitled:loop" }, "position": { "line": 0, "character": 7 } }),
    );
    assert!(hover_text(&h).contains("0.3 m"), "{h}");
    let d = c.diagnostics("untitled:loop", 2);
    assert_eq!(d.len(), 1);
    assert!(started.elapsed().as_secs() < 30, "{:?}", started.elapsed());
    assert!(
        !c.notifications.iter().any(|m| m["params"]["version"] == 1),
        "the stale check published: {:?}",
        c.notifications
    );
    assert_eq!(c.shut_down().code(), Some(0));
}
