//! Nesting right at lang's limit (64) through the whole compile, lang and
//! Rhai, in a thread with Rust's default 2 MB stack (where the REPL and
//! embedders run): a located error or success, never a stack overflow.

use pmo_runtime::compile::{CompileOptions, compile};

#[test]
fn nesting_at_the_limit_compiles_or_fails_located_on_a_2mb_stack() {
    let depth = pmo_lang::parser::MAX_NESTING;
    let cases = [
        ("(", ")"),
        ("[", "]"),
        ("{", "}"),
        ("#{a: ", "}"),
        ("if true { ", "}"),
        ("fn f() { ", "}"),
        ("(1 mm, ", ")"),
    ];
    for (open, close) in cases {
        let source = format!("let a = {}1{};", open.repeat(depth), close.repeat(depth));
        let result = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || match compile(&source, &CompileOptions::default()) {
                Ok(_) => Vec::new(),
                Err(f) => f.diagnostics.iter().map(|d| d.code).collect(),
            })
            .unwrap()
            .join();
        let codes = result.unwrap_or_else(|_| panic!("{open}: overflowed or panicked"));
        assert!(!codes.contains(&"E0999"), "{open}: {codes:?}");
    }
}
