//! Where the driver learns that a DDA cycle ended: the [`CycleSource`].
//!
//! On the real card the authority is the card's own timer: its DDA interrupt, read through
//! Linux UIO ([`super::uio::Interrupts`]). Without it the PC's clock stands in ([`PcClock`]),
//! which drifts against the card's crystal; the executor then bounds the run by the drift
//! budget (see `docs/decisions.md`). The emulator offers both kinds plus an on-demand cycle for
//! fast runs, so the code under test is the code that runs on the card.

use std::io;
use std::time::{Duration, Instant};

/// One observed end of a DDA cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Boundary {
    /// Cycles the card has ended since the DDA started, this one included (1 for the end of
    /// cycle 0). A jump of more than one since the last boundary means boundaries were missed.
    pub ended: u64,
    /// When the host woke up to it.
    pub woke: Instant,
    /// How the instant of the boundary is known.
    pub clock: BoundaryClock,
}

/// How a [`Boundary`]'s instant is known.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BoundaryClock {
    /// A PC-clock deadline: the boundary is taken to be `due` exactly (the card's crystal may
    /// disagree by the drift between the two clocks).
    Deadline {
        /// The absolute deadline the host slept to.
        due: Instant,
        /// How long after the card's boundary (as the PC clock reckons it) the deadline lies.
        phase: Duration,
        /// The card keeps its own time (a real card): the two clocks drift apart. False when
        /// the PC clock also runs the card (an emulator stepped by it).
        drifts: bool,
    },
    /// The card's interrupt: the boundary lies a little before `woke` (interrupt latency).
    Interrupt,
    /// Simulated time: no real instant (fast mode).
    Simulated,
}

/// Why waiting for a cycle boundary failed.
#[derive(Debug, thiserror::Error)]
pub enum CycleError {
    /// Reading the interrupt device failed (or no interrupt came in time).
    #[error("{what}: {source}")]
    Io {
        /// What was being done.
        what: String,
        /// The operating system's error.
        #[source]
        source: io::Error,
    },
    /// The DDA is not running, so no boundary will come.
    #[error("DDA not running: no cycle to wait for")]
    Idle,
}

/// The end of each DDA cycle, as some clock tells it.
pub trait CycleSource: Send {
    /// The DDA started now with `period` (first latch after a reset): count from here.
    fn start(&mut self, period: Duration) -> Result<(), CycleError>;
    /// Blocks until the running cycle ends; never longer than a few periods (a missing
    /// interrupt is an error, not a hang).
    fn wait(&mut self) -> Result<Boundary, CycleError>;
    /// True when no real time passes (the emulator's on-demand cycle, a test's source).
    fn is_simulated(&self) -> bool {
        false
    }
}

impl<S: CycleSource + ?Sized> CycleSource for Box<S> {
    fn start(&mut self, period: Duration) -> Result<(), CycleError> {
        (**self).start(period)
    }
    fn wait(&mut self) -> Result<Boundary, CycleError> {
        (**self).wait()
    }
    fn is_simulated(&self) -> bool {
        (**self).is_simulated()
    }
}

/// The PC's clock as the cycle source: absolute deadlines `t0 + phase + k·T` on
/// `CLOCK_MONOTONIC`, slept to with `clock_nanosleep(TIMER_ABSTIME)` (no drift from the
/// host's own sleeping, only from the two crystals).
///
/// On the real card the deadline sits half a cycle after the card's boundary
/// ([`PcClock::for_card`]): the next cycle is then loaded mid-cycle, and drift of either sign
/// has half a period before a load lands in the wrong cycle. An emulator that runs its cycle
/// when told ([`PcClock::driving`]) is stepped at the boundary itself.
pub struct PcClock {
    phase: Duration,
    period: Duration,
    t0: Option<Instant>,
    ended: u64,
    card: Option<Box<dyn CycleSource>>,
}

impl PcClock {
    /// The fallback for a real card whose interrupt pmo cannot see: half-cycle phase.
    pub fn for_card() -> Self {
        PcClock::new(None)
    }

    /// Paces an on-demand emulated card (`card` runs one cycle per wait) in real time.
    pub fn driving(card: Box<dyn CycleSource>) -> Self {
        PcClock::new(Some(card))
    }

