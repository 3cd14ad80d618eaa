//! What a live session answers to a statement: one headline (`ok …` or
//! `error[E…]: …`), what the script printed, and the diagnostics.

use pmo_lang::{Diagnostic, Severity};
use pmo_stdlib::program::PulseProgram;
use rhai::Dynamic;
use serde::Serialize;

use crate::exec::{ExecutionReport, Fault, HoldReport, Outcome};

/// How a statement ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReplyStatus {
    /// The statement ran (and its motion, if any, completed or was held).
    Ok,
    /// The statement has errors; the session is as it was before it.
    Error,
    /// It compiled, but its motion stopped on a fault (the card was made safe).
    Fault,
}

/// A statement's motion as executed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MotionReply {
    /// The moves the statement ran (profiles, in order).
    pub moves: Vec<&'static str>,
    /// Program cycles sent (a hold's included).
    pub cycles: u64,
    /// Time of those cycles at the DDA period, s.
    pub duration_s: f64,
    /// Largest |following error| over the axes, pulses.
    pub max_following_error: u32,
    /// How the motion ended.
    pub outcome: Outcome,
    /// The feed hold, when the motion was stopped by the user.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub hold: Option<HoldReport>,
    /// The faults that stopped it, in order.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub faults: Vec<Fault>,
    /// Joint angles θ1–θ3 where the compiler now stands, rad.
    pub joints: [f64; 3],
}

impl MotionReply {
    /// The motion of program cycles `range` as `report` ran it.
    pub fn of(
        report: &ExecutionReport,
        program: &PulseProgram,
        range: std::ops::Range<u64>,
    ) -> Self {
        let moves = program
            .moves
            .iter()
            .filter(|m| {
                m.start_cycle >= range.start && m.start_cycle < range.end.max(range.start + 1)
            })
            .map(|m| m.profile.name())
            .collect();
        let end = program
            .trajectory
            .get(range.end as usize)
            .or(program.trajectory.last());
        MotionReply {
            moves,
            cycles: range.end - range.start,
            duration_s: program.slice(range).duration_s(),
            max_following_error: report.max_following_error(),
            outcome: report.outcome.clone(),
            hold: report.hold.clone(),
            faults: report.faults.clone(),
            joints: end.map(|s| s.q).unwrap_or_default(),
        }
    }
}

/// The answer to one statement.
#[derive(Debug, Clone, Serialize)]
pub struct Reply {
    /// Ok, error or fault.
    pub status: ReplyStatus,
    /// The one line that answers first: `ok …`, `error[E…]: …` or `fault: …`.
    pub headline: String,
    /// Lines the script printed (`print`, `debug`), in order.
    pub printed: Vec<String>,
    /// Errors and warnings, spans into the session's transcript.
    pub diagnostics: Vec<Diagnostic>,
    /// The motion, when the statement moved.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub motion: Option<MotionReply>,
}

impl Reply {
    pub(super) fn ok(value: Option<String>, warnings: Vec<Diagnostic>) -> Self {
        Reply {
            status: ReplyStatus::Ok,
            headline: match value {
                Some(v) => format!("ok {v}"),
                None => "ok".into(),
            },
            printed: Vec::new(),
            diagnostics: warnings,
            motion: None,
        }
    }

    pub(super) fn error(diagnostics: Vec<Diagnostic>, printed: Vec<String>) -> Self {
        let first = diagnostics
            .iter()
            .find(|d| d.severity == Severity::Error)
            .or(diagnostics.first());
        Reply {
            status: ReplyStatus::Error,
            headline: match first {
                Some(d) => format!("error[{}]: {}", d.code, d.message),
                None => "error".into(),
            },
            printed,
            diagnostics,
            motion: None,
        }
    }

    pub(super) fn motion(motion: MotionReply, warnings: Vec<Diagnostic>) -> Self {
        let what = if motion.moves.is_empty() {
            "motion".to_string()
        } else {
            motion.moves.join(", ")
        };
        let figures = format!(
            "{what}  {:.3} s  {} cycles  max following error {} pulses",
            motion.duration_s, motion.cycles, motion.max_following_error
        );
        let (status, headline) = match (&motion.outcome, motion.faults.first()) {
            (Outcome::Completed, _) => (ReplyStatus::Ok, format!("ok {figures}")),
            (Outcome::Held, _) => (
                ReplyStatus::Ok,
                format!("ok held: {figures}, {}", stopped_at(&motion.joints)),
            ),
            (_, Some(f)) => (ReplyStatus::Fault, format!("fault: {f}  ({figures})")),
            (_, None) => (ReplyStatus::Fault, format!("fault  ({figures})")),
        };
        Reply {
            status,
            headline,
            printed: Vec::new(),
            diagnostics: warnings,
            motion: Some(motion),
        }
    }

    /// Adds the lines the script printed.
    pub fn with_printed(mut self, printed: Vec<String>) -> Self {
        self.printed = printed;
        self
    }
}

/// "stopped at θ = (…°, …°, …°)".
pub fn stopped_at(q: &[f64; 3]) -> String {
    format!(
        "stopped at θ = ({:.3}°, {:.3}°, {:.3}°)",
        q[0].to_degrees(),
        q[1].to_degrees(),
        q[2].to_degrees()
    )
}

/// A statement's value worth showing (not `()`), as `print` shows it:
/// quantities with their unit, points and paths as the language writes them.
pub(super) fn value_text(value: &Dynamic) -> Option<String> {
    use crate::engine::path::{ScriptPath, ScriptPoint, show_path, show_point};
    if value.is_unit() {
        return None;
    }
    Some(
        if let Some(q) = value.read_lock::<pmo_stdlib::units::Quantity>() {
            q.to_string()
        } else if let Some(p) = value.read_lock::<ScriptPoint>() {
            show_point(&p)
        } else if let Some(p) = value.read_lock::<ScriptPath>() {
            show_path(&p)
        } else {
            value.to_string()
        },
    )
}
