//! The PCL-832 driver: the [`Card`] operations as port accesses (see [`regs`] for the map).
//!
//! Written against [`PortIo`], so it runs on `ioperm` ([`IopermPort`], word-wide, the default),
//! `/dev/port` ([`DevPort`]), the register-level emulator ([`Pcl832Emulator`]) and a recorder
//! ([`RecordingPort`]) with the same code. It learns the end of each DDA cycle from the
//! [`CycleSource`] it is given: the card's interrupt through UIO ([`Interrupts`]), the PC clock
//! ([`PcClock`]), or an emulator's clock.
//! It checks every argument before touching a port: pulses above the card maximum, gains above
//! 63 and bad DDA words are refused and never written.

pub mod cycle;
pub mod emulated_irq;
pub mod emulator;
pub mod host;
pub mod ioperm;
mod poll;
pub mod port;
pub mod regs;
pub mod uio;

pub use cycle::{Boundary, BoundaryClock, CycleError, CycleSource, Immediate, PcClock};
pub use emulated_irq::{InterruptLine, IrqOptions};
pub use emulator::Pcl832Emulator;
pub use host::{HostPorts, PortBackend};
pub use ioperm::IopermPort;
pub use port::{DevPort, NullPort, PortIo, PortOp, RecordingPort};
pub use uio::{Interrupts, UioDevice};

use std::time::Duration;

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
    /// How the real card's ports are reached. Default: `ioperm`, word-wide.
    #[serde(default)]
    pub port_io: PortBackend,
    /// The UIO device number N of `/dev/uioN` that delivers the card's DDA interrupt; `None`:
    /// the PC clock paces the card (a fallback, bounded by the clock drift). Default: 0.
    #[serde(default = "default_uio")]
    pub uio: Option<u8>,
}

fn default_uio() -> Option<u8> {
    Some(0)
}

impl Default for Pcl832Config {
    fn default() -> Self {
        Pcl832Config {
            base: DEFAULT_BASE,
            status_register: None,
            port_io: PortBackend::default(),
            uio: default_uio(),
        }
    }
}

impl Pcl832Config {
    /// The configuration that matches [`Pcl832Emulator`] (status byte at +0x1C).
    pub fn emulated() -> Self {
        Pcl832Config {
            status_register: Some(ASSUMED_STATUS_REGISTER),
            ..Pcl832Config::default()
        }
    }
}

/// The PCL-832 driver over a port backend and a cycle source.
pub struct Pcl832<P: PortIo> {
    io: P,
    cycles: Box<dyn CycleSource>,
    config: Pcl832Config,
    divisor: u16,
    /// The DDA runs (first enable after a reset or after it ran out).
    started: bool,
    /// A cycle was latched since the last boundary: without one the DDA stops at the next.
    latched: bool,
    /// Cycles ended since the DDA started, as the cycle source counted them.
    cycle: u64,
    last: Option<Boundary>,
}

impl Pcl832<HostPorts> {
    /// The real card at `config.base` through `config.port_io`, its cycles from
    /// `/dev/uio{config.uio}` (or the PC clock).
    pub fn open(config: Pcl832Config) -> Result<Self, CardError> {
        // A base the card cannot have would put its registers on other devices' ports.
        pmo_stdlib::dda::check_pcl832_base(config.base).map_err(|range| {
            CardError::NotReady(format!(
                "{:#x} is not a PCL-832 base address ({range})",
                config.base
            ))
        })?;
        let io = HostPorts::open(config.port_io, config.base)?;
        let cycles: Box<dyn CycleSource> = match config.uio {
            Some(n) => Box::new(Interrupts::new(UioDevice::open_card(n)?)?),
            None => Box::new(PcClock::for_card()),
        };
        Ok(Pcl832::new(io, config, cycles))
    }
}

