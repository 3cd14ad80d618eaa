//! The one place lang asks stdlib about units: is this word a unit, is this
//! unit text well formed, and what did the user probably mean.

use pmo_stdlib::units::{UnitError, parse_unit, simple_unit, suggest_unit};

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

/// The nearest known unit to a misspelt one.
pub fn suggest(word: &str) -> Option<String> {
    suggest_unit(word)
}

#[derive(Debug, Clone, PartialEq)]
pub enum UnitProblem {
    Unknown {
        unit: String,
        suggestion: Option<String>,
    },
    Malformed(String),
}
