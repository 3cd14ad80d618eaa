//! Reading a unit's spelling (`mm`, `rad/s^2`, `kg*m^2`, `N·m`) into the SI
//! value of one such unit, and suggesting a known unit for a misspelt one.

use std::f64::consts::PI;

use super::{Dim, Quantity, UnitError};

/// Every simple unit: name, SI value, dimension. Names are case-sensitive
/// (`mm` is not `Mm`); the micro sign is accepted both as `µ` (U+00B5) and
/// as Greek `μ` (U+03BC), and as `u` for ASCII keyboards.
const SIMPLE: &[(&str, f64, Dim)] = &[
    // length
    ("m", 1.0, Dim::LENGTH),
    ("cm", 1e-2, Dim::LENGTH),
    ("mm", 1e-3, Dim::LENGTH),
    ("um", 1e-6, Dim::LENGTH),
    ("µm", 1e-6, Dim::LENGTH),
    ("μm", 1e-6, Dim::LENGTH),
    ("in", 0.0254, Dim::LENGTH),
    // angle
    ("rad", 1.0, Dim::ANGLE),
    ("mrad", 1e-3, Dim::ANGLE),
    ("deg", PI / 180.0, Dim::ANGLE),
    ("°", PI / 180.0, Dim::ANGLE),
    ("rev", 2.0 * PI, Dim::ANGLE),
    // time
    ("s", 1.0, Dim::TIME),
    ("ms", 1e-3, Dim::TIME),
    ("us", 1e-6, Dim::TIME),
    ("µs", 1e-6, Dim::TIME),
    ("μs", 1e-6, Dim::TIME),
    ("min", 60.0, Dim::TIME),
    // mass
    ("kg", 1.0, Dim::MASS),
    ("g", 1e-3, Dim::MASS),
    // derived
    ("Hz", 1.0, Dim::FREQUENCY),
    ("rpm", 2.0 * PI / 60.0, Dim::ANGULAR_VELOCITY),
    ("N", 1.0, Dim::FORCE),
    ("J", 1.0, Dim::ENERGY),
    ("Nm", 1.0, Dim::TORQUE),
];

/// Every simple unit name, for a lexer that recognises a unit after a
/// number. Compound units (`rad/s^2`) are built from these by
/// [`parse_unit`].
pub const UNIT_NAMES: &[&str] = &[
    "m", "cm", "mm", "um", "µm", "μm", "in", "rad", "mrad", "deg", "°", "rev", "s", "ms", "us",
    "µs", "μs", "min", "kg", "g", "Hz", "rpm", "N", "J", "Nm",
];

/// Words people write for a unit that are not its symbol. Checked before
/// edit distance, which would for instance find `deg` as near to `sec` as `s`.
const ALIASES: &[(&str, &str)] = &[
    ("sec", "s"),
    ("secs", "s"),
    ("second", "s"),
    ("seconds", "s"),
    ("msec", "ms"),
    ("msecs", "ms"),
    ("usec", "us"),
    ("usecs", "us"),
    ("mins", "min"),
    ("minute", "min"),
    ("minutes", "min"),
    ("meter", "m"),
    ("metre", "m"),
    ("meters", "m"),
    ("metres", "m"),
    ("millimeter", "mm"),
    ("millimetre", "mm"),
    ("millimeters", "mm"),
    ("millimetres", "mm"),
    ("inch", "in"),
    ("inches", "in"),
    ("rads", "rad"),
    ("radian", "rad"),
    ("radians", "rad"),
    ("degs", "deg"),
    ("degree", "deg"),
    ("degrees", "deg"),
    ("revs", "rev"),
    ("gram", "g"),
    ("grams", "g"),
    ("kilogram", "kg"),
    ("kilograms", "kg"),
    ("joule", "J"),
    ("joules", "J"),
    ("newton", "N"),
    ("hertz", "Hz"),
    ("cps", "Hz"),
];

/// The SI value of one simple unit (`"mm"` → 0.001 m), if it is one.
pub fn simple_unit(name: &str) -> Option<Quantity> {
    SIMPLE
        .iter()
        .find(|(n, _, _)| *n == name)
        .map(|&(_, v, d)| Quantity::new(v, d))
}

