//! The code blocks of `docs/language.md` run as tests, through the code path
//! of `pmo check` ([`pmo_runtime::compile::compile`]).
//!
//! Fences (documented at the top of the reference):
//! - ` ```pmo `: a whole script, compiles with no error (warnings allowed);
//! - ` ```pmo,error=E0xxx `: fails, and every error has code E0xxx; a
//!   ` ```text ` block right after it starts with the first diagnostic as
//!   `CODE line:column message`;
//! - ` ```pmo,warning=E0xxx `: compiles, warns with E0xxx and no other code;
//! - ` ```pmo,fragment `: compiled after the one ` ```pmo,prelude ` block;
//! - ` ```pmo,ignore `: not run.
//!
//! Also: every code of `pmo_lang::codes` has its section in the reference,
//! and the VS Code grammar parses and covers the examples' keywords.

use pmo_lang::line_col;
use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::engine::Limits;

const DOC: &str = "docs/language.md";

/// One fenced block: its info string's attributes, its text, the line it starts on.
#[derive(Debug)]
struct Block {
    attrs: Vec<String>,
    body: String,
    line: usize,
    /// The ```text block that directly follows, if any.
    output: Option<String>,
}

impl Block {
    fn has(&self, a: &str) -> bool {
        self.attrs.iter().any(|x| x == a)
    }

    fn value(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find_map(|a| a.strip_prefix(key)?.strip_prefix('='))
    }
}

/// Every fenced block of `text` whose language is `pmo`, with the following `text` block.
fn blocks(text: &str) -> Vec<Block> {
    let mut out: Vec<Block> = Vec::new();
    let mut lines = text.lines().enumerate().peekable();
    // Lines since the last pmo block ended that are not blank (a `text` block must follow directly).
    let mut gap = true;
    while let Some((n, line)) = lines.next() {
        let Some(info) = line.strip_prefix("```") else {
            if !line.trim().is_empty() {
                gap = true;
            }
            continue;
        };
        let info = info.trim().to_string();
        let mut body = String::new();
        for (_, l) in lines.by_ref() {
            if l.starts_with("```") {
                break;
            }
            body.push_str(l);
            body.push('\n');
        }
        let mut parts = info.split(',').map(|s| s.trim().to_string());
        match parts.next().as_deref() {
            Some("pmo") => {
                out.push(Block {
                    attrs: parts.collect(),
                    body,
                    line: n + 1,
                    output: None,
                });
                gap = false;
            }
            Some("text") if !gap => {
                if let Some(last) = out.last_mut() {
                    last.output = Some(body);
                }
                gap = true;
            }
            _ => gap = true,
        }
    }
    out
}

fn doc_text() -> String {
    std::fs::read_to_string(pmo_tests::root().join(DOC)).expect("docs/language.md")
}

fn options() -> CompileOptions {
    CompileOptions {
        // Smaller than the default so the endless loop ends fast in debug builds.
        limits: Some(Limits {
            max_operations: 1_000_000,
            ..Limits::default()
        }),
        ..Default::default()
    }
}

/// `CODE line:column message` of a diagnostic (the limit in E0902's message is the default's).
fn first_line(source: &str, d: &pmo_lang::Diagnostic) -> String {
    let (line, col) = line_col(source, d.span.start);
    let message = d.message.replace(
        &options().limits.unwrap().max_operations.to_string(),
        &Limits::default().max_operations.to_string(),
    );
    format!("{} {}:{} {}", d.code, line, col, message)
}

