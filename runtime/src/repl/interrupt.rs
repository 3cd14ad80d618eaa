//! Ctrl-C: one handler for the process, which holds the motion running now.
//!
//! While an entry runs, the handler presses that live session's
//! [`StopRequest`] (first press: a controlled stop along the path; second:
//! stop at once). At the interactive prompt Ctrl-C never reaches it (the
//! line editor reads it as a key and clears the line); anywhere else, with
//! nothing running, it ends the process as Ctrl-C always does.

use std::sync::{Mutex, OnceLock};

use crate::exec::StopRequest;

/// The stop of the entry that is running, if one is.
static RUNNING: Mutex<Option<StopRequest>> = Mutex::new(None);

/// Exit code of a process ended by Ctrl-C (128 + SIGINT), as shells report it.
const EXIT_INTERRUPTED: i32 = 130;

/// Installs the handler, or warns that Ctrl-C will not hold a motion.
///
/// At a terminal, call it after the line editor is made: rustyline takes
/// SIGINT for itself for as long as its editor lives (to wake a read), and
/// would swallow a Ctrl-C during a motion; it does not need it, since at
/// its prompt Ctrl-C is read as a key.
pub fn install_or_warn() {
    if let Err(e) = install() {
        eprintln!("warning: {e}");
    }
}

/// Installs the handler (once; later calls say how the first went).
fn install() -> Result<(), String> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    INSTALLED
        .get_or_init(|| {
            ctrlc::set_handler(|| match running().as_ref() {
                Some(stop) => stop.press(),
                None => std::process::exit(EXIT_INTERRUPTED),
            })
            .map_err(|e| format!("Ctrl-C will not hold a motion: {e}"))
        })
        .clone()
}

/// Runs `f` with Ctrl-C pressing `stop`.
pub fn while_running<T>(stop: StopRequest, f: impl FnOnce() -> T) -> T {
    struct Done;
    impl Drop for Done {
        fn drop(&mut self) {
            *running() = None;
        }
    }
    *running() = Some(stop);
    let _done = Done;
    f()
}

fn running() -> std::sync::MutexGuard<'static, Option<StopRequest>> {
    RUNNING
        .lock()
        .unwrap_or_else(|poisoned| poisoned.into_inner())
}
