//! The `robot` and `card` blocks: `__robot`, `__robot_set`, `__joint_set`,
//! `__card`, `__card_set`, `__axis_set`.
//!
//! Each value is checked for its dimension (`vmax 0.5 mm/s` names the
//! angular velocity it needed) and its range (gain 0–63, a DDA period the
//! card can do, encoder > 0) when it is set, so the error points at the
//! setting's statement.

use pmo_stdlib::dda::{DdaClock, PCL832_MAX_PULSES};
use pmo_stdlib::kinematics::{Arm, ElbowSide};
use pmo_stdlib::program::AxisHeader;
use pmo_stdlib::robot::Choice;
use pmo_stdlib::units::Dim;
use rhai::{Dynamic, ImmutableString, Module, NativeCallContext};

use pmo_lang::codes;

use super::error::{Res, ScriptError, number, out_of_range, type_mismatch};
use super::path::{ScriptPoint, short_type};
use super::quantity::{as_quantity, expect};
use super::sim_settings;
use super::state::{MotionState, StateHandle};

pub const ROBOT_SETTINGS: &[&str] = &["plane_x", "elbow", "arm", "resolution", "blend", "home"];

/// The largest corner-blending tolerance, m (as the resolution's range).
pub(crate) const MAX_BLEND: f64 = 0.1;
pub const JOINT_SETTINGS: &[&str] = &["vmax", "amax", "min", "max"];
pub const CARD_SETTINGS: &[&str] = &["dda", "base", "max_pulses"];
pub const DH_SETTINGS: &[&str] = &["a", "d", "alpha"];
pub const AXIS_SETTINGS: &[&str] = &["joint", "gear", "encoder", "gain", "invert"];

fn unknown(kind: &str, name: &str, known: &[&str]) -> ScriptError {
    let near = pmo_lang::suggest::did_you_mean(name, known);
    let help = match near {
        Some(k) => format!("did you mean `{k}`?"),
        None => format!("the {kind} settings are: {}", known.join(", ")),
    };
    ScriptError::new(&codes::UNKNOWN_SETTING, &[name, kind, &help])
}

/// A setting whose value has the right kind but is outside what the robot or card can do.
fn range(message: impl Into<String>) -> ScriptError {
    ScriptError::say(&codes::SETTING_OUT_OF_RANGE, message)
}

/// A whole number in `lo..=hi`, given as an integer or an integral dimensionless quantity.
fn integer(v: &Dynamic, what: &str, lo: i64, hi: i64) -> Result<i64, ScriptError> {
    let x = expect(v, Dim::NONE, what)?;
    if x.fract() != 0.0 {
        return Err(type_mismatch(what, "a whole number", &number(x)));
    }
    if x < lo as f64 || x > hi as f64 {
        return Err(out_of_range(what, &number(x), &format!("{lo}–{hi}")));
    }
    Ok(x as i64)
}

fn word(v: &Dynamic, what: &str, words: &[&str]) -> Result<String, ScriptError> {
    let list = words.join(", ");
    let s = v.clone().into_immutable_string().map_err(|_| {
        type_mismatch(
            what,
            &format!("one of {list}"),
            &format!("a {}", short_type(v)),
        )
    })?;
    if words.contains(&s.as_str()) {
        Ok(s.to_string())
    } else {
        Err(ScriptError::new(
            &codes::BAD_SETTING_VALUE,
            &[&s, what, &list, &format!("write `{what} {};`", words[0])],
        ))
    }
}

/// Why a setting of the robot's geometry or start is fixed once motion began.
const FIXES_POSE: &str = pmo_stdlib::compiler::FIXES_POSE;
/// Why an axis's mapping to its joint is fixed once motion began.
const COUNTS_PULSES: &str = pmo_stdlib::compiler::COUNTS_PULSES;