impl<P: PortIo> Pcl832<P> {
    /// A driver over any port I/O `io` whose cycles end as `cycles` says (an emulator, or a
    /// recorder with [`Immediate`] in tests).
    pub fn new(io: P, config: Pcl832Config, cycles: impl CycleSource + 'static) -> Self {
        Pcl832 {
            io,
            cycles: Box::new(cycles),
            config,
            divisor: 0,
            started: false,
            latched: false,
            cycle: 0,
            last: None,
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
        self.started = false;
        self.latched = false;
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
        if !self.started {
            self.cycles
                .start(Duration::from_secs_f64(self.period_s()))
                .map_err(cycle_error)?;
            self.started = true;
            self.cycle = 0;
            self.last = None;
        } else {
            self.latched = true;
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
                dda_running: self.started,
            },
        })
    }

    fn wait_cycle(&mut self) -> Result<u64, CardError> {
        if !self.started {
            return Err(CardError::NotReady(
                "DDA not running: no cycle to wait for".into(),
            ));
        }
        let ended = self.cycle;
        let boundary = self.cycles.wait().map_err(cycle_error)?;
        // Nothing latched for the next cycle: the DDA stopped at this boundary, and the next
        // enable starts it (and its count) afresh.
        self.started = std::mem::take(&mut self.latched);
        let previous = self.last.replace(boundary);
        let overflowed = match self.read_status()? {
            Some(s) => (0..AXES).find(|a| s & (1 << a) != 0).map(|a| a as u8 + 1),
            None => None,
        };
        if let Some(axis) = overflowed {
            self.started = false;
            return Err(CardError::Overflow { axis, cycle: ended });
        }
        if self.config.status_register.is_none()
            && let Some(early) = early_interrupt(previous, boundary, self.period_s())
        {
            self.started = false;
            return Err(CardError::EarlyInterrupt {
                cycle: ended,
                after_s: early,
            });
        }
        self.cycle = boundary.ended;
        Ok(ended)
    }

    fn last_boundary(&self) -> Option<Boundary> {
        self.last
    }

    fn is_simulated(&self) -> bool {
        self.cycles.is_simulated()
    }
}

fn cycle_error(e: CycleError) -> CardError {
    match e {
        CycleError::Idle => CardError::NotReady("DDA not running: no cycle to wait for".into()),
        CycleError::Io { what, source } => CardError::io(what, source),
    }
}

/// A card without a status register tells its overflow interrupt from the DDA interrupt only
/// by its time: it comes during a cycle, not at its end. An interrupt sooner than half a
/// period after the last boundary is that one; the time since that boundary, s.
fn early_interrupt(previous: Option<Boundary>, now: Boundary, period_s: f64) -> Option<f64> {
    let previous = previous?;
    if now.clock != BoundaryClock::Interrupt {
        return None;
    }
    let after = now
        .woke
        .saturating_duration_since(previous.woke)
        .as_secs_f64();
    (now.ended == previous.ended + 1 && after < period_s / 2.0).then_some(after)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Instant;

    fn irq(ended: u64, woke: Instant) -> Boundary {
        Boundary {
            ended,
            woke,
            clock: BoundaryClock::Interrupt,
        }
    }

    #[test]
    fn an_interrupt_mid_cycle_is_the_overflow() {
        let t = Instant::now();
        let ms = Duration::from_millis;
        let period = 0.015;
        assert_eq!(early_interrupt(None, irq(1, t), period), None);
        // On time, and late after a late one: DDA interrupts.
        assert_eq!(
            early_interrupt(Some(irq(1, t)), irq(2, t + ms(15)), period),
            None
        );
        assert_eq!(
            early_interrupt(Some(irq(1, t)), irq(2, t + ms(9)), period),
            None
        );
        let early = early_interrupt(Some(irq(1, t)), irq(2, t + ms(3)), period).unwrap();
        assert!((early - 0.003).abs() < 1e-9);
        // PC-clock boundaries are never interrupts.
        let deadline = Boundary {
            clock: BoundaryClock::Deadline {
                due: t,
                phase: Duration::ZERO,
                drifts: true,
            },
            ..irq(2, t + ms(1))
        };
        assert_eq!(early_interrupt(Some(irq(1, t)), deadline, period), None);
    }
}
