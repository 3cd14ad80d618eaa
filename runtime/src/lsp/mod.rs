//! `pmo lsp`: a language server over stdio, on lsp-server's message types
//! and lsp-types (see docs/editors.md).
//!
//! One thread reads frames ([`transport`]), the main thread answers
//! requests from the open documents (hover, completion, symbols,
//! definitions, semantic tokens: each a pass over one document's text), and
//! the check thread ([`check`]) compiles each document as `pmo check` does
//! and publishes the diagnostics. Nothing a client sends stops the server
//! but `exit`: a malformed frame gets a JSON-RPC error, a request before
//! `initialize` or after `shutdown` an error response, a request whose
//! handler fails an internal error, and the next message is read.

mod check;
mod completion;
mod document;
mod hover;
mod semantic;
mod symbols;
mod transport;

use std::collections::HashMap;
use std::io::{BufRead, Write};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crossbeam_channel::Receiver;
use lsp_server::{ErrorCode, Message, Notification, Request, Response, ResponseError};
use lsp_types::notification::{
    DidChangeTextDocument, DidCloseTextDocument, DidOpenTextDocument, Notification as _,
};
use lsp_types::request::{
    Completion, DocumentSymbolRequest, GotoDefinition, HoverRequest, Request as _,
    SemanticTokensFullRequest,
};
use lsp_types::{
    CompletionOptions, CompletionParams, CompletionResponse, DidChangeTextDocumentParams,
    DidCloseTextDocumentParams, DidOpenTextDocumentParams, DocumentSymbolParams,
    DocumentSymbolResponse, GotoDefinitionParams, GotoDefinitionResponse, Hover, HoverContents,
    HoverParams, HoverProviderCapability, InitializeParams, InitializeResult, MarkupContent,
    MarkupKind, OneOf, PositionEncodingKind, SemanticTokens, SemanticTokensFullOptions,
    SemanticTokensOptions, SemanticTokensParams, SemanticTokensServerCapabilities,
    ServerCapabilities, ServerInfo, TextDocumentPositionParams, TextDocumentSyncCapability,
    TextDocumentSyncKind, Uri,
};
use serde::de::DeserializeOwned;
use serde_json::Value;

use self::check::Checker;
use self::document::{Document, Encoding};
use self::transport::{Incoming, Outbox};
use crate::engine::{Limits, PmoEngine};
use crate::repl::Words;

pub use self::check::DEBOUNCE;
pub use self::transport::MAX_BODY;

/// Serves the client that writes to `input` and reads `output` (`pmo lsp`:
/// stdin and stdout); checks run under `limits`. The exit code: 0 after
/// `shutdown` then `exit`, 1 otherwise, as LSP asks.
pub fn serve(
    input: impl BufRead + Send + 'static,
    output: impl Write + Send + 'static,
    limits: Limits,
) -> i32 {
    let rx = transport::reader(input);
    let out = Outbox::new(output);
    let Some(enc) = initialize(&rx, &out) else {
        return 1;
    };
    let mut server = Server {
        checker: Checker::start(out.clone(), enc, limits),
        out,
        enc,
        docs: HashMap::new(),
        words: Words::new(&PmoEngine::new()),
    };
    server.run(&rx)
}

/// Waits for `initialize` and answers it; `None` if the input ended or
/// `exit` came first. Requests before it get "server not initialized".
fn initialize(rx: &Receiver<Incoming>, out: &Outbox) -> Option<Encoding> {
    for incoming in rx {
        let request = match incoming {
            Incoming::Malformed { code, why } => {
                out.send_error(code, &why);
                continue;
            }
            Incoming::Message(Message::Request(r)) => r,
            Incoming::Message(Message::Notification(n)) if n.method == "exit" => return None,
            Incoming::Message(_) => continue,
        };
        if request.method != "initialize" {
            out.send(Message::Response(error(
                request.id,
                ErrorCode::ServerNotInitialized,
                "the server is not initialized: send `initialize` first",
            )));
            continue;
        }
        let params: InitializeParams = match serde_json::from_value(request.params) {
            Ok(p) => p,
            Err(e) => {
                out.send(Message::Response(error(
                    request.id,
                    ErrorCode::InvalidParams,
                    &format!("invalid initialize parameters: {e}"),
                )));
                continue;
            }
        };
        let utf8 = params
            .capabilities
            .general
            .and_then(|g| g.position_encodings)
            .is_some_and(|e| e.contains(&PositionEncodingKind::UTF8));
        let enc = if utf8 {
            Encoding::Utf8
        } else {
            Encoding::Utf16
        };
        let result = InitializeResult {
            capabilities: capabilities(enc),
            server_info: Some(ServerInfo {
                name: "pmo".into(),
                version: Some(env!("CARGO_PKG_VERSION").into()),
            }),
        };
        out.send(Message::Response(Response::new_ok(request.id, result)));
        return Some(enc);
    }
    None
}

