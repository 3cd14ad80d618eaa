//! Checks as you type: the whole compile `pmo check` does (script, inverse
//! kinematics, planning, card limits), on a thread of its own.
//!
//! Edits are debounced: a check starts once the document has been quiet for
//! [`DEBOUNCE`]. An edit to a document being checked raises that check's
//! [`Interrupt`], so the script stops at its next operation and the newer
//! text is checked instead; the editor's thread never waits for a check.
//! Diagnostics are published only for the version checked, and the facts
//! (moves, paths) are kept with that version for hover.

use std::collections::{BTreeMap, HashMap};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread;
use std::time::Duration;

use crossbeam_channel::{Receiver, RecvTimeoutError, Sender, unbounded};
use lsp_server::{Message, Notification};
use lsp_types::notification::{Notification as _, PublishDiagnostics};
use lsp_types::{
    DiagnosticRelatedInformation, DiagnosticSeverity, Location, NumberOrString,
    PublishDiagnosticsParams, Uri,
};
use pmo_lang::{Diagnostic, Severity};

use super::document::{Document, Encoding};
use super::transport::Outbox;
use crate::compile::{CompileOptions, compile};
use crate::engine::{Interrupt, Limits};
use crate::facts::Facts;

/// How long a document must be left alone before it is checked.
pub const DEBOUNCE: Duration = Duration::from_millis(150);

/// What the last finished check of a document found.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The document version checked.
    pub version: i32,
    /// Its moves and paths; empty when the check failed.
    pub facts: Facts,
}

enum Job {
    Check {
        uri: Uri,
        version: i32,
        text: String,
    },
    Close(Uri),
}

type Running = Arc<Mutex<Option<(Uri, Interrupt)>>>;
type Analyses = Arc<Mutex<HashMap<String, Arc<Analysis>>>>;

/// The checking thread and what it found.
pub struct Checker {
    jobs: Sender<Job>,
    running: Running,
    analyses: Analyses,
}

impl Checker {
    /// Starts the thread; it publishes diagnostics to `out` with positions in `enc`.
    pub fn start(out: Outbox, enc: Encoding, limits: Limits) -> Self {
        let (jobs, rx) = unbounded();
        let running = Running::default();
        let analyses = Analyses::default();
        let worker = Worker {
            out,
            enc,
            limits,
            running: running.clone(),
            analyses: analyses.clone(),
        };
        thread::Builder::new()
            .name("pmo-lsp-check".into())
            .spawn(move || worker.serve(&rx))
            .expect("the check thread starts");
        Checker {
            jobs,
            running,
            analyses,
        }
    }

    /// Asks for a check of `text`, version `version`; a check of an older
    /// version of the same document is stopped.
    pub fn submit(&self, uri: &Uri, version: i32, text: &str) {
        self.stop(uri);
        let _ = self.jobs.send(Job::Check {
            uri: uri.clone(),
            version,
            text: text.to_string(),
        });
    }

    /// Forgets `uri` and clears its diagnostics.
    pub fn close(&self, uri: &Uri) {
        self.stop(uri);
        let _ = self.jobs.send(Job::Close(uri.clone()));
    }

    fn stop(&self, uri: &Uri) {
        if let Some((u, i)) = lock(&self.running).as_ref()
            && u == uri
        {
            i.raise();
        }
    }

    /// The last finished check of `uri`, if it was of `version`.
    pub fn analysis(&self, uri: &Uri, version: i32) -> Option<Arc<Analysis>> {
        lock(&self.analyses)
            .get(uri.as_str())
            .filter(|a| a.version == version)
            .cloned()
    }
}

struct Worker {
    out: Outbox,
    enc: Encoding,
    limits: Limits,
    running: Running,
    analyses: Analyses,
}