/// The known unit a misspelt name most likely meant (the first of
/// [`suggest_units`] with no dimension expected).
pub fn suggest_unit(name: &str) -> Option<String> {
    suggest_units(name, None).into_iter().next()
}

/// The known units a misspelt name may have meant, of dimension `dim` when
/// the place it is written expects one: the same letters in another case
/// (`MM`), a spelled-out or common alias (`sec`, `degrees`), a known unit
/// with a trailing power (`m2` → `m^2`); else *every* name nearest by edit
/// distance, when close enough to be a typo, names of the typo's length
/// and first letter first (`mn` → `mm`, `ms`; for a length, `mm` alone). Offering one of
/// several equally near units would let a user change a move's meaning
/// (`100 m` for `100 mm`) by following the help.
pub fn suggest_units(name: &str, dim: Option<Dim>) -> Vec<String> {
    let fits = |unit: &str| dim.is_none_or(|d| parse_unit(unit).is_ok_and(|q| q.dim == d));
    let lower = name.to_lowercase();
    let stem = name.trim_end_matches(|c: char| c.is_ascii_digit());
    let respelt = UNIT_NAMES
        .iter()
        .find(|n| n.eq_ignore_ascii_case(name))
        .map(|n| n.to_string())
        .or_else(|| {
            ALIASES
                .iter()
                .find(|(from, _)| *from == lower)
                .map(|(_, to)| to.to_string())
        })
        .or_else(|| {
            (stem.len() < name.len() && simple_unit(stem).is_some())
                .then(|| format!("{stem}^{}", &name[stem.len()..]))
        });
    if let Some(unit) = respelt.filter(|u| fits(u)) {
        return vec![unit];
    }
    let len = name.chars().count();
    if len > 40 {
        return Vec::new();
    }
    let limit = if len <= 3 { 1 } else { 2 };
    let first = name.chars().next();
    let near: Vec<((usize, usize, bool), &str)> = UNIT_NAMES
        .iter()
        .filter(|n| fits(n))
        .map(|n| {
            let n_len = n.chars().count();
            let dist = crate::suggest::edit_distance(name, n);
            ((dist, n_len.abs_diff(len), first != n.chars().next()), *n)
        })
        .filter(|&((dist, _, _), n)| dist <= limit && dist < n.chars().count().max(len))
        .collect();
    let best = near.iter().map(|&(key, _)| key).min();
    near.into_iter()
        .filter(|&(key, _)| Some(key) == best)
        .map(|(_, n)| n.to_string())
        .collect()
}

/// The SI value of one of the unit `text`: `"mm"` → 0.001 m, `"rad/s^2"`
/// → 1 rad/s², `"deg/s"` → 0.01745… rad/s.
///
/// Grammar: `factor (op factor)*` with `op` one of `/`, `*`, `·`, read left
/// to right (`m/s/s` is m/s²), and `factor` a simple unit name (or `1`)
/// with an optional exponent `^n`, `^-n` or superscript (`²`, `³`, `⁻¹`).
/// Spaces around operators are allowed.
pub fn parse_unit(text: &str) -> Result<Quantity, UnitError> {
    let syntax = |message: &str| UnitError::Syntax {
        text: text.to_string(),
        message: message.to_string(),
    };
    let overflow = || UnitError::ExponentOverflow {
        context: format!("the unit `{text}`"),
    };
    let chars: Vec<char> = text.chars().collect();
    let mut pos = 0;
    let skip_spaces = |pos: &mut usize| {
        while *pos < chars.len() && chars[*pos].is_whitespace() {
            *pos += 1;
        }
    };
    let mut result = Quantity::dimensionless(1.0);
    let mut divide = false;
    skip_spaces(&mut pos);
    if pos == chars.len() {
        return Err(syntax("it is empty"));
    }
    loop {
        // factor
        let start = pos;
        while pos < chars.len() && is_name_char(chars[pos]) {
            pos += 1;
        }
        if start == pos {
            return Err(match chars.get(pos) {
                Some(c) => syntax(&format!("expected a unit name, found `{c}`")),
                None => syntax("expected a unit name at the end"),
            });
        }
        let name: String = chars[start..pos].iter().collect();
        let one = if name == "1" {
            Quantity::dimensionless(1.0)
        } else if let Some(q) = simple_unit(&name) {
            q
        } else if name.chars().all(|c| c.is_ascii_digit()) {
            return Err(syntax(&format!(
                "`{name}` cannot stand in a unit (only `1` can, as in `1/s`)"
            )));
        } else {
            return Err(UnitError::Unknown {
                suggestion: suggest_unit(&name),
                unit: name,
            });
        };
        // exponent
        let exponent = read_exponent(&chars, &mut pos).map_err(|m| syntax(&m))?;
        let power = one.powi(exponent).map_err(|_| overflow())?;
        result = if divide {
            result.checked_div(power)
        } else {
            result.checked_mul(power)
        }
        .map_err(|_| overflow())?;
        // operator or end
        skip_spaces(&mut pos);
        match chars.get(pos) {
            None => return Ok(result),
            Some('/') => divide = true,
            Some('*' | '·' | '⋅') => divide = false,
            Some(c) => {
                return Err(syntax(&format!(
                    "expected `*`, `/` or the end after `{name}`, found `{c}`"
                )));
            }
        }
        pos += 1;
        skip_spaces(&mut pos);
    }
}

