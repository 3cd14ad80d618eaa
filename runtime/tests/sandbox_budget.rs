//! One budget per run, spent by everything the script causes: closures the
//! planner calls, callbacks of built-ins that swallow errors, and time.

use std::time::{Duration, Instant};

use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::engine::{Limits, PmoEngine};
use pmo_runtime::session::Session;

fn codes_with(src: &str, limits: Limits) -> Vec<String> {
    match compile(
        src,
        &CompileOptions {
            limits: Some(limits),
            ..Default::default()
        },
    ) {
        Ok(_) => vec![],
        Err(f) => {
            let d = f.diagnostics;
            for x in &d {
                assert!(x.span.end <= src.len().max(1), "{x:?}");
            }
            d.into_iter().map(|d| d.code.to_string()).collect()
        }
    }
}

fn small() -> Limits {
    Limits {
        max_operations: 200_000,
        ..Limits::default()
    }
}

const MOVE: &str = "path p { from (300 mm, 300 mm); line to (500 mm, 300 mm); }
goto p.start;
";

#[test]
fn callbacks_of_built_ins_spend_the_budget() {
    for src in [
        "let a = [3, 1, 2]; a.sort(|x, y| { loop {} });",
        "let a = [3, 1, 2]; a.sort(|x, y| { let n = 0; loop { n += 1; } });",
        "let a = [3, 1, 2, 2]; a.dedup(|x, y| { loop {} });",
        "let a = [3, 1, 2]; let b = a.map(|x| { loop {} });",
        "let a = [3, 1, 2]; a.retain(|x| { loop {} });",
        "let f = |x| { loop {} }; f.call(1);",
        "let a = [3, 1, 2]; a.sort(|x, y| { loop {} }); let ok = 1;",
    ] {
        assert_eq!(codes_with(src, small()), ["E0902"], "{src}");
    }
}

#[test]
fn a_sort_still_sorts() {
    let src = "let a = [3, 1, 2]; a.sort(|x, y| x - y); if a != [1, 2, 3] { throw \"unsorted\"; }
let b = [1, 1, 2, 2, 1]; b.dedup(|x, y| x == y); if b != [1, 2, 1] { throw \"not deduped\"; }";
    assert_eq!(codes_with(src, Limits::default()), Vec::<String>::new());
}

#[test]
fn a_speed_law_shares_the_run_s_budget() {
    // Each call is cheap (a few hundred operations), but the planner calls it
    // at every sample: together they exceed the budget.
    let src =
        format!("{MOVE}move p speed |s| {{ let x = 0; for i in 0..200 {{ x += 1; }} 40 mm/s }};");
    let t = Instant::now();
    assert_eq!(codes_with(&src, small()), ["E0902"]);
    assert!(t.elapsed() < Duration::from_secs(20));
}

#[test]
fn wall_clock_time_is_bounded() {
    let limits = Limits {
        max_operations: 0,
        timeout: Some(Duration::from_millis(300)),
        ..Limits::default()
    };
    for src in [
        "loop {}".to_string(),
        "let a = [5, 4, 3, 2, 1]; a.sort(|x, y| { loop {} });".to_string(),
        format!("{MOVE}move p speed |s| {{ loop {{}} }};"),
    ] {
        let t = Instant::now();
        assert_eq!(codes_with(&src, limits), ["E0909"], "{src}");
        assert!(t.elapsed() < Duration::from_secs(10), "{src}");
    }
}

#[test]
fn sleep_is_refused() {
    for src in [
        "sleep(100);",
        "sleep(0.5);",
        "let f = || sleep(100); f.call();",
    ] {
        assert_eq!(codes_with(src, Limits::default()), ["E0907"], "{src}");
    }
}

#[test]
fn one_built_in_call_cannot_allocate_without_bound() {
    for src in [
        "let a = []; a.pad(1000000000000000, 0);",
        "let a = []; a.pad(100000, [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11]);",
        "let s = \"\"; s.pad(1000000000000000, 'x');",
        "let s = \"\"; s.pad(2000000, \"abc\");",
        "let b = blob(1000000000000000);",
        "let b = blob(); b.pad(1000000000000000, 1);",
    ] {
        assert_eq!(codes_with(src, Limits::default()), ["E0904"], "{src}");
    }
}

#[test]
fn a_session_refills_the_budget_at_every_run() {
    let mut engine = PmoEngine::new();
    engine.limits.max_operations = 5_000;
    let mut s = Session::new(&engine);
    for _ in 0..5 {
        s.run("let n = 0; for i in 0..1000 { n += 1; }").unwrap();
    }
    let e = s
        .run("let n = 0; for i in 0..100000 { n += 1; }")
        .unwrap_err();
    assert_eq!(e.diagnostics[0].code, "E0902");
    s.run("let m = 1;").unwrap();
}
