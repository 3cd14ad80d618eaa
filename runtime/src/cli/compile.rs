//! `pmo compile FILE [-o OUT] [--format json|csv|binary] [--trajectory]`.
//!
//! The output is streamed, never built whole in memory: into a temporary
//! file renamed over OUT once complete ([`files::write_atomically`]), never
//! onto the script itself, or through a buffer to standard output.

use std::io::{self, IsTerminal, Write};
use std::path::Path;

use super::{EXIT_USAGE, Format, Output, compile_file, files};
use crate::compile::write_program_json;
use crate::engine::Limits;
use pmo_stdlib::program::PulseProgram;

/// What `pmo compile` writes besides the program's pulses.
#[derive(Debug, Clone, Copy)]
pub struct CompileFlags {
    pub format: Format,
    /// Write the planned state of every cycle (JSON and binary; the CSV has
    /// its angle columns always).
    pub trajectory: bool,
}

pub fn run(
    path: &Path,
    output: Option<&Path>,
    flags: CompileFlags,
    limits: &Limits,
    out: &mut Output,
) -> i32 {
    if let Some(o) = output
        && files::same_file(path, o)
    {
        out.stderr.push_str(&format!(
            "error: {} is the script itself; choose another output file\n",
            o.display()
        ));
        return EXIT_USAGE;
    }
    if output.is_none()
        && flags.format == Format::Binary
        && out.direct
        && io::stdout().is_terminal()
    {
        out.stderr.push_str(
            "error: a binary program is not for a terminal; use -o FILE or redirect it\n",
        );
        return EXIT_USAGE;
    }
    let (_, c) = match compile_file(path, limits, out) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let mut program = c.program;
    // Not written: its memory (most of a long program's) is given back on
    // another thread while the program is written (4 ms of a 10⁶-cycle
    // program's, serially).
    // Where no thread can be started, it goes here, at once.
    let unwritten = (!flags.trajectory && flags.format != Format::Csv).then(|| {
        let start = program.trajectory[0];
        let spent = std::mem::replace(&mut program.trajectory, vec![start]);
        std::thread::Builder::new().spawn(move || drop(spent)).ok()
    });
    let write = |w: &mut dyn Write| write_program(w, &program, flags);
    let code = match output {
        None => match out.stream_stdout(write) {
            Ok(()) => 0,
            Err(e) if e.kind() == io::ErrorKind::BrokenPipe => 0,
            Err(e) => {
                out.stderr
                    .push_str(&format!("error: cannot write the standard output: {e}\n"));
                EXIT_USAGE
            }
        },
        Some(o) => match files::write_atomically(o, write) {
            Ok(()) => 0,
            Err(e) => {
                out.stderr
                    .push_str(&format!("error: cannot write {}: {e}\n", o.display()));
                EXIT_USAGE
            }
        },
    };
    if let Some(freeing) = unwritten.flatten() {
        let _ = freeing.join();
    }
    code
}

/// Writes the program in `flags.format`. Through a buffer of its own: the
/// serialisers make a write per token, each a call through `w`'s vtable
/// otherwise (the buffer hands its 64 KiB on in one write).
fn write_program(w: &mut dyn Write, program: &PulseProgram, flags: CompileFlags) -> io::Result<()> {
    let mut w = io::BufWriter::with_capacity(1 << 16, w);
    match flags.format {
        Format::Json => {
            write_program_json(&mut w, program, flags.trajectory)?;
            w.write_all(b"\n")?;
        }
        Format::Csv => program.write_csv(&mut w)?,
        Format::Binary => program.write_binary(&mut w, flags.trajectory)?,
    }
    w.flush()
}
