//! Waiting for a file descriptor to become readable, with a timeout: the
//! card's UIO device and the emulated card's end of its socket both wait so.

use std::io;
use std::os::fd::RawFd;
use std::time::Duration;

/// Waits up to `timeout` for `fd` to be readable: true when it is, false
/// when the time ran out. A signal does not end the wait early.
pub fn readable(fd: RawFd, timeout: Duration) -> io::Result<bool> {
    let mut pfd = libc::pollfd {
        fd,
        events: libc::POLLIN,
        revents: 0,
    };
    let ts = libc::timespec {
        tv_sec: timeout.as_secs() as libc::time_t,
        tv_nsec: timeout.subsec_nanos() as libc::c_long,
    };
    loop {
        // SAFETY: one valid pollfd, a valid timespec, no signal mask.
        match unsafe { libc::ppoll(&mut pfd, 1, &ts, std::ptr::null()) } {
            0 => return Ok(false),
            n if n > 0 => return Ok(true),
            _ => {
                let e = io::Error::last_os_error();
                if e.kind() != io::ErrorKind::Interrupted {
                    return Err(e);
                }
            }
        }
    }
}
