//! The dimension of a quantity: integer exponents of length, angle, time and
//! mass.

use std::fmt;

/// Exponents of the base dimensions: metre, radian, second, kilogram.
///
/// Angle is its own base dimension (not dimensionless as in strict SI) so
/// that rad/s, mm/s and 1/s are three different things and a joint limit
/// given in the wrong one is an error rather than a silent misreading.
///
/// The arithmetic on exponents saturates at ±127 instead of overflowing; the
/// `checked_*` forms report it. Exponents that large never describe a real
/// quantity, so saturation only has to avoid a panic, not be meaningful.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct Dim {
    pub length: i8,
    pub angle: i8,
    pub time: i8,
    pub mass: i8,
}

const fn d(length: i8, angle: i8, time: i8, mass: i8) -> Dim {
    Dim {
        length,
        angle,
        time,
        mass,
    }
}

/// Dimensions with a name of their own, and the SI unit they print with.
/// The first matching entry wins, so aliases (torque = energy) come after.
const NAMED: &[(Dim, &str, &str)] = &[
    (Dim::NONE, "dimensionless number", "1"),
    (Dim::LENGTH, "length", "m"),
    (Dim::ANGLE, "angle", "rad"),
    (Dim::TIME, "time", "s"),
    (Dim::MASS, "mass", "kg"),
    (Dim::VELOCITY, "velocity", "m/s"),
    (Dim::ACCELERATION, "acceleration", "m/s^2"),
    (Dim::ANGULAR_VELOCITY, "angular velocity", "rad/s"),
    (Dim::ANGULAR_ACCELERATION, "angular acceleration", "rad/s^2"),
    (Dim::FREQUENCY, "frequency", "Hz"),
    (Dim::AREA, "area", "m^2"),
    (Dim::FORCE, "force", "N"),
    (Dim::ENERGY, "energy or torque", "J"),
    (Dim::MOMENT_OF_INERTIA, "moment of inertia", "kg*m^2"),
];

impl Dim {
    pub const NONE: Dim = d(0, 0, 0, 0);
    pub const LENGTH: Dim = d(1, 0, 0, 0);
    pub const ANGLE: Dim = d(0, 1, 0, 0);
    pub const TIME: Dim = d(0, 0, 1, 0);
    pub const MASS: Dim = d(0, 0, 0, 1);
    /// m/s
    pub const VELOCITY: Dim = d(1, 0, -1, 0);
    /// m/s²
    pub const ACCELERATION: Dim = d(1, 0, -2, 0);
    /// rad/s
    pub const ANGULAR_VELOCITY: Dim = d(0, 1, -1, 0);
    /// rad/s²
    pub const ANGULAR_ACCELERATION: Dim = d(0, 1, -2, 0);
    /// 1/s (Hz). Not an angular velocity: see the type's doc.
    pub const FREQUENCY: Dim = d(0, 0, -1, 0);
    /// m²
    pub const AREA: Dim = d(2, 0, 0, 0);
    /// N = kg·m·s⁻²
    pub const FORCE: Dim = d(1, 0, -2, 1);
    /// J = kg·m²·s⁻²
    pub const ENERGY: Dim = d(2, 0, -2, 1);
    /// N·m. The same dimension as [`Dim::ENERGY`]: `N*m` is how torque
    /// limits are written, and a radian in the denominator (J/rad) would make
    /// every torque limit need one.
    pub const TORQUE: Dim = Dim::ENERGY;
    /// kg·m² (joint inertia)
    pub const MOMENT_OF_INERTIA: Dim = d(2, 0, 0, 1);

    fn zip(self, o: Dim, f: impl Fn(i8, i8) -> Option<i8>) -> Option<Dim> {
        Some(d(
            f(self.length, o.length)?,
            f(self.angle, o.angle)?,
            f(self.time, o.time)?,
            f(self.mass, o.mass)?,
        ))
    }

    /// The dimension of a product (exponents saturate at ±127).
    #[allow(clippy::should_implement_trait)]
    pub fn mul(self, o: Dim) -> Dim {
        self.checked_mul(o).unwrap_or_else(|| {
            d(
                self.length.saturating_add(o.length),
                self.angle.saturating_add(o.angle),
                self.time.saturating_add(o.time),
                self.mass.saturating_add(o.mass),
            )
        })
    }

    /// The dimension of a quotient (exponents saturate at ±127).
    #[allow(clippy::should_implement_trait)]
    pub fn div(self, o: Dim) -> Dim {
        self.checked_div(o).unwrap_or_else(|| {
            d(
                self.length.saturating_sub(o.length),
                self.angle.saturating_sub(o.angle),
                self.time.saturating_sub(o.time),
                self.mass.saturating_sub(o.mass),
            )
        })
    }

