//! What a script did, located in its text: the moves each motion statement
//! made and the shape of each path it defined. An editor shows them on
//! hover (a move's duration under the `move`, a path's length under its
//! name); a host can tell which statement made which move.

use pmo_lang::Span;
use pmo_stdlib::geometry::Path;
use pmo_stdlib::program::MoveRecord;

/// One move and the statement that made it.
#[derive(Debug, Clone)]
pub struct MotionFact {
    /// The statement (`move weld time_optimal;`), a span into the session's
    /// transcript. A statement inside a function called twice made two moves
    /// with the same span.
    pub span: Span,
    /// The move as compiled: profile, cycles, duration, peaks.
    pub record: MoveRecord,
}

/// A path a script defined, by the name it is held under.
#[derive(Debug, Clone, PartialEq)]
pub struct PathFact {
    /// The variable or constant holding it (`weld` for `path weld { … }`).
    pub name: String,
    /// Its arc length, metres.
    pub length_m: f64,
    /// Its line and arc segments.
    pub segments: usize,
    /// Its tangent breaks, where a move with acceleration limits stops.
    pub corners: usize,
}

impl PathFact {
    /// The facts of `path` held under `name`.
    pub fn of(name: &str, path: &Path) -> Self {
        PathFact {
            name: name.to_string(),
            length_m: path.length(),
            segments: path.segments().len(),
            corners: path.corners().len(),
        }
    }
}

/// Everything a run located (see [`crate::session::Session::facts`]).
#[derive(Debug, Clone, Default)]
pub struct Facts {
    /// The moves so far, in program order.
    pub motions: Vec<MotionFact>,
    /// The paths in scope, sorted by name.
    pub paths: Vec<PathFact>,
}

impl Facts {
    /// The moves made by the statement whose span holds `offset`.
    pub fn motions_at(&self, offset: usize) -> Vec<&MotionFact> {
        let innermost = self
            .motions
            .iter()
            .filter(|m| m.span.start <= offset && offset <= m.span.end)
            .map(|m| m.span)
            .min_by_key(|s| s.end - s.start);
        self.motions
            .iter()
            .filter(|m| Some(m.span) == innermost)
            .collect()
    }

    /// The path held under `name`.
    pub fn path(&self, name: &str) -> Option<&PathFact> {
        self.paths.iter().find(|p| p.name == name)
    }
}