impl Worker {
    fn serve(&self, rx: &Receiver<Job>) {
        let mut pending: BTreeMap<String, (Uri, i32, String)> = BTreeMap::new();
        loop {
            if pending.is_empty() {
                match rx.recv() {
                    Ok(job) => self.take(job, &mut pending),
                    Err(_) => return,
                }
            }
            // Quiet for DEBOUNCE: every edit typed meanwhile replaces the text.
            loop {
                match rx.recv_timeout(DEBOUNCE) {
                    Ok(job) => self.take(job, &mut pending),
                    Err(RecvTimeoutError::Timeout) => break,
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            }
            if let Some((_, (uri, version, text))) = pending.pop_first() {
                // A bug in a check costs that check, not the thread: later edits are checked.
                let checked = catch_unwind(AssertUnwindSafe(|| self.check(&uri, version, &text)));
                if checked.is_err() {
                    *lock(&self.running) = None;
                    let doc = Document::new(text, version);
                    let d = Diagnostic::new(
                        &pmo_lang::codes::INTERNAL,
                        pmo_lang::Span::new(0, 0),
                        &["the check failed inside pmo"],
                    );
                    self.publish(&uri, Some(version), vec![to_lsp(&d, &uri, &doc, self.enc)]);
                }
            }
        }
    }

    fn take(&self, job: Job, pending: &mut BTreeMap<String, (Uri, i32, String)>) {
        match job {
            Job::Check { uri, version, text } => {
                pending.insert(uri.as_str().to_string(), (uri, version, text));
            }
            Job::Close(uri) => {
                pending.remove(uri.as_str());
                lock(&self.analyses).remove(uri.as_str());
                self.publish(&uri, None, Vec::new());
            }
        }
    }

    fn check(&self, uri: &Uri, version: i32, text: &str) {
        let interrupt = Interrupt::default();
        *lock(&self.running) = Some((uri.clone(), interrupt.clone()));
        let options = CompileOptions {
            limits: Some(self.limits),
            interrupt: Some(interrupt.clone()),
            ..CompileOptions::default()
        };
        let (diagnostics, facts) = match compile(text, &options) {
            Ok(c) => (c.warnings, c.facts),
            Err(f) => (f.diagnostics, Facts::default()),
        };
        *lock(&self.running) = None;
        if interrupt.is_raised() {
            // A newer version is queued; this one's findings are stale.
            return;
        }
        let doc = Document::new(text.to_string(), version);
        let diagnostics = diagnostics
            .iter()
            .map(|d| to_lsp(d, uri, &doc, self.enc))
            .collect();
        lock(&self.analyses).insert(
            uri.as_str().to_string(),
            Arc::new(Analysis { version, facts }),
        );
        self.publish(uri, Some(version), diagnostics);
    }

    fn publish(&self, uri: &Uri, version: Option<i32>, diagnostics: Vec<lsp_types::Diagnostic>) {
        let params = PublishDiagnosticsParams {
            uri: uri.clone(),
            diagnostics,
            version,
        };
        self.out.send(Message::Notification(Notification::new(
            PublishDiagnostics::METHOD.to_string(),
            params,
        )));
    }
}

/// A pmo diagnostic as LSP's: the help after the message (editors show one
/// text), secondary labels as related information.
pub fn to_lsp(d: &Diagnostic, uri: &Uri, doc: &Document, enc: Encoding) -> lsp_types::Diagnostic {
    let mut message = d.message.clone();
    if let Some(h) = &d.help {
        message.push_str("\nhelp: ");
        message.push_str(h);
    }
    let related: Vec<DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .filter(|l| !l.message.is_empty())
        .map(|l| DiagnosticRelatedInformation {
            location: Location::new(uri.clone(), doc.range(l.span, enc)),
            message: l.message.clone(),
        })
        .collect();
    lsp_types::Diagnostic {
        range: doc.range(d.span, enc),
        severity: Some(match d.severity {
            Severity::Error => DiagnosticSeverity::ERROR,
            Severity::Warning => DiagnosticSeverity::WARNING,
        }),
        code: Some(NumberOrString::String(d.code.to_string())),
        source: Some("pmo".into()),
        message,
        related_information: (!related.is_empty()).then_some(related),
        ..lsp_types::Diagnostic::default()
    }
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}
