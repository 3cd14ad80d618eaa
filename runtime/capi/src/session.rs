//! Sessions: compile whole scripts, or run statements one at a time.

use std::ffi::{CString, c_char};

use pmo_lang::Diagnostic;
use pmo_runtime::compile::{CompileOptions, compile_with, source_hash};
use pmo_runtime::engine::PmoEngine;
use pmo_runtime::session::Session;

use crate::boundary::{Failure, PmoStatus, guard, out, text};
use crate::handles::{self, Kind};
use crate::program::PmoProgram;

/// A script session and the diagnostics of its last call.
pub struct PmoSession {
    engine: PmoEngine,
    session: Session,
    /// The last call's diagnostics, the name and text their spans point into.
    last: (Vec<Diagnostic>, String, String),
    /// `last` as JSON, made when the host asks for it (most calls have none to show).
    diagnostics: Option<CString>,
    /// What the script printed in the last call, one line each.
    printed: CString,
}

impl PmoSession {
    /// Keeps `diagnostics` (spans into `source`, shown as `file`) as JSON for the host.
    fn keep(&mut self, diagnostics: &[Diagnostic], printed: &[String], file: &str, source: &str) {
        self.last = (diagnostics.to_vec(), file.to_string(), source.to_string());
        self.diagnostics = None;
        let lines: String = printed.iter().map(|l| format!("{l}\n")).collect();
        self.printed = CString::new(lines.replace('\0', " ")).unwrap_or_default();
    }

    fn compile(
        &mut self,
        source: &str,
        file: &str,
        result: *mut *mut PmoProgram,
    ) -> Result<(), Failure> {
        let result = out(result, "the program out-pointer")?;
        *result = std::ptr::null_mut();
        let options = CompileOptions {
            limits: Some(self.engine.limits),
            source_hash: Some(source_hash(source)),
            ..Default::default()
        };
        match compile_with(&self.engine, source, &options) {
            Ok(compiled) => {
                self.keep(&compiled.warnings, &compiled.printed, file, source);
                *result = handles::give(
                    PmoProgram::new(compiled.program, compiled.sim),
                    Kind::Program,
                );
                Ok(())
            }
            Err(failure) => {
                self.keep(&failure.diagnostics, &failure.printed, file, source);
                Err(script_error(&failure.diagnostics))
            }
        }
    }
}

/// A script failure: its status and the first error as the message.
fn script_error(diagnostics: &[Diagnostic]) -> Failure {
    let first = diagnostics
        .iter()
        .find(|d| d.is_error())
        .or(diagnostics.first());
    let message = first.map_or("the script has errors".to_string(), |d| {
        format!("error[{}]: {}", d.code, d.message)
    });
    Failure(PmoStatus::ScriptError, message)
}

/// A new session with the default robot, card and sandbox limits; NULL only
/// if pmo failed internally (see pmo_last_error()). Free it with pmo_session_free().
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_new() -> *mut PmoSession {
    let mut session = std::ptr::null_mut();
    guard(|| {
        let engine = PmoEngine::new();
        session = handles::give(
            PmoSession {
                session: Session::new(&engine),
                engine,
                last: (Vec::new(), String::new(), String::new()),
                diagnostics: None,
                printed: CString::default(),
            },
            Kind::Session,
        );
        Ok(())
    });
    session
}

/// Frees a session (NULL is ignored; a freed one is PMO_STATUS_INVALID_HANDLE).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_free(session: *mut PmoSession) -> PmoStatus {
    guard(|| handles::free(session, Kind::Session))
}

/// Compiles a whole script (UTF-8 text) into a program, independent of the
/// statements the session ran. PMO_STATUS_SCRIPT_ERROR: see pmo_session_diagnostics_json().
#[unsafe(no_mangle)]
pub extern "C" fn pmo_compile(
    session: *mut PmoSession,
    source: *const c_char,
    program: *mut *mut PmoProgram,
) -> PmoStatus {
    guard(|| {
        let s = handles::get_mut(session, Kind::Session)?;
        let source = text(source, "the script")?;
        s.compile(source, "<string>", program)
    })
}

/// Compiles the script in the file at `path` (UTF-8 path); PMO_STATUS_IO if it cannot be read.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_compile_file(
    session: *mut PmoSession,
    path: *const c_char,
    program: *mut *mut PmoProgram,
) -> PmoStatus {
    guard(|| {
        let s = handles::get_mut(session, Kind::Session)?;
        let path = text(path, "the path")?;
        let bytes = std::fs::read(path)
            .map_err(|e| Failure(PmoStatus::Io, format!("cannot read {path}: {e}")))?;
        s.compile(&String::from_utf8_lossy(&bytes), path, program)
    })
}

/// Runs statements in the session (variables, functions, paths and the
/// robot's pose carry over to the next call). PMO_STATUS_SCRIPT_ERROR leaves the
/// session as it was; see pmo_session_diagnostics_json().
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_run(
    session: *mut PmoSession,
    statements: *const c_char,
) -> PmoStatus {
    guard(|| {
        let s = handles::get_mut(session, Kind::Session)?;
        let source = text(statements, "the statements")?;
        match s.session.run(source) {
            Ok(output) => {
                let transcript = s.session.transcript().to_string();
                s.keep(&output.warnings, &output.printed, "<session>", &transcript);
                Ok(())
            }
            Err(failure) => {
                let transcript = s.session.transcript().to_string();
                s.keep(
                    &failure.diagnostics,
                    &failure.printed,
                    "<session>",
                    &transcript,
                );
                Err(script_error(&failure.diagnostics))
            }
        }
    })
}

/// The program of every motion the session's statements ran so far.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_program(
    session: *mut PmoSession,
    program: *mut *mut PmoProgram,
) -> PmoStatus {
    guard(|| {
        let s = handles::get_mut(session, Kind::Session)?;
        let result = out(program, "the program out-pointer")?;
        *result = std::ptr::null_mut();
        let p = s.session.program().map_err(|e| {
            Failure(
                PmoStatus::ScriptError,
                e.code
                    .message(&e.args.iter().map(String::as_str).collect::<Vec<_>>()),
            )
        })?;
        let sim = s.session.state().lock().sim.clone();
        *result = handles::give(PmoProgram::new(p, sim), Kind::Program);
        Ok(())
    })
}

/// What the script printed (`print`, `debug`) in the session's last compile
/// or run, one line each. Owned by the session; NULL for an invalid handle.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_printed(session: *const PmoSession) -> *const c_char {
    let mut text = std::ptr::null();
    guard(|| {
        text = handles::get(session, Kind::Session)?.printed.as_ptr();
        Ok(())
    });
    text
}

/// The diagnostics of the session's last compile or run (line and column
/// count from the session's transcript of every statement run), as a JSON array of
/// {code, severity, message, line, column, end_line, end_column, span, help, labels}.
/// Owned by the session; NULL for an invalid handle.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_session_diagnostics_json(session: *mut PmoSession) -> *const c_char {
    let mut json = std::ptr::null();
    guard(|| {
        let s = handles::get_mut(session, Kind::Session)?;
        let text = s.diagnostics.get_or_insert_with(|| {
            let (diagnostics, file, source) = &s.last;
            CString::new(pmo_lang::to_json(diagnostics, file, source)).unwrap_or_default()
        });
        json = text.as_ptr();
        Ok(())
    });
    json
}
