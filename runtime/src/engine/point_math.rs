//! Arithmetic on points, coordinate by coordinate: `here + (10 mm, 0 mm)`,
//! `joints + (0 deg, 5 deg, 0 deg)`, `p - q`, `-p`, `2 * p`, `p / 2`.
//!
//! Each coordinate combines as quantities do (dimension-checked); a planar
//! point combines only with a planar one (its x is the robot's plane), a
//! point in space only with one in space.

use pmo_stdlib::units::{Quantity, UnitError};
use rhai::Module;

use super::error::{Res, ScriptError, type_mismatch};
use super::path::ScriptPoint;

fn kind(p: &ScriptPoint) -> &'static str {
    if p.planar {
        "a planar point (y, z)"
    } else {
        "a point of three coordinates"
    }
}

/// The coordinates a point has: (y, z) when planar, else (x, y, z).
fn used(p: &ScriptPoint) -> std::ops::Range<usize> {
    usize::from(p.planar)..3
}

fn combine(
    a: &ScriptPoint,
    b: &ScriptPoint,
    op: &str,
    f: fn(Quantity, Quantity) -> Result<Quantity, UnitError>,
) -> Res<ScriptPoint> {
    if a.planar != b.planar {
        let what = format!("the right operand of `{op}` with {}", kind(a));
        return Err(type_mismatch(&what, kind(a), kind(b)).into());
    }
    let mut coords = a.coords;
    for i in used(a) {
        coords[i] = f(a.coords[i], b.coords[i]).map_err(ScriptError::unit)?;
    }
    Ok(ScriptPoint { coords, ..*a })
}

fn scale(
    p: &ScriptPoint,
    k: Quantity,
    f: fn(Quantity, Quantity) -> Result<Quantity, UnitError>,
) -> Res<ScriptPoint> {
    let mut coords = p.coords;
    for i in used(p) {
        coords[i] = f(p.coords[i], k).map_err(ScriptError::unit)?;
    }
    Ok(ScriptPoint { coords, ..*p })
}

fn number(v: f64) -> Quantity {
    Quantity::dimensionless(v)
}

pub fn register(m: &mut Module) {
    reg!(m, "+", |a: ScriptPoint, b: ScriptPoint| combine(
        &a,
        &b,
        "+",
        Quantity::add
    ));
    reg!(m, "-", |a: ScriptPoint, b: ScriptPoint| combine(
        &a,
        &b,
        "-",
        Quantity::sub
    ));
    reg!(m, "-", |a: ScriptPoint| scale(
        &a,
        number(-1.0),
        Quantity::checked_mul
    ));
    reg!(m, "*", |a: ScriptPoint, k: f64| scale(
        &a,
        number(k),
        Quantity::checked_mul
    ));
    reg!(m, "*", |a: ScriptPoint, k: i64| scale(
        &a,
        number(k as f64),
        Quantity::checked_mul
    ));
    reg!(m, "*", |k: f64, a: ScriptPoint| scale(
        &a,
        number(k),
        Quantity::checked_mul
    ));
    reg!(m, "*", |k: i64, a: ScriptPoint| scale(
        &a,
        number(k as f64),
        Quantity::checked_mul
    ));
    reg!(m, "/", |a: ScriptPoint, k: f64| scale(
        &a,
        number(k),
        Quantity::checked_div
    ));
    reg!(m, "/", |a: ScriptPoint, k: i64| scale(
        &a,
        number(k as f64),
        Quantity::checked_div
    ));
}