    /// The dimension of a power (exponents saturate at ±127).
    pub fn powi(self, n: i8) -> Dim {
        let p = |e: i8| e.saturating_mul(n);
        self.checked_powi(i32::from(n)).unwrap_or(d(
            p(self.length),
            p(self.angle),
            p(self.time),
            p(self.mass),
        ))
    }

    /// Product, or `None` if an exponent would leave ±127.
    pub fn checked_mul(self, o: Dim) -> Option<Dim> {
        self.zip(o, i8::checked_add)
    }

    /// Quotient, or `None` if an exponent would leave ±127.
    pub fn checked_div(self, o: Dim) -> Option<Dim> {
        self.zip(o, i8::checked_sub)
    }

    /// Power, or `None` if an exponent would leave ±127.
    pub fn checked_powi(self, n: i32) -> Option<Dim> {
        let p = |e: i8| i8::try_from(i32::from(e).checked_mul(n)?).ok();
        Some(d(
            p(self.length)?,
            p(self.angle)?,
            p(self.time)?,
            p(self.mass)?,
        ))
    }

    /// Square root: `None` unless every exponent is even.
    pub fn sqrt(self) -> Option<Dim> {
        let h = |e: i8| (e % 2 == 0).then_some(e / 2);
        Some(d(
            h(self.length)?,
            h(self.angle)?,
            h(self.time)?,
            h(self.mass)?,
        ))
    }

    pub fn is_none(self) -> bool {
        self == Dim::NONE
    }

    fn named(&self) -> Option<(&'static str, &'static str)> {
        NAMED
            .iter()
            .find(|(dim, _, _)| dim == self)
            .map(|&(_, name, unit)| (name, unit))
    }

    /// What people call this dimension ("length", "angular velocity"), or,
    /// for the unnamed ones, its unit in mathematical form such as `m·s⁻³`.
    pub fn name(&self) -> String {
        match self.named() {
            Some((name, _)) => name.to_string(),
            None => self.math_form(),
        }
    }

    /// The SI unit in the spelling [`super::parse_unit`] reads back
    /// ("rad/s^2", "kg*m^2", "m/s^3"); "1" for a dimensionless number.
    pub fn si_unit(&self) -> String {
        if let Some((_, unit)) = self.named() {
            return unit.to_string();
        }
        let mut out = String::new();
        for (sym, e) in self.factors() {
            if e > 0 {
                if !out.is_empty() {
                    out.push('*');
                }
                push_ascii_power(&mut out, sym, e);
            }
        }
        if out.is_empty() {
            out.push('1');
        }
        for (sym, e) in self.factors() {
            if e < 0 {
                out.push('/');
                push_ascii_power(&mut out, sym, -i16::from(e));
            }
        }
        out
    }

    /// Described with its article and an example unit, as error messages
    /// use it: "an angular velocity (rad/s)", "a quantity in m·s⁻³ (m/s^3)",
    /// "a plain number (no unit)".
    pub fn described(&self) -> String {
        match self.named() {
            Some(_) if self.is_none() => "a plain number (no unit)".to_string(),
            Some((name, unit)) => {
                let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
                    "an"
                } else {
                    "a"
                };
                format!("{article} {name} ({unit})")
            }
            None => format!("a quantity in {} ({})", self.math_form(), self.si_unit()),
        }
    }

    fn factors(&self) -> [(&'static str, i8); 4] {
        [
            ("kg", self.mass),
            ("m", self.length),
            ("rad", self.angle),
            ("s", self.time),
        ]
    }

    fn math_form(&self) -> String {
        let mut out = String::new();
        for (sym, e) in self.factors() {
            if e == 0 {
                continue;
            }
            if !out.is_empty() {
                out.push('·');
            }
            out.push_str(sym);
            if e != 1 {
                out.push_str(&superscript(i16::from(e)));
            }
        }
        if out.is_empty() {
            out.push('1');
        }
        out
    }
}

fn push_ascii_power(out: &mut String, sym: &str, e: impl Into<i16>) {
    let e = e.into();
    out.push_str(sym);
    if e != 1 {
        out.push('^');
        out.push_str(&e.to_string());
    }
}

fn superscript(e: i16) -> String {
    const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
    e.to_string()
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            c => c.to_digit(10).map_or(c, |v| DIGITS[v as usize]),
        })
        .collect()
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.name())
    }
}
