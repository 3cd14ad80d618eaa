//! The error a `__` function raises: a code of lang's one table
//! ([`pmo_lang::codes`]) with its arguments, and the span id of the statement
//! (or path segment) that caused it.
//!
//! It travels through Rhai as the value of an `ErrorRuntime`, so a script's
//! `try`/`catch` sees it like any thrown value, and [`ScriptError::from_rhai`]
//! finds it again under Rhai's call-stack wrappers.

use super::budget::mib;
use pmo_lang::codes::{self, ErrorCode};
use pmo_stdlib::error::{Located, MotionError};
use pmo_stdlib::geometry::GeometryError;
use pmo_stdlib::kinematics::{Arm, Elbow, ElbowSide, KinematicsError};
use pmo_stdlib::profile::ProfileError;
use pmo_stdlib::pulses::PulseError;
use pmo_stdlib::units::UnitError;
use rhai::{Dynamic, EvalAltResult, Position};

/// A failure of a pmo function, pointing at its statement.
#[derive(Debug, Clone, PartialEq)]
pub struct ScriptError {
    /// The catalogue entry (`E…` number, message template, help).
    pub code: &'static ErrorCode,
    /// The values filled into the code's message template, in order.
    pub args: Vec<String>,
    /// Index into lang's source map; `None` if unknown.
    pub span_id: Option<usize>,
    /// Replaces the table's help when set.
    pub help: Option<String>,
}

/// What every registered function returns.
pub(crate) type Res<T> = Result<T, Box<EvalAltResult>>;

fn mm(v: f64) -> String {
    format!("{:.3} mm", v * 1e3)
}

/// An integer in groups of three digits: 10 000 000.
fn grouped(n: u64) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

/// A duration as a person reads it: seconds, minutes or hours.
fn duration(seconds: f64) -> String {
    if !seconds.is_finite() || seconds > 1e9 {
        format!("{seconds:.3e} s")
    } else if seconds >= 7200.0 {
        format!("{:.1} h", seconds / 3600.0)
    } else if seconds >= 120.0 {
        format!("{:.1} min", seconds / 60.0)
    } else {
        format!("{seconds:.3} s")
    }
}

fn point_mm(p: &[f64; 3]) -> String {
    format!(
        "({:.3} mm, {:.3} mm, {:.3} mm)",
        p[0] * 1e3,
        p[1] * 1e3,
        p[2] * 1e3
    )
}

impl ScriptError {
    /// An error `code` with its message arguments `args`.
    pub fn new(code: &'static ErrorCode, args: &[&str]) -> Self {
        ScriptError {
            code,
            args: args.iter().map(|s| s.to_string()).collect(),
            span_id: None,
            help: None,
        }
    }

    /// A whole-sentence error under `code` (one whose template is `{0}`-led).
    pub fn say(code: &'static ErrorCode, message: impl Into<String>) -> Self {
        ScriptError {
            code,
            args: vec![message.into()],
            span_id: None,
            help: None,
        }
    }

    /// The message: the code's template filled with [`ScriptError::args`].
    pub fn message(&self) -> String {
        let args: Vec<&str> = self.args.iter().map(String::as_str).collect();
        self.code.message(&args)
    }

    /// The help: this error's own, else the code's; `None` when neither has any.
    pub fn help_text(&self) -> Option<String> {
        let args: Vec<&str> = self.args.iter().map(String::as_str).collect();
        self.help
            .clone()
            .or_else(|| self.code.help(&args))
            .filter(|h| !h.is_empty())
    }

    /// Places the error at the statement with span id `id`, unless already placed.
    pub fn at(mut self, id: i64) -> Self {
        if self.span_id.is_none() {
            self.span_id = usize::try_from(id).ok();
        }
        self
    }

    /// Replaces the code's help with `help`.
    pub fn help(mut self, help: impl Into<String>) -> Self {
        self.help = Some(help.into());
        self
    }

    /// As a Rhai error.
    pub fn into_rhai(self) -> Box<EvalAltResult> {
        Box::new(EvalAltResult::ErrorRuntime(
            Dynamic::from(self),
            Position::NONE,
        ))
    }

    /// The pmo error inside a Rhai error, looking through the function-call wrappers.
    pub fn from_rhai(err: &EvalAltResult) -> Option<ScriptError> {
        match err {
            EvalAltResult::ErrorRuntime(value, _) => value.clone().try_cast::<ScriptError>(),
            EvalAltResult::ErrorInFunctionCall(_, _, inner, _) => Self::from_rhai(inner),
            // The budget stops a script with its error as the token.
            EvalAltResult::ErrorTerminated(value, _) => value.clone().try_cast::<ScriptError>(),
            _ => None,
        }
    }

