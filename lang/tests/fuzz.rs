//! No input makes lang panic, and every diagnostic span lies inside the
//! input on char boundaries: random token soups and random strings through
//! lex + parse + translate (+ highlight and rendering).

use proptest::prelude::*;

const TOKENS: &[&str] = &[
    "robot",
    "card",
    "path",
    "from",
    "line",
    "arc",
    "move",
    "goto",
    "wait",
    "home",
    "to",
    "by",
    "here",
    "joints",
    "radius",
    "center",
    "via",
    "cw",
    "ccw",
    "cruise",
    "time_optimal",
    "constant_energy",
    "speed",
    "clamp",
    "max",
    "joint",
    "axis",
    "dh",
    "vmax",
    "amax",
    "gain",
    "invert",
    "plane",
    "x",
    "=",
    "elbow",
    "up",
    "let",
    "fn",
    "for",
    "in",
    "if",
    "else",
    "0..3",
    "weld",
    "p",
    "__x",
    "(",
    ")",
    "{",
    "}",
    "[",
    "]",
    "#{",
    ",",
    ";",
    ":",
    ".",
    "|s|",
    "|",
    "+",
    "-",
    "*",
    "/",
    "^",
    "15 ms",
    "300mm",
    "0.5 rad/s",
    "1 rad/s^2",
    "2 J",
    "-149.09 mm",
    "3 mmm",
    "7",
    "0x240",
    "1.5",
    "\"str\"",
    "\"open",
    "`tpl ${x}`",
    "'c'",
    "'",
    "/* c */",
    "/* open",
    "// line\n",
    "\n",
    " ",
    "µ",
    "°",
    "²",
    "·",
    "¤",
    "é",
];

fn check(source: &str) {
    let lexed = pmo_lang::lexer::lex(source);
    for t in &lexed.tokens {
        assert!(source.is_char_boundary(t.span.start) && source.is_char_boundary(t.span.end));
    }
    let (_, diags) = pmo_lang::parse(source);
    let all = match pmo_lang::translate(source) {
        Ok(t) => {
            // the map answers every position without panicking
            for (i, line) in t.rhai.lines().enumerate() {
                for col in [1, 2, line.chars().count() + 1, 1000] {
                    if let Some(s) = t.map.user_span(i + 1, col) {
                        assert!(s.end <= source.len());
                    }
                }
            }
            for s in &t.map.spans {
                assert!(s.start <= s.end && s.end <= source.len());
            }
            t.warnings
        }
        Err(d) => d,
    };
    for d in diags.iter().chain(&all) {
        let s = d.span;
        assert!(
            s.start <= s.end && s.end <= source.len(),
            "{d:?} in {source:?}"
        );
        assert!(
            source.is_char_boundary(s.start) && source.is_char_boundary(s.end),
            "{d:?}"
        );
        for l in &d.labels {
            assert!(l.span.start <= l.span.end && l.span.end <= source.len());
            assert!(source.is_char_boundary(l.span.start) && source.is_char_boundary(l.span.end));
        }
    }
    for (s, _) in pmo_lang::highlight(source) {
        assert!(s.end <= source.len() && source.is_char_boundary(s.start));
    }
    let _ = pmo_lang::render::render(&all, "fuzz.pmo", source, false);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(600))]

    #[test]
    fn token_soup(parts in proptest::collection::vec(proptest::sample::select(TOKENS), 0..60),
                  seps in proptest::collection::vec(proptest::sample::select(&[" ", "", "\n"][..]), 60)) {
        let mut s = String::new();
        for (i, p) in parts.iter().enumerate() {
            s.push_str(p);
            s.push_str(seps[i]);
        }
        check(&s);
    }

    #[test]
    fn random_strings(s in "\\PC{0,200}") {
        check(&s);
    }

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        let s = String::from_utf8_lossy(&bytes);
        check(&s);
    }
}

#[test]
fn valid_soups_compile_as_rhai() {
    // translations of accepted inputs must be Rhai that compiles, for inputs
    // built from whole statements
    const STATEMENTS: &[&str] = &[
        "let a = 3 mm;",
        "move weld cruise;",
        "wait 5 ms;",
        "goto (1 mm, 2 mm);",
        "home;",
        "path q { from (0 mm, 0 mm); line to (1 mm, 0 mm); }",
        "let g = |x| { line to (x, 1 mm) cruise; x };",
        "let line = 1; line += 1;",
        "move q speed |s| 2 mm/s + s / 1 s;",
        "robot r { elbow up; joint 2 { vmax 1 rad/s; } }",
        "card c { axis 1 { invert; gain 3; } }",
        "line to (3 mm, 4 mm) time_optimal;",
        "if true { wait 1 s; } else { home; }",
        "goto by (0 deg, 5 deg, 0 deg);",
        "line by (1 mm, 0 mm) speed 5 mm/s;",
        "path r { from here; line by (1 mm, 0 mm); line to here; }",
        "card.axis(2).gain = 10;",
        "robot.joint[3].vmax = 1 rad/s;",
        "card.dda = 10 ms;",
        "robot.plane.x = -149.09 mm;",
        "let p = here + (1 mm, 0 mm); let q = joints;",
    ];
    let mut rng = 12345u64;
    for _ in 0..300 {
        let mut s = String::new();
        for _ in 0..6 {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            s.push_str(STATEMENTS[(rng >> 33) as usize % STATEMENTS.len()]);
            s.push('\n');
        }
        let t = pmo_lang::translate(&s).unwrap_or_else(|d| panic!("{s}\n{d:?}"));
        rhai::Engine::new_raw()
            .compile(&t.rhai)
            .unwrap_or_else(|e| panic!("{s}\n{}\n{e}", t.rhai));
    }
}

/// Found by `token_soup`: recovery at the end of an unclosed block left the
/// parser past its last token, and the next span lookup indexed out of bounds.
#[test]
fn recovery_at_the_end_of_an_unclosed_block() {
    let diags = pmo_lang::translate("robot { move \"str\" cruise max").unwrap_err();
    assert_eq!(diags[0].code, "E0203");
}
