//! Real-time hygiene of the thread that runs the cycle loop: SCHED_FIFO, memory locked, the
//! stack touched, the CPUs kept out of deep idle states (`/dev/cpu_dma_latency` held at 0 µs,
//! as `cyclictest` does), optionally one CPU. All best effort: where the system refuses, the run goes
//! on with a warning in the report (a simulator host or a CI box must still work).
//!
//! The previous policy and CPU set are restored, and memory unlocked, when the run ends, so an
//! embedding host's thread is left as it was.

use serde::{Deserialize, Serialize};
use std::io;

/// Default SCHED_FIFO priority: above the kernel's threaded IRQ handlers (50), below the
/// watchdog (99), as LinuxCNC's servo thread and `cyclictest -p 80` run.
pub const DEFAULT_PRIORITY: u8 = 80;

/// Stack the cycle loop may use, touched before the first cycle so no page fault comes later.
const STACK_TOUCH: usize = 256 * 1024;

/// What the executor asks of the system for a real-time run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct RealtimeOptions {
    /// SCHED_FIFO priority 1–99; `None`: leave the scheduling policy alone.
    pub priority: Option<u8>,
    /// Pin the thread to this CPU; `None`: leave the CPU set alone.
    pub cpu: Option<usize>,
    /// `mlockall(MCL_CURRENT | MCL_FUTURE)`: no page of the process is paged out or
    /// faulted in late.
    pub lock_memory: bool,
}

impl Default for RealtimeOptions {
    fn default() -> Self {
        RealtimeOptions {
            priority: Some(DEFAULT_PRIORITY),
            cpu: None,
            lock_memory: true,
        }
    }
}

/// What was in force during a run, for the report.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct RealtimeSetup {
    /// The SCHED_FIFO priority the loop ran at (`None`: the default policy).
    pub priority: Option<u8>,
    /// The CPU the loop was pinned to.
    pub cpu: Option<usize>,
    /// Memory was locked.
    pub memory_locked: bool,
    /// `/dev/cpu_dma_latency` was held at 0 µs (no deep C-state to wake from).
    #[serde(default)]
    pub idle_states_limited: bool,
    /// What was asked and refused, and what it means.
    pub warnings: Vec<String>,
}

/// Holds the real-time setup; restores the thread when dropped.
pub struct RealtimeGuard {
    policy: Option<(i32, libc::sched_param)>,
    cpus: Option<libc::cpu_set_t>,
    locked: bool,
    /// The PM QoS request lasts while the file is open.
    _dma_latency: Option<std::fs::File>,
}

/// The kernel's PM QoS interface: a 32-bit latency bound, in force while the file is open.
const CPU_DMA_LATENCY: &str = "/dev/cpu_dma_latency";

/// Sets SCHED_FIFO at `priority` on the calling thread.
pub fn set_fifo_priority(priority: u8) -> io::Result<()> {
    let param = libc::sched_param {
        sched_priority: i32::from(priority),
    };
    // SAFETY: a valid sched_param; 0 is the calling thread.
    if unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) } == 0 {
        Ok(())
    } else {
        Err(io::Error::last_os_error())
    }
}

/// Applies `options` to the calling thread; the guard undoes it.
pub fn enter(options: &RealtimeOptions) -> (RealtimeGuard, RealtimeSetup) {
    let mut setup = RealtimeSetup::default();
    let mut guard = RealtimeGuard {
        policy: None,
        cpus: None,
        locked: false,
        _dma_latency: None,
    };
    if let Some(p) = options.priority {
        let previous = current_policy();
        match set_fifo_priority(p) {
            Ok(()) => {
                setup.priority = Some(p);
                guard.policy = previous;
            }
            Err(e) => setup.warnings.push(format!(
                "SCHED_FIFO priority {p} refused ({e}): the loop runs at the default policy and may wake late under load; \
                 run as root, grant CAP_SYS_NICE, or raise `rtprio` in /etc/security/limits.conf (docs/hardware.md)"
            )),
        }
    }
    if let Some(cpu) = options.cpu {
        match pin(cpu) {
            Ok(previous) => {
                setup.cpu = Some(cpu);
                guard.cpus = Some(previous);
            }
            Err(e) => setup.warnings.push(format!(
                "pinning to CPU {cpu} refused ({e}): the loop may migrate"
            )),
        }
    }
    if options.lock_memory {
        // SAFETY: plain system call.
        if unsafe { libc::mlockall(libc::MCL_CURRENT | libc::MCL_FUTURE) } == 0 {
            setup.memory_locked = true;
            guard.locked = true;
        } else {
            setup.warnings.push(format!(
                "mlockall refused ({}): a page fault may delay a cycle; grant CAP_IPC_LOCK or raise `memlock` (docs/hardware.md)",
                io::Error::last_os_error()
            ));
        }
    }
    if let Ok(mut f) = std::fs::OpenOptions::new()
        .write(true)
        .open(CPU_DMA_LATENCY)
        && std::io::Write::write_all(&mut f, &0i32.to_ne_bytes()).is_ok()
    {
        setup.idle_states_limited = true;
        guard._dma_latency = Some(f);
    }
    touch_stack();
    (guard, setup)
}

/// Writes the stack the loop will use, so its pages are present (and locked) before cycle 0.
#[inline(never)]
fn touch_stack() {
    let mut pages = [0u8; STACK_TOUCH];
    std::hint::black_box(&mut pages);
}

fn current_policy() -> Option<(i32, libc::sched_param)> {
    let mut param = libc::sched_param { sched_priority: 0 };
    // SAFETY: a valid out-pointer; 0 is the calling thread.
    let policy = unsafe { libc::sched_getscheduler(0) };
    // SAFETY: as above.
    (policy >= 0 && unsafe { libc::sched_getparam(0, &mut param) } == 0).then_some((policy, param))
}

fn pin(cpu: usize) -> io::Result<libc::cpu_set_t> {
    if cpu >= libc::CPU_SETSIZE as usize {
        return Err(io::Error::new(io::ErrorKind::InvalidInput, "no such CPU"));
    }
    // SAFETY: cpu_set_t is plain data; the calls get valid pointers and its size.
    unsafe {
        let mut previous: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut previous) != 0 {
            return Err(io::Error::last_os_error());
        }
        let mut one: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut one);
        if libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &one) != 0 {
            return Err(io::Error::last_os_error());
        }
        Ok(previous)
    }
}

impl Drop for RealtimeGuard {
    fn drop(&mut self) {
        // SAFETY: restoring values read from the kernel for this thread.
        unsafe {
            if let Some((policy, param)) = self.policy {
                libc::sched_setscheduler(0, policy, &param);
            }
            if let Some(cpus) = &self.cpus {
                libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), cpus);
            }
            if self.locked {
                libc::munlockall();
            }
        }
    }
}
