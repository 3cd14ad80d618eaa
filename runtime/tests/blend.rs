//! Corner blending from a script (issue 12): `blend T` in the robot block is
//! every move's default, `blend T` after a move's profile overrides it,
//! `blend 0 mm` stops exactly at the corners; the summary reports each
//! blended move's corners, the path plot draws the programmed path under the
//! blended one, and a bad tolerance is a located error.

mod common;

use pmo_lang::line_col;
use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::plots::{PlotOptions, RunTrace, write_plots};
use pmo_runtime::summary::Summary;
use pmo_stdlib::geometry::StopReason;
use pmo_stdlib::program::PulseProgram;

/// A seam of six straight pieces turning ±30° (five blendable corners),
/// then back along its last piece (a reversal, which still stops).
const SEAM: &str = r#"
path seam {
    from (350 mm, 300 mm);
    for i in 0..6 {
        let a = if i % 2 == 0 { 15 deg } else { -15 deg };
        line by (30 mm * cos(a), 30 mm * sin(a));
    }
    line by (-30 mm * cos(-15 deg), -30 mm * sin(-15 deg));
}
goto seam.start;
"#;

fn script(robot_blend: &str, moves: &str) -> String {
    let robot = if robot_blend.is_empty() {
        String::new()
    } else {
        format!("robot puma560 {{ blend {robot_blend}; }}\n")
    };
    format!("{}{robot}{SEAM}{moves}", common::PAPER_SETUP)
}

fn program(source: &str) -> PulseProgram {
    match compile(source, &CompileOptions::default()) {
        Ok(out) => out.program,
        Err(f) => panic!(
            "{}",
            pmo_lang::render::render(&f.diagnostics, "script", source, false)
        ),
    }
}

/// The `(code, line:column, message)` of every error of `source`.
fn errors(source: &str) -> Vec<(String, String, String)> {
    let Err(f) = compile(source, &CompileOptions::default()) else {
        panic!("compiled: {source}");
    };
    f.diagnostics
        .iter()
        .filter(|d| d.is_error())
        .map(|d| {
            let (l, c) = line_col(source, d.span.start);
            (d.code.to_string(), format!("{l}:{c}"), d.message.clone())
        })
        .collect()
}

/// Line and column of the first `needle` in `source`.
fn at(source: &str, needle: &str) -> String {
    let i = source.find(needle).unwrap_or_else(|| panic!("no {needle}"));
    let (l, c) = line_col(source, i);
    format!("{l}:{c}")
}

#[test]
fn the_robot_default_blends_every_move_and_a_move_overrides_it() {
    let p = program(&script(
        "1 mm",
        "move seam time_optimal;\n\
         goto seam.start;\n\
         move seam time_optimal blend 0.2 mm;\n\
         goto seam.start;\n\
         move seam cruise blend 0 mm;\n",
    ));
    let blends: Vec<_> = p.moves.iter().map(|m| m.blend.as_ref()).collect();
    assert!(blends[0].is_none(), "a goto has no corners");
    let default = blends[1].expect("the robot's tolerance");
    assert_eq!(default.tolerance, 1e-3);
    assert_eq!(default.blended, 5);
    assert_eq!(default.stopped.len(), 1);
    assert_eq!(default.stopped[0].reason, StopReason::Reversal);
    assert!((default.stopped[0].lambda - 0.18).abs() < 1e-9);
    assert!(default.max_deviation <= 1e-3 + 1e-6 && default.max_deviation > 0.5e-3);
    assert!(!default.programmed.is_empty());
    let own = blends[3].expect("the move's own tolerance");
    assert_eq!(own.tolerance, 0.2e-3);
    assert!(own.max_deviation <= 0.2e-3 + 1e-6);
    assert!(blends[5].is_none(), "`blend 0 mm` stops at every corner");
}

