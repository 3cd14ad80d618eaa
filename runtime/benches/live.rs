//! The REPL's reply times: a statement that does not move, and a `goto`
//! compiled and simulated, on a live session that keeps its card; the same
//! statements through a bare session (no card) as the baseline of the run.

use criterion::{Criterion, criterion_group, criterion_main};
use pmo_runtime::engine::PmoEngine;
use pmo_runtime::live::{Live, LiveOptions};
use pmo_runtime::session::Session;

const SETUP: &str = include_str!("../../examples/fig3.pmo");

fn benches(c: &mut Criterion) {
    let mut live = Live::new(LiveOptions::default());
    live.submit(SETUP);
    let mut g = c.benchmark_group("reply");
    g.bench_function("live: let (no motion)", |b| {
        b.iter(|| live.submit("let gain = 8 + 2;"))
    });
    let mut session = Session::new(&PmoEngine::new());
    let _ = session.run(SETUP);
    g.bench_function("session: let (baseline)", |b| {
        b.iter(|| session.run("let gain = 8 + 2;").unwrap())
    });
    // A 2° jog of joints 2 and 3 there and back: about 20 DDA cycles each.
    let mut there = true;
    g.bench_function("live: goto, compiled and simulated", |b| {
        b.iter(|| {
            there = !there;
            let target = if there {
                "(90 deg, -88 deg, 178 deg)"
            } else {
                "(90 deg, -90 deg, 180 deg)"
            };
            live.submit(&format!("goto {target};"))
        })
    });
    g.finish();
}

criterion_group!(live, benches);
criterion_main!(live);
