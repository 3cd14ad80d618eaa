//! The cost of the C ABI: compiling fig3 through `pmo_compile` (C strings in,
//! a handle out, freed) against `compile_with` from Rust, same engine reuse.

use std::ffi::CString;

use criterion::{Criterion, criterion_group, criterion_main};
use pmo::{PmoStatus, pmo_compile, pmo_program_free, pmo_session_free, pmo_session_new};
use pmo_runtime::compile::{CompileOptions, compile_with};
use pmo_runtime::engine::PmoEngine;

const FIG3: &str = include_str!("../../../examples/fig3.pmo");

fn benches(c: &mut Criterion) {
    let mut g = c.benchmark_group("compile fig3");
    let engine = PmoEngine::new();
    g.bench_function("Rust API", |b| {
        b.iter(|| compile_with(&engine, FIG3, &CompileOptions::default()).unwrap())
    });
    let session = pmo_session_new();
    let source = CString::new(FIG3).unwrap();
    g.bench_function("C ABI", |b| {
        b.iter(|| {
            let mut program = std::ptr::null_mut();
            assert_eq!(
                pmo_compile(session, source.as_ptr(), &mut program),
                PmoStatus::Ok
            );
            pmo_program_free(program)
        })
    });
    g.finish();
    pmo_session_free(session);
}

criterion_group!(embedding, benches);
criterion_main!(embedding);