#[test]
fn blending_passes_the_corners_faster_and_blend_0_mm_is_todays_exact_stop() {
    let moves = "move seam time_optimal;\n";
    let exact = program(&script("", moves));
    let zero = program(&script("0 mm", moves));
    let per_move = program(&script("", "move seam time_optimal blend 0 mm;\n"));
    let blended = program(&script("", "move seam time_optimal blend 1 mm;\n"));
    assert!(exact.moves[1].blend.is_none());
    // Without blending nothing changes: the same pulses, cycle for cycle.
    for p in [&zero, &per_move] {
        assert_eq!(p.cycles(), exact.cycles());
        assert_eq!(p.runs, exact.runs);
    }
    // Five corners passed at speed instead of five stops.
    let (t_exact, t_blend) = (exact.moves[1].duration_s, blended.moves[1].duration_s);
    assert!(
        t_blend < 0.8 * t_exact,
        "blended {t_blend} s, exact {t_exact} s"
    );
    // The same end: the pulses still sum to the same displacement.
    assert_eq!(blended.net_pulses(), exact.net_pulses());
}

#[test]
fn the_tolerance_may_change_between_moves() {
    let p = program(&script(
        "",
        "move seam time_optimal;\n\
         robot.blend = 0.5 mm;\n\
         goto seam.start;\n\
         move seam time_optimal;\n\
         robot puma560 { blend 0 mm; }\n\
         goto seam.start;\n\
         move seam time_optimal;\n",
    ));
    let tolerances: Vec<Option<f64>> = p
        .moves
        .iter()
        .filter(|m| m.profile.name() == "time_optimal")
        .map(|m| m.blend.as_ref().map(|b| b.tolerance))
        .collect();
    assert_eq!(tolerances, [None, Some(0.5e-3), None]);
    assert!(p.changes.is_empty(), "a planning setting: {:?}", p.changes);
}

#[test]
fn every_profile_takes_a_tolerance() {
    let p = program(&script(
        "",
        "move seam cruise blend 1 mm;\n\
         goto seam.start;\n\
         move seam constant_energy max clamp blend 1 mm;\n\
         goto seam.start;\n\
         move seam constant_energy 0.05 J blend 1 mm clamp;\n\
         goto seam.start;\n\
         move seam speed 40 mm/s clamp blend 0.2 mm;\n\
         goto seam.start;\n\
         move seam speed |s| 30 mm/s + s / 20 s blend 1 mm;\n\
         goto seam.start;\n\
         line to (400 mm, 300 mm) time_optimal blend 1 mm;\n",
    ));
    let blended: Vec<usize> = p
        .moves
        .iter()
        .filter(|m| m.profile.name() != "goto")
        .map(|m| m.blend.as_ref().map_or(usize::MAX, |b| b.blended))
        .collect();
    // the seam's five corners every time; a single line has none
    assert_eq!(blended, [5, 5, 5, 5, 5, 0]);
}

#[test]
fn the_summary_reports_the_corners_of_each_blended_move() {
    let p = program(&script(
        "",
        "move seam time_optimal blend 0.5 mm;\ngoto seam.start;\nmove seam time_optimal;\n",
    ));
    let summary = Summary::of(&p);
    let text = summary.to_text();
    let lines: Vec<&str> = text.lines().filter(|l| l.contains("corners")).collect();
    assert_eq!(lines.len(), 1, "only the blended move: {text}");
    let deviation = p.moves[1].blend.as_ref().unwrap().max_deviation;
    assert_eq!(
        lines[0],
        format!(
            "         corners      5 blended, 1 stopped (reversal at λ = 180.0 mm), \
             max deviation {:.3} mm (tolerance 0.5 mm)",
            deviation * 1e3
        )
    );
    let json = serde_json::to_value(&summary).unwrap();
    let b = &json["moves"][1]["blend"];
    assert_eq!(b["blended"], 5);
    assert_eq!(b["stopped"][0]["reason"], "reversal");
    assert!(
        b.get("programmed").is_none(),
        "the plot's samples stay in the program"
    );
    assert!(json["moves"][3].get("blend").is_none());
    // The program keeps the programmed path, for plots.
    let program = serde_json::to_value(&p).unwrap();
    assert!(
        program["moves"][1]["blend"]["programmed"]
            .as_array()
            .unwrap()
            .len()
            > 100
    );
    assert!(program["moves"][3].get("blend").is_none());
}

