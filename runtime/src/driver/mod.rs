//! The PCL-832 driver: the [`Card`] operations as port accesses (see [`regs`] for the map).
//!
//! Written against [`PortIo`], so it runs on `/dev/port` ([`DevPort`]), on the register-level
//! emulator ([`Pcl832Emulator`]) and on a recorder ([`RecordingPort`]) with the same code.
//! It checks every argument before touching a port: pulses above the card maximum, gains above
//! 63 and bad DDA words are refused and never written.

pub mod emulator;
pub mod port;
pub mod regs;

pub use emulator::Pcl832Emulator;
pub use port::{DevPort, NullPort, PortIo, PortOp, RecordingPort};

use std::time::{Duration, Instant};

use crate::card::{
    AXES, AxisStatus, Card, CardError, MAX_DIVISOR, MAX_GAIN, check_axis, check_pulses,
    period_for_divisor,
};
use regs::*;

/// Where the card sits and what the driver may assume about it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Pcl832Config {
    /// I/O base address (jumpers on the card). Default 0x240.
    pub base: u16,
    /// Offset of a status byte (overflow bits), if the card has one. Not in the public driver
    /// source, so `None` for real hardware by default; the emulator provides it at +0x1C.
    pub status_register: Option<u16>,
}

impl Default for Pcl832Config {
    fn default() -> Self {
        Pcl832Config {
            base: DEFAULT_BASE,
            status_register: None,
        }
    }
}

impl Pcl832Config {
    /// The configuration that matches [`Pcl832Emulator`] (status byte at +0x1C).
    pub fn emulated() -> Self {
        Pcl832Config {
            base: DEFAULT_BASE,
            status_register: Some(ASSUMED_STATUS_REGISTER),
        }
    }
}

/// The PCL-832 driver over a port backend.
pub struct Pcl832<P: PortIo> {
    io: P,
    config: Pcl832Config,
    divisor: u16,
    /// When the DDA started (first enable after a reset), for the cycle deadlines.
    started: Option<Instant>,
    cycle: u64,
}

impl Pcl832<DevPort> {
    /// The real card through `/dev/port` at `config.base`.
    pub fn open(config: Pcl832Config) -> Result<Self, CardError> {
        // A base the card cannot have would put its registers on other devices' ports.
        pmo_stdlib::dda::check_pcl832_base(config.base).map_err(|range| {
            CardError::NotReady(format!(
                "{:#x} is not a PCL-832 base address ({range})",
                config.base
            ))
        })?;
        Ok(Pcl832::new(DevPort::open()?, config))
    }
}

impl<P: PortIo> Pcl832<P> {
    /// A driver over any port I/O `io` (an emulator or a recorder in tests).
    pub fn new(io: P, config: Pcl832Config) -> Self {
        Pcl832 {
            io,
            config,
            divisor: 0,
            started: None,
            cycle: 0,
        }
    }

    /// The port I/O underneath.
    pub fn io(&self) -> &P {
        &self.io
    }

    /// The port I/O underneath, mutably (e.g. to inspect an emulator's model).
    pub fn io_mut(&mut self) -> &mut P {
        &mut self.io
    }

    /// Gives the port I/O back (e.g. a [`RecordingPort`]'s log).
    pub fn into_io(self) -> P {
        self.io
    }

    fn port(&self, offset: u16) -> u16 {
        self.config.base.wrapping_add(offset)
    }

    fn outb(&mut self, offset: u16, value: u8, what: &str) -> Result<(), CardError> {
        let port = self.port(offset);
        self.io
            .outb(port, value)
            .map_err(|e| CardError::io(format!("{what} (outb {port:#06x})"), e))
    }

    fn outw(&mut self, offset: u16, value: u16, what: &str) -> Result<(), CardError> {
        let port = self.port(offset);
        self.io
            .outw(port, value)
            .map_err(|e| CardError::io(format!("{what} (outw {port:#06x})"), e))
    }

