//! `pmo compile FILE [-o OUT] [--format json|csv]`.
//!
//! The output is written atomically ([`files::write_atomically`]) and never
//! onto the script itself.

use std::path::Path;

use super::{EXIT_USAGE, Format, Output, compile_file, files};
use crate::compile::program_json;
use crate::engine::Limits;

pub fn run(
    path: &Path,
    output: Option<&Path>,
    format: Format,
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
    let (_, c) = match compile_file(path, limits, out) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let text = match format {
        Format::Json => program_json(&c.program),
        Format::Csv => c.program.to_csv(),
    };
    match output {
        None => {
            out.stdout.push_str(&text);
            if !text.ends_with('\n') {
                out.stdout.push('\n');
            }
            0
        }
        Some(o) => match files::write_atomically(o, text.as_bytes()) {
            Ok(()) => 0,
            Err(e) => {
                out.stderr
                    .push_str(&format!("error: cannot write {}: {e}\n", o.display()));
                EXIT_USAGE
            }
        },
    }
}
