//! `pmo check FILE [--json]`: everything `compile` does, nothing written.

use std::path::Path;

use super::{EXIT_SCRIPT, EXIT_USAGE, Output, display_name, read_source, render, show_printed};
use crate::compile::{CompileOptions, compile};
use crate::engine::Limits;

pub fn run(path: &Path, json: bool, limits: &Limits, out: &mut Output) -> i32 {
    let Some(source) = read_source(path, out) else {
        return EXIT_USAGE;
    };
    let (diags, code) = match compile(
        &source,
        &CompileOptions {
            limits: Some(*limits),
            ..CompileOptions::default()
        },
    ) {
        Ok(c) => {
            show_printed(&c.printed, out);
            (c.warnings, 0)
        }
        Err(f) => {
            show_printed(&f.printed, out);
            (f.diagnostics, EXIT_SCRIPT)
        }
    };
    let name = display_name(path);
    if json {
        out.stdout
            .push_str(&pmo_lang::diagnostic::to_json(&diags, &name, &source));
        out.stdout.push('\n');
    } else {
        render(&diags, path, &source, out);
        if code == 0 {
            out.stderr.push_str(&format!("{name}: ok\n"));
        }
    }
    code
}
