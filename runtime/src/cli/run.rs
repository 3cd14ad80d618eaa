//! `pmo run FILE`: compile and print the summary (DESIGN.md §5).
//!
//! Execution on the simulator comes next; it goes here, after the compile,
//! so that nothing that failed a check is ever executed.

use std::path::Path;

use super::{Output, compile_file};
use crate::compile::Summary;

pub fn run(path: &Path, out: &mut Output) -> i32 {
    let (_, c) = match compile_file(path, out) {
        Ok(c) => c,
        Err(code) => return code,
    };
    out.stdout
        .push_str(&format!("{}: compiled\n", path.display()));
    out.stdout.push_str(&Summary::of(&c.program).to_text());
    out.stdout
        .push_str("nothing was executed: simulator execution is not wired into `pmo run` yet\n");
    0
}
