//! `pmo compile FILE [-o OUT] [--format json|csv]`.

use std::path::Path;

use super::{EXIT_USAGE, Format, Output, compile_file};
use crate::compile::program_json;

pub fn run(path: &Path, output: Option<&Path>, format: Format, out: &mut Output) -> i32 {
    let (_, c) = match compile_file(path, out) {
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
        Some(o) => match std::fs::write(o, text) {
            Ok(()) => 0,
            Err(e) => {
                out.stderr
                    .push_str(&format!("error: cannot write {}: {e}\n", o.display()));
                EXIT_USAGE
            }
        },
    }
}