fn robot_set(s: &mut MotionState, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    if matches!(name, "plane_x" | "home") {
        s.fixed_after_motion(&format!("`{}`", name.replace('_', " ")), FIXES_POSE)?;
    }
    match name {
        "plane_x" => {
            let x = expect(v, Dim::LENGTH, "the plane's x")?;
            let d2 = s.robot.kinematics.dh[1].d;
            if (x + d2).abs() > 1e-5 {
                return Err(range(format!(
                    "with joint 1 fixed at 90° the wrist centre moves in the plane x = {:.2} mm (−d2), not {:.2} mm",
                    -d2 * 1e3,
                    x * 1e3
                ))
                .help(format!("write `plane x = {:.2} mm;`", -d2 * 1e3)));
            }
            s.plane_x = x;
        }
        "elbow" => {
            s.robot.elbow = match word(v, "elbow", &["up", "down", "auto"])?.as_str() {
                "up" => Choice::Fixed(ElbowSide::Up),
                "down" => Choice::Fixed(ElbowSide::Down),
                _ => Choice::Auto,
            }
        }
        "arm" => {
            s.robot.arm = match word(v, "arm", &["left", "right", "auto"])?.as_str() {
                "left" => Choice::Fixed(Arm::Left),
                "right" => Choice::Fixed(Arm::Right),
                _ => Choice::Auto,
            }
        }
        "resolution" => {
            let r = expect(v, Dim::LENGTH, "the resolution")?;
            if !(1e-6..=0.1).contains(&r) {
                return Err(range(format!(
                    "the resolution must be between 0.001 mm and 100 mm, found {} mm",
                    r * 1e3
                )));
            }
            s.robot.resolution = r;
        }
        "blend" => {
            let t = expect(v, Dim::LENGTH, "the blending tolerance")?;
            if !(0.0..=MAX_BLEND).contains(&t) {
                return Err(range(format!(
                    "the blending tolerance must be between 0 mm and 100 mm, found {} mm",
                    number(t * 1e3)
                ))
                .help("for example `blend 0.5 mm`; `blend 0 mm` stops exactly at the corners"));
            }
            s.robot.blend = t;
        }
        "home" => {
            let p = v.clone().try_cast::<ScriptPoint>().ok_or_else(|| {
                type_mismatch(
                    "home",
                    "joint angles (θ1, θ2, θ3) or a wrist-centre point",
                    &format!("a {}", short_type(v)),
                )
            })?;
            let q = match p.as_angles() {
                Some(q) => q,
                None => {
                    let point = p.resolve(s)?;
                    pmo_stdlib::joint_path::solve(&s.robot, &point, &s.robot.home)
                        .map_err(|e| ScriptError::motion(&e.into()))?
                }
            };
            s.robot
                .kinematics
                .check_limits(&q)
                .map_err(|e| ScriptError::motion(&e.into()))?;
            s.robot.home = q;
        }
        other => return Err(unknown("robot", other, ROBOT_SETTINGS)),
    }
    Ok(())
}

fn joint_set(s: &mut MotionState, n: i64, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    if matches!(name, "min" | "max") {
        s.fixed_after_motion(
            &format!("the range of joint {n}"),
            "the program records it with the robot's geometry",
        )?;
    }
    let position_joint = (1..=3).contains(&n);
    if !(1..=6).contains(&n) || (!position_joint && matches!(name, "vmax" | "amax")) {
        return Err(range(format!(
            "the PUMA 560 has joints 1 to 6 and velocity limits for the position joints 1 to 3; there is no `{name}` for joint {n}"
        )));
    }
    let j = (n - 1) as usize;
    let what = |w: &str| format!("{w} of joint {n}");
    match name {
        "vmax" => {
            let x = expect(v, Dim::ANGULAR_VELOCITY, &what("vmax"))?;
            if x <= 0.0 {
                return Err(range(format!("vmax of joint {n} must be positive")));
            }
            s.robot.limits.vmax[j] = x;
        }
        "amax" => {
            let x = expect(v, Dim::ANGULAR_ACCELERATION, &what("amax"))?;
            if x <= 0.0 {
                return Err(range(format!("amax of joint {n} must be positive")));
            }
            s.robot.limits.amax[j] = Some(x);
        }
        "min" => s.robot.kinematics.limits[j].min = expect(v, Dim::ANGLE, &what("min"))?,
        "max" => s.robot.kinematics.limits[j].max = expect(v, Dim::ANGLE, &what("max"))?,
        other => return Err(unknown("joint", other, JOINT_SETTINGS)),
    }
    let r = s.robot.kinematics.limits[j];
    if r.min > r.max {
        return Err(range(format!(
            "joint {n}: min ({:.2}°) is above max ({:.2}°)",
            r.min.to_degrees(),
            r.max.to_degrees()
        )));
    }
    Ok(())
}

