//! Opaque handles that cannot be used after they are freed: every handle
//! handed out is registered, every call checks it is still registered, and
//! freeing unregisters it, so a double free or a use after free is a status,
//! not undefined behaviour (unless the allocator reuses the address for a
//! new handle of the same kind, which a registry cannot tell apart).

use std::collections::HashSet;
use std::sync::Mutex;

use crate::boundary::{Failure, PmoStatus};

/// The kinds of handle, so that a program is never taken for a session.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub(crate) enum Kind {
    Session,
    Program,
    Report,
}

static LIVE: Mutex<Option<HashSet<(usize, Kind)>>> = Mutex::new(None);

fn with<R>(f: impl FnOnce(&mut HashSet<(usize, Kind)>) -> R) -> R {
    let mut guard = LIVE.lock().unwrap_or_else(|p| p.into_inner());
    f(guard.get_or_insert_with(HashSet::new))
}

/// Hands `value` out as a registered handle.
pub(crate) fn give<T>(value: T, kind: Kind) -> *mut T {
    let p = Box::into_raw(Box::new(value));
    with(|live| live.insert((p as usize, kind)));
    p
}

fn invalid(kind: Kind) -> Failure {
    Failure(
        PmoStatus::InvalidHandle,
        format!("the {kind:?} handle is null, freed already, or not one of pmo's").to_lowercase(),
    )
}

/// The value behind a registered handle.
pub(crate) fn get<'a, T>(p: *const T, kind: Kind) -> Result<&'a T, Failure> {
    if p.is_null() || !with(|live| live.contains(&(p as usize, kind))) {
        return Err(invalid(kind));
    }
    // SAFETY: registered handles are live boxes of `T` made by `give` for this kind.
    Ok(unsafe { &*p })
}

/// The value behind a registered handle, mutably.
pub(crate) fn get_mut<'a, T>(p: *mut T, kind: Kind) -> Result<&'a mut T, Failure> {
    get(p, kind)?;
    // SAFETY: as in `get`; the caller owns the handle and uses it from one thread (pmo.h).
    Ok(unsafe { &mut *p })
}

/// Unregisters and drops a handle; null is a no-op, anything else unknown an error.
pub(crate) fn free<T>(p: *mut T, kind: Kind) -> Result<(), Failure> {
    if p.is_null() {
        return Ok(());
    }
    if !with(|live| live.remove(&(p as usize, kind))) {
        return Err(invalid(kind));
    }
    // SAFETY: it was registered, so it is a box made by `give` that nobody freed.
    drop(unsafe { Box::from_raw(p) });
    Ok(())
}
