//! How `pmo compile` scales with the number of path samples (issue 14): a
//! time-optimal move along a zigzag raster of 400 mm legs 0.2 mm apart at
//! 0.5 mm, 10⁴…10⁷ samples, written as a binary program. Prints wall time
//! and peak resident memory, in all and per sample; each column should stay
//! flat down the rows.
//!
//! `cargo bench -p pmo-runtime --bench samples` (whole processes of the
//! release `pmo`; a run over 300 s is stopped and shown as such).

use std::time::Duration;

#[path = "common/process.rs"]
mod process;

/// Samples per leg: 800 intervals along it and the two of the step to the next.
const PER_LEG: u64 = 802;

/// The raster starts again every this many legs, as `common/zigzag.pmo.in`
/// writes it (its first leg runs back across), so a long scan stays in reach.
const ROWS: u64 = 1000;

/// A zigzag of `legs` legs: the script and its number of path samples.
fn zigzag(legs: u64) -> (String, u64) {
    let returns = (legs - 1) / ROWS;
    let source = include_str!("common/zigzag.pmo.in")
        .replace("{legs}", &legs.to_string())
        .replace("{resolution}", "0.5 mm");
    // A leg that starts the rows again runs back 200 mm as it crosses:
    // 447 mm, 94 samples more.
    (source, legs * PER_LEG + 1 + returns * 94)
}

fn main() {
    let args = ["compile", "--format", "binary", "-o", "program.bin"];
    println!(
        "{:>12} {:>9} {:>10} {:>12} {:>10} {:>12} {:>10}",
        "samples ≈", "legs", "seconds", "µs/sample", "peak MB", "B/sample", "file MB"
    );
    for target in [1e4, 1e5, 1e6, 1e7] {
        // Just under the target, so that 10⁷ stays inside the sample limit.
        let legs = ((target - 1.0) / (PER_LEG as f64 + 0.1)).floor() as u64;
        let (source, samples) = zigzag(legs);
        let out = process::work_dir().join("program.bin");
        let _ = std::fs::remove_file(&out);
        match process::measure(&args, &source, Duration::from_secs(300)) {
            Some((s, mb)) => {
                let file = std::fs::metadata(&out).map(|m| m.len()).unwrap_or(0);
                if file == 0 {
                    println!("{samples:>12} {legs:>9}  compile failed");
                    continue;
                }
                let n = samples as f64;
                println!(
                    "{samples:>12} {legs:>9} {s:>10.3} {:>12.3} {mb:>10.1} {:>12.1} {:>10.2}",
                    s / n * 1e6,
                    mb * 1024.0 * 1024.0 / n,
                    file as f64 / 1e6
                );
            }
            None => println!("{samples:>12} {legs:>9} {:>10}", "> 300"),
        }
    }
}
