//! The .pmo syntax: lexer, motion-statement parser, translation into Rhai
//! with a source map, diagnostics as plain data, highlighting.

pub mod codes;
pub mod diagnostic;
pub mod lexer;
pub mod span;
pub mod token;
pub mod units;

pub use diagnostic::{Diagnostic, Label, Severity, line_col};
pub use span::Span;
pub mod globals;
pub mod parser;
pub mod source_map;
pub mod suggest;
pub mod translate;

pub use parser::parse;
pub use source_map::SourceMap;
pub use translate::{Translation, translate};
pub mod highlight;
pub mod render;

pub use highlight::{TokenClass, highlight};
