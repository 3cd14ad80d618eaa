//! pmo's C ABI: `libpmo.so` and `include/pmo.h`.
//!
//! The seed's own host was LabVIEW calling a C DLL; C programs, LabVIEW's
//! Call Library Function Node and Python's ctypes all load this library. It
//! wraps the Rust API of [`pmo_runtime`] — the same compiler, session and
//! executor as the `pmo` command — behind opaque handles and status codes.
//!
//! Every exported function catches panics at the boundary, checks every
//! pointer it is given (null, a freed or foreign handle, invalid UTF-8) and
//! reports failure as a [`PmoStatus`] with a message ([`pmo_last_error`]);
//! nothing a host passes can abort it. See `docs/embedding.md`.

#![warn(missing_docs)]

mod boundary;
mod handles;
mod program;
mod report;
mod session;

pub use boundary::{PmoStatus, pmo_last_error, pmo_version};
pub use program::*;
pub use report::*;
pub use session::*;
