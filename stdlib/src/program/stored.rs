//! The program as it is stored in a file, apart from the in-memory
//! [`PulseProgram`]: the cycle-0 state is written on its own (`start`), so
//! that the per-cycle `trajectory` can be left out of a long program's file
//! (it is most of its size) and the planned angles still be known. Both the
//! JSON and the binary form carry exactly these fields.

use super::{
    FORMAT_VERSION, Header, MoveRecord, PulseProgram, PulseRun, SettingChange, TrajectorySample,
};
use serde::{Deserialize, Serialize};

/// What a writer puts in a file, borrowed from a program.
#[derive(Serialize)]
pub(super) struct Written<'a> {
    pub format: u32,
    pub header: &'a Header,
    pub start: &'a TrajectorySample,
    pub runs: &'a [PulseRun],
    pub moves: &'a [MoveRecord],
    #[serde(skip_serializing_if = "<[_]>::is_empty")]
    pub changes: &'a [SettingChange],
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trajectory: Option<&'a [TrajectorySample]>,
}

/// What a reader finds in a file of any version up to [`FORMAT_VERSION`].
#[derive(Deserialize)]
pub(super) struct Stored {
    /// Version 1 had no `format` field.
    #[serde(default = "format_v1")]
    pub format: u32,
    pub header: Header,
    /// Since version 3; before, the trajectory's first sample.
    #[serde(default)]
    pub start: Option<TrajectorySample>,
    pub runs: Vec<PulseRun>,
    pub moves: Vec<MoveRecord>,
    #[serde(default)]
    pub changes: Vec<SettingChange>,
    /// Required before version 3, optional since.
    #[serde(default)]
    pub trajectory: Option<Vec<TrajectorySample>>,
}

fn format_v1() -> u32 {
    1
}

/// Why a stored program cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StoredError {
    #[error(
        "the program is of format {0}, this pmo reads formats up to {FORMAT_VERSION}; use a newer pmo"
    )]
    NewerFormat(u32),
    #[error("the program has neither a `start` state nor a `trajectory`")]
    NoStart,
    #[error(
        "the program's trajectory has {samples} samples for {cycles} cycles (expected one more than the cycles)"
    )]
    TrajectoryLength { samples: usize, cycles: u64 },
}

impl PulseProgram {
    /// The fields a file stores; the trajectory only `with_trajectory`.
    pub(super) fn written(&self, with_trajectory: bool) -> Written<'_> {
        Written {
            format: FORMAT_VERSION,
            header: &self.header,
            start: &self.trajectory[0],
            runs: &self.runs,
            moves: &self.moves,
            changes: &self.changes,
            trajectory: with_trajectory.then_some(&self.trajectory[..]),
        }
    }
}

impl TryFrom<Stored> for PulseProgram {
    type Error = StoredError;

    /// A program without its trajectory gets one reconstructed from the
    /// pulses ([`PulseProgram::planned_from_pulses`]).
    fn try_from(s: Stored) -> Result<Self, StoredError> {
        if s.format > FORMAT_VERSION {
            return Err(StoredError::NewerFormat(s.format));
        }
        let start = s
            .start
            .or_else(|| s.trajectory.as_ref().and_then(|t| t.first().copied()))
            .ok_or(StoredError::NoStart)?;
        let mut program = PulseProgram {
            format: s.format,
            header: s.header,
            runs: s.runs,
            moves: s.moves,
            changes: s.changes,
            trajectory: Vec::new(),
        };
        let cycles = program.cycles();
        program.trajectory = match s.trajectory {
            Some(t) if t.len() as u64 == cycles + 1 => t,
            Some(t) => {
                return Err(StoredError::TrajectoryLength {
                    samples: t.len(),
                    cycles,
                });
            }
            None => program.planned_from_pulses(start),
        };
        Ok(program)
    }
}
