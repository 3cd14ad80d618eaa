//! Broken inputs as annotated source files (`tests/errors/*.pmo`): header
//! comments `// expect: CODE LINE:COL MESSAGE` pin every diagnostic, in
//! order; `// expect: ok` says the file translates (and compiles as Rhai);
//! `// expect: rhai LINE` says lang accepts it and Rhai's syntax error maps
//! back to that line. The rendered report of each file is a snapshot in
//! `tests/expected/errors/NAME.txt` (`BLESS=1` rewrites).

mod common;

use std::path::{Path, PathBuf};

enum Expect {
    Ok,
    Rhai(usize),
    Diags(Vec<String>),
}

fn expectations(source: &str) -> Expect {
    let lines: Vec<&str> = source
        .lines()
        .filter_map(|l| l.strip_prefix("// expect: "))
        .collect();
    match lines.as_slice() {
        ["ok"] => Expect::Ok,
        [r] if r.starts_with("rhai ") => Expect::Rhai(r[5..].trim().parse().unwrap()),
        _ => Expect::Diags(lines.iter().map(|s| s.to_string()).collect()),
    }
}

fn files() -> Vec<PathBuf> {
    common::pmo_files("errors")
}

#[test]
fn error_files() {
    let bless = std::env::var_os("BLESS").is_some();
    let snap_dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/expected/errors");
    std::fs::create_dir_all(&snap_dir).unwrap();
    let mut failures = Vec::new();
    let files = files();
    assert!(files.len() >= 15);
    for file in files {
        let name = file.file_stem().unwrap().to_str().unwrap().to_string();
        let source = std::fs::read_to_string(&file).unwrap();
        let result = pmo_lang::translate(&source);
        let diags = match &result {
            Ok(t) => t.warnings.clone(),
            Err(d) => d.clone(),
        };
        let actual: Vec<String> = diags
            .iter()
            .map(|d| {
                let (l, c) = pmo_lang::line_col(&source, d.span.start);
                format!("{} {l}:{c} {}", d.code, d.message)
            })
            .collect();
        match expectations(&source) {
            Expect::Ok => match &result {
                Ok(t) if t.warnings.is_empty() => {
                    if let Err(e) = rhai::Engine::new_raw().compile(&t.rhai) {
                        failures.push(format!("{name}: Rhai rejects the translation: {e}"));
                    }
                }
                _ => failures.push(format!("{name}: expected ok, got {actual:#?}")),
            },
            Expect::Rhai(line) => match &result {
                Ok(t) => match rhai::Engine::new_raw().compile(&t.rhai) {
                    Ok(_) => failures.push(format!("{name}: Rhai accepted it")),
                    Err(e) => {
                        let span = t
                            .map
                            .user_span(e.1.line().unwrap(), e.1.position().unwrap_or(1))
                            .unwrap();
                        let got = pmo_lang::line_col(&source, span.start).0;
                        if got != line {
                            failures.push(format!(
                                "{name}: Rhai error maps to line {got}, expected {line}"
                            ));
                        }
                    }
                },
                Err(_) => failures.push(format!("{name}: lang rejected it: {actual:#?}")),
            },
            Expect::Diags(expected) => {
                if expected != actual {
                    failures.push(format!(
                        "{name}:\n  expected {expected:#?}\n  actual   {actual:#?}"
                    ));
                }
                for d in &diags {
                    let s = d.span;
                    assert!(
                        s.start <= s.end && s.end <= source.len(),
                        "{name}: span out of input"
                    );
                    assert!(source.is_char_boundary(s.start) && source.is_char_boundary(s.end));
                    assert!(
                        d.help.is_some() || d.code == "E0210",
                        "{name}: {} has no help",
                        d.code
                    );
                }
            }
        }
        let rendered = pmo_lang::render::render(&diags, &format!("{name}.pmo"), &source, false);
        let snap = snap_dir.join(format!("{name}.txt"));
        if bless {
            std::fs::write(&snap, &rendered).unwrap();
        } else if std::fs::read_to_string(&snap).unwrap_or_default() != rendered {
            failures.push(format!("{name}: rendered report differs:\n{rendered}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
