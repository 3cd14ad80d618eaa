//! `pmo run PROGRAM`: a program `pmo compile` wrote, run without its script.
//! A file is a program when it starts with the binary magic, or when its
//! name ends in `.json` (the JSON `pmo compile` writes, `{summary, program}`,
//! or a bare program as the REPL's `:program FILE` saves it); anything else
//! is a script.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use pmo_stdlib::program::{BINARY_MAGIC, PulseProgram};

/// Whether `path` holds a compiled program rather than a script.
pub fn is_program(path: &Path) -> bool {
    if path.as_os_str() == "-" {
        return false;
    }
    let mut magic = [0u8; BINARY_MAGIC.len()];
    let binary = File::open(path)
        .and_then(|mut f| f.read_exact(&mut magic))
        .is_ok_and(|()| PulseProgram::is_binary(&magic));
    binary
        || path
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("json"))
}

/// Reads the program in `path`, streaming (the file's text is never held).
pub fn read(path: &Path) -> Result<PulseProgram, String> {
    let fail =
        |e: &dyn std::fmt::Display| format!("cannot read the program {}: {e}", path.display());
    let file = File::open(path).map_err(|e| fail(&e))?;
    let len = file.metadata().map_err(|e| fail(&e))?.len();
    let mut r = BufReader::with_capacity(1 << 16, file);
    let prefix = r.fill_buf().map_err(|e| fail(&e))?;
    if PulseProgram::is_binary(prefix) {
        return PulseProgram::read_binary(r, len).map_err(|e| fail(&e));
    }
    if first_key(prefix).is_some_and(|k| k == "summary" || k == "program") {
        #[derive(serde::Deserialize)]
        struct Compiled {
            program: PulseProgram,
        }
        serde_json::from_reader::<_, Compiled>(r).map(|c| c.program)
    } else {
        PulseProgram::read_json(r)
    }
    .map_err(|e| fail(&e))
}

/// The first key of the JSON object `text` starts, if it shows one.
fn first_key(text: &[u8]) -> Option<&str> {
    let text = &text[..text.len().min(256)];
    let text = match std::str::from_utf8(text) {
        Ok(t) => t,
        Err(e) => std::str::from_utf8(&text[..e.valid_up_to()]).ok()?,
    };
    let rest = text
        .trim_start()
        .strip_prefix('{')?
        .trim_start()
        .strip_prefix('"')?;
    rest.split('"').next()
}

#[cfg(test)]
mod tests {
    use super::first_key;

    #[test]
    fn the_first_key_tells_the_compile_output_from_a_bare_program() {
        assert_eq!(first_key(b"{\n  \"summary\": {"), Some("summary"));
        assert_eq!(first_key(b" { \"format\": 3"), Some("format"));
        assert_eq!(first_key(b"[1, 2]"), None);
    }
}
