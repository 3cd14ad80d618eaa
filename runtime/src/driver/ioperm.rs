//! Word-wide port I/O with `ioperm`: true 8- and 16-bit `in`/`out` instructions, as the card's
//! own DLL did with `inpw`/`outpw`, and no system call per access.
//!
//! `ioperm` grants the calling thread (and threads it creates later) the card's 32 ports only;
//! an access outside them, or from a thread without the grant, would fault the process. So every
//! access is checked against the range first and refused with an error instead, and a thread that
//! uses the port without the grant (a REPL's worker) asks for it once. Needs `CAP_SYS_RAWIO` and a kernel built with
//! `CONFIG_X86_IOPL_IOPERM`; x86 Linux only.

use std::cell::Cell;
use std::io;

use super::port::PortIo;
use crate::card::CardError;

/// Ports of the PCL-832's register block.
pub const CARD_PORTS: u16 = 0x20;

thread_local! {
    /// The port range this thread holds by `ioperm`, if any.
    static GRANTED: Cell<Option<(u16, u16)>> = const { Cell::new(None) };
}

/// Port I/O by `in`/`out` on the ports `ioperm` granted.
#[derive(Debug)]
pub struct IopermPort {
    base: u16,
    len: u16,
}

impl IopermPort {
    /// Asks the kernel for the card's ports at `base`. Refusals are [`CardError::NotPermitted`]
    /// saying why and what to do.
    pub fn open(base: u16) -> Result<Self, CardError> {
        let port = IopermPort {
            base,
            len: CARD_PORTS,
        };
        port.hold().map_err(|e| refusal(base, e))?;
        Ok(port)
    }

    /// Makes sure this thread holds the grant.
    fn hold(&self) -> io::Result<()> {
        if GRANTED.get() != Some((self.base, self.len)) {
            grant(self.base, self.len, true)?;
            GRANTED.set(Some((self.base, self.len)));
        }
        Ok(())
    }

    fn check(&self, port: u16, width: u16) -> io::Result<()> {
        self.hold()?;
        let inside = port >= self.base
            && u32::from(port) + u32::from(width) <= u32::from(self.base) + u32::from(self.len);
        if inside {
            Ok(())
        } else {
            Err(io::Error::new(
                io::ErrorKind::PermissionDenied,
                format!(
                    "port {port:#06x} is outside the card's ports {:#06x}–{:#06x} that ioperm granted",
                    self.base,
                    self.base + self.len - 1
                ),
            ))
        }
    }
}

impl Drop for IopermPort {
    fn drop(&mut self) {
        if GRANTED.get() == Some((self.base, self.len)) {
            let _ = grant(self.base, self.len, false);
            GRANTED.set(None);
        }
    }
}

fn refusal(base: u16, e: io::Error) -> CardError {
    let what = format!("ioperm({base:#x}, {CARD_PORTS:#x}) refused: {e}");
    let hint = match e.raw_os_error() {
        Some(libc::EPERM) => {
            "run as root or give pmo CAP_SYS_RAWIO (setcap cap_sys_rawio,cap_sys_nice,cap_ipc_lock+ep pmo)"
        }
        Some(libc::ENOSYS) => {
            "this kernel has no ioperm (CONFIG_X86_IOPL_IOPERM off, or not x86): use `--port-io dev-port`"
        }
        _ => "see docs/hardware.md, or use `--port-io dev-port`",
    };
    CardError::NotPermitted {
        what,
        hint: hint.into(),
    }
}

#[cfg(all(target_os = "linux", any(target_arch = "x86", target_arch = "x86_64")))]
fn grant(base: u16, len: u16, on: bool) -> io::Result<()> {
    // SAFETY: ioperm only changes this thread's I/O permission bitmap.
    let rc = unsafe {
        libc::ioperm(
            libc::c_ulong::from(base),
            libc::c_ulong::from(len),
            i32::from(on),
        )
    };
    if rc == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

#[cfg(not(all(target_os = "linux", any(target_arch = "x86", target_arch = "x86_64"))))]
fn grant(_base: u16, _len: u16, _on: bool) -> io::Result<()> {
    Err(io::Error::from_raw_os_error(libc::ENOSYS))
}

#[cfg(all(target_os = "linux", any(target_arch = "x86", target_arch = "x86_64")))]
impl PortIo for IopermPort {
    fn inb(&mut self, port: u16) -> io::Result<u8> {
        self.check(port, 1)?;
        let value: u8;
        // SAFETY: `port` lies in the range ioperm granted (checked above).
        unsafe {
            std::arch::asm!("in al, dx", out("al") value, in("dx") port, options(nomem, nostack, preserves_flags))
        };
        Ok(value)
    }
    fn outb(&mut self, port: u16, value: u8) -> io::Result<()> {
        self.check(port, 1)?;
        // SAFETY: as in `inb`.
        unsafe {
            std::arch::asm!("out dx, al", in("dx") port, in("al") value, options(nomem, nostack, preserves_flags))
        };
        Ok(())
    }
    fn inw(&mut self, port: u16) -> io::Result<u16> {
        self.check(port, 2)?;
        let value: u16;
        // SAFETY: as in `inb`; one 16-bit bus cycle.
        unsafe {
            std::arch::asm!("in ax, dx", out("ax") value, in("dx") port, options(nomem, nostack, preserves_flags))
        };
        Ok(value)
    }
    fn outw(&mut self, port: u16, value: u16) -> io::Result<()> {
        self.check(port, 2)?;
        // SAFETY: as in `inb`; one 16-bit bus cycle.
        unsafe {
            std::arch::asm!("out dx, ax", in("dx") port, in("ax") value, options(nomem, nostack, preserves_flags))
        };
        Ok(())
    }
}

#[cfg(not(all(target_os = "linux", any(target_arch = "x86", target_arch = "x86_64"))))]
impl PortIo for IopermPort {
    // `open` always fails off x86 Linux, so no value exists to call these on.
    fn inb(&mut self, _port: u16) -> io::Result<u8> {
        Err(io::Error::from_raw_os_error(libc::ENOSYS))
    }
    fn outb(&mut self, _port: u16, _value: u8) -> io::Result<()> {
        Err(io::Error::from_raw_os_error(libc::ENOSYS))
    }
    fn inw(&mut self, _port: u16) -> io::Result<u16> {
        Err(io::Error::from_raw_os_error(libc::ENOSYS))
    }
    fn outw(&mut self, _port: u16, _value: u16) -> io::Result<()> {
        Err(io::Error::from_raw_os_error(libc::ENOSYS))
    }
}
