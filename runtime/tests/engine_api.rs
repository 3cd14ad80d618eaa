//! The motion API on hand-translated scripts (the form lang generates, docs/translation.md).

use pmo_runtime::engine::{PmoEngine, ScriptError, StateHandle};

/// Fig. 3 as lang translates it (span ids are arbitrary here).
pub const FIG3_RHAI: &str = r#"
__robot(0, "puma560");
__robot_set(1, "plane_x", __q(-149.09, "mm"));
__robot_set(2, "elbow", "up");
__joint_set(3, 2, "vmax", __q(0.5, "rad/s"));
__joint_set(4, 2, "amax", __q(1, "rad/s^2"));
__joint_set(5, 3, "vmax", __q(0.5, "rad/s"));
__joint_set(6, 3, "amax", __q(1, "rad/s^2"));
__card(7, "pcl832");
__card_set(8, "dda", __q(15, "ms"));
__axis_set(9, 2, "joint", 2);
__axis_set(10, 2, "gear", 107.36);
__axis_set(11, 2, "encoder", 800);
__axis_set(12, 2, "gain", 8);
__axis_set(13, 3, "joint", 3);
__axis_set(14, 3, "gear", 53.69);
__axis_set(15, 3, "encoder", 1000);
__axis_set(16, 3, "gain", 8);
let weld = { let __path = __path_new(17, "weld");
    __path.__from(18, __pt(__q(150, "mm"), __q(350, "mm")));
    __path.__line(19, __pt(__q(450, "mm"), __q(350, "mm")));
    __path.__arc_radius(20, __pt(__q(666.506, "mm"), __q(225, "mm")), __q(250, "mm"), "cw");
    __path.__line(21, __pt(__q(766.506, "mm"), __q(51.795, "mm")));
    __path.__arc_radius(22, __pt(__q(723.205, "mm"), __q(-23.205, "mm")), __q(50, "mm"), "cw");
    __path.__finish(17) };
__goto(23, weld.start);
__move(24, weld, "cruise", (), false, ());
"#;

fn run(script: &str) -> Result<StateHandle, ScriptError> {
    let state = StateHandle::default();
    let engine = PmoEngine::new().instance(state.clone());
    engine.run(script).map_err(|e| {
        ScriptError::from_rhai(&e).unwrap_or_else(|| panic!("not a pmo error: {e}"))
    })?;
    Ok(state)
}

#[test]
fn fig3_translated_runs() {
    let state = run(FIG3_RHAI).unwrap();
    let mut s = state.lock();
    let p = s.compiler.take().unwrap().finish();
    assert_eq!(p.moves.len(), 2);
    assert!(p.cycles() > 100, "{}", p.cycles());
    eprintln!(
        "{} cycles {} s net {:?}",
        p.cycles(),
        p.duration_s(),
        p.net_pulses()
    );
}

#[test]
fn joint_vmax_in_mm_per_s_names_the_dimension() {
    let e = run(r#"__joint_set(3, 2, "vmax", __q(0.5, "mm/s"));"#).unwrap_err();
    assert_eq!(e.code.code, "E0306");
    assert_eq!(e.span_id, Some(3));
    assert!(e.message().contains("angular velocity"), "{}", e.message());
}

#[test]
fn gain_out_of_range() {
    let e = run(r#"__card(0, "pcl832"); __axis_set(5, 2, "gain", 64);"#).unwrap_err();
    assert_eq!(e.code.code, "E0805");
    assert_eq!(e.span_id, Some(5));
}

#[test]
fn quantity_arithmetic_checks_dimensions() {
    let state = StateHandle::default();
    let engine = PmoEngine::new().instance(state);
    let ok: bool = engine
        .eval(r#"let a = __q(300, "mm") + __q(0.2, "m"); a == __q(500, "mm") && 2 * a > a"#)
        .unwrap();
    assert!(ok);
    let e = engine
        .run(r#"let a = __q(300, "mm") + __q(2, "s");"#)
        .unwrap_err();
    assert_eq!(ScriptError::from_rhai(&e).unwrap().code.code, "E0306");
}

#[test]
fn speed_closure_is_called_and_checked() {
    let base = FIG3_RHAI.replace(r#"__move(24, weld, "cruise", (), false, ());"#, "");
    let ok = format!(
        "{base}\n__move(30, weld, \"speed\", |s| __q(20, \"mm/s\") + __q(10, \"mm/s\") * sin(s / __q(80, \"mm\")), false, ());"
    );
    run(&ok).unwrap();
    let bad = format!("{base}\n__move(30, weld, \"speed\", |s| s, false, ());");
    let e = run(&bad).unwrap_err();
    assert_eq!(e.code.code, "E0306", "{}", e.message());
    assert_eq!(e.span_id, Some(30));
}

#[test]
fn move_not_at_start_suggests_goto() {
    let script = FIG3_RHAI.replace("__goto(23, weld.start);", "");
    let e = run(&script).unwrap_err();
    assert_eq!(e.code.code, "E0703");
    assert!(e.help_text().unwrap().contains("goto weld.start;"));
}
