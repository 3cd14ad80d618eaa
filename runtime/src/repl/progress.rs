//! A spinner for entries that move long enough to wait for (a real-time
//! move on the card, a long simulation), drawn on the terminal's stderr by
//! a thread that watches the executor's cycle counter. The total is not
//! known before the entry compiles, so it counts cycles rather than filling
//! a bar.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};

/// Shown once an entry has run this long and its motion has started.
const SHOW_AFTER: Duration = Duration::from_secs(2);

/// The watching thread; dropping it clears the spinner.
pub struct Spinner {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Spinner {
    /// Watches `cycles` (the live session's progress counter) while an entry runs.
    pub fn start(cycles: Arc<AtomicU64>) -> Spinner {
        let stop = Arc::new(AtomicBool::new(false));
        if !std::io::stderr().is_terminal() {
            return Spinner { stop, thread: None };
        }
        let flag = stop.clone();
        let thread = std::thread::spawn(move || {
            let started = Instant::now();
            let before = cycles.load(Ordering::Relaxed);
            let mut bar: Option<ProgressBar> = None;
            while !flag.load(Ordering::Relaxed) {
                let now = cycles.load(Ordering::Relaxed);
                if bar.is_none() && now != before && started.elapsed() >= SHOW_AFTER {
                    let b = ProgressBar::new_spinner();
                    b.set_style(
                        ProgressStyle::with_template(
                            "{spinner} {pos} DDA cycles  {elapsed}  (Ctrl-C holds)",
                        )
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                    );
                    bar = Some(b);
                }
                if let Some(b) = &bar {
                    b.set_position(now);
                    b.tick();
                }
                std::thread::sleep(Duration::from_millis(100));
            }
            if let Some(b) = bar {
                b.finish_and_clear();
            }
        });
        Spinner {
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for Spinner {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
