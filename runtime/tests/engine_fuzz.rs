//! No input makes `pmo check`'s code path panic or hang: random bytes and
//! random sequences of pmo and Rhai tokens go through `compile`.

use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::engine::Limits;
use proptest::prelude::*;

const TOKENS: &[&str] = &[
    "robot",
    "puma560",
    "card",
    "pcl832",
    "path",
    "p",
    "from",
    "line",
    "to",
    "arc",
    "radius",
    "center",
    "via",
    "cw",
    "ccw",
    "move",
    "goto",
    "wait",
    "home",
    "cruise",
    "time_optimal",
    "constant_energy",
    "speed",
    "max",
    "clamp",
    "joint",
    "axis",
    "vmax",
    "amax",
    "gain",
    "gear",
    "encoder",
    "dda",
    "elbow",
    "up",
    "plane",
    "x",
    "=",
    "{",
    "}",
    "(",
    ")",
    ",",
    ";",
    "|s|",
    "s",
    "let",
    "fn",
    "for",
    "in",
    "0..3",
    "if",
    "else",
    "loop",
    "+",
    "-",
    "*",
    "/",
    "150 mm",
    "350 mm",
    "0.5 rad/s",
    "1 rad/s^2",
    "15 ms",
    "2 J",
    "40 mm/s",
    "8",
    "1e308",
    "-0.0",
    "\"up\"",
    ".start",
    ".end",
    "__q",
    "throw",
    "return",
    "[",
    "]",
    "#{",
    "//",
    "/*",
    "\n",
];

fn options() -> CompileOptions {
    CompileOptions {
        limits: Some(Limits {
            max_operations: 100_000,
            ..Limits::default()
        }),
        ..Default::default()
    }
}

fn check(src: &str) {
    let r = std::panic::catch_unwind(|| compile(src, &options()));
    assert!(r.is_ok(), "panicked on {src:?}");
    if let Ok(Err(f)) = r {
        for d in f.diagnostics {
            assert!(
                d.span.start <= d.span.end && d.span.end <= src.len().max(1),
                "{d:?} for {src:?}"
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..200)) {
        check(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_token_sequences_never_panic(idx in proptest::collection::vec(0..TOKENS.len(), 0..60)) {
        let src: Vec<&str> = idx.iter().map(|&i| TOKENS[i]).collect();
        check(&src.join(" "));
    }

    #[test]
    fn mutated_fig3_never_panics(cut in 0usize..1400, insert in 0..TOKENS.len()) {
        let fig3 = include_str!("../../examples/fig3.pmo");
        let mut cut = cut.min(fig3.len());
        while !fig3.is_char_boundary(cut) { cut -= 1; }
        let src = format!("{} {} {}", &fig3[..cut], TOKENS[insert], &fig3[cut..]);
        check(&src);
    }
}
