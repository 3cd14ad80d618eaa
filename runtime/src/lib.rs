//! pmo's runtime: executing pulse programs on a card or on the simulator.

pub mod card;
pub mod driver;
pub mod engine;
pub mod exec;
pub mod sim;
pub mod compile;
pub mod diagnostics;
pub mod session;
pub mod cli;
pub mod plots;
