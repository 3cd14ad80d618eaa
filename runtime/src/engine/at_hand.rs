//! Values at hand: `here` (the wrist centre where the robot is) and
//! `joints` (its joint angles θ1–θ3), read by name in any expression.
//!
//! They are resolved by the engine's variable resolver, so they work in
//! functions, closures and string interpolation alike, and always give the
//! pose after the last move (before any move: the `home` pose, without
//! starting the motion compiler). lang forbids defining either name
//! (E0406), so a script never shadows them.

use pmo_stdlib::units::{Dim, Quantity};
use rhai::{Dynamic, EvalAltResult, EvalContext};

use pmo_lang::codes;

use super::error::ScriptError;
use super::path::ScriptPoint;
use super::state::{MotionState, StateHandle};

/// The names, as lang reserves them.
pub const VALUES_AT_HAND: &[&str] = pmo_lang::parser::VALUES_AT_HAND;

/// The variable resolver: `Some` for `here` and `joints`, `None` (an
/// ordinary variable) for every other name.
pub fn resolve(
    name: &str,
    _: usize,
    ctx: EvalContext,
) -> Result<Option<Dynamic>, Box<EvalAltResult>> {
    let read: fn(&MotionState) -> ScriptPoint = match name {
        "here" => here,
        "joints" => joints,
        _ => return Ok(None),
    };
    let handle = ctx.tag().clone().try_cast::<StateHandle>().ok_or_else(|| {
        ScriptError::new(&codes::INTERNAL, &["this engine has no motion state"]).into_rhai()
    })?;
    let state = match handle.0.try_lock() {
        Ok(g) => g,
        Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
        Err(std::sync::TryLockError::WouldBlock) => {
            return Err(ScriptError::new(
                &codes::NOT_PERMITTED,
                &[&format!("reading `{name}` inside a speed law")],
            )
            .help("a speed law only computes the path speed from s; read the pose before the move: `let p = here;`")
            .into_rhai());
        }
    };
    Ok(Some(Dynamic::from(read(&state))))
}

/// The joint angles where the robot is.
fn position(s: &MotionState) -> [f64; 3] {
    s.compiler.as_ref().map_or(s.robot.home, |c| c.position())
}

/// The wrist centre: a planar point (y, z) when the arm moves in its plane.
fn here(s: &MotionState) -> ScriptPoint {
    let p = match &s.compiler {
        Some(c) => c.wrist_centre(),
        None => s.robot.kinematics.wrist_centre(&s.robot.home),
    };
    let l = |v: f64| Quantity::new(v, Dim::LENGTH);
    ScriptPoint {
        coords: [l(p.x), l(p.y), l(p.z)],
        planar: !s.in_space(),
    }
}

fn joints(s: &MotionState) -> ScriptPoint {
    ScriptPoint {
        coords: position(s).map(|q| Quantity::new(q, Dim::ANGLE)),
        planar: false,
    }
}
