//! How a user stops a running motion: a feed hold first, at once second.
//!
//! One [`StopRequest`] is shared between whoever watches the operator
//! (Ctrl-C, a REPL, an embedding host) and the executor. The first request
//! asks for a controlled stop along the path ([`pmo_stdlib::hold`]); a second
//! one while the hold runs stops at once: zero pulses, DDA stopped.

use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};

/// What has been asked of the running motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum StopLevel {
    /// Nothing asked: run on.
    Run,
    /// Decelerate along the path within the limits, then stop.
    Hold,
    /// Stop at the next cycle: zero pulses, DDA stopped.
    Now,
}

/// A shared, escalating stop request (cheap to clone).
#[derive(Debug, Clone, Default)]
pub struct StopRequest(Arc<AtomicU8>);

impl StopRequest {
    /// A request at [`StopLevel::Run`].
    pub fn new() -> Self {
        Self::default()
    }

    /// One press: a hold when running, a stop at once when already holding.
    /// Safe to call from a signal handler's thread.
    pub fn press(&self) {
        let _ = self
            .0
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |l| Some((l + 1).min(2)));
    }

    /// Asks for `level` at least.
    pub fn request(&self, level: StopLevel) {
        self.0.fetch_max(level as u8, Ordering::SeqCst);
    }

    /// What has been asked so far.
    pub fn level(&self) -> StopLevel {
        match self.0.load(Ordering::Relaxed) {
            0 => StopLevel::Run,
            1 => StopLevel::Hold,
            _ => StopLevel::Now,
        }
    }

    /// Back to running (before the next motion).
    pub fn clear(&self) {
        self.0.store(0, Ordering::SeqCst);
    }
}
