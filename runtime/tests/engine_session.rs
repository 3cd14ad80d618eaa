//! A session keeps state between statements; a failed statement leaves it as it was.

use pmo_runtime::engine::PmoEngine;
use pmo_runtime::session::Session;

const SETUP: &str = "robot puma560 {
    joint 2 { vmax 0.5 rad/s; amax 1 rad/s^2; }
    joint 3 { vmax 0.5 rad/s; amax 1 rad/s^2; }
}";

#[test]
fn variables_functions_and_paths_persist() {
    let mut s = Session::new(&PmoEngine::new());
    s.run(SETUP).unwrap();
    s.run("let r = 250 mm;").unwrap();
    s.run("fn twice(x) { 2 * x }").unwrap();
    let v = s.run("twice(r) == 500 mm").unwrap().value;
    assert!(v.as_bool().unwrap());
    s.run("path p { from (300 mm, 300 mm); line to (300 mm + r, 300 mm); }")
        .unwrap();
    s.run("goto p.start;").unwrap();
    s.run("move p time_optimal;").unwrap();
    let cycles = s.program().unwrap().cycles();
    assert!(cycles > 0);
    // The robot is now at p.end: moving p again does not start where it is.
    let e = s.run("move p cruise;").unwrap_err().diagnostics;
    assert_eq!(e[0].code, "E0703");
    assert_eq!(s.program().unwrap().cycles(), cycles);
}

#[test]
fn a_failed_statement_leaves_the_session_as_it_was() {
    let mut s = Session::new(&PmoEngine::new());
    s.run("let a = 1; robot puma560 { elbow down; }").unwrap();
    let e = s
        .run("a = 5; robot puma560 { elbow up; } let b = a + 2 s;")
        .unwrap_err()
        .diagnostics;
    assert_eq!(e[0].code, "E0306");
    assert_eq!(s.run("a").unwrap().value.as_int().unwrap(), 1);
    assert!(s.run("b").is_err());
    let elbow = s.state().lock().robot.elbow;
    assert_eq!(
        elbow,
        pmo_stdlib::robot::Choice::Fixed(pmo_stdlib::kinematics::ElbowSide::Down)
    );
}

#[test]
fn the_sandbox_has_no_files() {
    let mut s = Session::new(&PmoEngine::new());
    let e = s.run(r#"import "std" as m;"#).unwrap_err().diagnostics;
    assert!(e[0].code == "E0907" || e[0].code == "E0901", "{e:?}");
}

#[test]
fn a_statement_that_moves_then_fails_leaves_no_cycles() {
    let mut s = Session::new(&PmoEngine::new());
    s.run("goto (400 mm, 300 mm);").unwrap();
    let before = s.program().unwrap();
    // The goto completes, then the unit error fails the statement.
    let e = s
        .run("goto (450 mm, 300 mm); let x = 1 mm + 1 s;")
        .unwrap_err()
        .diagnostics;
    assert_eq!(e[0].code, "E0306");
    let after = s.program().unwrap();
    assert_eq!(after.cycles(), before.cycles());
    assert_eq!(after.moves.len(), before.moves.len());
    // And the robot is still where the last successful statement left it.
    s.run("goto (400 mm, 300 mm);").unwrap();
    assert_eq!(s.program().unwrap().moves.last().unwrap().cycles, 0);
}

#[test]
fn retyping_a_let_replaces_the_variable_instead_of_adding_one() {
    // A REPL user types `let x = …;` again and again: the session keeps one x.
    let mut engine = PmoEngine::new();
    engine.limits.max_variables = 50;
    let mut s = Session::new(&engine);
    for i in 0..200 {
        s.run(&format!("let x = {i};")).unwrap();
    }
    assert_eq!(s.run("x").unwrap().value.as_int().unwrap(), 199);
    assert_eq!(s.names(), ["x"]);
}
