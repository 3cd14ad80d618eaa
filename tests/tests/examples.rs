//! Every `examples/*.pmo` compiles, with its key figures pinned: total DDA
//! cycles, duration, net pulses per axis, and cycles per move. A change in
//! the planner that moves one of these must be looked at, then re-pinned.

use pmo_runtime::compile::{CompileOptions, Summary, compile};

/// (example, cycles, duration s, net pulses per used axis, (profile, cycles) per move)
type Pin = (
    &'static str,
    u64,
    f64,
    &'static [i64],
    &'static [(&'static str, u64)],
);

const PINS: &[Pin] = &[
    (
        "fig3",
        567,
        8.416761,
        &[13957, -3100],
        &[("goto", 130), ("cruise", 437)],
    ),
    (
        "profiles",
        1997,
        29.644217,
        &[-3781, 5066],
        &[
            ("goto", 114),
            ("cruise", 184),
            ("time_optimal", 146),
            ("wait", 34),
            ("constant_energy", 170),
            ("constant_energy", 153),
            ("speed", 607),
            ("speed", 589),
        ],
    ),
    (
        "zigzag",
        2220,
        32.954512,
        &[-1563, 4799],
        &[("goto", 135), ("time_optimal", 2085)],
    ),
    (
        "arcs",
        649,
        9.633999,
        &[2884, 3663],
        &[("goto", 86), ("time_optimal", 281), ("cruise", 282)],
    ),
    (
        "seam",
        325,
        4.824422,
        &[10627, -6090],
        &[("goto", 101), ("time_optimal", 224)],
    ),
    (
        "space",
        1001,
        14.859219,
        &[-24929, -27340, 2935],
        &[("goto", 361), ("time_optimal", 359), ("goto", 281)],
    ),
];

#[test]
fn every_example_is_pinned() {
    let files = pmo_tests::pmo_files("examples");
    for f in &files {
        let name = f.file_stem().unwrap().to_string_lossy();
        assert!(
            PINS.iter().any(|p| p.0 == name),
            "examples/{name}.pmo has no pinned figures"
        );
    }
}

#[test]
fn examples_compile_to_the_pinned_figures() {
    let mut failures = Vec::new();
    for &(name, cycles, duration, net, moves) in PINS {
        let path = pmo_tests::root().join(format!("examples/{name}.pmo"));
        let source = std::fs::read_to_string(&path).unwrap();
        let out = match compile(&source, &CompileOptions::default()) {
            Ok(o) => o,
            Err(f) => {
                failures.push(format!(
                    "{name}: {}",
                    pmo_lang::render::render(&f.diagnostics, name, &source, false)
                ));
                continue;
            }
        };
        assert!(out.warnings.iter().all(|w| !w.is_error()));
        let p = &out.program;
        let s = Summary::of(p);
        // Invariants: the pulses sum to the net displacement; the card maximum holds.
        let total: Vec<i64> = s.axes.iter().map(|a| a.net_pulses).collect();
        let by_moves: Vec<i64> = s
            .axes
            .iter()
            .map(|a| {
                p.moves
                    .iter()
                    .map(|m| m.net_pulses[usize::from(a.axis) - 1])
                    .sum()
            })
            .collect();
        assert_eq!(total, by_moves, "{name}: move pulses do not add up");
        assert!(
            s.axes
                .iter()
                .all(|a| a.max_pulses_per_cycle <= p.header.max_pulses_per_cycle)
        );
        let got_moves: Vec<(&str, u64)> = s.moves.iter().map(|m| (m.profile, m.cycles)).collect();
        if s.cycles != cycles
            || (s.duration_s - duration).abs() > 1e-5
            || total != net
            || got_moves != moves
        {
            failures.push(format!(
                "{name}: got ({}, {:.6}, {:?}, {:?}), pinned ({cycles}, {duration:.6}, {net:?}, {moves:?})",
                s.cycles, s.duration_s, total, got_moves
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// examples/seam.pmo: 20 straight pieces with 30° corners, `time_optimal
/// blend 1 mm`. Blended, the seam takes a third of the time it takes with an
/// exact stop at every corner (`blend 0 mm`), and keeps within the tolerance.
#[test]
fn the_seam_passes_its_corners_within_the_tolerance() {
    let source = std::fs::read_to_string(pmo_tests::root().join("examples/seam.pmo")).unwrap();
    let exact = source.replace("blend 1 mm;", "blend 0 mm;");
    assert_ne!(exact, source);
    let seam = |src: &str| {
        let p = compile(src, &CompileOptions::default()).unwrap().program;
        p.moves[1].clone()
    };
    let (blended, stopped) = (seam(&source), seam(&exact));
    let report = blended.blend.as_ref().expect("a blended move");
    assert_eq!(report.blended, 19);
    assert!(report.stopped.is_empty(), "{:?}", report.stopped);
    assert!(
        report.max_deviation <= 1e-3 + 1e-6,
        "{}",
        report.max_deviation
    );
    assert!(stopped.blend.is_none());
    // the pinned figures: 224 cycles (3.325 s) blended, 669 (9.931 s) with stops
    assert_eq!((blended.cycles, stopped.cycles), (224, 669));
    assert!(
        (blended.duration_s - 3.325140).abs() < 1e-5,
        "{}",
        blended.duration_s
    );
    assert!(
        (stopped.duration_s - 9.930887).abs() < 1e-5,
        "{}",
        stopped.duration_s
    );
}

#[test]
fn an_empty_script_is_an_empty_program() {
    // Decided: an empty file (or one with only comments) is a valid script
    // that moves nothing: zero cycles, no diagnostics, exit code 0.
    for src in ["", "   \n", "// nothing yet\n"] {
        let out = compile(src, &CompileOptions::default()).unwrap();
        assert_eq!(out.program.cycles(), 0);
        assert!(out.warnings.is_empty());
    }
}
