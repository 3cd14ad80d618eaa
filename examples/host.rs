//! A host program embedding pmo: it registers a function of its own (the
//! height of a fixture it measured) and a constant, runs a script that calls
//! them, and executes the program on the simulator with a per-cycle callback
//! that watches the following error.
//!
//! `cargo run -p pmo-runtime --example host`

use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

use pmo_runtime::compile::{CompileOptions, compile_with};
use pmo_runtime::engine::PmoEngine;
use pmo_runtime::exec::{CycleControl, CycleObserver, ExecOptions, simulate};
use pmo_stdlib::units::{Dim, Quantity};

const SCRIPT: &str = r#"
robot puma560 {
    joint 2 { vmax 0.5 rad/s; amax 1 rad/s^2; }
    joint 3 { vmax 0.5 rad/s; amax 1 rad/s^2; }
}
// Two passes over the fixture, at the height the host measured.
let z = fixture_height();
path pass { from (300 mm, z); line to (500 mm, z); }
goto pass.start;
for i in 0..passes {
    move pass time_optimal;
    goto pass.start;
}
"#;

fn main() {
    let mut engine = PmoEngine::new();
    // The host's own function: in a real cell it would ask a probe.
    engine.register_fn("fixture_height", || Quantity::new(0.350, Dim::LENGTH));
    engine.set_constant("passes", 2_i64);

    let compiled = match compile_with(&engine, SCRIPT, &CompileOptions::default()) {
        Ok(c) => c,
        Err(diagnostics) => {
            eprint!(
                "{}",
                pmo_lang::render::render(&diagnostics, "host.pmo", SCRIPT, false)
            );
            std::process::exit(1);
        }
    };
    let program = &compiled.program;
    println!(
        "compiled: {} moves, {} cycles, {:.3} s",
        program.moves.len(),
        program.cycles(),
        program.duration_s()
    );

    // Watch the following error cycle by cycle; hold the motion if it grows too large.
    let worst = Arc::new(AtomicU32::new(0));
    let seen = worst.clone();
    let observer = CycleObserver(Arc::new(move |c| {
        let e = c.error.iter().map(|e| e.unsigned_abs()).max().unwrap_or(0);
        seen.fetch_max(e, Ordering::Relaxed);
        if e > 1000 {
            CycleControl::Hold
        } else {
            CycleControl::Continue
        }
    }));
    let options = ExecOptions {
        observer: Some(observer),
        ..ExecOptions::default()
    };
    match simulate(program, compiled.sim.clone(), &options) {
        Ok(report) => println!(
            "{} (worst following error seen by the host: {} pulses)",
            report.summary(),
            worst.load(Ordering::Relaxed)
        ),
        Err(e) => {
            eprintln!("error: {e}");
            std::process::exit(3);
        }
    }
}