    /// A unit error, classified.
    pub(crate) fn unit(e: UnitError) -> Self {
        match &e {
            UnitError::Unknown { unit, suggestion } => {
                let help = match suggestion {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => "known units include mm, m, deg, rad, s, ms, mm/s, rad/s, rad/s^2, kg, J, N*m".into(),
                };
                ScriptError::new(&codes::UNKNOWN_UNIT, &[unit, &help])
            }
            UnitError::Syntax { .. } => ScriptError::say(&codes::MALFORMED_UNIT, e.to_string()),
            UnitError::Mismatch {
                expected,
                found,
                context,
            } => {
                let (unit, _) = pmo_stdlib::units::Quantity::new(1.0, *expected).display_unit();
                let help = format!("write it in {unit}, like `1 {unit}`");
                let help = if expected.is_none() {
                    "give it without a unit".to_string()
                } else {
                    help
                };
                ScriptError::new(
                    &codes::DIMENSION_MISMATCH,
                    &[context, &expected.described(), &found.described(), &help],
                )
            }
            UnitError::NonFinite { .. } => ScriptError::say(&codes::NON_FINITE, e.to_string()),
            _ => ScriptError::say(&codes::SCRIPT_ERROR, e.to_string()),
        }
    }

    /// A motion-core error, classified into lang's table.
    pub(crate) fn motion(e: &MotionError) -> Self {
        let whole = |code: &'static ErrorCode| ScriptError::say(code, e.to_string());
        match e {
            MotionError::Unit(u) => Self::unit(u.clone()),
            MotionError::Fixed(f) => ScriptError::new(&codes::SETTING_FIXED, &[&f.what, f.why]),
            MotionError::Geometry(g) => match g {
                GeometryError::NonFinite { .. } => whole(&codes::NON_FINITE),
                GeometryError::RadiusTooSmall {
                    radius, half_chord, ..
                } => ScriptError::new(
                    &codes::ARC_RADIUS_TOO_SMALL,
                    &[&mm(*radius), &mm(*half_chord)],
                ),
                GeometryError::EmptyPath => ScriptError::new(&codes::EMPTY_PATH, &["?"]),
                // the runtime checks a tolerance before planning (E0309, E0706)
                GeometryError::BadTolerance { .. } => whole(&codes::SETTING_OUT_OF_RANGE),
                GeometryError::Gap { .. } => whole(&codes::SCRIPT_ERROR),
                GeometryError::ZeroLength { .. }
                | GeometryError::BadStep { .. }
                | GeometryError::TooManySamples { .. }
                | GeometryError::OutOfRange { .. } => whole(&codes::SEGMENT_UNUSABLE),
                _ => whole(&codes::DEGENERATE_ARC),
            },
            MotionError::Kinematics(k) => match k {
                KinematicsError::OutOfReach { point, .. } => {
                    ScriptError::new(&codes::UNREACHABLE, &[&point_mm(point), &e.to_string()])
                }
                KinematicsError::JointLimit {
                    joint,
                    angle,
                    min,
                    max,
                    other_configuration,
                } => ScriptError::new(
                    &codes::JOINT_RANGE,
                    &[
                        &joint.to_string(),
                        &format!("{:.2}°", angle.to_degrees()),
                        &format!("{:.1}° to {:.1}°", min.to_degrees(), max.to_degrees()),
                        &joint_range_help(&e.to_string(), *other_configuration),
                    ],
                ),
                KinematicsError::Singular { .. } => {
                    ScriptError::new(&codes::SINGULARITY, &["this point", &e.to_string()])
                }
                KinematicsError::NonFinite => whole(&codes::NON_FINITE),
            },
            MotionError::Profile(p) => match p {
                ProfileError::TooFast {
                    lambda,
                    joint,
                    asked,
                    allowed,
                } => ScriptError::new(
                    &codes::VELOCITY_LIMIT,
                    &[
                        &mm(*lambda),
                        &joint.to_string(),
                        &format!("{} rad/s", four_decimals(*asked)),
                        &format!("{} rad/s", four_decimals(*allowed)),
                    ],
                ),
                ProfileError::EnergyTooHigh {
                    energy, max_energy, ..
                } => ScriptError::new(
                    &codes::ENERGY_TOO_HIGH,
                    &[
                        &format!("{} J", four_decimals(*energy)),
                        &format!("{} J", four_decimals(*max_energy)),
                    ],
                ),
                ProfileError::BadSpeed { lambda, speed } => ScriptError::new(
                    &codes::SPEED_NOT_POSITIVE,
                    &[&format!("{:.4} mm/s", speed * 1e3), &mm(*lambda)],
                ),
                ProfileError::NotAtStart { robot, start, .. } => ScriptError::new(
                    &codes::MOVE_NOT_AT_START,
                    &[&point_mm(start), &point_mm(robot), "<path>"],
                ),
                ProfileError::BadEnergy { energy } => ScriptError::new(
                    &codes::BAD_PROFILE_ARGUMENT,
                    &[
                        "constant_energy",
                        "a positive energy",
                        &format!("{energy} J"),
                        "for example `constant_energy 2 J`",
                    ],
                ),
                ProfileError::TooLong {
                    cycles,
                    seconds,
                    limit,
                    period,
                } => ScriptError::new(
                    &codes::PROGRAM_TOO_LONG,
                    &[
                        &format!("{cycles:.3e}"),
                        &duration(*seconds),
                        &format!("{} cycles", grouped(*limit)),
                        &duration(*limit as f64 * period),
                    ],
                ),
                ProfileError::TooLarge {
                    samples,
                    bytes,
                    budget,
                } => ScriptError::new(
                    &codes::MOVE_TOO_LARGE,
                    &[&grouped(*samples as u64), &mib(*bytes), &mib(*budget)],
                ),
                ProfileError::LimitNotKept { .. } => ScriptError::new(
                    &codes::INFEASIBLE_PROFILE,
                    &[
                        &e.to_string(),
                        "move the path away from where the joints turn fastest, or lower the limits' demands there",
                    ],
                ),
                ProfileError::Stuck { .. } => ScriptError::new(
                    &codes::INFEASIBLE_PROFILE,
                    &[&e.to_string(), "check the joint limits"],
                ),
                _ => whole(&codes::SCRIPT_ERROR),
            },
            MotionError::Pulse(p) => match p {
                PulseError::TooManyPulses {
                    axis,
                    cycle,
                    pulses,
                    max,
                } => ScriptError::new(
                    &codes::PULSES_OVER_MAX,
                    &[
                        &axis.to_string(),
                        &pulses.to_string(),
                        &cycle.to_string(),
                        &max.to_string(),
                    ],
                ),
                PulseError::UnmappedJoint { joint } => {
                    ScriptError::new(&codes::JOINT_WITHOUT_AXIS, &[&joint.to_string()])
                }
                PulseError::BadPeriod {
                    requested,
                    tick,
                    min,
                    max,
                } => ScriptError::new(
                    &codes::CARD_VALUE_RANGE,
                    &[
                        "dda",
                        &format!("{:.4} ms", requested * 1e3),
                        &format!(
                            "{:.4} ms to {:.1} ms in ticks of {:.6} ms",
                            min * 1e3,
                            max * 1e3,
                            tick * 1e3
                        ),
                    ],
                ),
                PulseError::BadAxis { .. } => whole(&codes::SCRIPT_ERROR),
            },
        }
    }

