//! Simulator parameters set from the script's `card` block: the card's loop
//! constants at card level, the amplifier and motor per axis.
//!
//! Names are the fields of [`SimParams`] (documented there with their
//! sources); values are plain SI numbers (V, A, Ω, H, A/V), or quantities for
//! the fields that are times (`…_s`) or frequencies (`…_hz`). They only
//! affect `pmo run` on the simulator: the pulse program is the same.
//!
//! Every setting has a range ([`Range`], E0309): a value outside it would
//! hang the simulator (a sub-step rate of 1 THz), overflow it (a 64-bit DAC)
//! or model no real drive, so it is refused where it is written.

use pmo_stdlib::units::Dim;
use rhai::Dynamic;
use serde_json::Value;

use super::error::{ScriptError, number, type_mismatch};
use super::quantity::expect;
use crate::sim::SimParams;
use pmo_lang::codes;

/// What values a simulator setting takes.
pub struct Range {
    pub name: &'static str,
    pub min: f64,
    pub max: f64,
    /// Unit of `min` and `max` as the docs write them (SI).
    pub unit: &'static str,
    /// A whole number (a count).
    pub whole: bool,
}

const fn range(name: &'static str, min: f64, max: f64, unit: &'static str) -> Range {
    Range {
        name,
        min,
        max,
        unit,
        whole: false,
    }
}

const fn count(name: &'static str, min: f64, max: f64) -> Range {
    Range {
        name,
        min,
        max,
        unit: "",
        whole: true,
    }
}

/// Card-level simulator settings: top-level fields of `SimParams`, then `SimParams::card`.
pub const CARD: &[Range] = &[
    range("substep_hz", 1e3, 1e6, "Hz"),
    count("dynamics_every", 1.0, 1000.0),
    range("friction_smoothing", 1e-6, 1.0, "rad/s"),
    range("gain_divisor", 0.01, 1000.0, ""),
    range("offset_codes", -2047.0, 2047.0, "DAC codes"),
    range("dac_full_scale_v", 0.1, 100.0, "V"),
    count("dac_bits", 8.0, 16.0),
    range("fv_full_scale_hz", 1e3, 1e7, "Hz"),
    range("fv_filter_s", 1e-6, 1.0, "s"),
];
const TOP_LEVEL: &[&str] = &["substep_hz", "dynamics_every", "friction_smoothing"];

/// Per-axis simulator settings: the fields of `DriveParams`.
pub const DRIVE: &[Range] = &[
    range("velocity_gain", 0.01, 1000.0, "A/V"),
    range("velocity_integral_s", 1e-4, 10.0, "s"),
    range("peak_current", 0.1, 100.0, "A"),
    range("bus_voltage", 1.0, 1000.0, "V"),
    range("torque_constant", 1e-3, 10.0, "N·m/A"),
    range("armature_resistance", 0.01, 100.0, "Ω"),
    range("armature_inductance", 1e-6, 1.0, "H"),
];

/// The setting called `name` in `table`.
pub fn find(table: &'static [Range], name: &str) -> Option<&'static Range> {
    table.iter().find(|r| r.name == name)
}

/// The names of `table`'s settings.
pub fn names(table: &[Range]) -> impl Iterator<Item = &'static str> + '_ {
    table.iter().map(|r| r.name)
}

/// The value of a simulator setting in SI, checked for its dimension and range.
fn si_value(r: &Range, v: &Dynamic) -> Result<f64, ScriptError> {
    let name = r.name;
    let dim = if name.ends_with("_s") {
        Dim::TIME
    } else if name.ends_with("_hz") {
        Dim::NONE.div(Dim::TIME)
    } else {
        Dim::NONE
    };
    let what = format!("the simulator's {name}");
    let x = expect(v, dim, &what)?;
    if r.whole && x.fract() != 0.0 {
        return Err(type_mismatch(&what, "a whole number", &number(x)));
    }
    if !(x >= r.min && x <= r.max) {
        let unit = if r.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", r.unit)
        };
        return Err(ScriptError::say(
            &codes::SETTING_OUT_OF_RANGE,
            format!(
                "the simulator's {name} must be from {} to {}{unit}, found {}",
                number(r.min),
                number(r.max),
                number(x)
            ),
        )
        .help("the defaults and what each setting models are in runtime/src/sim/params.rs"));
    }
    Ok(x)
}

/// Writes `x` at `path` in the serialised parameters and reads them back, so
/// that the serde definitions stay the one place the fields are listed. The
/// value was checked against its [`Range`], so a serde failure is a bug.
fn patch(sim: &mut SimParams, path: &[&str], x: f64) -> Result<(), ScriptError> {
    let mut tree = serde_json::to_value(&*sim).unwrap_or(Value::Null);
    let mut slot = &mut tree;
    for key in path {
        slot = match key.parse::<usize>() {
            Ok(i) => &mut slot[i],
            Err(_) => &mut slot[*key],
        };
    }
    *slot = if x.fract() == 0.0 && x.abs() < 1e15 {
        Value::from(x as i64)
    } else {
        Value::from(x)
    };
    *sim = serde_json::from_value(tree).map_err(|_| {
        ScriptError::new(
            &codes::INTERNAL,
            &[&format!("the simulator's {} was not set", path.join("."))],
        )
    })?;
    Ok(())
}

pub fn set_card(sim: &mut SimParams, r: &Range, v: &Dynamic) -> Result<(), ScriptError> {
    let x = si_value(r, v)?;
    if TOP_LEVEL.contains(&r.name) {
        patch(sim, &[r.name], x)
    } else {
        patch(sim, &["card", r.name], x)
    }
}

pub fn set_drive(
    sim: &mut SimParams,
    axis: usize,
    r: &Range,
    v: &Dynamic,
) -> Result<(), ScriptError> {
    let x = si_value(r, v)?;
    let index = (axis - 1).to_string();
    patch(sim, &["drives", &index, r.name], x)
}
