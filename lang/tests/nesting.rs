//! Deep nesting of every bracket and block kind is a located E0214, never a
//! stack overflow: lex, parse, globals analysis, translation, highlighting
//! and rendering all run in a thread with Rust's default 2 MB stack (where
//! the REPL and embedders run), in a debug build.

use pmo_lang::parser::MAX_NESTING;

/// `(open, close)` around a core, per nesting kind.
const KINDS: &[(&str, &str, &str)] = &[
    ("parens", "(", ")"),
    ("brackets", "[", "]"),
    ("blocks", "{", "}"),
    ("maps", "#{a: ", "}"),
    ("points", "(1 mm, ", ")"),
    ("calls", "f(", ")"),
    ("paths", "path p { from (1 mm, 2 mm); ", "}"),
    ("settings", "card pcl832 { dda { ", "} }"),
    ("fn bodies", "fn f() { ", "}"),
    ("closures", "|x| { ", "}"),
    ("if blocks", "if true { ", "}"),
    ("move targets", "move (", ") cruise;"),
    ("speed laws", "line to (1 mm, 2 mm) speed |s| (", ");"),
];

fn nested(open: &str, close: &str, depth: usize) -> String {
    format!("{}1{}", open.repeat(depth), close.repeat(depth))
}

/// Everything lang does with a source, on a 2 MB stack.
fn all_of_lang(source: String) -> Vec<pmo_lang::Diagnostic> {
    std::thread::Builder::new()
        .stack_size(2 << 20)
        .spawn(move || {
            let _ = pmo_lang::highlight(&source);
            let diags = match pmo_lang::translate(&source) {
                Ok(t) => t.warnings,
                Err(d) => d,
            };
            let _ = pmo_lang::render(&diags, "deep.pmo", &source, false);
            let _ = pmo_lang::to_json(&diags, "deep.pmo", &source);
            diags
        })
        .unwrap()
        .join()
        .expect("lang overflowed its stack or panicked")
}

#[test]
fn far_too_deep_is_one_located_error_per_kind() {
    for &(name, open, close) in KINDS {
        let source = nested(open, close, 10_000);
        let diags = all_of_lang(source.clone());
        let deep: Vec<_> = diags.iter().filter(|d| d.code == "E0214").collect();
        assert!((1..=2).contains(&deep.len()), "{name}: {diags:?}");
        assert!(deep[0].help.is_some(), "{name}");
        let opener = deep[0].span.text(&source);
        assert!(
            ["(", "[", "{", "#{"].contains(&opener),
            "{name}: E0214 at `{opener}`"
        );
    }
}

#[test]
fn the_limit_itself_is_fine_and_one_more_is_not() {
    for &(name, open, close) in KINDS {
        // Some kinds add a level of their own (a block inside a settings
        // value), so the boundary is checked on plain groups only.
        if !matches!(name, "parens" | "brackets" | "blocks" | "maps") {
            continue;
        }
        let at_limit = all_of_lang(nested(open, close, MAX_NESTING));
        assert!(
            !at_limit.iter().any(|d| d.code == "E0214"),
            "{name}: {at_limit:?}"
        );
        let over = all_of_lang(nested(open, close, MAX_NESTING + 1));
        assert!(over.iter().any(|d| d.code == "E0214"), "{name}: {over:?}");
    }
}

#[test]
fn unclosed_deep_nesting_ends_too() {
    for &(name, open, _) in KINDS {
        // Every level is also unclosed (E0203), so E0214 may be among the
        // diagnostics past the cap, counted by E0215.
        let diags = all_of_lang(open.repeat(20_000));
        assert!(
            diags.iter().any(|d| matches!(d.code, "E0214" | "E0215")),
            "{name}"
        );
    }
}
