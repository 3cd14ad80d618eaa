//! How the whole `pmo check` process scales with the size of its input:
//! n = 10³…10⁶ of pushes, nested values, bad lines (diagnostics), path
//! segments and n/20 seconds of `wait`. Prints wall time and peak resident memory
//! per run; each should grow linearly in n (docs/decisions.md, Execution).
//!
//! `cargo bench -p pmo-runtime --bench scaling` (whole processes of the
//! release `pmo`; a run over 120 s is stopped and shown as such).

use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

#[path = "common/scripts.rs"]
mod scripts;
use scripts::{HEADER, scripted_path};

fn scripts(n: u64) -> Vec<(&'static str, String)> {
    vec![
        (
            "push loop",
            format!("let a = []; for i in 0..{n} {{ a.push(i); }}"),
        ),
        (
            "nested data",
            format!("let a = []; for i in 0..{n} {{ a.push([i, #{{ x: [i] }}]); }}"),
        ),
        ("diagnostics", "let x = 1 mm; §\n".repeat(n as usize)),
        ("path segments", scripted_path(n as usize, "cruise")),
        // n / 20 seconds: 50 s to 13.9 h, inside the program's cycle limit
        // (E0708 at 16.5 h); the pulses are one run, the trajectory one
        // sample per cycle.
        ("wait n/20 seconds", format!("{HEADER}wait {} s;", n / 20)),
    ]
}

/// Runs `pmo check` on `source`: wall time and peak RSS (MB), or `None` on timeout.
fn measure(source: &str, limit: Duration) -> Option<(f64, f64)> {
    let dir = std::env::temp_dir().join(format!("pmo-scaling-{}", std::process::id()));
    std::fs::create_dir_all(&dir).ok()?;
    let file = dir.join("s.pmo");
    std::fs::write(&file, source).ok()?;
    let t = Instant::now();
    let mut child = Command::new(env!("CARGO_BIN_EXE_pmo"))
        .args([
            "check",
            "--max-operations",
            "0",
            "--timeout",
            "0",
            "--max-memory",
            "0",
        ])
        .arg(&file)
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

fn main() {
    // `cargo bench` passes `--bench`; a filter word picks cases.
    let filter: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .collect();
    println!(
        "{:<18} {:>9} {:>10} {:>10}",
        "case", "n", "seconds", "peak MB"
    );
    for exp in 3..=6 {
        let n = 10u64.pow(exp);
        for (case, source) in scripts(n) {
            if !filter.is_empty() && !filter.iter().any(|f| case.contains(f.as_str())) {
                continue;
            }
            match measure(&source, Duration::from_secs(120)) {
                Some((s, mb)) => println!("{case:<18} {n:>9} {s:>10.3} {mb:>10.1}"),
                None => println!("{case:<18} {n:>9} {:>10} {:>10}", "> 120", "-"),
            }
        }
    }
}
