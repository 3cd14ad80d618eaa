//! The card's DDA interrupt through Linux UIO: a `/dev/uioN` whose blocking `read` returns the
//! interrupt count once per interrupt.
//!
//! The UIO protocol (kernel `Documentation/driver-api/uio-howto.rst`): `write` a 32-bit 1 to
//! enable (and, after each interrupt, re-enable) the IRQ when the kernel driver masks it; a
//! driver without `irqcontrol` answers `ENOSYS`, which means its IRQ is never masked. A `read`
//! of 4 bytes blocks until an interrupt arrived since the last read and returns the total count
//! (u32, native endian): a jump of more than one is a missed interrupt. pmo `poll`s first with a
//! timeout of three periods + 0.5 s, so a card that stopped interrupting is an error, not a hang.
//!
//! The emulator's interrupt line ([`super::emulated_irq`]) speaks the same protocol over a
//! socket, so [`Interrupts`] runs unchanged against it.

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Write};
use std::os::fd::AsRawFd;
use std::path::Path;
use std::time::{Duration, Instant};

use super::cycle::{Boundary, BoundaryClock, CycleError, CycleSource};
use crate::card::CardError;

/// The name the card's UIO device carries in sysfs (docs/hardware.md sets it).
pub const CARD_NAME: &str = "pcl832";

/// The reader of an interrupt device: enable, wait with a timeout, count.
pub struct UioDevice {
    file: File,
    /// The driver masks the IRQ per interrupt and wants a 1 written to unmask it.
    acknowledges: bool,
    name: String,
}

impl UioDevice {
    /// Opens `/dev/uioN` (or another path) read-write. Missing or forbidden is
    /// [`CardError::NotPermitted`] with what to do.
    pub fn open(path: &Path) -> Result<Self, CardError> {
        let name = path.display().to_string();
        match OpenOptions::new().read(true).write(true).open(path) {
            Ok(file) => Ok(UioDevice::from_file(file, name)),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Err(CardError::NotPermitted {
                what: format!("{name} does not exist"),
                hint: "bind the PCL-832's IRQ to a UIO device (docs/hardware.md, \"The DDA interrupt\"), \
                       or pace by the PC clock (`--cycle-source pc-clock`)"
                    .into(),
            }),
            Err(e) if e.kind() == io::ErrorKind::PermissionDenied => Err(CardError::NotPermitted {
                what: format!("cannot open {name}: {e}"),
                hint: "run as root, or give the operator's group read/write access to the UIO device \
                       with a udev rule (docs/hardware.md)"
                    .into(),
            }),
            Err(e) => Err(CardError::io(format!("opening {name}"), e)),
        }
    }

    /// `/dev/uio{n}`, after checking that sysfs names it the PCL-832's (`pcl832`): another
    /// device's interrupts would pace the card at the wrong times.
    pub fn open_card(n: u8) -> Result<Self, CardError> {
        let sysfs = format!("/sys/class/uio/uio{n}/name");
        if let Ok(name) = std::fs::read_to_string(&sysfs)
            && name.trim() != CARD_NAME
        {
            return Err(CardError::NotPermitted {
                what: format!(
                    "/dev/uio{n} is the interrupt of \"{}\", not of the PCL-832",
                    name.trim()
                ),
                hint: format!(
                    "pass the UIO device whose {sysfs} reads \"{CARD_NAME}\" (`--cycle-source /dev/uioN`, docs/hardware.md)"
                ),
            });
        }
        UioDevice::open(Path::new(&format!("/dev/uio{n}")))
    }

    /// A device already open (the emulator's end of its interrupt line).
    pub fn from_file(file: File, name: String) -> Self {
        UioDevice {
            file,
            acknowledges: true,
            name,
        }
    }

    /// Enables (unmasks) the interrupt: a 32-bit 1. `ENOSYS`: the driver never masks it.
    pub fn enable(&mut self) -> io::Result<()> {
        if !self.acknowledges {
            return Ok(());
        }
        match self.file.write(&1u32.to_ne_bytes()) {
            Ok(4) => Ok(()),
            Ok(n) => Err(io::Error::other(format!("short write of {n} bytes"))),
            Err(e) if e.raw_os_error() == Some(libc::ENOSYS) => {
                self.acknowledges = false;
                Ok(())
            }
            Err(e) => Err(e),
        }
    }

    /// Waits up to `timeout` for an interrupt; its total count, or `None` when none came.
    pub fn wait(&mut self, timeout: Duration) -> io::Result<Option<u32>> {
        if !super::poll::readable(self.file.as_raw_fd(), timeout)? {
            return Ok(None);
        }
        let mut count = [0u8; 4];
        self.file.read_exact(&mut count)?;
        self.enable()?;
        Ok(Some(u32::from_ne_bytes(count)))
    }
}

/// The card's DDA interrupt as the cycle source.
pub struct Interrupts {
    device: UioDevice,
    period: Duration,
    /// The interrupt count at the DDA's start; `None` until the first interrupt after it.
    base: Option<u32>,
    started: bool,
}

impl Interrupts {
    /// Counts DDA cycles by the interrupts of `device`.
    pub fn new(mut device: UioDevice) -> Result<Self, CardError> {
        device
            .enable()
            .map_err(|e| CardError::io(format!("enabling the interrupt of {}", device.name), e))?;
        Ok(Interrupts {
            device,
            period: Duration::ZERO,
            base: None,
            started: false,
        })
    }

    fn io_error(&self, what: &str, source: io::Error) -> CycleError {
        CycleError::Io {
            what: format!("{what} ({})", self.device.name),
            source,
        }
    }
}

impl CycleSource for Interrupts {
    fn start(&mut self, period: Duration) -> Result<(), CycleError> {
        // An interrupt still pending from before the reset (a run stopped mid-cycle) belongs
        // to no cycle of this run: read it, so the count starts here.
        let pending = self
            .device
            .wait(Duration::ZERO)
            .map_err(|e| self.io_error("clearing a stale interrupt", e))?;
        self.base = pending;
        self.period = period;
        self.started = true;
        Ok(())
    }

    fn wait(&mut self) -> Result<Boundary, CycleError> {
        if !self.started {
            return Err(CycleError::Idle);
        }
        // Generous: a host that stalled (a VM descheduled) must see its late interrupt, not
        // take itself for a dead card; a card that really stopped moves nothing meanwhile.
        let timeout = self.period * 3 + Duration::from_millis(500);
        let count = self
            .device
            .wait(timeout)
            .map_err(|e| self.io_error("reading the DDA interrupt", e))?
            .ok_or_else(|| {
                self.io_error(
                    "waiting for the DDA interrupt",
                    io::Error::new(
                        io::ErrorKind::TimedOut,
                        format!(
                            "no interrupt in {} ms: the DDA stopped, or the IRQ is not the card's (docs/hardware.md)",
                            timeout.as_millis()
                        ),
                    ),
                )
            })?;
        let woke = Instant::now();
        // The first interrupt of a run is its first boundary; later ones count from there.
        let base = *self.base.get_or_insert(count.wrapping_sub(1));
        Ok(Boundary {
            ended: u64::from(count.wrapping_sub(base)),
            woke,
            clock: BoundaryClock::Interrupt,
        })
    }
}
