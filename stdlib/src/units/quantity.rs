//! A number with its dimension, in SI.

use std::cmp::Ordering;
use std::fmt;

use super::{Dim, UnitError, parse_unit};

/// A value in SI units (metres, radians, seconds, kilograms) with its
/// dimension. Multiplication and division always work and combine the
/// dimensions; addition, subtraction and comparison need equal dimensions
/// and say so otherwise.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Quantity {
    /// The value in the SI unit of `dim` (e.g. metres, not millimetres).
    pub value: f64,
    pub dim: Dim,
}

impl Quantity {
    pub fn new(value: f64, dim: Dim) -> Self {
        Quantity { value, dim }
    }

    /// A bare number, as a script writes it without a unit.
    pub fn dimensionless(value: f64) -> Self {
        Quantity::new(value, Dim::NONE)
    }

    fn same_dim(self, o: Quantity, context: &str) -> Result<(), UnitError> {
        if self.dim == o.dim {
            Ok(())
        } else {
            Err(UnitError::Mismatch {
                expected: self.dim,
                found: o.dim,
                context: context.to_string(),
            })
        }
    }

    /// `self + o`; the dimensions must be equal.
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, o: Quantity) -> Result<Quantity, UnitError> {
        self.same_dim(o, "the right operand of `+`")?;
        Ok(Quantity::new(self.value + o.value, self.dim))
    }

    /// `self - o`; the dimensions must be equal.
    #[allow(clippy::should_implement_trait)]
    pub fn sub(self, o: Quantity) -> Result<Quantity, UnitError> {
        self.same_dim(o, "the right operand of `-`")?;
        Ok(Quantity::new(self.value - o.value, self.dim))
    }

    /// `self * o`. Dimension exponents saturate at ±127 (see [`Dim`]);
    /// [`Quantity::checked_mul`] reports that instead.
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, o: Quantity) -> Quantity {
        Quantity::new(self.value * o.value, self.dim.mul(o.dim))
    }

    /// `self / o`. Dimension exponents saturate at ±127 (see [`Dim`]);
    /// [`Quantity::checked_div`] reports that instead. Division by zero
    /// gives ±inf or NaN, as for `f64`; [`Quantity::expect`] rejects those.
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, o: Quantity) -> Quantity {
        Quantity::new(self.value / o.value, self.dim.div(o.dim))
    }

    /// `self * o`, or an error if a dimension exponent leaves ±127.
    pub fn checked_mul(self, o: Quantity) -> Result<Quantity, UnitError> {
        let dim = self.dim.checked_mul(o.dim).ok_or_else(|| overflow("`*`"))?;
        Ok(Quantity::new(self.value * o.value, dim))
    }

    /// `self / o`, or an error if a dimension exponent leaves ±127.
    pub fn checked_div(self, o: Quantity) -> Result<Quantity, UnitError> {
        let dim = self.dim.checked_div(o.dim).ok_or_else(|| overflow("`/`"))?;
        Ok(Quantity::new(self.value / o.value, dim))
    }

    /// `self ^ n`. Fallible, unlike `mul`, because a literal exponent
    /// (`x^200`) can push a dimension past ±127 in one step.
    pub fn powi(self, n: i32) -> Result<Quantity, UnitError> {
        let dim = self.dim.checked_powi(n).ok_or_else(|| overflow("`^`"))?;
        Ok(Quantity::new(self.value.powi(n), dim))
    }

    /// Square root: every exponent must be even (`m^2` → `m`, `m^3` is an
    /// error) and the value not negative.
    pub fn sqrt(self) -> Result<Quantity, UnitError> {
        let dim = self
            .dim
            .sqrt()
            .ok_or(UnitError::OddRoot { dim: self.dim })?;
        if self.value < 0.0 {
            return Err(UnitError::NegativeRoot { value: self.value });
        }
        Ok(Quantity::new(self.value.sqrt(), dim))
    }

    #[allow(clippy::should_implement_trait)]
    pub fn neg(self) -> Quantity {
        Quantity::new(-self.value, self.dim)
    }

    /// Multiply by a plain factor, keeping the dimension.
    pub fn scale(self, factor: f64) -> Quantity {
        Quantity::new(self.value * factor, self.dim)
    }

    pub fn abs(self) -> Quantity {
        Quantity::new(self.value.abs(), self.dim)
    }

    /// Compare two quantities of the same dimension (`None` when a value is
    /// NaN, as for `f64`).
    pub fn partial_cmp_checked(self, o: Quantity) -> Result<Option<Ordering>, UnitError> {
        self.same_dim(o, "the right operand of a comparison")?;
        Ok(self.value.partial_cmp(&o.value))
    }

    /// The SI value, if the quantity has dimension `dim` and is finite.
    ///
    /// This is where a script's value enters the motion core (`what` names
    /// it: "vmax of joint 2"), so it also rejects NaN and infinities: no
    /// limit or coordinate is meaningful as one.
    pub fn expect(self, dim: Dim, what: &str) -> Result<f64, UnitError> {
        if self.dim != dim {
            return Err(UnitError::Mismatch {
                expected: dim,
                found: self.dim,
                context: what.to_string(),
            });
        }
        if !self.value.is_finite() {
            return Err(UnitError::NonFinite {
                value: self.value,
                context: what.to_string(),
            });
        }
        Ok(self.value)
    }

    /// The value expressed in `unit` (`0.25 m` in `"mm"` is 250). The unit
    /// must have the quantity's dimension. Non-finite values pass through.
    pub fn in_unit(self, unit: &str) -> Result<f64, UnitError> {
        let one = parse_unit(unit)?;
        if one.dim != self.dim {
            return Err(UnitError::Mismatch {
                expected: one.dim,
                found: self.dim,
                context: format!("a value shown in `{unit}`"),
            });
        }
        Ok(self.value / one.value)
    }

    /// The unit [`fmt::Display`] shows this quantity in and its SI value:
    /// mm for lengths (the robot's scale), degrees for plain angles (how
    /// joint angles are read), rad for angular rates, ms below a second.
    pub fn display_unit(&self) -> (String, f64) {
        let fixed = |u: &str, f: f64| (u.to_string(), f);
        match self.dim {
            Dim::NONE => fixed("", 1.0),
            Dim::LENGTH => fixed("mm", 1e-3),
            Dim::ANGLE => fixed("deg", std::f64::consts::PI / 180.0),
            Dim::TIME if self.value != 0.0 && self.value.abs() < 1.0 => fixed("ms", 1e-3),
            Dim::VELOCITY => fixed("mm/s", 1e-3),
            Dim::ACCELERATION => fixed("mm/s^2", 1e-3),
            d => (d.si_unit(), 1.0),
        }
    }
}

