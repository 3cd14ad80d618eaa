//! Plots of degenerate and unusual programs: nothing panics, and what is
//! drawn still says what it is.

use pmo_runtime::plots::{PlotOptions, RunTrace, write_plots};
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::program::PulseProgram;
use pmo_stdlib::reference::{paper_card, paper_robot, space_card};
use std::path::PathBuf;

fn dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pmo-plots-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn plot(program: &PulseProgram, trace: &RunTrace, name: &str) -> (PathBuf, Vec<String>) {
    let dir = dir(name);
    let opts = PlotOptions {
        dir: dir.clone(),
        png: true,
        title: format!("{name}.pmo"),
    };
    let files = write_plots(program, trace, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    for f in &files {
        assert!(std::fs::metadata(f).unwrap().len() > 0, "{}", f.display());
    }
    let names = files
        .iter()
        .map(|f| f.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    (dir, names)
}

fn read(dir: &std::path::Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap()
}

#[test]
fn empty_program_plots_without_panicking() {
    let program = MotionCompiler::new(paper_robot(), paper_card())
        .unwrap()
        .finish();
    assert_eq!(program.cycles(), 0);
    let (dir, names) = plot(&program, &RunTrace::default(), "empty");
    assert!(names.contains(&"path.svg".to_string()));
    assert!(!names.iter().any(|n| n.starts_with("speed")), "{names:?}");
    assert!(read(&dir, "joints.svg").contains("no moves"));

    // An executed trace of nothing is fine too.
    let trace = RunTrace {
        actual_q: Some(&[]),
        following_error: Some(&[]),
        ..RunTrace::default()
    };
    let (_, names) = plot(&program, &trace, "empty-run");
    assert!(names.contains(&"following_error.svg".to_string()));
}

#[test]
fn single_cycle_program_plots() {
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    let period = c.program().header.period_s;
    c.wait(period).unwrap();
    let program = c.finish();
    assert_eq!(program.cycles(), 1);
    let q = [program.trajectory[1].q];
    let e = [[0, 3, -2]];
    let trace = RunTrace {
        actual_q: Some(&q),
        following_error: Some(&e),
        ..RunTrace::default()
    };
    let (dir, _) = plot(&program, &trace, "single");
    assert!(read(&dir, "pulses.svg").contains("1 cycles"));
}

#[test]
fn joint_1_moving_gives_a_top_view_and_theta1() {
    let mut c = MotionCompiler::new(paper_robot(), space_card()).unwrap();
    let start = c.position();
    c.goto_joints([start[0] + 0.6, start[1] + 0.2, start[2] - 0.3])
        .unwrap();
    let program = c.finish();
    // Far behind the plan: the error counter's range is drawn.
    let e: Vec<[i32; 3]> = (0..program.cycles() as i32)
        .map(|k| [k * 40, -k * 30, 5])
        .collect();
    let trace = RunTrace {
        actual_q: None,
        following_error: Some(&e),
        ..RunTrace::default()
    };
    let (dir, _) = plot(&program, &trace, "spatial");
    let path = read(&dir, "path.svg");
    assert!(
        path.contains("top view") && path.contains("x (mm)"),
        "{path}"
    );
    let joints = read(&dir, "joints.svg");
    assert!(joints.contains("θ1 (deg)") && joints.contains("θ2 (deg)"));
    assert!(read(&dir, "pulses.svg").contains("axis 1 (pulses)"));
    assert!(read(&dir, "following_error.svg").contains("counter range ±2047"));
}
