//! A register-level emulation of the PCL-832: port accesses decoded onto the simulator's
//! [`Pcl832Model`], so the driver's own code runs against the same physics as [`crate::sim`].

use std::io;
use std::time::Instant;

use super::port::PortIo;
use super::regs::*;
use crate::card::AXES;
use crate::sim::{CycleEnd, Pcl832Model};

/// The emulated card at an I/O base. Accesses outside its registers are I/O errors (a real bus
/// would float), so a driver bug shows at once.
pub struct Pcl832Emulator {
    /// The I/O base address its registers decode at.
    pub base: u16,
    /// The simulated card, servos and arm behind the registers.
    pub model: Pcl832Model,
}

impl Pcl832Emulator {
    /// An emulated card at `base` over `model`.
    pub fn new(base: u16, model: Pcl832Model) -> Self {
        Pcl832Emulator { base, model }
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
                let mut s = 0u8;
                for a in 0..AXES {
                    if self.model.status(a).overflow {
                        s |= 1 << a;
                    }
                }
                if self.model.dda_running() {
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
            self.model.set_gain(a, value);
            return Ok(());
        }
        match off {
            Some(ENABLE_REGISTER) => {
                if !self.model.enable() {
                    return Err(io::Error::other(
                        "emulated PCL-832: DDA enabled before the DDA time was set",
                    ));
                }
                Ok(())
            }
            Some(RESET_REGISTER) => {
                self.model.reset();
                Ok(())
            }
            _ => Err(Self::no_register(port, "byte-write")),
        }
    }

    fn inw(&mut self, port: u16) -> io::Result<u16> {
        let off = self.offset(port);
        match PULSE_REGISTER.iter().position(|r| Some(*r) == off) {
            Some(a) => Ok(encode_error(self.model.error_counter(a))),
            None => Err(Self::no_register(port, "word-read")),
        }
    }

    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        let off = self.offset(port);
        if let Some(a) = PULSE_REGISTER.iter().position(|r| Some(*r) == off) {
            self.model.write_pulses(a, decode_pulses(value));
            return Ok(());
        }
        match off {
            Some(DDA_TIME_REGISTER) => {
                self.model.set_divisor(value);
                Ok(())
            }
            _ => Err(Self::no_register(port, "word-write")),
        }
    }

    fn wait_dda_interrupt(&mut self, _deadline: Instant) -> io::Result<()> {
        match self.model.run_cycle() {
            CycleEnd::Done(_) | CycleEnd::Overflow { .. } => Ok(()),
            CycleEnd::Idle => Err(io::Error::other(
                "emulated PCL-832: DDA not running, no interrupt will come",
            )),
        }
    }

    fn is_emulated(&self) -> bool {
        true
    }
}
