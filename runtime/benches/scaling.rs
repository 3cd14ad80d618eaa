//! How the whole `pmo check` process scales with the size of its input:
//! n = 10³…10⁶ of pushes, nested values, bad lines (diagnostics), path
//! segments and n/20 seconds of `wait`. Prints wall time and peak resident memory
//! per run; each should grow linearly in n (docs/decisions.md, Execution).
//!
//! `cargo bench -p pmo-runtime --bench scaling` (whole processes of the
//! release `pmo`; a run over 120 s is stopped and shown as such).

use std::time::Duration;

#[path = "common/process.rs"]
mod process;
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
            match process::measure(&["check"], &source, Duration::from_secs(120)) {
                Some((s, mb)) => println!("{case:<18} {n:>9} {s:>10.3} {mb:>10.1}"),
                None => println!("{case:<18} {n:>9} {:>10} {:>10}", "> 120", "-"),
            }
        }
    }
}
