//! pmo's runtime, and the entry point of its Rust API: the language's
//! engine, the compiler from scripts to pulse programs, the card, the
//! simulator, the PCL-832 driver and the executor that sends a program to a
//! card DDA cycle by DDA cycle. The `pmo` command is built on this crate and
//! on nothing private to it.
//!
//! # Modules
//!
//! - [`compile`]: a whole script to a [`PulseProgram`](pmo_stdlib::program::PulseProgram),
//!   or to diagnostics — what `pmo compile` and `pmo run` do.
//! - [`session`]: statements run one at a time, keeping variables, functions,
//!   paths, the robot's pose and the card settings between them.
//! - [`live`]: a session with a card attached, each statement's motion
//!   executed at once (what `pmo repl` runs on).
//! - [`engine`]: the script engine factory ([`engine::PmoEngine`]): the motion
//!   API, the sandbox limits ([`engine::Limits`]), and the host's own
//!   functions and constants.
//! - [`exec`]: the executor, one loop for the real card and the simulator:
//!   configure, send every cycle's pulse numbers, read the error counters,
//!   feed hold and stop, settle, and the execution report.
//! - [`card`]: the [`Card`](card::Card) trait, the operations of the paper's
//!   DLL for the PCL-832; a host implements it to drive a card of its own.
//! - [`driver`]: the real PCL-832 through x86 port I/O, and an emulator of
//!   its registers.
//! - [`sim`]: the simulator of card, servos and arm ([`sim::SimCard`]).
//! - [`plots`]: the figures of a run (path, joints, pulses, following error).
//! - [`summary`]: the figures of a compiled program, as text and JSON.
//!
//! # Three uses
//!
//! - **Whole files**: [`compile::compile`] (or [`compile::compile_with`] to
//!   reuse an engine with the host's functions) gives a
//!   [`CompileOutput`](compile::CompileOutput) or a
//!   [`RunFailure`](session::RunFailure) with diagnostics.
//! - **Statements one at a time**: [`session::Session::run`] compiles;
//!   [`live::Live::submit`] compiles and executes on a card that stays
//!   between statements.
//! - **Execution**: [`exec::simulate`] runs a program on the simulator,
//!   [`exec::execute`] on any [`Card`](card::Card), with a per-cycle
//!   callback ([`exec::ExecOptions::observer`]) that may ask for a feed hold
//!   or a stop; both return an [`ExecutionReport`](exec::ExecutionReport).
//!
//! ```rust
//! use pmo_runtime::compile::{CompileOptions, compile};
//! use pmo_runtime::exec::{ExecOptions, simulate};
//!
//! let script = r#"
//!     robot puma560 { joint 2 { vmax 0.5 rad/s; amax 1 rad/s^2; } joint 3 { vmax 0.5 rad/s; amax 1 rad/s^2; } }
//!     path p { from (300 mm, 300 mm); line to (450 mm, 300 mm); }
//!     goto p.start;
//!     move p time_optimal;
//! "#;
//! let compiled = compile(script, &CompileOptions::default()).expect("no errors");
//! let program = &compiled.program;
//! println!("{} DDA cycles, {:.3} s", program.cycles(), program.duration_s());
//!
//! let report = simulate(program, compiled.sim.clone(), &ExecOptions::default()).unwrap();
//! assert!(report.completed(), "{}", report.summary());
//! ```
//!
//! docs/embedding.md shows more (host functions, sandbox limits, a per-cycle
//! observer, the C ABI and the Python package).

#![warn(missing_docs)]

pub mod card;
#[doc(hidden)]
pub mod cli;
pub mod compile;
#[doc(hidden)]
pub mod diagnostics;
pub mod driver;
pub mod engine;
pub mod exec;
pub mod facts;
pub mod latency;
pub mod live;
pub mod lsp;
pub mod plots;
#[doc(hidden)]
pub mod repl;
pub mod session;
pub mod sim;
pub mod summary;
pub mod thinning;

/// The Rust examples of docs/embedding.md, run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../../docs/embedding.md")]
pub struct EmbeddingGuide;
