//! Physical quantities with checked dimensions.
//!
//! Every number a `.pmo` script hands to the motion core carries its unit
//! (`15 ms`, `0.5 rad/s`, `250 mm`), and the core works in SI only. This
//! module is the border: [`parse_unit`] turns a unit's spelling into its SI
//! value, [`Quantity`] does arithmetic that tracks the [`Dim`]ension, and
//! [`Quantity::expect`] is the gate where a limit or a coordinate leaves the
//! world of units and becomes a plain `f64` in SI, with an error that names
//! what was expected and what was found.
//!
//! Angle is kept as a dimension of its own, unlike in strict SI, so that a
//! joint velocity limit written `0.5 mm/s` or `0.5 Hz` is caught instead of
//! being taken as `0.5 rad/s`.

mod dim;
mod parse;
mod quantity;

pub use dim::Dim;
pub use parse::{UNIT_NAMES, parse_unit, simple_unit, suggest_unit, suggest_units};
pub use quantity::{Quantity, fmt_number};

/// Why a unit could not be read or a quantity could not be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum UnitError {
    /// A name that is not a unit. `suggestion` is the nearest known unit
    /// name (case, common aliases like `sec`, then edit distance), if any is
    /// close enough to be a likely typo.
    #[error("unknown unit `{unit}`{}", match suggestion {
        Some(s) => format!("; did you mean `{s}`?"),
        None => "; known units include mm, m, deg, rad, s, ms, mm/s, rad/s, rad/s^2, kg, J, N*m".to_string(),
    })]
    Unknown {
        unit: String,
        suggestion: Option<String>,
    },
    /// A quantity of the wrong dimension: `context` says what it was for
    /// (e.g. "vmax of joint 2", "the right operand of `+`").
    #[error("{context} must be {}, found {}", expected.described(), found.described())]
    Mismatch {
        expected: Dim,
        found: Dim,
        context: String,
    },
    /// A NaN or infinite value where a real number is needed.
    #[error("{context} is {}; it must be a finite number", if value.is_nan() { "not a number (NaN)" } else { "infinite" })]
    NonFinite { value: f64, context: String },
    /// A unit's spelling that does not follow `unit (('/'|'*'|'·') unit)*`
    /// with optional `^int` exponents.
    #[error("cannot read the unit `{text}`: {message}")]
    Syntax { text: String, message: String },
    /// Square root of a quantity whose exponents are not all even, like `m^3`.
    #[error("the square root of {} has no unit: every exponent of its unit must be even", dim.described())]
    OddRoot { dim: Dim },
    /// Square root of a negative quantity.
    #[error("the square root of a negative quantity ({value}) is not a real number")]
    NegativeRoot { value: f64 },
    /// An exponent of a unit left the range ±127 (e.g. `x^200` for a length).
    #[error("{context}: the exponents of the resulting unit leave the range ±127")]
    ExponentOverflow { context: String },
}