#[test]
fn reference_code_blocks_compile_as_annotated() {
    let text = doc_text();
    let all = blocks(&text);
    let preludes: Vec<&Block> = all.iter().filter(|b| b.has("prelude")).collect();
    assert_eq!(preludes.len(), 1, "exactly one ```pmo,prelude block");
    let prelude = &preludes[0].body;
    let options = options();
    let (mut valid, mut broken, mut warned, mut ignored) = (0, 0, 0, 0);
    let mut failures = Vec::new();
    for b in &all {
        if b.has("ignore") {
            ignored += 1;
            continue;
        }
        let source = if b.has("fragment") {
            format!("{prelude}{}", b.body)
        } else {
            b.body.clone()
        };
        let at = format!("{DOC}:{}", b.line);
        let result = std::panic::catch_unwind(|| compile(&source, &options));
        let Ok(result) = result else {
            failures.push(format!("{at}: panicked"));
            continue;
        };
        match (b.value("error"), b.value("warning"), result) {
            (Some(code), _, Err(failure)) => {
                let diags = failure.diagnostics;
                broken += 1;
                let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
                if errors.is_empty() || errors.iter().any(|d| d.code != code) {
                    let got: Vec<_> = diags.iter().map(|d| first_line(&source, d)).collect();
                    failures.push(format!("{at}: expected only {code}, got {got:?}"));
                    continue;
                }
                if let Some(out) = &b.output {
                    let want = out.lines().next().unwrap_or("");
                    let got = first_line(&source, errors[0]);
                    if b.has("fragment") {
                        // Lines of a fragment are not the lines of prelude + fragment.
                        let tail = |s: &str| s.split_once(' ').map(|x| x.1.to_string());
                        let msg = |s: &str| tail(&tail(s).unwrap_or_default());
                        if msg(want) != msg(&got) {
                            failures.push(format!("{at}: shown `{want}`, got `{got}`"));
                        }
                    } else if want != got {
                        failures.push(format!("{at}: shown `{want}`, got `{got}`"));
                    }
                }
            }
            (Some(code), _, Ok(_)) => {
                failures.push(format!("{at}: expected {code}, compiled"));
            }
            (None, warning, Err(failure)) => {
                let diags = failure.diagnostics;
                let got: Vec<_> = diags.iter().map(|d| first_line(&source, d)).collect();
                failures.push(format!("{at}: expected to compile, got {got:?}"));
                let _ = warning;
            }
            (None, Some(code), Ok(out)) => {
                warned += 1;
                if out.warnings.is_empty() || out.warnings.iter().any(|d| d.code != code) {
                    let got: Vec<_> = out.warnings.iter().map(|d| d.code).collect();
                    failures.push(format!("{at}: expected warning {code}, got {got:?}"));
                }
            }
            (None, None, Ok(_)) => valid += 1,
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    eprintln!("{DOC}: {valid} valid, {warned} warning, {broken} broken, {ignored} ignored blocks");
    assert!(valid >= 12, "only {valid} valid blocks");
    assert!(broken >= 50, "only {broken} broken blocks");
}

#[test]
fn every_error_code_has_a_section() {
    let text = doc_text();
    let tested: std::collections::HashSet<String> = blocks(&text)
        .iter()
        .filter_map(|b| b.value("error").or(b.value("warning")).map(String::from))
        .collect();
    let mut missing = Vec::new();
    for c in pmo_lang::codes::ALL {
        let heading = format!("### {} {}", c.code, c.name);
        if !text.contains(&heading) {
            missing.push(format!("no section `{heading}`"));
            continue;
        }
        // A code without an example must say why.
        if !tested.contains(c.code) {
            let section = text.split(&heading).nth(1).unwrap_or("");
            let section = section.split("\n### ").next().unwrap_or("");
            if !(section.contains("not raised") || section.contains("Not raised"))
                && c.code != "E0999"
            {
                missing.push(format!("{}: no example and no reason", c.code));
            }
        }
    }
    assert!(missing.is_empty(), "{}", missing.join("\n"));
}

mod grammar {
    use std::collections::BTreeSet;

    fn load(rel: &str) -> serde_json::Value {
        let path = pmo_tests::root().join(rel);
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{rel}: {e}"));
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("{rel} is not JSON: {e}"))
    }

    /// Every `match`/`begin`/`end` regex of the grammar, recursively.
    fn regexes(v: &serde_json::Value, out: &mut Vec<String>) {
        match v {
            serde_json::Value::Object(m) => {
                for (k, x) in m {
                    if matches!(k.as_str(), "match" | "begin" | "end")
                        && let Some(s) = x.as_str()
                    {
                        out.push(s.to_string());
                    }
                    regexes(x, out);
                }
            }
            serde_json::Value::Array(a) => a.iter().for_each(|x| regexes(x, out)),
            _ => {}
        }
    }

    /// The words of the `\b(?:a|b|c)\b` and `\b(a|b|c)\b` alternations in the
    /// grammar's regexes. (`lang/tests/grammar_words.rs` runs the grammar on
    /// every word in its place; this is the quick check.)
    fn words(patterns: &[String]) -> BTreeSet<String> {
        let mut out = BTreeSet::new();
        for p in patterns {
            let mut rest = p.as_str();
            while let Some(i) = rest.find('(') {
                rest = &rest[i + 1..];
                let body = rest.strip_prefix("?:").unwrap_or(rest);
                let end = body.find(')').unwrap_or(body.len());
                for w in body[..end].split('|') {
                    if !w.is_empty() && w.chars().all(|c| c.is_alphanumeric() || c == '_') {
                        out.insert(w.to_string());
                    }
                }
            }
        }
        out
    }

    #[test]
    fn vscode_extension_files_parse() {
        let pkg = load("editors/vscode/package.json");
        let lang = &pkg["contributes"]["languages"][0];
        assert_eq!(lang["id"], "pmo");
        assert!(
            lang["extensions"]
                .as_array()
                .is_some_and(|a| a.iter().any(|e| e == ".pmo"))
        );
        assert_eq!(pkg["contributes"]["grammars"][0]["scopeName"], "source.pmo");
        let conf = load("editors/vscode/language-configuration.json");
        assert_eq!(conf["comments"]["lineComment"], "//");
        let g = load("editors/vscode/syntaxes/pmo.tmLanguage.json");
        assert_eq!(g["scopeName"], "source.pmo");
        // Every `include: #name` names a repository entry.
        let repo = g["repository"].as_object().expect("repository");
        let text = g.to_string();
        for part in text.split("\"include\":\"#").skip(1) {
            let name = part.split('"').next().unwrap_or("");
            assert!(
                repo.contains_key(name),
                "include #{name} is not in the repository"
            );
        }
    }

    #[test]
    fn grammar_covers_the_motion_words_and_the_examples() {
        let g = load("editors/vscode/syntaxes/pmo.tmLanguage.json");
        let mut patterns = Vec::new();
        regexes(&g, &mut patterns);
        let covered = words(&patterns);
        // The words of the motion layer: statements, profiles, settings, arc shapes.
        let mut needed: BTreeSet<String> = [
            "robot", "card", "path", "from", "line", "arc", "to", "move", "goto", "wait", "home",
            "clamp", "radius", "center", "via", "cw", "ccw", "max",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        needed.extend(pmo_runtime::engine::PROFILES.iter().map(|s| s.to_string()));
        for b in pmo_lang::parser::settings::BLOCKS {
            needed.extend(b.words().iter().map(|s| s.to_string()));
            for g in b.groups {
                needed.extend(g.settings.iter().map(|s| s.name.to_string()));
            }
        }
        for u in pmo_stdlib::units::UNIT_NAMES {
            if u.chars().all(|c| c.is_ascii_alphanumeric()) {
                needed.insert(u.to_string());
            }
        }
        // Rhai keywords the examples use.
        for file in pmo_tests::pmo_files("examples") {
            let text = std::fs::read_to_string(&file).unwrap();
            for w in ["let", "fn", "for", "in", "if", "else", "return"] {
                if text.split(|c: char| !c.is_alphanumeric()).any(|x| x == w) {
                    needed.insert(w.to_string());
                }
            }
        }
        let missing: Vec<_> = needed.difference(&covered).collect();
        assert!(missing.is_empty(), "not in the grammar: {missing:?}");
    }
}
