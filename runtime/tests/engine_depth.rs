//! Rhai's own depth limits (call levels, expression depth) stop a deep script
//! with a located error before any stack is exhausted: on the main thread and
//! on a thread with a 2 MB stack (the REPL's and an embedder's case), in the
//! debug build the tests run.

use pmo_runtime::compile::{CompileOptions, compile};

/// Compiles `src` on a fresh thread with a `stack`-byte stack; the first code.
fn first_code_on(stack: usize, src: String) -> String {
    std::thread::Builder::new()
        .stack_size(stack)
        .spawn(move || match compile(&src, &CompileOptions::default()) {
            Ok(_) => "ok".to_string(),
            Err(f) => {
                let d = f.diagnostics;
                assert!(d[0].span.end <= src.len(), "{d:?}");
                d[0].code.to_string()
            }
        })
        .unwrap()
        .join()
        .unwrap()
}

const TWO_MB: usize = 2 << 20;

fn scripts() -> Vec<(&'static str, String)> {
    let nest = |open: &str, close: &str, n: usize| {
        format!("let x = {}1{};", open.repeat(n), close.repeat(n))
    };
    vec![
        (
            "endless recursion",
            "fn f(n) { f(n + 1) } f(0);".to_string(),
        ),
        (
            "recursion with a big frame",
            "fn f(n) { let a = [n, n, n]; let b = #{ x: a }; f(n + 1) + b.x[0] } f(0);".to_string(),
        ),
        (
            "mutual recursion",
            "fn a(n) { b(n + 1) } fn b(n) { a(n + 1) } a(0);".to_string(),
        ),
        (
            "recursion through a closure",
            "fn f(g, n) { g.call(g, n + 1) } let g = |h, n| f(h, n); f(g, 0);".to_string(),
        ),
        (
            "recursion in a method call",
            "fn f(n) { this.push(n); this.f(n + 1) } let a = []; a.f(0);".to_string(),
        ),
        ("deep parentheses", nest("(", ")", 200)),
        ("deep arrays", nest("[", "]", 200)),
        (
            "deep unary minus",
            format!("let x = {}1;", "-".repeat(2000)),
        ),
        (
            "deep binary chain",
            format!("let x = 1{};", " + 1".repeat(5000)),
        ),
        (
            "deep if-else",
            format!(
                "let x = {}1{};",
                "if true { ".repeat(200),
                " } else { 0 }".repeat(200)
            ),
        ),
        // The deepest stack the defaults allow: every call level inside an
        // expression near the function expression depth limit.
        (
            "recursion inside deep expressions",
            format!(
                "fn f(n) {{ {}f(n + 1){} }} f(0);",
                "1 + [".repeat(8),
                "][0]".repeat(8)
            ),
        ),
        (
            "deep function nesting",
            format!(
                "fn f(x) {{ {}x{} }} f(1);",
                "(".repeat(100),
                ")".repeat(100)
            ),
        ),
    ]
}

fn assert_all_stop(stack: usize) {
    for (what, src) in scripts() {
        let code = first_code_on(stack, src);
        assert!(code.starts_with('E'), "{what}: {code}");
        if what.contains("recursion") {
            assert_eq!(code, "E0903", "{what}");
        }
    }
}

#[test]
fn deep_scripts_stop_with_a_code_on_a_2_mb_thread() {
    assert_all_stop(TWO_MB);
}

#[test]
fn deep_scripts_stop_with_a_code_on_a_main_sized_thread() {
    assert_all_stop(8 << 20);
}
