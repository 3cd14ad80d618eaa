//! The plots of the paper's experiment: files written, valid SVG, labelled,
//! the planned path drawn through every DDA instant.

use pmo_runtime::compile::{CompileOptions, compile};
use pmo_runtime::exec::{ExecOptions, simulate};
use pmo_runtime::plots::{PlotError, PlotOptions, RunTrace, write_plots};
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::profile::Profile;
use pmo_stdlib::program::PulseProgram;
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};
use std::path::{Path, PathBuf};

fn fig3_program() -> PulseProgram {
    let path = fig3_path().unwrap();
    let mut compiler = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    compiler.goto_point(&path.start()).unwrap();
    compiler.move_path(&path, Profile::Cruise).unwrap();
    compiler.finish()
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pmo-plots-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn options(dir: &Path, png: bool) -> PlotOptions {
    PlotOptions {
        dir: dir.to_path_buf(),
        png,
        title: "fig3.pmo".into(),
    }
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

fn names(files: &[PathBuf]) -> Vec<String> {
    files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect()
}

/// Rough XML check: an `<svg` root, closed, with balanced-looking tags.
fn assert_svg(text: &str, file: &Path) {
    let head = text.trim_start();
    assert!(
        head.starts_with("<svg") || head.starts_with("<?xml"),
        "{}: not SVG: {:?}",
        file.display(),
        &head[..head.len().min(80)]
    );
    assert!(
        text.trim_end().ends_with("</svg>"),
        "{}: unclosed",
        file.display()
    );
    assert_eq!(
        text.matches('<').count(),
        text.matches('>').count(),
        "{}: unbalanced brackets",
        file.display()
    );
}

/// The number of points of the longest polyline drawn in `colour` (#RRGGBB).
fn longest_polyline(svg: &str, colour: &str) -> usize {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.split("/>").next().unwrap().contains(colour))
        .map(|p| {
            let points = p
                .split("points=\"")
                .nth(1)
                .unwrap()
                .split('"')
                .next()
                .unwrap();
            points.split_whitespace().count()
        })
        .max()
        .unwrap_or(0)
}

#[test]
fn plan_only_fig3_writes_the_plan_figures() {
    let program = fig3_program();
    let dir = out_dir("plan");
    let files = write_plots(&program, &RunTrace::default(), &options(&dir, false)).unwrap();
    assert_eq!(
        names(&files),
        [
            "path.svg",
            "joints.svg",
            "velocity.svg",
            "acceleration.svg",
            "pulses.svg",
            "speed.svg"
        ]
    );
    for f in &files {
        assert!(f.starts_with(&dir));
        assert_svg(&read(f), f);
    }

    let path = read(&dir.join("path.svg"));
    assert!(path.contains("y (mm)") && path.contains("z (mm)"));
    assert!(path.contains("fig3.pmo"));
    assert!(path.contains("planned path") && !path.contains("executed"));
    assert!(path.contains("planned joint move (goto)"));
    // The plan goes through cycle 0 and the end of every cycle (thin grey, all
    // moves); the path move over it (blue) through its own cycles.
    let cycles = program.cycles() as usize;
    assert!(cycles > 100, "{cycles}");
    assert_eq!(longest_polyline(&path, "#707070"), cycles + 1);
    let cruise = &program.moves[1];
    assert_eq!(
        longest_polyline(&path, "#0072B2"),
        cruise.cycles as usize + 1
    );

    let joints = read(&dir.join("joints.svg"));
    assert!(joints.contains("θ2 (deg)") && joints.contains("θ3 (deg)"));
    assert!(
        !joints.contains("θ1 (deg)"),
        "joint 1 does not move in the plane"
    );
    assert!(joints.contains("t (s)"));
    assert!(joints.contains("cruise") && joints.contains("goto"));

    let pulses = read(&dir.join("pulses.svg"));
    assert!(pulses.contains("axis 2 (pulses)") && pulses.contains("axis 3 (pulses)"));
    assert!(!pulses.contains("axis 1 (pulses)"), "axis 1 is not in use");
    assert!(pulses.contains("card max ±4095"));

    let speed = read(&dir.join("speed.svg"));
    assert!(speed.contains("(mm)") && speed.contains("(mm/s)"));
    assert!(speed.contains("move 2: cruise"));
}

#[test]
fn executed_fig3_adds_dashed_curves_and_the_following_error() {
    let program = fig3_program();
    let cycles = program.cycles() as usize;
    // A stand-in for the simulator: the arm lags the plan by one cycle.
    let actual: Vec<[f64; 3]> = (0..cycles).map(|k| program.trajectory[k].q).collect();
    let error: Vec<[i32; 3]> = program
        .pulses()
        .map(|p| [p[0] / 2, p[1] / 2, p[2] / 2])
        .collect();
    let dir = out_dir("run");
    let trace = RunTrace {
        actual_q: Some(&actual),
        following_error: Some(&error),
        ..RunTrace::default()
    };
    let files = write_plots(&program, &trace, &options(&dir, true)).unwrap();
    assert_eq!(
        names(&files),
        [
            "path.svg",
            "path.png",
            "joints.svg",
            "joints.png",
            "velocity.svg",
            "velocity.png",
            "acceleration.svg",
            "acceleration.png",
            "pulses.svg",
            "pulses.png",
            "following_error.svg",
            "following_error.png",
            "speed.svg",
            "speed.png",
        ]
    );
    for f in &files {
        let bytes = std::fs::read(f).unwrap();
        if f.extension().unwrap() == "png" {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{}", f.display());
        } else {
            assert_svg(&String::from_utf8(bytes).unwrap(), f);
        }
    }
    let path = read(&dir.join("path.svg"));
    assert!(path.contains("executed"));
    let fe = read(&dir.join("following_error.svg"));
    assert!(fe.contains("error counter (pulses)") && fe.contains("axis 2"));
    assert!(read(&dir.join("joints.svg")).contains("θ2 executed"));
}

#[test]
fn unwritable_dir_is_an_io_error() {
    let dir = out_dir("blocked");
    std::fs::write(&dir, "a file where the folder should be").unwrap();
    let err =
        write_plots(&fig3_program(), &RunTrace::default(), &options(&dir, false)).unwrap_err();
    assert!(matches!(err, PlotError::Io { .. }), "{err:?}");
    assert!(err.to_string().contains("cannot write plots"), "{err}");
    let _ = std::fs::remove_file(&dir);
}

/// Writes the README's pictures into docs/img: `examples/fig3.pmo` compiled
/// and run on the simulator, as `pmo run examples/fig3.pmo --png` draws it.
/// `cargo test -p pmo-runtime --test plots_fig3 -- --ignored`.
#[test]
#[ignore = "writes docs/img; run by hand"]
fn docs_images() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let source = std::fs::read_to_string(root.join("examples/fig3.pmo")).unwrap();
    let compiled = compile(&source, &CompileOptions::default()).unwrap();
    let report = simulate(&compiled.program, compiled.sim, &ExecOptions::default()).unwrap();
    let trace = RunTrace::of(&report.traces);
    let files = write_plots(
        &compiled.program,
        &trace,
        &options(&root.join("docs/img"), true),
    )
    .unwrap();
    for f in files {
        if f.extension().unwrap() == "svg" {
            std::fs::remove_file(f).unwrap();
        }
    }
}
