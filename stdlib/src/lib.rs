//! pmo's motion maths, free of any script engine.
//!
//! Everything is SI inside (metres, radians, seconds, kilograms, joules); units
//! only appear at the edges ([`units`]). The pipeline a `move` goes through is
//! geometry ([`geometry`]) → inverse kinematics ([`kinematics`], sampled by
//! [`joint_path`]) → a velocity profile ([`profile`]) → DDA sampling and pulse
//! numbers ([`dda`], [`pulses`]) → a [`program::PulseProgram`].

pub mod compiler;
pub mod dda;
pub mod dynamics;
pub mod error;
pub mod geometry;
pub mod halves;
pub mod hold;
pub mod joint_path;
pub mod kinematics;
pub mod profile;
pub mod program;
pub mod pulses;
pub mod reference;
pub mod robot;
pub mod suggest;
pub mod units;

pub use error::{Located, MotionError, PathLocation};
