//! Quantities in scripts: `__q(300.0, "mm")` and dimension-checked arithmetic.
//!
//! A bare Rhai number mixes with a quantity as a dimensionless one, so
//! `2 * pitch` and `w / pitch + 1` work and `pitch + 1` is a dimension error.
//! Results stay quantities (a dimensionless one where the units cancel);
//! every pmo function takes a number where it takes a dimensionless quantity.

use pmo_stdlib::units::{Dim, Quantity, parse_unit};
use rhai::{Dynamic, ImmutableString, Module};

use pmo_lang::codes;

use super::error::{Res, ScriptError, type_mismatch};

/// A number or a quantity, as a quantity; `None` for anything else.
pub(crate) fn as_quantity(v: &Dynamic) -> Option<Quantity> {
    if let Some(q) = v.read_lock::<Quantity>() {
        return Some(*q);
    }
    if let Ok(i) = v.as_int() {
        return Some(Quantity::dimensionless(i as f64));
    }
    v.as_float().ok().map(Quantity::dimensionless)
}

/// `v` as a quantity of dimension `dim` in SI, named `what` in errors.
pub(crate) fn expect(v: &Dynamic, dim: Dim, what: &str) -> Result<f64, ScriptError> {
    let q = as_quantity(v).ok_or_else(|| {
        type_mismatch(
            what,
            &dim.described(),
            &format!("a {}", super::path::short_type(v)),
        )
    })?;
    q.expect(dim, what).map_err(ScriptError::unit)
}

/// `__q(value, "unit")`: `value` in `unit`, in SI. Parsed units are cached
/// per thread: a closure evaluated at every sample would otherwise parse
/// the same unit text thousands of times.
fn make(value: f64, unit: &str) -> Res<Quantity> {
    thread_local! {
        static UNITS: std::cell::RefCell<std::collections::HashMap<String, Quantity>> =
            std::cell::RefCell::new(std::collections::HashMap::new());
    }
    let cached = UNITS.with(|u| u.borrow().get(unit).copied());
    let one = match cached {
        Some(q) => q,
        None => {
            let q = parse_unit(unit).map_err(ScriptError::unit)?;
            UNITS.with(|u| {
                let mut u = u.borrow_mut();
                if u.len() < 512 {
                    u.insert(unit.to_string(), q);
                }
            });
            q
        }
    };
    Ok(Quantity::new(value * one.value, one.dim))
}

fn dl(v: f64) -> Quantity {
    Quantity::dimensionless(v)
}

fn add(a: Quantity, b: Quantity) -> Res<Quantity> {
    Ok(a.add(b).map_err(ScriptError::unit)?)
}
fn sub(a: Quantity, b: Quantity) -> Res<Quantity> {
    Ok(a.sub(b).map_err(ScriptError::unit)?)
}
fn mul(a: Quantity, b: Quantity) -> Res<Quantity> {
    Ok(a.checked_mul(b).map_err(ScriptError::unit)?)
}
fn div(a: Quantity, b: Quantity) -> Res<Quantity> {
    Ok(a.checked_div(b).map_err(ScriptError::unit)?)
}

fn cmp(a: Quantity, b: Quantity) -> Res<Option<std::cmp::Ordering>> {
    Ok(a.partial_cmp_checked(b).map_err(ScriptError::unit)?)
}
fn lt(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(cmp(a, b)? == Some(std::cmp::Ordering::Less))
}
fn le(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(matches!(
        cmp(a, b)?,
        Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal)
    ))
}
fn gt(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(cmp(a, b)? == Some(std::cmp::Ordering::Greater))
}
fn ge(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(matches!(
        cmp(a, b)?,
        Some(std::cmp::Ordering::Greater | std::cmp::Ordering::Equal)
    ))
}
fn eq(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(cmp(a, b)? == Some(std::cmp::Ordering::Equal))
}
fn ne(a: Quantity, b: Quantity) -> Res<bool> {
    Ok(cmp(a, b)? != Some(std::cmp::Ordering::Equal))
}

