//! Golden diagnostics: every `tests/errors/NAME.pmo` must fail with the
//! diagnostics pinned in `NAME.expected` (code, line:column, message, help).
//! `BLESS=1 cargo test -p pmo-tests --test errors` rewrites the expectations.

use std::time::{Duration, Instant};

use pmo_lang::line_col;
use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::engine::Limits;

fn golden(source: &str, diags: &[pmo_lang::Diagnostic]) -> String {
    let mut out = String::new();
    for d in diags {
        let (line, col) = line_col(source, d.span.start);
        out.push_str(&format!("{} {}:{} {}\n", d.code, line, col, d.message));
        if let Some(h) = &d.help {
            out.push_str(&format!("  help: {h}\n"));
        }
    }
    out
}

/// A `__name` in `text` that the user did not write in `source` (lang
/// rejects user names starting with `__`, quoting them, E0401).
fn generated_name(text: &str, source: &str) -> Option<String> {
    text.match_indices("__").find_map(|(i, _)| {
        let name: String = text[i..]
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        (!source.contains(&name)).then_some(name)
    })
}

/// Scripts whose errors come from Rhai looking at generated code: their
/// messages speak of statements, never of `__` functions, and say what
/// was found (each script has a stray `=`).
#[test]
fn rhai_errors_about_generated_code_name_no_generated_function() {
    let scripts = [
        "wait 1 s = 2;",
        "goto (1 mm, 2 mm) = 3;",
        "path p { from (1 mm, 2 mm) = 1; }",
        "robot puma560 { joint 2 { vmax 1 rad/s = 1; } }",
        "card pcl832 { axis 1 { gear 2 = 3; } }",
        "for i in 0..2 { wait 1 s = 1; }",
        "let f = |x| x; wait f(1) = 2;",
    ];
    let mut failures = Vec::new();
    for source in scripts {
        let Err(failure) = compile(source, &CompileOptions::default()) else {
            failures.push(format!("{source}: compiled"));
            continue;
        };
        for d in &failure.diagnostics {
            // Rhai's "expected `,`" says what it found instead
            if d.code == "E0201" && !d.message.ends_with("found `=`") {
                failures.push(format!("{source}: {}", d.message));
            }
            for text in std::iter::once(&d.message).chain(&d.help) {
                if let Some(name) = generated_name(text, source) {
                    failures.push(format!("{source}: {} names `{name}`: {text}", d.code));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn broken_scripts_give_pinned_diagnostics() {
    let bless = std::env::var_os("BLESS").is_some();
    let files = pmo_tests::pmo_files("tests/errors");
    assert!(files.len() >= 30, "only {} broken scripts", files.len());
    let options = CompileOptions {
        // Smaller than the default so the endless loop ends fast in debug builds.
        limits: Some(Limits {
            max_operations: 1_000_000,
            ..Limits::default()
        }),
        ..Default::default()
    };
    let mut failures = Vec::new();
    for file in files {
        let name = file.file_stem().unwrap().to_string_lossy().to_string();
        let source = String::from_utf8_lossy(&std::fs::read(&file).unwrap()).into_owned();
        let start = Instant::now();
        let result = std::panic::catch_unwind(|| compile(&source, &options));
        let elapsed = start.elapsed();
        let diags = match result {
            Err(_) => {
                failures.push(format!("{name}: panicked"));
                continue;
            }
            Ok(Ok(_)) => {
                failures.push(format!("{name}: compiled without error"));
                continue;
            }
            Ok(Err(f)) => f.diagnostics,
        };
        if elapsed > Duration::from_secs(20) {
            failures.push(format!("{name}: took {elapsed:?}"));
        }
        if !diags.iter().any(|d| d.is_error()) {
            failures.push(format!("{name}: no error diagnostic"));
        }
        let rendered = pmo_lang::render::render(&diags, &format!("{name}.pmo"), &source, false);
        let (line, col) = line_col(&source, diags[0].span.start);
        if !rendered.contains(&format!("{name}.pmo:{line}:{col}")) {
            failures.push(format!("{name}: rendering lacks {line}:{col}:\n{rendered}"));
        }
        for text in diags
            .iter()
            .flat_map(|d| std::iter::once(&d.message).chain(&d.help))
        {
            if let Some(name) = generated_name(text, &source) {
                failures.push(format!(
                    "{name}: a message names generated `{name}`: {text}"
                ));
            }
        }
        let got = golden(&source, &diags);
        let expected_path = file.with_extension("expected");
        if bless {
            std::fs::write(&expected_path, &got).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
        if expected != got {
            failures.push(format!("{name}: expected\n{expected}got\n{got}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