fn overflow(op: &str) -> UnitError {
    UnitError::ExponentOverflow {
        context: format!("the result of {op}"),
    }
}

/// A number for people: up to 9 significant digits (hiding the binary
/// rounding of unit conversions), no trailing zeros, exponent form only for
/// very large or small magnitudes.
pub fn fmt_number(v: f64) -> String {
    if !v.is_finite() {
        return if v.is_nan() {
            "NaN".into()
        } else if v > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    if v == 0.0 {
        return "0".into();
    }
    let mag = v.abs().log10().floor();
    if (-4.0..15.0).contains(&mag) {
        let decimals = (8.0 - mag).max(0.0) as usize;
        let s = format!("{v:.decimals$}");
        let s = if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        };
        if s == "-0" { "0".into() } else { s }
    } else {
        format!("{v:.8e}")
            .split_once('e')
            .map(|(m, e)| {
                let m = if m.contains('.') {
                    m.trim_end_matches('0').trim_end_matches('.')
                } else {
                    m
                };
                format!("{m}e{e}")
            })
            .unwrap_or_default()
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (unit, factor) = self.display_unit();
        let n = fmt_number(self.value / factor);
        if unit.is_empty() {
            f.write_str(&n)
        } else {
            write!(f, "{n} {unit}")
        }
    }
}

impl std::ops::Mul for Quantity {
    type Output = Quantity;
    fn mul(self, o: Quantity) -> Quantity {
        Quantity::mul(self, o)
    }
}

impl std::ops::Div for Quantity {
    type Output = Quantity;
    fn div(self, o: Quantity) -> Quantity {
        Quantity::div(self, o)
    }
}

impl std::ops::Neg for Quantity {
    type Output = Quantity;
    fn neg(self) -> Quantity {
        Quantity::neg(self)
    }
}
