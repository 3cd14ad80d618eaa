//! `pmo lsp` takes whatever arrives: frames that are not JSON or not
//! JSON-RPC, requests before `initialize` or after `shutdown`, parameters of
//! the wrong shape, positions past the end, edits to documents never
//! opened, invalid UTF-8 in a document, and random bytes. It answers what
//! needs an answer and goes on; a final request is still served.

mod lsp_client;

use lsp_client::Client;
use serde_json::{Value, json};

fn error_code(v: &Value) -> i64 {
    v["error"]["code"]
        .as_i64()
        .unwrap_or_else(|| panic!("not an error: {v}"))
}

fn still_serving(c: &mut Client) {
    c.open("untitled:alive", 1, "let a = 300 mm;");
    let h = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": "untitled:alive" }, "position": { "line": 0, "character": 9 } }),
    );
    assert!(
        h["contents"]["value"].as_str().unwrap().contains("0.3 m"),
        "{h}"
    );
}

#[test]
fn out_of_order_and_malformed_messages() {
    let mut c = Client::start(&[]);
    // Before initialize: requests are refused, notifications dropped.
    let r = c.call("textDocument/hover", json!({}));
    assert_eq!(error_code(&r), -32002);
    c.notify("textDocument/didOpen", json!({ "nonsense": true }));
    // Not JSON, and JSON that is no message: errors with a null id.
    c.send_raw(b"Content-Length: 9\r\n\r\n{not json");
    let e = c.wait_for(|m| m["id"].is_null() && m.get("error").is_some());
    assert_eq!(error_code(&e), -32700);
    c.send(&json!({ "jsonrpc": "2.0", "hello": 1 }));
    let e = c.wait_for(|m| m["id"].is_null() && m.get("error").is_some());
    assert_eq!(error_code(&e), -32600);
    // A frame without Content-Length, then a valid initialize with bad params, then a good one.
    c.send_raw(b"X-Whatever: 1\r\n\r\n");
    let e = c.wait_for(|m| m["id"].is_null() && m.get("error").is_some());
    assert_eq!(error_code(&e), -32700);
    assert_eq!(
        error_code(&c.call("initialize", json!({ "capabilities": 7 }))),
        -32602
    );
    let init = c.request(
        "initialize",
        json!({ "capabilities": { "general": { "positionEncodings": ["utf-8", "utf-16"] } } }),
    );
    assert_eq!(init["capabilities"]["positionEncoding"], "utf-8");
    // A second initialize, an unknown method, wrong parameters.
    assert_eq!(
        error_code(&c.call("initialize", json!({ "capabilities": {} }))),
        -32600
    );
    assert_eq!(error_code(&c.call("pmo/unknown", json!({}))), -32601);
    assert_eq!(
        error_code(&c.call("textDocument/hover", json!({ "position": "here" }))),
        -32602
    );
    // Documents never opened, positions past the end, a response nobody asked for.
    c.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": "untitled:never", "version": 2 }, "contentChanges": [{ "text": "x" }] }),
    );
    let r = c.request(
        "textDocument/hover",
        json!({ "textDocument": { "uri": "untitled:never" }, "position": { "line": 0, "character": 0 } }),
    );
    assert_eq!(r, Value::Null);
    c.send(&json!({ "jsonrpc": "2.0", "id": 99, "result": null }));
    c.open("untitled:short", 1, "goto");
    for method in [
        "textDocument/hover",
        "textDocument/completion",
        "textDocument/definition",
    ] {
        let r = c.call(
            method,
            json!({ "textDocument": { "uri": "untitled:short" }, "position": { "line": 4_000_000_000u32, "character": 4_000_000_000u32 } }),
        );
        assert!(r.get("error").is_none(), "{method}: {r}");
    }
    // An edit whose range is past the end and reversed.
    c.notify(
        "textDocument/didChange",
        json!({ "textDocument": { "uri": "untitled:short", "version": 2 }, "contentChanges": [
            { "range": { "start": { "line": 9, "character": 9 }, "end": { "line": 0, "character": 2 } }, "text": "😀" }
        ] }),
    );
    let d = c.diagnostics("untitled:short", 2);
    assert!(!d.is_empty());
    still_serving(&mut c);
    // After shutdown requests are refused, and exit ends the server with 0.
    assert_eq!(c.request("shutdown", Value::Null), Value::Null);
    assert_eq!(error_code(&c.call("textDocument/hover", json!({}))), -32600);
    c.notify("exit", Value::Null);
    assert_eq!(c.wait().code(), Some(0));
}

#[test]
fn exit_without_shutdown_and_end_of_input() {
    let (mut c, _) = Client::initialized(&[]);
    c.notify("exit", Value::Null);
    assert_eq!(c.wait().code(), Some(1));
    let (c, _) = Client::initialized(&[]);
    assert_eq!(c.wait().code(), Some(1));
    // The input ends in the middle of a frame.
    let mut c = Client::start(&[]);
    c.send_raw(b"Content-Length: 500\r\n\r\n{\"jsonrpc\":");
    assert_eq!(c.wait().code(), Some(1));
}

#[test]
fn a_document_with_invalid_utf8_is_checked_with_replacement_characters() {
    let (mut c, _) = Client::initialized(&[]);
    let mut body = br#"{"jsonrpc":"2.0","method":"textDocument/didOpen","params":{"textDocument":{"uri":"untitled:bytes","languageId":"pmo","version":1,"text":"goto (300 mm, 300 mm);\nlet x = "#.to_vec();
    body.extend([0xff, 0xc3, 0x28]);
    body.extend(br#";"}}}"#);
    let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
    frame.extend(body);
    c.send_raw(&frame);
    let d = c.diagnostics("untitled:bytes", 1);
    assert!(!d.is_empty());
    assert_eq!(d[0]["range"]["start"]["line"], 1, "{d:?}");
    still_serving(&mut c);
    assert_eq!(c.shut_down().code(), Some(0));
}

#[test]
fn random_frames_never_stop_the_server() {
    let (mut c, _) = Client::initialized(&[]);
    // A fixed-seed generator: the same frames on every run.
    let mut seed: u64 = 0x9e37_79b9_7f4a_7c15;
    let mut next = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        seed
    };
    let pieces: &[&[u8]] = &[
        b"{",
        b"}",
        b"\"jsonrpc\":\"2.0\"",
        b",",
        b"\"id\":",
        b"1",
        b"null",
        b"\"method\":",
        b"\"textDocument/hover\"",
        b"\"textDocument/didOpen\"",
        b"\"params\":",
        b"[",
        b"]",
        b"\"text\":\"move\"",
        b"\xff",
        b"\"uri\":\"untitled:r\"",
        b"\"position\":{\"line\":0,\"character\":2}",
    ];
    for _ in 0..300 {
        let mut body: Vec<u8> = Vec::new();
        for _ in 0..(next() % 12) {
            body.extend(pieces[(next() % pieces.len() as u64) as usize]);
        }
        let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        frame.extend(body);
        c.send_raw(&frame);
    }
    still_serving(&mut c);
    assert_eq!(c.shut_down().code(), Some(0));
}
