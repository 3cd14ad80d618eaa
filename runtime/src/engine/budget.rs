//! One budget per script run: operations, wall-clock time and memory,
//! counting everything the script causes.
//!
//! Rhai's own operation limit is per evaluation, and a closure called from
//! Rust (a speed law at every sample, a `sort` comparator) runs in a copy of
//! the caller's state whose count starts again at zero, so a heavy closure
//! had a fresh budget at each call. Rhai calls the engine's `on_progress`
//! hook at every operation, in closures too; the budget counts those calls
//! itself, and checks the clock and the heap there. Once spent it stays
//! spent: every later operation fails again, so a built-in that swallows its
//! callback's errors (`sort`) cannot let the script run on.

use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use pmo_lang::codes;
use rhai::Dynamic;

use super::Limits;
use super::error::ScriptError;
use super::memory;

/// The clock is read every this many operations (about a microsecond of script).
const CLOCK_EVERY: u64 = 64;

/// A flag another thread raises to stop a script: an editor's check that a
/// newer edit made stale, a host's cancel button. Once raised, every run of
/// a session watching it fails with E0905 at its next operation, until
/// [`Interrupt::reset`].
#[derive(Debug, Clone, Default)]
pub struct Interrupt(Arc<AtomicBool>);

impl Interrupt {
    /// Asks the script to stop.
    pub fn raise(&self) {
        self.0.store(true, Ordering::Release);
    }

    /// Lets later runs go on.
    pub fn reset(&self) {
        self.0.store(false, Ordering::Release);
    }

    /// Whether it was raised.
    pub fn is_raised(&self) -> bool {
        self.0.load(Ordering::Acquire)
    }
}

/// What one script run may still use; cheap to clone (shared).
#[derive(Clone)]
pub struct Budget(Arc<Inner>);

struct Inner {
    limits: Limits,
    operations: AtomicU64,
    started: Mutex<Instant>,
    /// Heap bytes held when the run started: the script pays for what it adds.
    baseline: AtomicUsize,
    spent: AtomicBool,
    why: Mutex<Option<ScriptError>>,
    interrupt: Interrupt,
}

impl std::fmt::Debug for Budget {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Budget")
            .field("operations", &self.operations())
            .field("limits", &self.0.limits)
            .finish()
    }
}

impl Budget {
    /// A full budget under `limits`, its clock started now.
    pub fn new(limits: Limits) -> Self {
        Self::watching(limits, Interrupt::default())
    }

    /// A full budget that also ends when `interrupt` is raised.
    pub fn watching(limits: Limits, interrupt: Interrupt) -> Self {
        Budget(Arc::new(Inner {
            limits,
            operations: AtomicU64::new(0),
            started: Mutex::new(Instant::now()),
            baseline: AtomicUsize::new(memory::live_bytes()),
            spent: AtomicBool::new(false),
            why: Mutex::new(None),
            interrupt,
        }))
    }

    /// Refills the budget for a new run (a session's next statement).
    pub fn restart(&self) {
        let i = &*self.0;
        i.operations.store(0, Ordering::Relaxed);
        *lock(&i.started) = Instant::now();
        i.baseline.store(memory::live_bytes(), Ordering::Relaxed);
        *lock(&i.why) = None;
        i.spent.store(false, Ordering::Release);
    }

    /// Operations counted since the run started.
    pub fn operations(&self) -> u64 {
        self.0.operations.load(Ordering::Relaxed)
    }

    /// Why the budget is spent, if it is.
    pub(crate) fn spent(&self) -> Option<ScriptError> {
        lock(&self.0.why).clone()
    }

    /// Counts one operation; the error to stop the script with once the
    /// budget is spent (the `on_progress` hook's token).
    pub(crate) fn tick(&self) -> Option<Dynamic> {
        let i = &*self.0;
        if i.spent.load(Ordering::Acquire) {
            return lock(&i.why).clone().map(Dynamic::from);
        }
        let n = i.operations.fetch_add(1, Ordering::Relaxed) + 1;
        let why = self.exceeded(n)?;
        *lock(&i.why) = Some(why.clone());
        i.spent.store(true, Ordering::Release);
        Some(Dynamic::from(why))
    }

    fn exceeded(&self, n: u64) -> Option<ScriptError> {
        let l = &self.0.limits;
        if l.max_operations > 0 && n > l.max_operations {
            return Some(
                ScriptError::new(
                    &codes::TOO_MANY_OPERATIONS,
                    &[&l.max_operations.to_string()],
                )
                .help("look for a loop that never ends; `--max-operations N` raises the limit"),
            );
        }
        if l.max_memory > 0 {
            let held = memory::live_bytes().saturating_sub(self.0.baseline.load(Ordering::Relaxed));
            if held > l.max_memory {
                return Some(ScriptError::new(
                    &codes::MEMORY_LIMIT,
                    &[&mib(l.max_memory)],
                ));
            }
        }
        if !n.is_multiple_of(CLOCK_EVERY) {
            return None;
        }
        // The interrupt and the clock, every CLOCK_EVERY operations (a microsecond).
        if self.0.interrupt.is_raised() {
            return Some(ScriptError::new(&codes::INTERRUPTED, &[]));
        }
        if let Some(t) = l.timeout
            && lock(&self.0.started).elapsed() > t
        {
            return Some(ScriptError::new(&codes::TIME_LIMIT, &[&seconds(t)]));
        }
        None
    }
}

fn lock<T>(m: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

pub(crate) fn mib(bytes: usize) -> String {
    format!("{} MB", bytes >> 20)
}

fn seconds(t: Duration) -> String {
    format!("{} s", t.as_secs_f64())
}
