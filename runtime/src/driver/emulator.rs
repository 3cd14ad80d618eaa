//! A register-level emulation of the PCL-832: port accesses decoded onto the simulator's
//! [`Pcl832Model`], so the driver's own code runs against the same physics as [`crate::sim`].
//!
//! The card's clock runs either on demand ([`Pcl832Emulator::stepped_cycles`]: one cycle per
//! wait, fast) or on its own timer thread raising the DDA interrupt like a UIO device
//! ([`Pcl832Emulator::interrupt_line`]); both step the one model the ports decode onto.

use std::io;
use std::sync::{Arc, Mutex, MutexGuard};
use std::time::{Duration, Instant};

use super::cycle::{Boundary, BoundaryClock, CycleError, CycleSource};
use super::port::PortIo;
use super::regs::*;
use crate::card::AXES;
use crate::sim::{CycleEnd, Pcl832Model};

/// The model and its clock, shared by the ports and whichever clock runs the cycles.
pub(super) struct Board {
    pub(super) model: Pcl832Model,
    /// When the running cycle ends (set when the DDA starts; the timer thread moves it on).
    pub(super) cycle_end: Option<Instant>,
}

/// The emulated card at an I/O base. Accesses outside its registers are I/O errors (a real bus
/// would float), so a driver bug shows at once.
pub struct Pcl832Emulator {
    /// The I/O base address its registers decode at.
    pub base: u16,
    board: Arc<Mutex<Board>>,
}

impl Pcl832Emulator {
    /// An emulated card at `base` over `model`.
    pub fn new(base: u16, model: Pcl832Model) -> Self {
        Pcl832Emulator {
            base,
            board: Arc::new(Mutex::new(Board {
                model,
                cycle_end: None,
            })),
        }
    }

    /// The simulated card, servos and arm behind the registers.
    pub fn model(&self) -> ModelGuard<'_> {
        ModelGuard(self.board())
    }

    fn board(&self) -> MutexGuard<'_, Board> {
        // A panic on another thread holding the board leaves plain data: carry on with it.
        self.board.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// The card's clock on demand: each wait runs one whole cycle at once (fast mode).
    pub fn stepped_cycles(&self) -> SteppedCycles {
        SteppedCycles {
            board: self.board.clone(),
            ended: 0,
        }
    }

    /// The card's clock on a timer thread of its own, raising the DDA interrupt through a
    /// device that speaks UIO's protocol ([`super::uio`]).
    pub fn interrupt_line(
        &self,
        options: super::emulated_irq::IrqOptions,
    ) -> io::Result<super::emulated_irq::InterruptLine> {
        super::emulated_irq::InterruptLine::start(self.board.clone(), options)
    }

    fn offset(&self, port: u16) -> Option<u16> {
        port.checked_sub(self.base).filter(|o| *o < 0x20)
    }

    fn no_register(port: u16, what: &str) -> io::Error {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("emulated PCL-832: no {what} register at port {port:#06x}"),
        )
    }
}

impl PortIo for Pcl832Emulator {
    fn inb(&mut self, port: u16) -> io::Result<u8> {
        match self.offset(port) {
            Some(ASSUMED_STATUS_REGISTER) => {
                let model = self.model();
                let mut s = 0u8;
                for a in 0..AXES {
                    if model.status(a).overflow {
                        s |= 1 << a;
                    }
                }
                if model.dda_running() {
                    s |= STATUS_DDA_RUNNING;
                }
                Ok(s)
            }
            _ => Err(Self::no_register(port, "byte-read")),
        }
    }

    fn outb(&mut self, port: u16, value: u8) -> io::Result<()> {
        let off = self.offset(port);
        if let Some(a) = GAIN_REGISTER.iter().position(|r| Some(*r) == off) {
            self.model().set_gain(a, value);
            return Ok(());
        }
        match off {
            Some(ENABLE_REGISTER) => {
                let mut board = self.board();
                let starts = !board.model.dda_running();
                if !board.model.enable() {
                    return Err(io::Error::other(
                        "emulated PCL-832: DDA enabled before the DDA time was set",
                    ));
                }
                if starts {
                    let period = Duration::from_secs_f64(board.model.period_s());
                    board.cycle_end = Some(Instant::now() + period);
                }
                Ok(())
            }
            Some(RESET_REGISTER) => {
                let mut board = self.board();
                board.model.reset();
                board.cycle_end = None;
                Ok(())
            }
            _ => Err(Self::no_register(port, "byte-write")),
        }
    }

    fn inw(&mut self, port: u16) -> io::Result<u16> {
        let off = self.offset(port);
        match PULSE_REGISTER.iter().position(|r| Some(*r) == off) {
            Some(a) => Ok(encode_error(self.model().error_counter(a))),
            None => Err(Self::no_register(port, "word-read")),
        }
    }

    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        let off = self.offset(port);
        if let Some(a) = PULSE_REGISTER.iter().position(|r| Some(*r) == off) {
            self.model().write_pulses(a, decode_pulses(value));
            return Ok(());
        }
        match off {
            Some(DDA_TIME_REGISTER) => {
                self.model().set_divisor(value);
                Ok(())
            }
            _ => Err(Self::no_register(port, "word-write")),
        }
    }
}

/// The emulated model, locked against the card's clock thread while held.
pub struct ModelGuard<'a>(MutexGuard<'a, Board>);

impl std::ops::Deref for ModelGuard<'_> {
    type Target = Pcl832Model;
    fn deref(&self) -> &Pcl832Model {
        &self.0.model
    }
}

impl std::ops::DerefMut for ModelGuard<'_> {
    fn deref_mut(&mut self) -> &mut Pcl832Model {
        &mut self.0.model
    }
}

/// The emulated card's clock run on demand: a wait runs the cycle in progress to its end.
pub struct SteppedCycles {
    board: Arc<Mutex<Board>>,
    ended: u64,
}

impl CycleSource for SteppedCycles {
    fn start(&mut self, _period: Duration) -> Result<(), CycleError> {
        self.ended = 0;
        Ok(())
    }

    fn wait(&mut self) -> Result<Boundary, CycleError> {
        let mut board = self.board.lock().unwrap_or_else(|p| p.into_inner());
        match board.model.run_cycle() {
            CycleEnd::Done(_) | CycleEnd::Overflow { .. } => {
                self.ended += 1;
                Ok(Boundary {
                    ended: self.ended,
                    woke: Instant::now(),
                    clock: BoundaryClock::Simulated,
                })
            }
            CycleEnd::Idle => Err(CycleError::Idle),
        }
    }

    fn is_simulated(&self) -> bool {
        true
    }
}