fn capabilities(enc: Encoding) -> ServerCapabilities {
    ServerCapabilities {
        position_encoding: Some(match enc {
            Encoding::Utf8 => PositionEncodingKind::UTF8,
            Encoding::Utf16 => PositionEncodingKind::UTF16,
        }),
        text_document_sync: Some(TextDocumentSyncCapability::Kind(
            TextDocumentSyncKind::INCREMENTAL,
        )),
        hover_provider: Some(HoverProviderCapability::Simple(true)),
        completion_provider: Some(CompletionOptions::default()),
        definition_provider: Some(OneOf::Left(true)),
        document_symbol_provider: Some(OneOf::Left(true)),
        semantic_tokens_provider: Some(SemanticTokensServerCapabilities::SemanticTokensOptions(
            SemanticTokensOptions {
                legend: semantic::legend(),
                full: Some(SemanticTokensFullOptions::Bool(true)),
                range: None,
                ..SemanticTokensOptions::default()
            },
        )),
        ..ServerCapabilities::default()
    }
}

struct Server {
    out: Outbox,
    enc: Encoding,
    /// Open documents by URI.
    docs: HashMap<String, Document>,
    checker: Checker,
    words: Words,
}

impl Server {
    fn run(&mut self, rx: &Receiver<Incoming>) -> i32 {
        let mut shut_down = false;
        for incoming in rx {
            match incoming {
                Incoming::Malformed { code, why } => self.out.send_error(code, &why),
                Incoming::Message(Message::Request(r)) => {
                    let response = if shut_down {
                        error(
                            r.id,
                            ErrorCode::InvalidRequest,
                            "the server is shutting down",
                        )
                    } else if r.method == "shutdown" {
                        shut_down = true;
                        Response::new_ok(r.id, Value::Null)
                    } else if r.method == "initialize" {
                        error(
                            r.id,
                            ErrorCode::InvalidRequest,
                            "the server is already initialized",
                        )
                    } else {
                        let id = r.id.clone();
                        match catch_unwind(AssertUnwindSafe(|| self.request(r))) {
                            Ok(Ok(result)) => {
                                self.out.send_result(&id, &result);
                                continue;
                            }
                            Ok(Err(e)) => Response {
                                id,
                                response_result: Err(e),
                            },
                            Err(_) => error(
                                id,
                                ErrorCode::InternalError,
                                "the request failed inside pmo (a bug; please report it)",
                            ),
                        }
                    };
                    self.out.send(Message::Response(response));
                }
                Incoming::Message(Message::Notification(n)) => {
                    if n.method == "exit" {
                        return if shut_down { 0 } else { 1 };
                    }
                    if !shut_down {
                        // A notification has no answer: one the server cannot use is dropped.
                        let _ = catch_unwind(AssertUnwindSafe(|| self.notify(n)));
                    }
                }
                // The server sends no requests, so there is nothing to match a response to.
                Incoming::Message(Message::Response(_)) => {}
            }
        }
        1
    }