/// The argument of a trigonometric function in radians: an angle or a plain number.
fn angle(q: Quantity, f: &str) -> Res<f64> {
    if q.dim == Dim::ANGLE || q.dim == Dim::NONE {
        Ok(q.value)
    } else {
        Err(ScriptError::new(
            &codes::DIMENSION_MISMATCH,
            &[
                &format!("the argument of `{f}`"),
                "an angle or a dimensionless number",
                &q.dim.described(),
                "",
            ],
        )
        .into())
    }
}

/// A binary operator for every mix of quantity and number.
macro_rules! binary {
    ($m:expr, $name:expr, $f:ident) => {
        reg!($m, $name, |a: Quantity, b: Quantity| $f(a, b));
        reg!($m, $name, |a: Quantity, b: i64| $f(a, dl(b as f64)));
        reg!($m, $name, |a: Quantity, b: f64| $f(a, dl(b)));
        reg!($m, $name, |a: i64, b: Quantity| $f(dl(a as f64), b));
        reg!($m, $name, |a: f64, b: Quantity| $f(dl(a), b));
    };
}

/// Registers the `Quantity` type, `__q` and the arithmetic.
pub(crate) fn register(m: &mut Module) {
    m.set_custom_type::<Quantity>("Quantity");
    reg!(m, "__q", |v: f64, unit: &str| make(v, unit));
    reg!(m, "__q", |v: i64, unit: &str| make(v as f64, unit));
    binary!(m, "+", add);
    binary!(m, "-", sub);
    binary!(m, "*", mul);
    binary!(m, "/", div);
    binary!(m, "<", lt);
    binary!(m, "<=", le);
    binary!(m, ">", gt);
    binary!(m, ">=", ge);
    binary!(m, "==", eq);
    binary!(m, "!=", ne);
    reg!(m, "-", |a: Quantity| a.neg());
    reg!(m, "+", |a: Quantity| a);
    reg!(m, "**", |a: Quantity, n: i64| -> Res<Quantity> {
        let n = i32::try_from(n)
            .map_err(|_| ScriptError::say(&codes::SCRIPT_ERROR, "the exponent is too large"))?;
        Ok(a.powi(n).map_err(ScriptError::unit)?)
    });
    reg!(m, "sqrt", |a: Quantity| -> Res<Quantity> {
        Ok(a.sqrt().map_err(ScriptError::unit)?)
    });
    reg!(m, "abs", |a: Quantity| a.abs());
    reg!(m, "sin", |a: Quantity| -> Res<f64> {
        Ok(angle(a, "sin")?.sin())
    });
    reg!(m, "cos", |a: Quantity| -> Res<f64> {
        Ok(angle(a, "cos")?.cos())
    });
    reg!(m, "tan", |a: Quantity| -> Res<f64> {
        Ok(angle(a, "tan")?.tan())
    });
    reg!(m, "min", |a: Quantity, b: Quantity| -> Res<Quantity> {
        Ok(if lt(b, a)? { b } else { a })
    });
    reg!(m, "max", |a: Quantity, b: Quantity| -> Res<Quantity> {
        Ok(if gt(b, a)? { b } else { a })
    });
    // `q.value_in("mm")`: the number of `mm` in q.
    reg!(m, "value_in", |a: &mut Quantity, unit: &str| -> Res<f64> {
        Ok(a.in_unit(unit).map_err(ScriptError::unit)?)
    });
    reg!(m, "to_string", |a: &mut Quantity| -> ImmutableString {
        a.to_string().into()
    });
    reg!(m, "to_debug", |a: &mut Quantity| -> ImmutableString {
        a.to_string().into()
    });
    // String interpolation and `+` with strings.
    reg!(m, "+", |s: ImmutableString,
                  a: Quantity|
     -> ImmutableString { format!("{s}{a}").into() });
    reg!(m, "+", |a: Quantity,
                  s: ImmutableString|
     -> ImmutableString { format!("{a}{s}").into() });
}
