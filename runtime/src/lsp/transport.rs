//! LSP's framing over a byte stream (`Content-Length: N\r\n\r\n` then N bytes
//! of JSON), read leniently: the server lives as long as the editor, so a
//! malformed frame is answered with a JSON-RPC error and the next frame is
//! read, where lsp-server's own stdio reader ends the connection (and would
//! allocate whatever a `Content-Length` claims).

use std::io::{BufRead, Read, Write};
use std::sync::{Arc, Mutex};
use std::thread;

use crossbeam_channel::{Receiver, Sender, unbounded};
use lsp_server::Message;
use serde_json::{Value, json};

/// The largest message body read; larger ones are skipped with an error.
/// A 5000-line script is about 200 KB, as JSON with its escapes under 1 MB.
pub const MAX_BODY: usize = 64 << 20;

/// The longest header line read.
const MAX_HEADER: u64 = 8 << 10;

/// What the reader got: a message, or why a frame was refused.
#[derive(Debug)]
pub enum Incoming {
    Message(Message),
    /// A frame that is not a JSON-RPC message; answered with this error.
    Malformed {
        code: i32,
        why: String,
    },
}

/// Where responses and notifications go: one writer shared by the server's
/// threads, each message written whole.
#[derive(Clone)]
pub struct Outbox(Arc<Mutex<Box<dyn Write + Send>>>);

impl Outbox {
    pub fn new(w: impl Write + Send + 'static) -> Self {
        Outbox(Arc::new(Mutex::new(Box::new(w))))
    }

    /// Writes `message`; a closed output (the editor went away) is ignored,
    /// the reader sees the end of input next.
    pub fn send(&self, message: Message) {
        // Serialised once, straight to text (a large outline is 0.4 MB of
        // JSON: building it as a `Value` tree first cost several times more).
        let text = serde_json::to_string(&message).unwrap_or_default();
        match text.strip_prefix('{') {
            Some(rest) => self.write_text(&format!("{{\"jsonrpc\":\"2.0\",{rest}")),
            None => self.send_error(
                lsp_server::ErrorCode::InternalError as i32,
                "a message could not be written",
            ),
        }
    }

    /// A successful response to request `id` whose result is the JSON text
    /// `result` (serialised by the handler, never built as a `Value` tree).
    pub fn send_result(&self, id: &lsp_server::RequestId, result: &str) {
        let id = serde_json::to_string(id).unwrap_or_else(|_| "null".into());
        self.write_text(&format!(
            "{{\"jsonrpc\":\"2.0\",\"id\":{id},\"result\":{result}}}"
        ));
    }

    /// A JSON-RPC error with a null id: the answer to a frame whose id could not be read.
    pub fn send_error(&self, code: i32, why: &str) {
        self.write_value(&json!({
            "jsonrpc": "2.0",
            "id": null,
            "error": { "code": code, "message": why },
        }));
    }

    fn write_value(&self, v: &Value) {
        self.write_text(&v.to_string());
    }

    fn write_text(&self, text: &str) {
        let mut w = self.0.lock().unwrap_or_else(|p| p.into_inner());
        let _ = write!(w, "Content-Length: {}\r\n\r\n{text}", text.len()).and_then(|_| w.flush());
    }
}

/// Reads frames from `input` on a thread of its own until the end of input.
pub fn reader(input: impl BufRead + Send + 'static) -> Receiver<Incoming> {
    let (tx, rx) = unbounded();
    thread::Builder::new()
        .name("pmo-lsp-reader".into())
        .spawn(move || read_all(input, &tx))
        .expect("the reader thread starts");
    rx
}

fn read_all(mut input: impl BufRead, tx: &Sender<Incoming>) {
    loop {
        let incoming = match read_frame(&mut input) {
            Frame::End => return,
            Frame::Body(body) => parse(&body),
            Frame::Bad(why) => Incoming::Malformed {
                code: lsp_server::ErrorCode::ParseError as i32,
                why,
            },
        };
        if tx.send(incoming).is_err() {
            return;
        }
    }
}

enum Frame {
    Body(Vec<u8>),
    Bad(String),
    End,
}