    /// A located motion error: the span of the segment it happened on when
    /// `segment_ids` knows it, else `id`.
    pub(crate) fn located(e: &Located, id: i64, segment_ids: &[i64]) -> Self {
        let err = Self::motion(&e.error);
        match e.at.and_then(|at| segment_ids.get(at.segment)) {
            Some(&seg) => err.at(seg),
            None => err.at(id),
        }
    }
}

/// E0602's help: how far out the joint is, and when the other configuration
/// fits, the settings that choose it (the stdlib's text names it in the
/// paper's ARM/ELBOW indicator words, which are not settings).
fn joint_range_help(text: &str, other: Option<(Arm, Elbow)>) -> String {
    let Some((arm, elbow)) = other else {
        return text.to_string();
    };
    let head = text.split("; the ").next().unwrap_or(text);
    let side = match ElbowSide::of(arm, elbow) {
        ElbowSide::Up => "up",
        ElbowSide::Down => "down",
    };
    let arm = match arm {
        Arm::Left => "left",
        Arm::Right => "right",
    };
    format!(
        "{head}; the other configuration fits: write `elbow {side};` in the robot block (and, in space mode, `arm {arm};`)"
    )
}

impl From<ScriptError> for Box<EvalAltResult> {
    fn from(e: ScriptError) -> Self {
        e.into_rhai()
    }
}

/// `what` must be `expected`, found `found` (E0906).
pub(crate) fn type_mismatch(what: &str, expected: &str, found: &str) -> ScriptError {
    ScriptError::new(&codes::TYPE_MISMATCH, &[what, expected, found])
}

/// Four decimals, the precision a limit is read at, unless that would show
/// a value that is not zero as `0.0000` (a `vmax 1e-12 rad/s`): then four
/// significant digits.
fn four_decimals(x: f64) -> String {
    if x != 0.0 && x.abs() < 5e-5 {
        format!("{x:.3e}")
    } else {
        number_fixed(x, 4)
    }
}

/// `x` with `decimals` decimals, or as [`number`] where that would print hundreds of digits.
fn number_fixed(x: f64, decimals: usize) -> String {
    if x.abs() >= 1e15 {
        number(x)
    } else {
        format!("{x:.decimals$}")
    }
}

/// A number as a message shows it: `1e308`, not 309 digits.
pub(crate) fn number(x: f64) -> String {
    if x != 0.0 && !(1e-6..1e15).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        x.to_string()
    }
}

/// A card or setting value out of range (E0805).
pub(crate) fn out_of_range(what: &str, value: &str, range: &str) -> ScriptError {
    ScriptError::new(&codes::CARD_VALUE_RANGE, &[what, value, range])
}

#[cfg(test)]
mod four_decimals_tests {
    use super::four_decimals;

    #[test]
    fn a_tiny_limit_is_not_shown_as_zero() {
        assert_eq!(four_decimals(0.5), "0.5000");
        assert_eq!(four_decimals(1e-12), "1.000e-12");
        assert_eq!(four_decimals(0.0), "0.0000");
        assert_eq!(four_decimals(1e300), "1e300");
    }
}
