//! `pmo run`'s code path on arbitrary bytes: compile as `check` does, then,
//! for short programs, execute on the simulator with the script's card and
//! simulator settings. Any panic is a bug; a run may fault (that is a result).
//!
//! cd runtime/fuzz && cargo +nightly fuzz run run corpus/run seeds/run -- -max_total_time=600
//! (seeds/run: the examples and a few adversarial scripts, committed).

#![no_main]

use std::time::Duration;

use libfuzzer_sys::fuzz_target;
use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::engine::Limits;
use pmo_runtime::exec::{ExecOptions, simulate};

/// Programs longer than this are only compiled: the simulator's cost is per
/// cycle, and a fuzzer needs many inputs per second.
const MAX_CYCLES: u64 = 2_000;

fuzz_target!(|data: &[u8]| {
    let source = String::from_utf8_lossy(data);
    let options = CompileOptions {
        limits: Some(Limits {
            max_operations: 100_000,
            timeout: Some(Duration::from_secs(2)),
            ..Limits::default()
        }),
        ..Default::default()
    };
    let Ok(compiled) = compile(&source, &options) else {
        return;
    };
    if compiled.program.cycles() > MAX_CYCLES {
        return;
    }
    let exec = ExecOptions {
        settle_cycles: 5,
        record_traces: false,
        ..ExecOptions::default()
    };
    let _ = simulate(&compiled.program, compiled.sim, &exec);
});