/// One frame: headers up to an empty line, then the body.
fn read_frame(input: &mut impl BufRead) -> Frame {
    let mut length: Option<Result<usize, String>> = None;
    let mut any = false;
    loop {
        let mut line = Vec::new();
        match input.by_ref().take(MAX_HEADER).read_until(b'\n', &mut line) {
            Ok(0) | Err(_) => return Frame::End,
            Ok(_) => {}
        }
        if !line.ends_with(b"\n") {
            // A header longer than any real one: skip to its end.
            let mut rest = Vec::new();
            if input.read_until(b'\n', &mut rest).unwrap_or(0) == 0 {
                return Frame::End;
            }
            return Frame::Bad("a header line longer than 8 KiB".into());
        }
        let text = String::from_utf8_lossy(&line);
        let text = text.trim_end_matches(['\r', '\n']);
        if text.is_empty() {
            if !any {
                continue;
            }
            break;
        }
        any = true;
        if let Some((name, value)) = text.split_once(':')
            && name.trim().eq_ignore_ascii_case("content-length")
        {
            length = Some(
                value
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| format!("Content-Length `{}` is not a byte count", value.trim())),
            );
        }
    }
    let n = match length {
        None => return Frame::Bad("a message without a Content-Length header".into()),
        Some(Err(why)) => return Frame::Bad(why),
        Some(Ok(n)) => n,
    };
    if n > MAX_BODY {
        let skipped = std::io::copy(&mut input.by_ref().take(n as u64), &mut std::io::sink());
        return match skipped {
            Ok(k) if k == n as u64 => Frame::Bad(format!(
                "a message of {n} bytes, more than the {} MB a message may have",
                MAX_BODY >> 20
            )),
            _ => Frame::End,
        };
    }
    let mut body = vec![0; n];
    match input.read_exact(&mut body) {
        Ok(()) => Frame::Body(body),
        Err(_) => Frame::End,
    }
}

/// A body as a message. Invalid UTF-8 inside becomes U+FFFD (a document's
/// text then holds the replacement characters, which the checker reports,
/// as `pmo check` does for a file).
fn parse(body: &[u8]) -> Incoming {
    let text = String::from_utf8_lossy(body);
    let value: Value = match serde_json::from_str(&text) {
        Ok(v) => v,
        Err(e) => {
            return Incoming::Malformed {
                code: lsp_server::ErrorCode::ParseError as i32,
                why: format!("the message is not JSON: {e}"),
            };
        }
    };
    match serde_json::from_value::<Message>(value) {
        Ok(m) => Incoming::Message(m),
        Err(e) => Incoming::Malformed {
            code: lsp_server::ErrorCode::InvalidRequest as i32,
            why: format!("the message is not a JSON-RPC request, response or notification: {e}"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frames(input: &[u8]) -> Vec<Incoming> {
        let rx = reader(std::io::Cursor::new(input.to_vec()));
        rx.iter().collect()
    }

    fn frame(body: &str) -> Vec<u8> {
        format!("Content-Length: {}\r\n\r\n{body}", body.len()).into_bytes()
    }

    #[test]
    fn reads_messages_and_survives_malformed_frames() {
        let mut input = frame(r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#);
        input.extend(frame("{not json"));
        input.extend(b"Content-Type: x\r\n\r\n");
        input.extend(b"Content-Length: lots\r\n\r\n");
        input.extend(frame(r#"{"jsonrpc":"2.0","what":1}"#));
        input.extend(b"Content-Length: 70000000\r\n\r\n");
        input.extend(vec![b'x'; 70_000_000]);
        input.extend(frame(r#"{"jsonrpc":"2.0","id":1,"method":"shutdown"}"#));
        let got = frames(&input);
        let kinds: Vec<String> = got
            .iter()
            .map(|i| match i {
                Incoming::Message(Message::Request(r)) => format!("request {}", r.method),
                Incoming::Message(Message::Notification(n)) => format!("notification {}", n.method),
                Incoming::Message(Message::Response(_)) => "response".into(),
                Incoming::Malformed { code, .. } => format!("malformed {code}"),
            })
            .collect();
        assert_eq!(
            kinds,
            [
                "notification initialized",
                "malformed -32700",
                "malformed -32700",
                "malformed -32700",
                "malformed -32600",
                "malformed -32700",
                "request shutdown"
            ]
        );
    }

    #[test]
    fn invalid_utf8_becomes_replacement_characters() {
        let mut body = br#"{"jsonrpc":"2.0","method":"x","params":{"text":"a"#.to_vec();
        body.extend([0xff, 0xfe]);
        body.extend(br#"b"}}"#);
        let mut input = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        input.extend(body);
        match &frames(&input)[..] {
            [Incoming::Message(Message::Notification(n))] => {
                assert_eq!(n.params["text"], "a\u{fffd}\u{fffd}b");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_truncated_stream_ends_without_a_message() {
        assert!(frames(b"Content-Length: 100\r\n\r\n{\"jsonrpc\"").is_empty());
        assert!(frames(b"Content-Le").is_empty());
        assert!(frames(&vec![b'a'; 20_000]).len() <= 1);
    }
}
