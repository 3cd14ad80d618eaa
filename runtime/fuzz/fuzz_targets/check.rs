//! `pmo check`'s code path on arbitrary bytes: lex + translate + Rhai compile
//! and run in the sandbox + plan + DDA + pulses. Any panic is a bug; every
//! input must end in a program or in diagnostics whose spans lie in the input.
//!
//! cargo install cargo-fuzz && cd runtime/fuzz && cargo fuzz run check -- -max_total_time=60

#![no_main]

use libfuzzer_sys::fuzz_target;
use pmo_runtime::compile::{CompileOptions, compile};

fuzz_target!(|data: &[u8]| {
    let source = String::from_utf8_lossy(data);
    if let Err(failure) = compile(&source, &CompileOptions::default()) {
        for d in failure.diagnostics {
            assert!(d.span.end <= source.len(), "span outside the input: {d:?}");
            assert!(source.is_char_boundary(d.span.start) && source.is_char_boundary(d.span.end));
        }
    }
});
