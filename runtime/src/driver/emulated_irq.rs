//! The emulated card's DDA interrupt: a timer thread that ends each cycle of the model on the
//! card's own schedule and raises the interrupt through a socket that speaks UIO's protocol.
//!
//! The thread plays both the card and the kernel's UIO driver: it counts every interrupt, and
//! delivers the total count (u32) to the reader once the reader has enabled the interrupt by
//! writing a 1, at most one count in flight. A reader that comes late gets the latest count at
//! once, with the interrupts it missed counted in, exactly as a `read` of `/dev/uioN` does. So
//! [`super::uio::Interrupts`] reads it with the code that reads the real card.
//!
//! Its clock can be made to drift against the PC's ([`IrqOptions::drift_ppm`]), as a real
//! card's crystal does, to test the drift measurement.

use std::fs::File;
use std::io;
use std::os::fd::{AsRawFd, OwnedFd};
use std::os::unix::net::UnixDatagram;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use super::emulator::Board;
use super::uio::UioDevice;
use crate::sim::CycleEnd;

/// How the emulated card's clock runs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct IrqOptions {
    /// The card's crystal against the PC's, parts per million (positive: the card is slower).
    pub drift_ppm: f64,
    /// SCHED_FIFO priority of the timer thread (the card is hardware: it should not lose
    /// the CPU to the load an executor test runs beside it). `None`: the default policy.
    pub priority: Option<u8>,
}

/// A running interrupt line; stops its thread when dropped.
pub struct InterruptLine {
    device: Option<File>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

/// How long the idle thread sleeps before it looks for a started DDA again.
const IDLE_POLL: Duration = Duration::from_micros(500);

impl InterruptLine {
    pub(super) fn start(board: Arc<Mutex<Board>>, options: IrqOptions) -> io::Result<Self> {
        // A connected datagram pair keeps the UIO-like message boundaries: one count per read.
        let (device, kernel) = UnixDatagram::pair()?;
        let stop = Arc::new(AtomicBool::new(false));
        let stopping = stop.clone();
        let thread = std::thread::Builder::new()
            .name("pcl832-emulated-irq".into())
            .spawn(move || {
                if let Some(p) = options.priority {
                    // Best effort: without the privilege the emulated card just runs unprivileged.
                    let _ = crate::exec::realtime::set_fifo_priority(p);
                }
                Card {
                    board,
                    kernel,
                    stop: stopping,
                    scale: 1.0 + options.drift_ppm * 1e-6,
                    count: 0,
                    delivered: 0,
                    enabled: false,
                }
                .run()
            })?;
        let device = File::from(OwnedFd::from(device));
        Ok(InterruptLine {
            device: Some(device),
            stop,
            thread: Some(thread),
        })
    }

    /// The reader's end, as a UIO device (once: the line has one reader).
    pub fn device(&mut self) -> io::Result<UioDevice> {
        let file = self
            .device
            .take()
            .ok_or_else(|| io::Error::other("the emulated interrupt line has one reader"))?;
        Ok(UioDevice::from_file(
            file,
            "emulated PCL-832 interrupt".into(),
        ))
    }
}

impl Drop for InterruptLine {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// The timer thread's state: the card's clock and the UIO driver's count.
struct Card {
    board: Arc<Mutex<Board>>,
    kernel: UnixDatagram,
    stop: Arc<AtomicBool>,
    /// Card period ÷ the PC's idea of it.
    scale: f64,
    count: u32,
    delivered: u32,
    enabled: bool,
}

impl Card {
    fn run(mut self) {
        while !self.stop.load(Ordering::Relaxed) {
            let cycle_end = self.lock().cycle_end;
            let timeout = cycle_end
                .map(|t| t.saturating_duration_since(Instant::now()))
                .unwrap_or(IDLE_POLL)
                .min(IDLE_POLL * 20);
            // A failed receive (the reader's end gone) leaves the card ticking unread.
            let _ = self.poll_reader(timeout);
            self.tick_if_due();
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Board> {
        self.board.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Waits up to `timeout` for the reader's enable.
    fn poll_reader(&mut self, timeout: Duration) -> io::Result<()> {
        // An error is as good as no enable: the caller polls again.
        if !super::poll::readable(self.kernel.as_raw_fd(), timeout).unwrap_or(false) {
            return Ok(());
        }
        let mut word = [0u8; 4];
        if self.kernel.recv(&mut word)? == 4 && u32::from_ne_bytes(word) == 1 {
            self.enabled = true;
            // Interrupts that came while the reader was away: the latest count at once.
            if self.count != self.delivered {
                self.deliver()?;
            }
        }
        Ok(())
    }

    /// Ends the running cycle when its time has come, and raises the interrupt.
    fn tick_if_due(&mut self) {
        let now = Instant::now();
        let raised = {
            let mut board = self.lock();
            match board.cycle_end {
                Some(end) if end <= now => {
                    let period = Duration::from_secs_f64(board.model.period_s() * self.scale);
                    let ended = board.model.run_cycle();
                    board.cycle_end = match ended {
                        CycleEnd::Done(_) if board.model.dda_running() => Some(end + period),
                        _ => None,
                    };
                    ended != CycleEnd::Idle
                }
                _ => false,
            }
        };
        if raised {
            self.count = self.count.wrapping_add(1);
            if self.enabled {
                // A reader that went away only leaves the line idle until it is dropped.
                let _ = self.deliver();
            }
        }
    }

    fn deliver(&mut self) -> io::Result<()> {
        self.kernel.send(&self.count.to_ne_bytes())?;
        self.delivered = self.count;
        self.enabled = false;
        Ok(())
    }
}
