//! Script → pulse program: lang translates the `.pmo` text into Rhai, Rhai
//! compiles it (its parse errors mapped back through the source map), the
//! session runs it on the motion compiler, and the program is finished.

use pmo_lang::Diagnostic;
use pmo_stdlib::program::PulseProgram;
use serde::Serialize;

use crate::diagnostics;
use crate::engine::{Interrupt, Limits, PmoEngine};
use crate::facts::Facts;
use crate::session::{RunFailure, Session};

pub use crate::summary::{AxisSummary, DdaSummary, MoveSummary, Summary};

/// How to compile.
#[derive(Debug, Clone, Default)]
pub struct CompileOptions {
    /// Sandbox limits; `None`: the defaults.
    pub limits: Option<Limits>,
    /// Recorded in the program header (e.g. a hash of the source file).
    pub source_hash: Option<String>,
    /// Raised by another thread, it stops the compile with E0905 (an
    /// editor's check made stale by a newer edit).
    pub interrupt: Option<Interrupt>,
}

/// A compiled script.
#[derive(Debug, Clone)]
pub struct CompileOutput {
    /// The pulse program: every DDA cycle's pulse numbers per card axis, and the header.
    pub program: PulseProgram,
    /// Warnings (errors make [`compile`] fail), spans into the source.
    pub warnings: Vec<Diagnostic>,
    /// What the script printed (`print`, `debug`), line by line.
    pub printed: Vec<String>,
    /// The simulator's parameters with the card block's overrides.
    pub sim: crate::sim::SimParams,
    /// The card's I/O base address the script set (`base`), checked.
    pub base: u16,
    /// Which statement made each move, and the paths defined, spans into
    /// the source (what an editor shows on hover).
    pub facts: Facts,
}

/// Compiles `source` with a fresh engine (see [`compile_with`] to reuse one).
///
/// The whole text runs as one [`Session::run`]; the motion it commanded is
/// the [`CompileOutput::program`]. Errors come back as a [`RunFailure`] with
/// diagnostics (code, message, byte span into `source`, help).
///
/// ```rust
/// use pmo_runtime::compile::{CompileOptions, compile};
///
/// let out = compile("goto (300 mm, 300 mm);", &CompileOptions::default()).unwrap();
/// assert!(out.program.cycles() > 0);
///
/// let failure = compile("goto (300 mm, 300);", &CompileOptions::default()).unwrap_err();
/// assert!(!failure.diagnostics.is_empty());
/// ```
pub fn compile(source: &str, options: &CompileOptions) -> Result<CompileOutput, RunFailure> {
    compile_with(&PmoEngine::new(), source, options)
}

/// Why [`compile_file`] gave no program.
#[derive(Debug)]
pub enum FileError {
    /// The file could not be read.
    Read(std::io::Error),
    /// The script has errors: diagnostics with spans into the file's text.
    Script(RunFailure),
}

/// Compiles the script in the file at `path` (read as UTF-8, lossily: lang
/// reports the replacement characters), its hash in the program's header.
///
/// ```
/// use pmo_runtime::compile::{CompileOptions, FileError, compile_file};
/// use pmo_runtime::engine::PmoEngine;
///
/// let fig3 = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/fig3.pmo");
/// let out = compile_file(&PmoEngine::new(), fig3.as_ref(), &CompileOptions::default()).unwrap();
/// assert!(out.program.header.source_hash.is_some());
/// let missing = compile_file(&PmoEngine::new(), "no/such.pmo".as_ref(), &CompileOptions::default());
/// assert!(matches!(missing, Err(FileError::Read(_))));
/// ```
pub fn compile_file(
    engine: &PmoEngine,
    path: &std::path::Path,
    options: &CompileOptions,
) -> Result<CompileOutput, FileError> {
    let bytes = std::fs::read(path).map_err(FileError::Read)?;
    let source = String::from_utf8_lossy(&bytes);
    let options = CompileOptions {
        source_hash: Some(source_hash(&source)),
        ..options.clone()
    };
    compile_with(engine, &source, &options).map_err(FileError::Script)
}

/// Compiles `source` with the modules of `engine`.
pub fn compile_with(
    engine: &PmoEngine,
    source: &str,
    options: &CompileOptions,
) -> Result<CompileOutput, RunFailure> {
    let mut engine = engine.clone();
    if let Some(l) = options.limits {
        engine.limits = l;
    }
    if let Some(i) = &options.interrupt {
        engine.interrupt = i.clone();
    }
    let mut session = Session::new(&engine);
    let out = session.run(source)?;
    let facts = session.facts();
    let (sim, base) = {
        let s = session.state().lock();
        (s.sim.clone(), s.base)
    };
    let failure = |diagnostics| RunFailure {
        diagnostics,
        printed: out.printed.clone(),
        entry: out.entry,
    };
    let transcript = pmo_lang::Transcript::default();
    let first = source.chars().next().map_or(0, char::len_utf8);
    let mut program = session.finish().map_err(|e| {
        failure(vec![diagnostics::from_script_error(
            &e,
            &transcript,
            pmo_lang::Span::new(0, first),
        )])
    })?;
    program.header.source_hash = options.source_hash.clone();
    Ok(CompileOutput {
        program,
        warnings: out.warnings,
        printed: out.printed,
        sim,
        base,
        facts,
    })
}

/// A 64-bit FNV-1a hash of the source, hex: enough to tell programs apart.
pub fn source_hash(source: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in source.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// Streams the JSON `pmo compile` writes into `w` (buffered by the caller):
/// the summary alongside the program, its trajectory only `with_trajectory`.
pub fn write_program_json(
    w: impl std::io::Write,
    p: &PulseProgram,
    with_trajectory: bool,
) -> std::io::Result<()> {
    #[derive(Serialize)]
    struct Out<P> {
        summary: Summary,
        program: P,
    }
    let out = Out {
        summary: Summary::of(p),
        program: p.stored(with_trajectory),
    };
    pmo_stdlib::program::write_pretty_json(w, &out)
}