    fn read_status(&mut self) -> Result<Option<u8>, CardError> {
        let Some(off) = self.config.status_register else {
            return Ok(None);
        };
        let port = self.port(off);
        self.io
            .inb(port)
            .map(Some)
            .map_err(|e| CardError::io(format!("reading status (inb {port:#06x})"), e))
    }
}

impl<P: PortIo> Card for Pcl832<P> {
    fn reset(&mut self) -> Result<(), CardError> {
        self.outb(RESET_REGISTER, 0, "resetting the card")?;
        self.started = None;
        self.cycle = 0;
        Ok(())
    }

    fn set_gain(&mut self, axis: u8, gain: u8) -> Result<(), CardError> {
        let a = check_axis(axis)?;
        if gain > MAX_GAIN {
            return Err(CardError::GainOutOfRange { axis, gain });
        }
        self.outb(GAIN_REGISTER[a], gain, "setting the gain")
    }

    fn set_dda_time(&mut self, divisor: u16) -> Result<(), CardError> {
        if divisor == 0 || divisor > MAX_DIVISOR {
            return Err(CardError::DivisorOutOfRange {
                divisor: u32::from(divisor),
            });
        }
        self.outw(DDA_TIME_REGISTER, divisor, "setting the DDA time")?;
        self.divisor = divisor;
        Ok(())
    }

    fn period_s(&self) -> f64 {
        period_for_divisor(self.divisor)
    }

    fn load_pulses(&mut self, axis: u8, pulses: i32) -> Result<(), CardError> {
        let a = check_axis(axis)?;
        check_pulses(axis, pulses)?;
        let word = encode_pulses(pulses).ok_or(CardError::PulsesOutOfRange {
            axis,
            pulses,
            max: crate::card::MAX_PULSES_PER_CYCLE,
        })?;
        self.outw(PULSE_REGISTER[a], word, "loading pulses")
    }

    fn enable_dda(&mut self) -> Result<(), CardError> {
        if self.divisor == 0 {
            return Err(CardError::NotReady(
                "DDA enabled before the DDA time was set".into(),
            ));
        }
        self.outb(ENABLE_REGISTER, 0, "enabling the DDA cycle")?;
        if self.started.is_none() {
            self.started = Some(Instant::now());
            self.cycle = 0;
        }
        Ok(())
    }

    fn read_error_counter(&mut self, axis: u8) -> Result<i32, CardError> {
        let a = check_axis(axis)?;
        let port = self.port(PULSE_REGISTER[a]);
        let word = self.io.inw(port).map_err(|e| {
            CardError::io(format!("reading the error counter (inw {port:#06x})"), e)
        })?;
        Ok(decode_error(word))
    }

    fn axis_status(&mut self, axis: u8) -> Result<AxisStatus, CardError> {
        let a = check_axis(axis)?;
        Ok(match self.read_status()? {
            Some(s) => AxisStatus {
                overflow: s & (1 << a) != 0,
                dda_running: s & STATUS_DDA_RUNNING != 0,
            },
            None => AxisStatus {
                overflow: false,
                dda_running: self.started.is_some(),
            },
        })
    }

    fn wait_cycle(&mut self) -> Result<u64, CardError> {
        let Some(t0) = self.started else {
            return Err(CardError::NotReady(
                "DDA not running: no cycle to wait for".into(),
            ));
        };
        let period = Duration::from_secs_f64(self.period_s());
        let ended = self.cycle;
        let deadline = t0 + period * u32::try_from(ended + 1).unwrap_or(u32::MAX);
        self.io
            .wait_dda_interrupt(deadline)
            .map_err(|e| CardError::io("waiting for the DDA interrupt", e))?;
        if let Some(s) = self.read_status()?
            && let Some(a) = (0..AXES).find(|a| s & (1 << a) != 0)
        {
            self.started = None;
            return Err(CardError::Overflow {
                axis: a as u8 + 1,
                cycle: ended,
            });
        }
        self.cycle += 1;
        Ok(ended)
    }

    fn is_simulated(&self) -> bool {
        self.io.is_emulated()
    }
}
