//! Whole `pmo` processes as a user runs them: wall time and peak resident
//! memory (the kernel's `ru_maxrss`, what `/usr/bin/time -f %M` prints).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// The folder the measured processes run in.
pub fn work_dir() -> std::path::PathBuf {
    std::env::temp_dir().join(format!("pmo-bench-{}", std::process::id()))
}

/// The sandbox's limits turned off: the benches measure the engine.
const UNLIMITED: [&str; 6] = [
    "--max-operations",
    "0",
    "--timeout",
    "0",
    "--max-memory",
    "0",
];

/// Writes `source` to a script file and runs the release `pmo` with `args`,
/// the sandbox's limits off, then that file, in a folder of its own (the
/// working directory, where outputs go); wall seconds and peak RSS (MB)
/// whatever its exit status, or `None` when it runs past `limit` (it is
/// then killed).
pub fn measure(args: &[&str], source: &str, limit: Duration) -> Option<(f64, f64)> {
    let dir = work_dir();
    std::fs::create_dir_all(&dir).ok()?;
    let file = dir.join("s.pmo");
    std::fs::write(&file, source).ok()?;
    let t = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_pmo"))
        .args(args)
        .args(UNLIMITED)
        .arg(&file)
        .current_dir(&dir)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .ok()?;
    let pid = child.id() as libc::pid_t;
    loop {
        let mut status = 0;
        // SAFETY: plain FFI call with valid pointers to locals.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            return Some((t.elapsed().as_secs_f64(), usage.ru_maxrss as f64 / 1024.0));
        }
        if r < 0 || t.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            return None;
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}