/// `dh N { a E; d E; alpha E; }`: one row of the Denavit–Hartenberg table
/// (Table 1 by default). The closed-form inverse kinematics assumes the PUMA's
/// structure, so only the lengths and twists change, not the kind of joint.
fn dh_set(s: &mut MotionState, n: i64, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    s.fixed_after_motion(&format!("DH row {n}"), FIXES_POSE)?;
    if !(1..=6).contains(&n) {
        return Err(out_of_range("the DH row", &n.to_string(), "1–6"));
    }
    let row = &mut s.robot.kinematics.dh[(n - 1) as usize];
    let what = |w: &str| format!("{w} of DH row {n}");
    match name {
        "a" => row.a = expect(v, Dim::LENGTH, &what("a"))?,
        "d" => row.d = expect(v, Dim::LENGTH, &what("d"))?,
        "alpha" => row.alpha = expect(v, Dim::ANGLE, &what("alpha"))?,
        other => return Err(unknown("dh", other, DH_SETTINGS)),
    }
    Ok(())
}

fn card_set(s: &mut MotionState, id: i64, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    match name {
        "dda" => {
            let t = expect(v, Dim::TIME, "the DDA period")?;
            DdaClock::new(s.card.tick, t).map_err(|e| ScriptError::motion(&e.into()))?;
            s.card.requested_period = t;
            s.dda_id = Some(id);
        }
        "base" => {
            s.fixed_after_motion("the card's base address", "the card is in use at it")?;
            let base = integer(v, "the card's base address", 0, 0xFFFF)? as u16;
            pmo_stdlib::dda::check_pcl832_base(base).map_err(|range| {
                out_of_range("the card's base address", &format!("{base:#x}"), &range)
            })?;
            s.base = base;
        }
        // A lower cap than the card's own 12 bits, e.g. to keep a margin on a weak axis.
        "max_pulses" => {
            let max = integer(v, "max_pulses", 1, i64::from(PCL832_MAX_PULSES))?;
            s.card.max_pulses_per_cycle = max as u32;
        }
        other if let Some(r) = sim_settings::find(sim_settings::CARD, other) => {
            s.fixed_after_motion(&format!("the simulator's `{other}`"), SIMULATED_HARDWARE)?;
            sim_settings::set_card(&mut s.sim, r, v)?
        }
        other => {
            let known: Vec<&str> = CARD_SETTINGS
                .iter()
                .copied()
                .chain(sim_settings::names(sim_settings::CARD))
                .collect();
            return Err(unknown("card", other, &known));
        }
    }
    Ok(())
}

/// Why a simulator parameter is fixed once motion began.
const SIMULATED_HARDWARE: &str = "it is the simulated hardware, the same for a whole program";

fn axis_set(s: &mut MotionState, n: i64, name: &str, v: &Dynamic) -> Result<(), ScriptError> {
    let axes = pmo_stdlib::program::AXES;
    if !(1..=axes as i64).contains(&n) {
        return Err(out_of_range(
            "the axis number",
            &n.to_string(),
            &format!("1–{axes}"),
        ));
    }
    if let Some(r) = sim_settings::find(sim_settings::DRIVE, name) {
        s.fixed_after_motion(
            &format!("the simulator's `{name}` of axis {n}"),
            SIMULATED_HARDWARE,
        )?;
        return sim_settings::set_drive(&mut s.sim, n as usize, r, v);
    }
    if !AXIS_SETTINGS.contains(&name) {
        let known: Vec<&str> = AXIS_SETTINGS
            .iter()
            .copied()
            .chain(sim_settings::names(sim_settings::DRIVE))
            .collect();
        return Err(unknown("axis", name, &known));
    }
    if name != "gain" || !s.card.axes.iter().any(|a| i64::from(a.axis) == n) {
        let what = match name {
            "gain" => format!("the axes in use (axis {n} is not one)"),
            "invert" => format!("the direction of axis {n}"),
            "gear" => format!("the gear ratio of axis {n}"),
            _ => format!("the {name} of axis {n}"),
        };
        s.fixed_after_motion(&what, COUNTS_PULSES)?;
    }
    let joint = match name {
        "joint" => Some(integer(v, &format!("the joint of axis {n}"), 1, 3)? as u8),
        _ => None,
    };
    if let Some(j) = joint
        && let Some(other) = s
            .card
            .axes
            .iter()
            .find(|a| a.joint == j && i64::from(a.axis) != n)
    {
        return Err(range(format!(
            "joint {j} is already driven by axis {}",
            other.axis
        )));
    }
    let idx = match s.card.axes.iter().position(|a| i64::from(a.axis) == n) {
        Some(i) => i,
        None => {
            let axis = n as u8;
            s.card.axes.push(AxisHeader {
                axis,
                joint: axis,
                gear: 1.0,
                encoder: 1000,
                sign: 1,
                gain: 8,
            });
            s.card.axes.sort_by_key(|a| a.axis);
            s.card.axes.iter().position(|a| a.axis == axis).unwrap_or(0)
        }
    };
    let a = &mut s.card.axes[idx];
    match name {
        "joint" => a.joint = joint.unwrap_or(a.joint),
        "gear" => {
            let g = expect(v, Dim::NONE, &format!("the gear ratio of axis {n}"))?;
            if g <= 0.0 {
                return Err(range(format!(
                    "the gear ratio of axis {n} must be positive, found {g}"
                )));
            }
            a.gear = g;
        }
        "encoder" => {
            a.encoder = integer(
                v,
                &format!("the encoder of axis {n} (pulses per revolution)"),
                1,
                1 << 24,
            )? as u32
        }
        "gain" => {
            let max = i64::from(pmo_stdlib::dda::PCL832_MAX_GAIN);
            a.gain = integer(v, &format!("the gain of axis {n}"), 0, max)? as u8
        }
        "invert" => {
            let on = v
                .as_bool()
                .map_err(|_| ScriptError::new(&codes::SETTING_TAKES_NO_VALUE, &["invert"]))?;
            a.sign = if on { -1 } else { 1 };
        }
        _ => {}
    }
    Ok(())
}