    /// The result of request `r`, as JSON text.
    fn request(&mut self, r: Request) -> Result<String, ResponseError> {
        let enc = self.enc;
        match r.method.as_str() {
            HoverRequest::METHOD => {
                let p: HoverParams = params(r.params)?;
                let Some((uri, doc, offset)) = self.at(&p.text_document_position_params) else {
                    return Ok("null".into());
                };
                let analysis = self.checker.analysis(&uri, doc.version);
                let hover = hover::hover(
                    &doc.text,
                    doc.tokens(),
                    offset,
                    analysis.as_ref().map(|a| &a.facts),
                )
                .map(|(text, span)| Hover {
                    contents: HoverContents::Markup(MarkupContent {
                        kind: MarkupKind::Markdown,
                        value: text,
                    }),
                    range: Some(doc.range(span, enc)),
                });
                to_json(hover)
            }
            Completion::METHOD => {
                let p: CompletionParams = params(r.params)?;
                let Some((_, doc, offset)) = self.at(&p.text_document_position) else {
                    return Ok("null".into());
                };
                let items = completion::complete(&self.words, doc, offset, enc);
                to_json(CompletionResponse::Array(items))
            }
            GotoDefinition::METHOD => {
                let p: GotoDefinitionParams = params(r.params)?;
                let Some((uri, doc, offset)) = self.at(&p.text_document_position_params) else {
                    return Ok("null".into());
                };
                to_json(
                    symbols::goto_definition(&uri, doc, offset, enc)
                        .map(GotoDefinitionResponse::Scalar),
                )
            }
            DocumentSymbolRequest::METHOD => {
                let p: DocumentSymbolParams = params(r.params)?;
                let Some(doc) = self.docs.get(p.text_document.uri.as_str()) else {
                    return Ok("null".into());
                };
                to_json(DocumentSymbolResponse::Nested(symbols::document_symbols(
                    doc, enc,
                )))
            }
            SemanticTokensFullRequest::METHOD => {
                let p: SemanticTokensParams = params(r.params)?;
                let Some(doc) = self.docs.get(p.text_document.uri.as_str()) else {
                    return Ok("null".into());
                };
                to_json(SemanticTokens {
                    result_id: None,
                    data: semantic::tokens(doc, enc),
                })
            }
            other => Err(ResponseError {
                code: ErrorCode::MethodNotFound as i32,
                message: format!("pmo lsp does not answer `{other}`"),
                data: None,
            }),
        }
    }

    /// The document and byte offset a request points at.
    fn at(&self, p: &TextDocumentPositionParams) -> Option<(Uri, &Document, usize)> {
        let doc = self.docs.get(p.text_document.uri.as_str())?;
        let offset = doc.offset(p.position, self.enc);
        Some((p.text_document.uri.clone(), doc, offset))
    }

    fn notify(&mut self, n: Notification) {
        match n.method.as_str() {
            DidOpenTextDocument::METHOD => {
                let Ok(p) = params::<DidOpenTextDocumentParams>(n.params) else {
                    return;
                };
                let d = p.text_document;
                self.checker.submit(&d.uri, d.version, &d.text);
                self.docs
                    .insert(d.uri.as_str().to_string(), Document::new(d.text, d.version));
            }
            DidChangeTextDocument::METHOD => {
                let Ok(p) = params::<DidChangeTextDocumentParams>(n.params) else {
                    return;
                };
                let uri = p.text_document.uri;
                let Some(doc) = self.docs.get_mut(uri.as_str()) else {
                    return;
                };
                for change in p.content_changes {
                    doc.apply(change, self.enc);
                }
                doc.version = p.text_document.version;
                self.checker.submit(&uri, doc.version, &doc.text);
            }
            DidCloseTextDocument::METHOD => {
                let Ok(p) = params::<DidCloseTextDocumentParams>(n.params) else {
                    return;
                };
                self.docs.remove(p.text_document.uri.as_str());
                self.checker.close(&p.text_document.uri);
            }
            _ => {}
        }
    }
}

fn params<P: DeserializeOwned>(v: Value) -> Result<P, ResponseError> {
    serde_json::from_value(v).map_err(|e| ResponseError {
        code: ErrorCode::InvalidParams as i32,
        message: format!("invalid parameters: {e}"),
        data: None,
    })
}

fn to_json(v: impl serde::Serialize) -> Result<String, ResponseError> {
    serde_json::to_string(&v).map_err(|e| ResponseError {
        code: ErrorCode::InternalError as i32,
        message: e.to_string(),
        data: None,
    })
}

fn error(id: lsp_server::RequestId, code: ErrorCode, message: &str) -> Response {
    Response::new_err(id, code as i32, message.to_string())
}
