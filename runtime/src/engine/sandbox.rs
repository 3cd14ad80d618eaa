//! Built-ins the sandbox replaces: the ones that sleep, the ones that grow a
//! value by a user-given amount in one call, and the ones that swallow their
//! callback's errors (Rhai's `sort` and `dedup` with a function ignore a
//! failed call, so a budget spent in the comparator did not stop the script).
//!
//! The budget checks the heap between operations, so a single call must not
//! be able to allocate without bound: `a.pad(1e15, x)` would abort the
//! process (a failed allocation is fatal in Rust) before the next check.
//! These replacements check the size first, against the engine's limits, and
//! then do what Rhai's own would. Registered after the standard package, they
//! take precedence over it.

use std::cmp::Ordering;

use rhai::{
    Array, Blob, Dynamic, EvalAltResult, FnPtr, INT, ImmutableString, Module, NativeCallContext,
};

use pmo_lang::codes;

use super::error::{Res, ScriptError};
use super::state::StateHandle;

/// The script may not stop the process's thread: time passes only in the
/// motion it describes.
fn no_sleep() -> Res<()> {
    Err(ScriptError::new(&codes::NOT_PERMITTED, &["`sleep`"])
        .help("a script has no use for wall-clock time; to hold the robot still, write `wait 1 s;`")
        .into())
}

fn too_large(what: &str, limit: usize, unit: &str) -> Box<rhai::EvalAltResult> {
    ScriptError::new(&codes::DATA_TOO_LARGE, &[what, &format!("{limit} {unit}")]).into()
}

/// Elements (and string bytes, 16 to an element) a value holds, nested ones included.
fn weight(v: &Dynamic) -> usize {
    if let Some(a) = v.read_lock::<Array>() {
        a.iter().map(|x| 1 + weight(x)).sum()
    } else if let Some(m) = v.read_lock::<rhai::Map>() {
        m.values().map(|x| 1 + weight(x)).sum()
    } else if let Some(s) = v.read_lock::<ImmutableString>() {
        s.len() / 16
    } else {
        0
    }
}

/// The new length of a `pad`, or nothing to do.
fn pad_target(len: INT, current: usize) -> Option<usize> {
    usize::try_from(len).ok().filter(|&n| n > current)
}

fn pad_array(ctx: NativeCallContext, a: &mut Array, len: INT, item: Dynamic) -> Res<()> {
    let Some(n) = pad_target(len, a.len()) else {
        return Ok(());
    };
    let max = StateHandle::limits(&ctx).max_array_size;
    let added = (n - a.len()).saturating_mul(1 + weight(&item));
    if added > max {
        return Err(too_large("an array", max, "elements"));
    }
    a.resize(n, item);
    Ok(())
}

fn pad_blob(ctx: NativeCallContext, b: &mut Blob, len: INT, value: INT) -> Res<()> {
    let Some(n) = pad_target(len, b.len()) else {
        return Ok(());
    };
    let max = StateHandle::limits(&ctx).max_array_size;
    if n > max {
        return Err(too_large("a BLOB", max, "bytes"));
    }
    b.resize(n, (value & 0xff) as u8);
    Ok(())
}

fn pad_string(ctx: NativeCallContext, s: &mut ImmutableString, len: INT, with: &str) -> Res<()> {
    let count = s.chars().count();
    let Some(n) = pad_target(len, count) else {
        return Ok(());
    };
    let max = StateHandle::limits(&ctx).max_string_size;
    let bytes = s.len() + (n - count).saturating_mul(with.len().max(1));
    if bytes > max {
        return Err(too_large("a string", max, "bytes"));
    }
    if with.is_empty() {
        return Ok(());
    }
    let mut out = s.to_string();
    let mut have = count;
    'fill: while have < n {
        for c in with.chars() {
            if have == n {
                break 'fill;
            }
            out.push(c);
            have += 1;
        }
    }
    *s = out.into();
    Ok(())
}

/// Calls a comparator until the first failure, which is kept; after it
/// every comparison is "equal", so the sort ends quickly.
struct Comparator<'a, 'c> {
    ctx: &'a NativeCallContext<'c>,
    f: &'a FnPtr,
    failure: Option<Box<EvalAltResult>>,
}

impl Comparator<'_, '_> {
    fn call(&mut self, x: &Dynamic, y: &Dynamic) -> Option<Dynamic> {
        if self.failure.is_some() {
            return None;
        }
        self.f
            .call_raw(self.ctx, None, [x.clone(), y.clone()])
            .map_err(|e| self.failure = Some(e))
            .ok()
    }

    fn order(&mut self, x: &Dynamic, y: &Dynamic) -> Ordering {
        let v = self.call(x, y);
        match v.as_ref().map(|v| (v.as_int(), v.as_bool())) {
            Some((Ok(n), _)) => n.cmp(&0),
            Some((_, Ok(true))) => Ordering::Less,
            Some((_, Ok(false))) => Ordering::Greater,
            _ => Ordering::Equal,
        }
    }

    fn done(self) -> Res<()> {
        self.failure.map_or(Ok(()), Err)
    }
}

fn sort_by(ctx: NativeCallContext, a: &mut Array, f: FnPtr) -> Res<()> {
    let mut c = Comparator {
        ctx: &ctx,
        f: &f,
        failure: None,
    };
    // `sort_by` may panic on a comparator that is not a total order.
    let sorted = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        a.sort_by(|x, y| c.order(x, y));
    }));
    if sorted.is_err() {
        return Err(ScriptError::say(
            &codes::SCRIPT_ERROR,
            "the sort's comparator is not a consistent order",
        )
        .into());
    }
    c.done()
}

fn dedup_by(ctx: NativeCallContext, a: &mut Array, f: FnPtr) -> Res<()> {
    let mut c = Comparator {
        ctx: &ctx,
        f: &f,
        failure: None,
    };
    a.dedup_by(|x, y| c.call(y, x).and_then(|v| v.as_bool().ok()).unwrap_or(false));
    c.done()
}

pub fn register(m: &mut Module) {
    reg!(m, "sort", sort_by);
    reg!(m, "dedup", dedup_by);
    reg!(m, "sleep", |_: INT| no_sleep());
    reg!(m, "sleep", |_: rhai::FLOAT| no_sleep());
    reg!(m, "pad", pad_array);
    reg!(m, "pad", pad_blob);
    reg!(m, "pad", |ctx: NativeCallContext,
                    s: &mut ImmutableString,
                    len: INT,
                    c: char|
     -> Res<()> {
        pad_string(ctx, s, len, &c.to_string())
    });
    reg!(m, "pad", |ctx: NativeCallContext,
                    s: &mut ImmutableString,
                    len: INT,
                    with: &str|
     -> Res<()> { pad_string(ctx, s, len, with) });
    reg!(m, "blob", |ctx: NativeCallContext, len: INT| -> Res<Blob> {
        let mut b = Blob::new();
        pad_blob(ctx, &mut b, len, 0)?;
        Ok(b)
    });
    reg!(m, "blob", |ctx: NativeCallContext,
                     len: INT,
                     value: INT|
     -> Res<Blob> {
        let mut b = Blob::new();
        pad_blob(ctx, &mut b, len, value)?;
        Ok(b)
    });
}