    fn new(card: Option<Box<dyn CycleSource>>) -> Self {
        PcClock {
            phase: Duration::ZERO,
            period: Duration::ZERO,
            t0: None,
            ended: 0,
            card,
        }
    }
}

impl CycleSource for PcClock {
    fn start(&mut self, period: Duration) -> Result<(), CycleError> {
        self.period = period;
        self.phase = if self.card.is_some() {
            Duration::ZERO
        } else {
            period / 2
        };
        self.t0 = Some(Instant::now());
        self.ended = 0;
        if let Some(card) = &mut self.card {
            card.start(period)?;
        }
        Ok(())
    }

    fn wait(&mut self) -> Result<Boundary, CycleError> {
        let t0 = self.t0.ok_or(CycleError::Idle)?;
        let due = t0 + self.phase + self.period * cycle_count(self.ended + 1);
        sleep_until(due);
        let woke = Instant::now();
        // Overslept past later boundaries: they count as ended (the executor sees the jump).
        let late = woke.saturating_duration_since(due);
        let extra = if self.period.is_zero() {
            0
        } else {
            (late.as_nanos() / self.period.as_nanos()) as u64
        };
        self.ended += 1 + extra;
        if let Some(card) = &mut self.card {
            for i in 0..=extra {
                match card.wait() {
                    Ok(_) => {}
                    // The boundaries slept through ran the card out of latched cycles.
                    Err(CycleError::Idle) if i > 0 => break,
                    Err(e) => return Err(e),
                }
            }
        }
        Ok(Boundary {
            ended: self.ended,
            woke,
            clock: BoundaryClock::Deadline {
                due: t0 + self.phase + self.period * cycle_count(self.ended),
                phase: self.phase,
                drifts: self.card.is_none(),
            },
        })
    }
}

fn cycle_count(k: u64) -> u32 {
    u32::try_from(k).unwrap_or(u32::MAX)
}

/// Sleeps until `deadline` on `CLOCK_MONOTONIC` (what [`Instant`] reads on Linux) with an
/// absolute `clock_nanosleep`: no arithmetic drift, and a signal just resumes the same sleep.
pub fn sleep_until(deadline: Instant) {
    #[cfg(target_os = "linux")]
    {
        let now = Instant::now();
        if deadline <= now {
            return;
        }
        let mut ts = libc::timespec {
            tv_sec: 0,
            tv_nsec: 0,
        };
        // SAFETY: `ts` is a valid timespec for the call to fill.
        unsafe { libc::clock_gettime(libc::CLOCK_MONOTONIC, &mut ts) };
        let left = deadline - now;
        let ns = ts.tv_nsec as u64 + u64::from(left.subsec_nanos());
        let target = libc::timespec {
            tv_sec: ts.tv_sec
                + left.as_secs() as libc::time_t
                + (ns / 1_000_000_000) as libc::time_t,
            tv_nsec: (ns % 1_000_000_000) as libc::c_long,
        };
        loop {
            // SAFETY: `target` is a valid timespec; the remainder pointer may be null for
            // TIMER_ABSTIME.
            let rc = unsafe {
                libc::clock_nanosleep(
                    libc::CLOCK_MONOTONIC,
                    libc::TIMER_ABSTIME,
                    &target,
                    std::ptr::null_mut(),
                )
            };
            if rc != libc::EINTR {
                return;
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    {
        let now = Instant::now();
        if deadline > now {
            std::thread::sleep(deadline - now);
        }
    }
}

/// Boundaries at once, counted: for traces of the port traffic (no time passes).
#[derive(Debug, Default)]
pub struct Immediate {
    ended: u64,
}

impl CycleSource for Immediate {
    fn start(&mut self, _period: Duration) -> Result<(), CycleError> {
        self.ended = 0;
        Ok(())
    }
    fn wait(&mut self) -> Result<Boundary, CycleError> {
        self.ended += 1;
        Ok(Boundary {
            ended: self.ended,
            woke: Instant::now(),
            clock: BoundaryClock::Simulated,
        })
    }
    fn is_simulated(&self) -> bool {
        true
    }
}
