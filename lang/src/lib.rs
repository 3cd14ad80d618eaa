//! The .pmo syntax: lexer, motion-statement parser, translation into Rhai
//! with a source map, diagnostics as plain data, highlighting.
//!
//! ```
//! let t = pmo_lang::translate("wait 500 ms;").unwrap();
//! assert_eq!(t.rhai, r#"__wait(0, __q(500.0, "ms"));"#);
//! assert_eq!(t.map.span(0).unwrap().text("wait 500 ms;"), "wait 500 ms");
//! ```
//!
//! The pipeline: [`lexer::lex`] (logos; quantities folded into one token) →
//! [`parser::parse`] (motion statements where a statement starts, plain Rhai
//! kept as token runs) → [`globals::analyse`] (top-level values functions
//! read) → [`translate::emit`] (Rhai text + [`SourceMap`]), per
//! `docs/translation.md`. All wording is in [`codes`]; [`render`] draws
//! diagnostics with miette; [`diagnostic::to_json`] is the `--json` form.

pub mod codes;
pub mod complete;
pub mod diagnostic;
mod generated;
pub mod globals;
pub mod highlight;
mod hoist;
pub mod lexer;
pub mod line_index;
pub mod outline;
pub mod parser;
pub mod render;
pub mod source_map;
pub mod span;
pub mod suggest;
pub mod token;
pub mod transcript;
pub mod translate;
pub mod units;
pub mod user_words;

pub use complete::is_complete;
pub use diagnostic::{Diagnostic, Label, Severity, line_col, to_json};
pub use highlight::{TokenClass, highlight};
pub use line_index::LineIndex;
pub use parser::parse;
pub use render::render;
pub use source_map::SourceMap;
pub use span::Span;
pub use transcript::Transcript;
pub use translate::{Origin, Translation, translate, translate_at};
