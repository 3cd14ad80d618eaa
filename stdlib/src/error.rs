//! The one error type a caller of the motion core sees.
//!
//! Each family of failure has its own typed error in its module; [`MotionError`]
//! gathers them, and [`Located`] adds where on the path it happened (segment
//! index and arc length λ), which is what the language layer needs to point at
//! the source span of the statement or segment.

use serde::Serialize;

/// Where on a path a failure happened.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PathLocation {
    /// Index of the segment in its path (0-based).
    pub segment: usize,
    /// Arc length from the start of the path, metres.
    pub lambda: f64,
}

/// Every failure of the motion core.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotionError {
    #[error(transparent)]
    Unit(#[from] crate::units::UnitError),
    #[error(transparent)]
    Geometry(#[from] crate::geometry::GeometryError),
    #[error(transparent)]
    Kinematics(#[from] crate::kinematics::KinematicsError),
    #[error(transparent)]
    Profile(#[from] crate::profile::ProfileError),
    #[error(transparent)]
    Pulse(#[from] crate::pulses::PulseError),
    #[error(transparent)]
    Fixed(#[from] crate::compiler::FixedSetting),
}

/// A [`MotionError`] with the place on the path where it happened, if any.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{error}")]
pub struct Located {
    pub error: MotionError,
    pub at: Option<PathLocation>,
}

impl Located {
    pub fn at(error: impl Into<MotionError>, segment: usize, lambda: f64) -> Self {
        Located {
            error: error.into(),
            at: Some(PathLocation { segment, lambda }),
        }
    }
}

/// `?` on any error of the motion core gives an unlocated [`Located`].
macro_rules! unlocated_from {
    ($($t:ty),*) => {$(
        impl From<$t> for Located {
            fn from(error: $t) -> Self {
                Located { error: error.into(), at: None }
            }
        }
    )*};
}

unlocated_from!(
    MotionError,
    crate::units::UnitError,
    crate::geometry::GeometryError,
    crate::kinematics::KinematicsError,
    crate::profile::ProfileError,
    crate::pulses::PulseError,
    crate::compiler::FixedSetting
);
