//! A session's transcript: diagnostics of any run point into the text of
//! the run that holds the failing code, and printed lines come back.

use pmo_runtime::engine::{PmoEngine, printed};
use pmo_runtime::session::Session;

#[test]
fn an_error_in_an_earlier_function_points_into_its_entry() {
    let mut s = Session::new(&PmoEngine::new());
    let first = s.run("let a = 1;\n").unwrap().entry;
    let def = s
        .run("fn f() {\n    goto (5000 mm, 0 mm);\n}\n")
        .unwrap()
        .entry;
    assert_eq!(first.end, def.start);
    let f = s.run("f();").unwrap_err();
    let d = &f.diagnostics[0];
    assert_eq!(d.code, "E0601", "{d:?}");
    assert!(def.start <= d.span.start && d.span.end <= def.end, "{d:?}");
    assert_eq!(d.span.text(s.transcript()), "goto (5000 mm, 0 mm)");
    assert_eq!(&s.transcript()[f.entry.start..f.entry.end], "f();");
    assert_eq!(s.entry_at(d.span.start).map(|(i, _)| i), Some(1));
    assert_eq!(s.entries().len(), 3);
}

#[test]
fn a_rhai_position_inside_an_earlier_function_maps_through_its_entry() {
    let mut s = Session::new(&PmoEngine::new());
    let def = s
        .run("// units\nfn g(x) {\n    let y = x + 1 s;\n    y\n}\n")
        .unwrap()
        .entry;
    s.run("let pad = 0;\n").unwrap();
    let f = s.run("g(1 mm);").unwrap_err();
    let d = &f.diagnostics[0];
    assert_eq!(d.code, "E0306", "{d:?}");
    assert!(def.start <= d.span.start && d.span.end <= def.end, "{d:?}");
    assert!(
        d.span.text(s.transcript()).contains('+') || d.span.text(s.transcript()).contains("1 s"),
        "{:?}",
        d.span.text(s.transcript())
    );
}

#[test]
fn a_failed_run_stays_in_the_transcript_and_its_definitions_do_not() {
    let mut s = Session::new(&PmoEngine::new());
    let f = s.run("fn h() { 1 } wait 5 msec;").unwrap_err();
    assert_eq!(f.diagnostics[0].span.text(s.transcript()), "msec");
    assert!(s.run("h()").is_err());
    let ok = s.run("wait 1 ms;").unwrap();
    assert_eq!(ok.entry.start, "fn h() { 1 } wait 5 msec;h()".len());
}

#[test]
fn printed_lines_come_back_even_on_failure() {
    let mut s = Session::new(&PmoEngine::new());
    let out = s.run(r#"print("a\nb"); debug(1 mm); 7"#).unwrap();
    assert_eq!(out.printed[..2], ["a", "b"]);
    assert!(
        out.printed[2].starts_with(printed::DEBUG_PREFIX),
        "{:?}",
        out.printed
    );
    let f = s
        .run(r#"print("before"); let x = 1 mm + 1 s;"#)
        .unwrap_err();
    assert_eq!(f.printed, ["before"]);
    let lines = match s.run(r#"for i in 0..5000 { print(`line ${i}`); }"#) {
        Ok(out) => out.printed,
        Err(f) => f.printed,
    };
    assert_eq!(lines.len(), printed::MAX_LINES + 1);
    assert!(lines.last().unwrap().starts_with("[output cut"));
}
