//! A progress bar for long executions, drawn on the terminal's stderr by a
//! thread that watches the executor's cycle counter: the executor itself
//! never waits on the terminal, which matters in real time.

use std::io::IsTerminal;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::thread::JoinHandle;
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};

use super::run::Target;

/// Shown only when a run lasts long enough to wait for: real time of more
/// than this many seconds, or a simulation of more than this many cycles.
const REAL_TIME_MIN_S: f64 = 2.0;
const SIMULATED_MIN_CYCLES: u64 = 200_000;

/// The bar's drawing thread; dropping it finishes the bar.
pub struct Bar {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Bar {
    pub fn start(cycles: u64, period_s: f64, target: Target, done: Arc<AtomicU64>) -> Bar {
        let stop = Arc::new(AtomicBool::new(false));
        let long = match target {
            Target::Pcl832 => cycles as f64 * period_s > REAL_TIME_MIN_S,
            Target::Sim => cycles > SIMULATED_MIN_CYCLES,
        };
        if !long || !std::io::stderr().is_terminal() {
            return Bar { stop, thread: None };
        }
        let flag = stop.clone();
        let thread = std::thread::spawn(move || {
            let bar = ProgressBar::new(cycles);
            bar.set_style(
                ProgressStyle::with_template("{bar:40} {pos}/{len} DDA cycles  {elapsed} / {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            while !flag.load(Ordering::Relaxed) {
                bar.set_position(done.load(Ordering::Relaxed));
                std::thread::sleep(Duration::from_millis(100));
            }
            bar.finish_and_clear();
        });
        Bar {
            stop,
            thread: Some(thread),
        }
    }
}

impl Drop for Bar {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}
