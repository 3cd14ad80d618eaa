//! Engine benchmarks: engine creation, `check` of fig3, a 10⁵-point scripted
//! path, and the cost per sample of a `speed |s| ...` closure.

use criterion::{Criterion, criterion_group, criterion_main};
use pmo_runtime::compile::{CompileOptions, compile_with};
use pmo_runtime::engine::{PmoEngine, StateHandle};

const FIG3: &str = include_str!("../../examples/fig3.pmo");

#[path = "common/scripts.rs"]
mod scripts;
use scripts::{HEADER, scripted_path};

fn benches(c: &mut Criterion) {
    c.bench_function("PmoEngine::new (std package + pmo module)", |b| {
        b.iter(PmoEngine::new)
    });
    let factory = PmoEngine::new();
    c.bench_function("instance (Engine::new_raw + shared modules)", |b| {
        b.iter(|| factory.instance(StateHandle::default()))
    });
    c.bench_function("rhai::Engine::new (for comparison)", |b| {
        b.iter(rhai::Engine::new)
    });
    c.bench_function("check fig3", |b| {
        b.iter(|| compile_with(&factory, FIG3, &CompileOptions::default()).unwrap())
    });

    let mut g = c.benchmark_group("large");
    g.sample_size(10);
    let big = scripted_path(100_000, "cruise");
    g.bench_function("compile 1e5-point scripted path (cruise)", |b| {
        b.iter(|| compile_with(&factory, &big, &CompileOptions::default()).unwrap())
    });
    // Cost per sample of a closure: a 200 mm line sampled every 0.1 mm (2001
    // samples), with a closure and with a constant speed; the difference / 2001.
    let line = |profile: &str| {
        format!(
            "{HEADER}robot puma560 {{ resolution 0.1 mm; }}
path p {{ from (300 mm, 300 mm); line to (500 mm, 300 mm); }}
goto p.start;
move p {profile};
"
        )
    };
    let closure = line("speed |s| 20 mm/s + 5 mm/s * sin(s / 80 mm)");
    let constant = line("speed 20 mm/s");
    g.bench_function("2001 samples, speed closure", |b| {
        b.iter(|| compile_with(&factory, &closure, &CompileOptions::default()).unwrap())
    });
    g.bench_function("2001 samples, constant speed", |b| {
        b.iter(|| compile_with(&factory, &constant, &CompileOptions::default()).unwrap())
    });
    g.finish();
}

criterion_group!(engine, benches);
criterion_main!(engine);