fn is_name_char(c: char) -> bool {
    c.is_alphabetic() || c.is_ascii_digit() || c == '°'
}

fn superscript_digit(c: char) -> Option<u32> {
    "⁰¹²³⁴⁵⁶⁷⁸⁹".chars().position(|d| d == c).map(|p| p as u32)
}

/// An optional exponent after a unit name: `^n`, `^-n`, `^+n` or
/// superscript digits with an optional `⁻`. 1 when there is none.
fn read_exponent(chars: &[char], pos: &mut usize) -> Result<i32, String> {
    let mut negative = false;
    let mut digits: Vec<u32> = Vec::new();
    match chars.get(*pos) {
        Some('^') => {
            *pos += 1;
            match chars.get(*pos) {
                Some('-') => {
                    negative = true;
                    *pos += 1;
                }
                Some('+') => *pos += 1,
                _ => {}
            }
            while let Some(v) = chars.get(*pos).and_then(|c| c.to_digit(10)) {
                digits.push(v);
                *pos += 1;
            }
            if digits.is_empty() {
                return Err("expected a whole number after `^`".into());
            }
        }
        Some(&c) if c == '⁻' || superscript_digit(c).is_some() => {
            if c == '⁻' {
                negative = true;
                *pos += 1;
            }
            while let Some(v) = chars.get(*pos).and_then(|&c| superscript_digit(c)) {
                digits.push(v);
                *pos += 1;
            }
            if digits.is_empty() {
                return Err("expected superscript digits after `⁻`".into());
            }
        }
        _ => return Ok(1),
    }
    let mut n: i32 = 0;
    for v in digits {
        n = n
            .checked_mul(10)
            .and_then(|n| n.checked_add(v as i32))
            .ok_or("the exponent is too large")?;
    }
    Ok(if negative { -n } else { n })
}

#[cfg(test)]
mod suggestion_tests {
    use super::*;

    #[test]
    fn every_equally_near_unit_of_the_expected_dimension() {
        assert_eq!(suggest_units("mn", None), ["mm", "ms"]);
        assert_eq!(suggest_units("mn", Some(Dim::LENGTH)), ["mm"]);
        assert_eq!(suggest_units("mn", Some(Dim::TIME)), ["ms"]);
        assert_eq!(suggest_units("MM", Some(Dim::LENGTH)), ["mm"]);
        assert_eq!(suggest_units("sec", Some(Dim::TIME)), ["s"]);
        // a respelling of another dimension is no answer for this one
        assert!(!suggest_units("sec", Some(Dim::LENGTH)).contains(&"s".to_string()));
        assert_eq!(suggest_unit("msec").as_deref(), Some("ms"));
        assert!(suggest_units("zzzzzz", None).is_empty());
    }
}
