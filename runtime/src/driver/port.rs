//! Port I/O: the trait the driver is written against, `/dev/port`, and a recorder for tests.
//! (The word-wide `ioperm` backend is [`super::ioperm`].)

use std::fs::{File, OpenOptions};
use std::io::{self, Read, Seek, SeekFrom, Write};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use super::cycle::{Boundary, CycleError, CycleSource};
use crate::card::CardError;

/// x86 port I/O at 16-bit port addresses.
pub trait PortIo {
    /// Reads a byte from `port`.
    fn inb(&mut self, port: u16) -> io::Result<u8>;
    /// Writes byte `value` to `port`.
    fn outb(&mut self, port: u16, value: u8) -> io::Result<()>;
    /// Reads a 16-bit word from `port`.
    fn inw(&mut self, port: u16) -> io::Result<u16>;
    /// Writes the 16-bit word `value` to `port`.
    fn outw(&mut self, port: u16, value: u16) -> io::Result<()>;
}

/// Port I/O through Linux's `/dev/port` (seek to the port, read or write bytes).
///
/// `/dev/port` does byte accesses: a word is written low byte (port) then high byte (port + 1),
/// and read the same way, one system call each. The public driver used 16-bit `outpw`/`inpw`,
/// which [`super::ioperm::IopermPort`] does; this backend stays for kernels without `ioperm`.
#[derive(Debug)]
pub struct DevPort {
    file: File,
}

impl DevPort {
    /// Where Linux exposes the I/O port space.
    pub const PATH: &'static str = "/dev/port";

    /// Opens `/dev/port` read-write. Missing or forbidden gives [`CardError::NotPermitted`] with
    /// what to do.
    pub fn open() -> Result<Self, CardError> {
        Self::open_path(Self::PATH)
    }

    /// Opens `path` as the port space (a test may pass another file).
    pub fn open_path(path: &str) -> Result<Self, CardError> {
        match OpenOptions::new().read(true).write(true).open(path) {
            Ok(file) => Ok(DevPort { file }),
            Err(e) if e.kind() == io::ErrorKind::NotFound => Err(CardError::NotPermitted {
                what: format!("{path} does not exist"),
                hint: "the PCL-832 driver needs Linux's /dev/port (x86, kernel with CONFIG_DEVPORT); \
                       use the simulator elsewhere (`pmo run` without `--card`, or `--card sim`)"
                    .into(),
            }),
            Err(e) if e.kind() == io::ErrorKind::PermissionDenied => Err(CardError::NotPermitted {
                what: format!("cannot open {path}: {e}"),
                hint: "run as root, or grant this program CAP_SYS_RAWIO and read/write access to /dev/port"
                    .into(),
            }),
            Err(e) => Err(CardError::io(format!("opening {path}"), e)),
        }
    }

    fn read_at(&mut self, port: u16, buf: &mut [u8]) -> io::Result<()> {
        self.file.seek(SeekFrom::Start(u64::from(port)))?;
        self.file.read_exact(buf)
    }

    fn write_at(&mut self, port: u16, buf: &[u8]) -> io::Result<()> {
        self.file.seek(SeekFrom::Start(u64::from(port)))?;
        self.file.write_all(buf)
    }
}

impl PortIo for DevPort {
    fn inb(&mut self, port: u16) -> io::Result<u8> {
        let mut b = [0u8; 1];
        self.read_at(port, &mut b)?;
        Ok(b[0])
    }
    fn outb(&mut self, port: u16, value: u8) -> io::Result<()> {
        self.write_at(port, &[value])
    }
    fn inw(&mut self, port: u16) -> io::Result<u16> {
        let mut b = [0u8; 2];
        self.read_at(port, &mut b)?;
        Ok(u16::from_le_bytes(b))
    }
    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        self.write_at(port, &value.to_le_bytes())
    }
}

/// One port access, as recorded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PortOp {
    /// A byte read from the port.
    Inb(u16),
    /// A byte written to the port.
    Outb(u16, u8),
    /// A word read from the port.
    Inw(u16),
    /// A word written to the port.
    Outw(u16, u16),
    /// A wait for the DDA interrupt.
    Wait,
}

/// A port that answers every read with 0 and ignores writes.
#[derive(Debug, Default, Clone, Copy)]
pub struct NullPort;

impl PortIo for NullPort {
    fn inb(&mut self, _port: u16) -> io::Result<u8> {
        Ok(0)
    }
    fn outb(&mut self, _port: u16, _value: u8) -> io::Result<()> {
        Ok(())
    }
    fn inw(&mut self, _port: u16) -> io::Result<u16> {
        Ok(0)
    }
    fn outw(&mut self, _port: u16, _value: u16) -> io::Result<()> {
        Ok(())
    }
}

/// Records every access, passing it on to an inner port (a [`NullPort`] by default); the waits
/// of a cycle source made with [`RecordingPort::record_waits`] go into the same log.
#[derive(Debug, Default)]
pub struct RecordingPort<P = NullPort> {
    /// The port the accesses go to.
    pub inner: P,
    log: Arc<Mutex<Vec<PortOp>>>,
}

impl<P: PortIo> RecordingPort<P> {
    /// A recorder in front of `inner`, with an empty log.
    pub fn new(inner: P) -> Self {
        RecordingPort {
            inner,
            log: Arc::default(),
        }
    }

    /// Every access so far, in order.
    pub fn ops(&self) -> Vec<PortOp> {
        self.log.lock().map(|l| l.clone()).unwrap_or_default()
    }

    /// `source`, logging each wait as [`PortOp::Wait`] between the port accesses.
    pub fn record_waits<S: CycleSource>(&self, source: S) -> RecordedWaits<S> {
        RecordedWaits {
            inner: source,
            log: self.log.clone(),
        }
    }

    fn push(&self, op: PortOp) {
        if let Ok(mut log) = self.log.lock() {
            log.push(op);
        }
    }
}

impl<P: PortIo> PortIo for RecordingPort<P> {
    fn inb(&mut self, port: u16) -> io::Result<u8> {
        self.push(PortOp::Inb(port));
        self.inner.inb(port)
    }
    fn outb(&mut self, port: u16, value: u8) -> io::Result<()> {
        self.push(PortOp::Outb(port, value));
        self.inner.outb(port, value)
    }
    fn inw(&mut self, port: u16) -> io::Result<u16> {
        self.push(PortOp::Inw(port));
        self.inner.inw(port)
    }
    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        self.push(PortOp::Outw(port, value));
        self.inner.outw(port, value)
    }
}

/// A cycle source whose waits a [`RecordingPort`] logs.
pub struct RecordedWaits<S> {
    inner: S,
    log: Arc<Mutex<Vec<PortOp>>>,
}

impl<S: CycleSource> CycleSource for RecordedWaits<S> {
    fn start(&mut self, period: Duration) -> Result<(), CycleError> {
        self.inner.start(period)
    }
    fn wait(&mut self) -> Result<Boundary, CycleError> {
        if let Ok(mut log) = self.log.lock() {
            log.push(PortOp::Wait);
        }
        self.inner.wait()
    }
    fn is_simulated(&self) -> bool {
        self.inner.is_simulated()
    }
}
