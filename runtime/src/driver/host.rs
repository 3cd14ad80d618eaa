//! The real card's port backends, chosen at run time.

use std::io;

use super::ioperm::IopermPort;
use super::port::{DevPort, PortIo};
use crate::card::CardError;

/// How the real card's ports are reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PortBackend {
    /// `in`/`out` instructions after `ioperm`: true 16-bit accesses, no system call each.
    #[default]
    Ioperm,
    /// `/dev/port`: byte accesses, a system call each (kernels without `ioperm`).
    DevPort,
}

/// One of the host's port backends.
#[derive(Debug)]
pub enum HostPorts {
    /// See [`IopermPort`].
    Ioperm(IopermPort),
    /// See [`DevPort`].
    DevPort(DevPort),
}

impl HostPorts {
    /// Opens `backend` for the card's ports at `base`.
    pub fn open(backend: PortBackend, base: u16) -> Result<Self, CardError> {
        Ok(match backend {
            PortBackend::Ioperm => HostPorts::Ioperm(IopermPort::open(base)?),
            PortBackend::DevPort => HostPorts::DevPort(DevPort::open()?),
        })
    }

    fn ports(&mut self) -> &mut dyn PortIo {
        match self {
            HostPorts::Ioperm(p) => p,
            HostPorts::DevPort(p) => p,
        }
    }
}

impl PortIo for HostPorts {
    fn inb(&mut self, port: u16) -> io::Result<u8> {
        self.ports().inb(port)
    }
    fn outb(&mut self, port: u16, value: u8) -> io::Result<()> {
        self.ports().outb(port, value)
    }
    fn inw(&mut self, port: u16) -> io::Result<u16> {
        self.ports().inw(port)
    }
    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        self.ports().outw(port, value)
    }
}
