//! The two halves of a long computation on both cores.
//!
//! The machines pmo is measured on have two; a long move's inverse
//! kinematics, time-optimal solve, DDA sampling and plot bounds each split
//! into two halves that give the same numbers as one pass. A host may forbid
//! more threads (a process limit, a sandbox): then both halves run here,
//! one after the other, rather than the compile failing.

use std::sync::Mutex;
use std::thread::Builder;

/// Runs `second` on a thread of its own while `first` runs on this one, and
/// returns (`first`'s result, `second`'s). Where no thread can be started,
/// runs `second` here after `first`. A panic in `second` goes on here.
pub fn both<A, B: Send>(first: impl FnOnce() -> A, second: impl FnOnce() -> B + Send) -> (A, B) {
    both_on(Builder::new(), first, second)
}

/// [`both`] when the work is worth a thread (`long`); else `first` then
/// `second`, here.
pub fn both_if<A, B: Send>(
    long: bool,
    first: impl FnOnce() -> A,
    second: impl FnOnce() -> B + Send,
) -> (A, B) {
    if long {
        both(first, second)
    } else {
        (first(), second())
    }
}

/// [`both`], with `second`'s thread made by `builder`.
fn both_on<A, B: Send>(
    builder: Builder,
    first: impl FnOnce() -> A,
    second: impl FnOnce() -> B + Send,
) -> (A, B) {
    // `spawn_scoped` consumes the closure even when it fails: it takes it
    // from this slot instead, so a refused thread leaves it here to run.
    let slot = Mutex::new(Some(second));
    let take = || slot.lock().unwrap_or_else(|e| e.into_inner()).take();
    std::thread::scope(|scope| {
        let spawned = builder.spawn_scoped(scope, || take().map(|f| f()));
        let a = first();
        let b = match spawned {
            Ok(handle) => handle
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
            Err(_) => None,
        };
        (
            a,
            b.unwrap_or_else(|| take().expect("not taken by a thread")()),
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_halves_are_computed_and_returned_in_order() {
        let data: Vec<u64> = (0..1000).collect();
        let (low, high) = data.split_at(500);
        let (a, b) = both(|| low.iter().sum::<u64>(), || high.iter().sum::<u64>());
        assert_eq!((a, b), (124_750, 374_750));
    }

    /// A thread the system refuses (here: a stack larger than the address
    /// space, refused as a process limit would be, even for root) leaves
    /// both halves to this thread, in order, instead of failing.
    #[test]
    fn a_refused_thread_leaves_both_halves_here() {
        let refused = Builder::new().stack_size(1 << 62);
        assert!(
            std::thread::scope(|s| refused.spawn_scoped(s, || ()).is_err()),
            "the system gave a thread a 4 EiB stack"
        );
        let here = std::thread::current().id();
        let order = Mutex::new(Vec::new());
        let (a, b) = both_on(
            Builder::new().stack_size(1 << 62),
            || {
                order.lock().unwrap().push("first");
                std::thread::current().id()
            },
            || {
                order.lock().unwrap().push("second");
                std::thread::current().id()
            },
        );
        assert_eq!((a, b), (here, here));
        assert_eq!(*order.lock().unwrap(), ["first", "second"]);
    }

    #[test]
    fn a_panic_in_the_second_half_reaches_the_caller() {
        let r = std::panic::catch_unwind(|| both(|| 1, || -> u32 { panic!("second") }));
        assert!(r.is_err());
    }
}
