//! pmo's runtime: executing pulse programs on a card or on the simulator.

pub mod card;
pub mod cli;
pub mod compile;
pub mod diagnostics;
pub mod driver;
pub mod engine;
pub mod exec;
pub mod live;
pub mod plots;
pub mod repl;
pub mod session;
pub mod sim;
pub mod summary;

/// The Rust examples of docs/embedding.md, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../docs/embedding.md")]
pub struct EmbeddingGuide;
