//! The REPL's values at hand (`here`, `joints`), relative moves (`goto by`,
//! `line by`) and the assignment form of settings, in a session.

use pmo_runtime::engine::PmoEngine;
use pmo_runtime::session::Session;

fn session() -> Session {
    Session::new(&PmoEngine::new())
}

/// `expr` evaluated as a float.
fn num(s: &mut Session, expr: &str) -> f64 {
    let v = s
        .run(expr)
        .unwrap_or_else(|f| panic!("{expr}: {:?}", f.diagnostics))
        .value;
    v.as_float().unwrap_or_else(|_| panic!("{expr}: {v:?}"))
}

#[test]
fn here_and_joints_follow_the_robot() {
    let mut s = session();
    let home = s.state().lock().robot.home;
    assert!((num(&mut s, r#"joints.y.value_in("rad")"#) - home[1]).abs() < 1e-12);
    // Reading them before any move does not start the motion compiler.
    assert!(s.state().lock().compiler.is_none());
    s.run("goto here;").unwrap();
    s.run("goto (400 mm, 300 mm);").unwrap();
    assert!((num(&mut s, r#"here.y.value_in("mm")"#) - 400.0).abs() < 1e-6);
    assert!((num(&mut s, r#"here.z.value_in("mm")"#) - 300.0).abs() < 1e-6);
    let shown = s.run("`${here}`").unwrap().value.to_string();
    assert!(
        shown.starts_with('(') && shown.matches(',').count() == 1,
        "{shown}"
    );
    s.run("let start = joints; goto (450 mm, 300 mm); goto start;")
        .unwrap();
    assert!((num(&mut s, r#"here.y.value_in("mm")"#) - 400.0).abs() < 1e-6);
    // A function reads them too, in a later run.
    s.run(r#"fn y_mm() { here.y.value_in("mm") }"#).unwrap();
    s.run("goto (420 mm, 300 mm);").unwrap();
    assert!((num(&mut s, "y_mm()") - 420.0).abs() < 1e-6);
}

#[test]
fn relative_moves() {
    let mut s = session();
    s.run("goto (400 mm, 300 mm);").unwrap();
    let q2 = num(&mut s, r#"joints.y.value_in("deg")"#);
    s.run("goto by (0 deg, 5 deg, 0 deg);").unwrap();
    assert!((num(&mut s, r#"joints.y.value_in("deg")"#) - q2 - 5.0).abs() < 1e-9);
    s.run("goto by (0 deg, -5 deg, 0 deg);").unwrap();
    s.run("goto by (10 mm, 0 mm);").unwrap();
    assert!((num(&mut s, r#"here.y.value_in("mm")"#) - 410.0).abs() < 1e-6);
    s.run("line by (0 mm, 10 mm) speed 5 mm/s;").unwrap();
    assert!((num(&mut s, r#"here.z.value_in("mm")"#) - 310.0).abs() < 1e-6);
    s.run("path sq { from here; line by (10 mm, 0 mm); line by (0 mm, -10 mm); }")
        .unwrap();
    s.run("move sq time_optimal;").unwrap();
    assert!((num(&mut s, r#"here.y.value_in("mm")"#) - 420.0).abs() < 1e-6);
    assert!((num(&mut s, r#"here.z.value_in("mm")"#) - 300.0).abs() < 1e-6);
}

#[test]
fn relative_move_errors_point_at_the_statement() {
    let mut s = session();
    let f = s.run("wait 1 ms;\ngoto by (0 deg, 5 deg);").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0906", "{:?}", f.diagnostics);
    assert_eq!(
        f.diagnostics[0].span.text(s.transcript()),
        "goto by (0 deg, 5 deg)"
    );
    let f = s.run("goto by 3;").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0906");
    let f = s.run("path p { line by (1 mm, 0 mm); }").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0504");
    let f = s.run("goto by (5000 mm, 0 mm);").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0601");
}

#[test]
fn assignments_set_what_blocks_set() {
    let mut s = session();
    s.run("card.axis(2).gain = 10; robot.joint(2).vmax = 30 deg/s; robot.elbow = down;")
        .unwrap();
    let out = s.run("card.dda = 10 ms;").unwrap();
    assert_eq!(out.warnings[0].code, "E0802");
    assert_eq!(
        out.warnings[0].span.text(s.transcript()),
        "card.dda = 10 ms"
    );
    let st = s.state().lock();
    let gain = st.card.axes.iter().find(|a| a.axis == 2).unwrap().gain;
    assert_eq!(gain, 10);
    assert!((st.robot.limits.vmax[1] - 30f64.to_radians()).abs() < 1e-12);
    assert!((st.card.requested_period - 0.010).abs() < 1e-12);
    drop(st);
    let f = s.run("card.axis(2).gain = 64;").unwrap_err();
    assert_eq!(
        f.diagnostics[0].span.text(s.transcript()),
        "card.axis(2).gain = 64"
    );
}

#[test]
fn values_at_hand_cannot_be_defined() {
    let mut s = session();
    let f = s.run("let here = 1;").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0406");
    let f = s.run("fn f(joints) { joints }").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0406");
}

#[test]
fn points_add_subtract_and_scale() {
    let mut s = session();
    s.run("goto (400 mm, 300 mm);").unwrap();
    s.run("goto here + (10 mm, 0 mm) * 2;").unwrap();
    assert!((num(&mut s, r#"here.y.value_in("mm")"#) - 420.0).abs() < 1e-6);
    s.run("line to here - (0 mm, 10 mm) / 2 speed 5 mm/s;")
        .unwrap();
    assert!((num(&mut s, r#"here.z.value_in("mm")"#) - 295.0).abs() < 1e-6);
    let q2 = num(&mut s, r#"joints.y.value_in("deg")"#);
    s.run("goto joints + (0 deg, 2 deg, 0 deg);").unwrap();
    assert!((num(&mut s, r#"joints.y.value_in("deg")"#) - q2 - 2.0).abs() < 1e-9);
    assert!(num(&mut s, r#"((-here).y + here.y).value_in("mm")"#).abs() < 1e-9);
    let f = s.run("let p = here + (1 mm, 2 mm, 3 mm);").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0906");
    let f = s.run("let p = joints + (1 mm, 2 mm, 3 mm);").unwrap_err();
    assert_eq!(f.diagnostics[0].code, "E0306");
}
