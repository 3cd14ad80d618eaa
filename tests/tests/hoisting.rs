//! Hoisted quantities (docs/translation.md) across REPL entries: each entry
//! is translated alone, and the constants of one must not disturb another.

use pmo_runtime::engine::PmoEngine;
use pmo_runtime::session::Session;

#[test]
fn hoisted_constants_keep_their_meaning_across_entries() {
    let mut s = Session::new(&PmoEngine::new());
    s.run("fn pitch(n) { for i in 0..1 {} n * 8 mm }").unwrap();
    s.run("let total = 0 mm; for i in 0..3 { total += 8 mm; }")
        .unwrap();
    s.run("let t = 0 s; for i in 0..3 { t += 8 s; }").unwrap();
    let v = s.run("pitch(3) == total && t == 24 s").unwrap().value;
    assert!(v.as_bool().unwrap());
    // the same loop again: its constant is declared again, with the same value
    s.run("for i in 0..3 { total += 8 mm; }").unwrap();
    assert!(s.run("total == 48 mm").unwrap().value.as_bool().unwrap());
    let law = s
        .run("let law = |x| x * 2 mm; law.call(3) == 6 mm")
        .unwrap();
    assert!(law.value.as_bool().unwrap());
}
