//! Simulator parameters set from the script's `card` block: the card's loop
//! constants at card level, the amplifier and motor per axis.
//!
//! Names are the fields of [`SimParams`] (documented there with their
//! sources); values are plain SI numbers (V, A, Ω, H, A/V), or quantities for
//! the fields that are times (`…_s`) or frequencies (`…_hz`). They only
//! affect `pmo run` on the simulator: the pulse program is the same.

use pmo_stdlib::units::Dim;
use rhai::Dynamic;
use serde_json::Value;

use super::error::ScriptError;
use super::quantity::expect;
use crate::sim::SimParams;
use pmo_lang::codes;

/// Card-level simulator settings: top-level fields of `SimParams`, then `SimParams::card`.
pub const CARD: &[&str] = &[
    "substep_hz",
    "dynamics_every",
    "friction_smoothing",
    "gain_divisor",
    "offset_codes",
    "dac_full_scale_v",
    "dac_bits",
    "fv_full_scale_hz",
    "fv_filter_s",
];
const TOP_LEVEL: &[&str] = &["substep_hz", "dynamics_every", "friction_smoothing"];

/// Per-axis simulator settings: the fields of `DriveParams`.
pub const DRIVE: &[&str] = &[
    "velocity_gain",
    "velocity_integral_s",
    "peak_current",
    "bus_voltage",
    "torque_constant",
    "armature_resistance",
    "armature_inductance",
];

/// The value of a simulator setting in SI, checked for its dimension.
fn si_value(name: &str, v: &Dynamic) -> Result<f64, ScriptError> {
    let dim = if name.ends_with("_s") {
        Dim::TIME
    } else if name.ends_with("_hz") {
        Dim::NONE.div(Dim::TIME)
    } else {
        Dim::NONE
    };
    let x = expect(v, dim, &format!("the simulator's {name}"))?;
    // Only the controller offset may be zero or negative.
    if !(x.is_finite() && (x > 0.0 || name == "offset_codes")) {
        return Err(ScriptError::say(
            &codes::SETTING_OUT_OF_RANGE,
            format!("the simulator's {name} must be a positive finite number, found {x}"),
        ));
    }
    Ok(x)
}

/// Writes `x` at `path` in the serialised parameters and reads them back, so
/// that the serde definitions stay the one place the fields are listed.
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
    *sim = serde_json::from_value(tree).map_err(|e| {
        ScriptError::say(
            &codes::SETTING_OUT_OF_RANGE,
            format!(
                "the simulator's {} cannot be {x}: {e}",
                path.last().unwrap_or(&"")
            ),
        )
    })?;
    Ok(())
}

pub fn set_card(sim: &mut SimParams, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    let x = si_value(name, v)?;
    if TOP_LEVEL.contains(&name) {
        patch(sim, &[name], x)
    } else {
        patch(sim, &["card", name], x)
    }
}

pub fn set_drive(
    sim: &mut SimParams,
    axis: usize,
    name: &str,
    v: &Dynamic,
) -> Result<(), ScriptError> {
    let x = si_value(name, v)?;
    let index = (axis - 1).to_string();
    patch(sim, &["drives", &index, name], x)
}