pub fn register(m: &mut Module) {
    reg!(m, "__robot", |ctx: NativeCallContext,
                        id: i64,
                        model: ImmutableString|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |_| {
            if model != "puma560" {
                return Err(range(format!("unknown robot `{model}`"))
                    .help("the robot pmo knows is `puma560`"));
            }
            Ok(())
        })
        .map_err(|e| e.at(id))?)
    });
    reg!(m, "__robot_set", |ctx: NativeCallContext,
                            id: i64,
                            name: ImmutableString,
                            v: Dynamic|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |s| robot_set(s, &name, &v)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__joint_set", |ctx: NativeCallContext,
                            id: i64,
                            n: i64,
                            name: ImmutableString,
                            v: Dynamic|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |s| joint_set(s, n, &name, &v)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__dh_set", |ctx: NativeCallContext,
                         id: i64,
                         n: i64,
                         name: ImmutableString,
                         v: Dynamic|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |s| dh_set(s, n, &name, &v)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__card", |ctx: NativeCallContext,
                       id: i64,
                       model: ImmutableString|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |s| {
            if model != "pcl832" {
                return Err(
                    range(format!("unknown card `{model}`")).help("the card pmo knows is `pcl832`")
                );
            }
            // The first card block lists its axes: start from none. A later
            // one changes only the settings it names.
            if !s.started() {
                s.card.axes.clear();
            }
            Ok(())
        })
        .map_err(|e| e.at(id))?)
    });
    reg!(m, "__card_set", |ctx: NativeCallContext,
                           id: i64,
                           name: ImmutableString,
                           v: Dynamic|
     -> Res<()> {
        Ok(StateHandle::with(&ctx, |s| card_set(s, id, &name, &v)).map_err(|e| e.at(id))?)
    });
    reg!(m, "__axis_set", |ctx: NativeCallContext,
                           id: i64,
                           n: Dynamic,
                           name: ImmutableString,
                           v: Dynamic|
     -> Res<()> {
        let num = as_quantity(&n)
            .filter(|q| q.dim == Dim::NONE && q.value.fract() == 0.0)
            .map(|q| q.value);
        let n = num.ok_or_else(|| {
            type_mismatch(
                "an axis number",
                "a whole number",
                &format!("a {}", short_type(&n)),
            )
            .at(id)
        })?;
        let axes = pmo_stdlib::program::AXES as f64;
        if !(1.0..=axes).contains(&n) {
            return Err(
                out_of_range("the axis number", &number(n), &format!("1–{axes}"))
                    .at(id)
                    .into(),
            );
        }
        Ok(StateHandle::with(&ctx, |s| axis_set(s, n as i64, &name, &v)).map_err(|e| e.at(id))?)
    });
}
