//! The boundary every exported function goes through: status codes, the
//! per-thread message of the last failure, panics caught, C strings checked.

use std::cell::RefCell;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// What a pmo function reports. `PMO_STATUS_OK` is 0; on any other status,
/// `pmo_last_error()` says what went wrong.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PmoStatus {
    /// It worked.
    Ok = 0,
    /// The script has errors: the session's diagnostics JSON lists them.
    ScriptError = 1,
    /// A null pointer, invalid UTF-8 or a value out of range was passed.
    InvalidArgument = 2,
    /// The handle is null, freed already, or not one of this library's.
    InvalidHandle = 3,
    /// The caller's buffer is too small; `*needed` says how many elements it needs.
    BufferTooSmall = 4,
    /// A file could not be read.
    Io = 5,
    /// The program ran but its execution stopped on a fault or a stop request (the report says which).
    Fault = 6,
    /// A bug in pmo (a panic inside was caught).
    Internal = 7,
}

/// A failure: its status and message.
pub(crate) struct Failure(pub PmoStatus, pub String);

impl Failure {
    pub fn argument(what: impl Into<String>) -> Self {
        Failure(PmoStatus::InvalidArgument, what.into())
    }
}

thread_local! {
    static LAST_ERROR: RefCell<CString> = RefCell::new(CString::default());
}

fn set_last_error(message: &str) {
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    LAST_ERROR.with(|e| *e.borrow_mut() = text);
}

/// Runs `f` at the boundary: its failure or panic becomes a status and the
/// thread's last error; success clears nothing (the last error stays the last).
pub(crate) fn guard(f: impl FnOnce() -> Result<(), Failure>) -> PmoStatus {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(Ok(())) => PmoStatus::Ok,
        Ok(Err(Failure(status, message))) => {
            set_last_error(&message);
            status
        }
        Err(_) => {
            set_last_error("internal error: pmo panicked; please report it with the script");
            PmoStatus::Internal
        }
    }
}

/// A C string argument as UTF-8.
pub(crate) fn text<'a>(p: *const c_char, what: &str) -> Result<&'a str, Failure> {
    if p.is_null() {
        return Err(Failure::argument(format!("{what} is a null pointer")));
    }
    // SAFETY: the caller passes a NUL-terminated string (pmo.h); null was refused above.
    let s = unsafe { CStr::from_ptr(p) };
    s.to_str()
        .map_err(|e| Failure::argument(format!("{what} is not valid UTF-8: {e}")))
}

/// An out-parameter, checked for null.
pub(crate) fn out<'a, T>(p: *mut T, what: &str) -> Result<&'a mut T, Failure> {
    // SAFETY: a non-null out-pointer points to writable memory for a T (pmo.h).
    unsafe { p.as_mut() }.ok_or_else(|| Failure::argument(format!("{what} is a null pointer")))
}

/// The message of the last failure on this thread ("" if none). Valid until
/// the next failing call on this thread.
#[unsafe(no_mangle)]
pub extern "C" fn pmo_last_error() -> *const c_char {
    LAST_ERROR.with(|e| e.borrow().as_ptr())
}

/// The library's version, e.g. "0.1.0" (static, never freed).
#[unsafe(no_mangle)]
pub extern "C" fn pmo_version() -> *const c_char {
    static VERSION: &CStr =
        match CStr::from_bytes_with_nul(concat!(env!("CARGO_PKG_VERSION"), "\0").as_bytes()) {
            Ok(v) => v,
            Err(_) => c"unknown",
        };
    VERSION.as_ptr()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_panic_inside_is_a_status_and_a_message() {
        let status = guard(|| panic!("a bug"));
        assert_eq!(status, PmoStatus::Internal);
        // SAFETY: pmo_last_error returns a NUL-terminated string owned by this thread.
        let message = unsafe { CStr::from_ptr(pmo_last_error()) }
            .to_str()
            .unwrap();
        assert!(message.contains("panicked"), "{message}");
    }
}
