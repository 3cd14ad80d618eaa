//! Translation snapshots of the DESIGN §2 examples (and a few more), checked
//! against `tests/expected/NAME.rhai`; `BLESS=1 cargo test` rewrites them.
//! Every translation must also compile as Rhai.

mod common;

use std::path::PathBuf;

fn cases() -> Vec<PathBuf> {
    common::pmo_files("cases")
}

fn compile(rhai: &str) -> Result<(), String> {
    rhai::Engine::new_raw()
        .compile(rhai)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

#[test]
fn snapshots() {
    let bless = std::env::var_os("BLESS").is_some();
    let mut failures = Vec::new();
    for case in cases() {
        let source = std::fs::read_to_string(&case).unwrap();
        let t = pmo_lang::translate(&source).unwrap_or_else(|d| {
            panic!(
                "{}: {}",
                case.display(),
                pmo_lang::render::render(&d, "case", &source, false)
            )
        });
        let name = case.file_stem().unwrap().to_str().unwrap().to_string();
        let expected_path = case
            .parent()
            .unwrap()
            .parent()
            .unwrap()
            .join("expected")
            .join(format!("{name}.rhai"));
        if bless {
            std::fs::write(&expected_path, &t.rhai).unwrap();
        } else {
            let expected = std::fs::read_to_string(&expected_path).unwrap_or_default();
            if expected != t.rhai {
                failures.push(format!("{name}: translation differs:\n{}", t.rhai));
            }
        }
        if let Err(e) = compile(&t.rhai) {
            failures.push(format!(
                "{name}: generated Rhai does not compile: {e}\n{}",
                t.rhai
            ));
        }
        // plain tokens stay on their source line
        assert_eq!(
            t.rhai.lines().count(),
            source.lines().count(),
            "{name}: line count changed"
        );
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn source_map_points_back_at_user_tokens() {
    let source = "let a = 1;\nmove weld cruise;\nlet b = foo(300 mm);\n";
    let t = pmo_lang::translate(source).unwrap();
    // the generated line 3 is `let b = foo(__q(300.0, "mm"));`
    let line3 = t.rhai.lines().nth(2).unwrap();
    let col = line3.find("foo").unwrap() + 1;
    let span = t.map.user_span(3, col).unwrap();
    assert_eq!(span.text(source), "foo");
    let col = line3.find("__q").unwrap() + 1;
    assert_eq!(t.map.user_span(3, col).unwrap().text(source), "300 mm");
    // the move statement's span id
    assert_eq!(t.map.span(0).unwrap().text(source), "move weld cruise");
    let col = t.rhai.lines().nth(1).unwrap().find("__move").unwrap() + 1;
    assert_eq!(
        t.map.user_span(2, col).unwrap().text(source),
        "move weld cruise"
    );
}

#[test]
fn rhai_error_positions_map_back() {
    // a plain-code syntax error that lang leaves to Rhai
    let source = "let pitch = 8 mm;\nlet x = pitch + ;\n";
    let t = pmo_lang::translate(source).unwrap();
    let err = rhai::Engine::new_raw().compile(&t.rhai).unwrap_err();
    let pos = err.1;
    let span = t
        .map
        .user_span(pos.line().unwrap(), pos.position().unwrap())
        .unwrap();
    assert_eq!(pmo_lang::line_col(source, span.start).0, 2);
}

#[test]
fn outer_let_read_by_a_function_becomes_a_global_constant() {
    let source = "let pitch = 8;\nfn f(n) { n * pitch }\nlet y = f(2);\n";
    let t = pmo_lang::translate(source).unwrap();
    assert!(t.rhai.starts_with("const pitch = 8;"), "{}", t.rhai);
    assert!(t.rhai.contains("n * global::pitch"), "{}", t.rhai);
    let engine = rhai::Engine::new();
    let v: i64 = engine.eval(&format!("{}\ny", t.rhai)).unwrap();
    assert_eq!(v, 16);
}

#[test]
fn reassigned_outer_let_read_by_a_function_is_a_warning() {
    let source = "let pitch = 8;\npitch = 9;\nfn f(n) { n * pitch }\n";
    let t = pmo_lang::translate(source).unwrap();
    assert_eq!(t.warnings.len(), 1);
    assert_eq!(t.warnings[0].code, "E0403");
    assert!(t.rhai.starts_with("let pitch"));
}

#[test]
fn empty_file_is_valid() {
    let t = pmo_lang::translate("").unwrap();
    assert_eq!(t.rhai, "");
    assert!(t.map.spans.is_empty());
}

/// A Rhai syntax error in `source` mapped back: (line, column) in the user's text.
fn rhai_error_at(source: &str) -> (usize, usize) {
    let t = pmo_lang::translate(source).unwrap();
    let err = rhai::Engine::new_raw().compile(&t.rhai).unwrap_err();
    let (line, col) = (err.1.line().unwrap(), err.1.position().unwrap());
    assert!(
        line < 65535 && col < 65535,
        "Rhai position {line}:{col} saturated"
    );
    let span = t.map.user_span(line, col).unwrap();
    pmo_lang::line_col(source, span.start)
}

#[test]
fn rhai_positions_stay_unique_past_u16_columns() {
    let pad = " ".repeat(70_000);
    let source = format!("let a = 1;{pad}let b = 2;{pad}let x = a + ;\n");
    let semi = source.rfind(';').unwrap();
    assert_eq!(rhai_error_at(&source), pmo_lang::line_col(&source, semi));
}

#[test]
fn rhai_positions_stay_unique_past_u16_lines() {
    for lines in [65_534, 70_000, 140_000] {
        let source = "let a = 1; // one\n".repeat(lines) + "let x = a + ;\n";
        assert_eq!(rhai_error_at(&source).0, lines + 1, "{lines} lines");
    }
}

#[test]
fn quantities_in_loops_are_hoisted_once() {
    let source = "for i in 0..3 { wait 300 mm; wait 300 mm; }\nwait 300 mm;";
    let t = pmo_lang::translate(source).unwrap();
    assert_eq!(
        t.rhai.matches("= __q(300.0, \"mm\");").count(),
        1,
        "{}",
        t.rhai
    );
    assert_eq!(t.rhai.matches(", __q_").count(), 2, "{}", t.rhai);
    assert_eq!(t.rhai.lines().count(), 2);
    // function bodies keep their calls (a REPL calls them in later runs)
    let t = pmo_lang::translate("fn f() { for i in 0..2 { wait 300 mm; } }").unwrap();
    assert!(!t.rhai.contains("__q_"), "{}", t.rhai);
}

#[test]
fn a_byte_order_mark_is_skipped() {
    let t = pmo_lang::translate("\u{feff}wait 1 s;").unwrap();
    assert!(!t.rhai.contains('\u{feff}'));
    rhai::Engine::new_raw().compile(&t.rhai).unwrap();
    let source = "\u{feff}wait 1 sx;";
    let d = pmo_lang::translate(source).unwrap_err();
    assert_eq!(d[0].span.text(source), "sx");
    assert_eq!(pmo_lang::line_col(source, d[0].span.start), (1, 8));
}

#[test]
fn a_top_level_const_is_read_by_functions() {
    let source = "const PITCH = 8;\nfn f(n) { n * PITCH }\nlet y = f(2);\n";
    let t = pmo_lang::translate(source).unwrap();
    assert!(t.rhai.contains("n * global::PITCH"), "{}", t.rhai);
    let v: i64 = rhai::Engine::new().eval(&format!("{}\ny", t.rhai)).unwrap();
    assert_eq!(v, 16);
}
