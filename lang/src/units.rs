//! The one place lang asks stdlib about units: is this word a unit, is this
//! unit text well formed, and what did the user probably mean.

pub use pmo_stdlib::units::suggest_units;
use pmo_stdlib::units::{Dim, UnitError, parse_unit, simple_unit};

/// A simple unit name (`mm`, `rad`, `µm`, `°`): what may follow a number.
pub fn is_unit_name(word: &str) -> bool {
    simple_unit(word).is_some()
}

/// Checks a whole unit text (`rad/s^2`). `Err` carries the message and the
/// suggested spelling, if any.
pub fn check_unit(text: &str) -> Result<(), UnitProblem> {
    match parse_unit(text) {
        Ok(_) => Ok(()),
        Err(UnitError::Unknown { unit, suggestion }) => {
            Err(UnitProblem::Unknown { unit, suggestion })
        }
        Err(e) => Err(UnitProblem::Malformed(e.to_string())),
    }
}

/// The help of E0301 for the unknown unit `word`: every nearest known
/// unit (of dimension `dim` when the place expects one), else a list.
pub fn unknown_unit_help(word: &str, dim: Option<Dim>) -> String {
    let near: Vec<String> = suggest_units(word, dim)
        .iter()
        .map(|u| format!("`{u}`"))
        .collect();
    match near.as_slice() {
        [] => "known units include mm, m, deg, rad, s, ms, mm/s, rad/s, rad/s^2, kg, J, Nm".into(),
        [one] => format!("did you mean {one}?"),
        [rest @ .., last] => format!("did you mean {} or {last}?", rest.join(", ")),
    }
}

/// The dimension of a unit text, if it parses (`"15 ms"` examples give
/// settings theirs).
pub fn dimension(unit: &str) -> Option<Dim> {
    parse_unit(unit).ok().map(|q| q.dim)
}

#[derive(Debug, Clone, PartialEq)]
pub enum UnitProblem {
    Unknown {
        unit: String,
        suggestion: Option<String>,
    },
    Malformed(String),
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn help_names_all_equally_near_units() {
        assert_eq!(unknown_unit_help("mn", None), "did you mean `mm` or `ms`?");
        assert_eq!(
            unknown_unit_help("mn", Some(Dim::LENGTH)),
            "did you mean `mm`?"
        );
        assert!(unknown_unit_help("zzzzzz", None).starts_with("known units"));
    }
}