/// The points of every polyline drawn in `colour` (#RRGGBB).
fn polylines(svg: &str, colour: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.split("/>").next().unwrap().contains(colour))
        .count()
}

fn path_svg(p: &PulseProgram, name: &str) -> String {
    let dir = std::env::temp_dir().join(format!("pmo-blend-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = PlotOptions {
        dir: dir.clone(),
        png: false,
        title: "seam.pmo".into(),
    };
    write_plots(p, &RunTrace::default(), &opts).unwrap();
    let svg = std::fs::read_to_string(dir.join("path.svg")).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    svg
}

#[test]
fn the_path_plot_draws_the_programmed_path_under_the_blended_one() {
    const PROGRAMMED: &str = "#202020";
    let blended = path_svg(
        &program(&script("", "move seam time_optimal blend 1 mm;\n")),
        "blended",
    );
    let texts: Vec<&str> = blended
        .split("<text")
        .skip(1)
        .filter_map(|t| Some(t.split_once('>')?.1.split("</text>").next()?.trim()))
        .collect();
    assert!(texts.contains(&"programmed"), "a legend entry: {texts:?}");
    // dashed: many short pieces in the programmed colour, before the plan's
    assert!(polylines(&blended, PROGRAMMED) > 20, "{blended}");
    let first_programmed = blended.find(PROGRAMMED).unwrap();
    let last_planned = blended.rfind("#0072B2").unwrap();
    assert!(first_programmed < last_planned, "drawn under the plan");
    let exact = path_svg(&program(&script("", "move seam time_optimal;\n")), "exact");
    assert!(!exact.contains("programmed"));
    assert_eq!(polylines(&exact, PROGRAMMED), 0);
}

#[test]
fn a_bad_tolerance_is_a_located_error() {
    let cases = [
        ("robot puma560 { blend 1 s; }\n", "E0306", "1 s"),
        ("robot puma560 { blend 1; }\n", "E0306", "1;"),
        ("robot puma560 { blend -1 mm; }\n", "E0309", "-1 mm"),
        ("robot puma560 { blend 200 mm; }\n", "E0309", "200 mm"),
        ("robot.blend = 0.5 rad;\n", "E0306", "robot.blend"),
        (
            "move seam time_optimal blend -0.5 mm;\n",
            "E0706",
            "move seam",
        ),
        (
            "move seam speed 40 mm/s blend 101 mm;\n",
            "E0706",
            "move seam",
        ),
        ("move seam cruise blend 2 s;\n", "E0306", "move seam"),
        (
            "move seam cruise blend 0.0 / 0.0 * 1 mm;\n",
            "E0308",
            "move seam",
        ),
    ];
    for (extra, code, place) in cases {
        let (robot, moves) = if extra.starts_with("move") {
            ("", extra)
        } else {
            (extra, "move seam time_optimal;\n")
        };
        let source = format!("{}{robot}{SEAM}{moves}", common::PAPER_SETUP);
        let errs = errors(&source);
        assert_eq!(errs.len(), 1, "{extra}: {errs:?}");
        let (c, pos, message) = &errs[0];
        assert_eq!(c, code, "{extra}: {message}");
        // the setting's value or the move statement
        let want = at(&source, place);
        let line = |p: &str| p.split(':').next().unwrap().to_string();
        assert_eq!(line(pos), line(&want), "{extra}: {message}");
        if code != "E0308" {
            assert!(
                message.contains("blending tolerance") || message.contains("`blend`"),
                "{message}"
            );
        }
    }
}
