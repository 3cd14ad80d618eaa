//! The plots a user reads instead of numbers (issue 7): joint velocity and
//! acceleration against their limits, the path speed under the planner's
//! bounds with the energy held, the path error in mm beside the following
//! error in pulses, titles that fit, long programs thinned per pixel column,
//! and the robot's own kinematics.

use pmo_runtime::exec::{ExecOptions, simulate};
use pmo_runtime::plots::{PlotOptions, RunTrace, write_plots};
use pmo_runtime::sim::SimParams;
use pmo_stdlib::compiler::MotionCompiler;
use pmo_stdlib::profile::{EnergyLevel, Profile};
use pmo_stdlib::program::{CruisePeaks, PulseProgram, SpeedBound};
use pmo_stdlib::reference::{fig3_path, paper_card, paper_robot};
use pmo_stdlib::robot::{MotionLimits, Robot};
use std::path::{Path, PathBuf};

/// The paper's robot with the fig3 script's limits: 0.5 rad/s, 1 rad/s² on
/// joints 2 and 3.
fn fig3_robot() -> Robot {
    Robot {
        limits: MotionLimits {
            vmax: [0.5; 3],
            amax: [None, Some(1.0), Some(1.0)],
        },
        ..paper_robot()
    }
}

fn fig3_program(profile: Profile<'_>) -> PulseProgram {
    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(fig3_robot(), paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, profile).unwrap();
    c.finish()
}

fn plot(program: &PulseProgram, trace: &RunTrace, name: &str, title: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("pmo-plots-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let opts = PlotOptions {
        dir: dir.clone(),
        png: false,
        title: title.into(),
    };
    let files = write_plots(program, trace, &opts).unwrap_or_else(|e| panic!("{name}: {e}"));
    for f in &files {
        assert!(std::fs::metadata(f).unwrap().len() > 0, "{}", f.display());
    }
    dir
}

fn read(dir: &Path, file: &str) -> String {
    std::fs::read_to_string(dir.join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The texts of the SVG's `<text>` elements.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .filter_map(|t| t.split_once('>'))
        .map(|(_, rest)| rest.split("</text>").next().unwrap().trim().to_string())
        .collect()
}

/// The points of every polyline drawn in `colour` (#RRGGBB).
fn polylines(svg: &str, colour: &str) -> Vec<Vec<(f64, f64)>> {
    svg.split("<polyline")
        .skip(1)
        .filter(|p| p.split("/>").next().unwrap().contains(colour))
        .map(|p| {
            let points = p.split("points=\"").nth(1).unwrap().split('"').next();
            points
                .unwrap()
                .split_whitespace()
                .map(|xy| {
                    let (x, y) = xy.split_once(',').unwrap();
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect()
        })
        .collect()
}

const PLANNED: &str = "#0072B2";
const EXECUTED: &str = "#D55E00";
const LIMIT: &str = "#707070";

#[test]
fn joint_velocity_and_acceleration_are_drawn_against_their_limits() {
    let mut program = fig3_program(Profile::Cruise);
    program.moves[1].cruise_peaks = Some(CruisePeaks {
        transient_acceleration: [0.0, 0.998, 1.0],
        cruising_acceleration: [0.0, 0.24, 0.58],
        transients_m: [0.1, 0.7],
    });
    let dir = plot(&program, &RunTrace::default(), "rates", "fig3.pmo");
    let velocity = read(&dir, "velocity.svg");
    let acceleration = read(&dir, "acceleration.svg");
    for (svg, limit) in [
        (&velocity, "±vmax 0.5 rad/s"),
        (&acceleration, "±amax 1 rad/s²"),
    ] {
        let texts = texts(svg);
        assert_eq!(
            texts.iter().filter(|t| t.as_str() == limit).count(),
            2,
            "a legend entry per joint panel: {texts:?}"
        );
        // The planned curve through every DDA instant, one per joint.
        let planned = polylines(svg, PLANNED);
        assert_eq!(planned.iter().filter(|p| p.len() > 400).count(), 2);
        assert!(!polylines(svg, LIMIT).is_empty(), "the ±limit lines");
        assert!(!svg.contains(EXECUTED), "nothing executed");
    }
    assert!(velocity.contains("dθ2/dt (rad/s)") && velocity.contains("dθ3/dt (rad/s)"));
    assert!(acceleration.contains("d²θ3/dt² (rad/s²)"));
    // Each joint's cruise transients apart from its cruising part.
    let notes = texts(&acceleration);
    for note in [
        "transients peak 0.998, cruising 0.240 rad/s² (not bounded)",
        "transients peak 1.000, cruising 0.580 rad/s² (not bounded)",
    ] {
        assert!(notes.contains(&note.to_string()), "{notes:?}");
    }
    assert!(!velocity.contains("transients peak"));
    // fig3's cruise keeps amax in its transients and stays under it while
    // cruising: the caption gives the peak from the samples the card gets,
    // and counts no instant over the limit.
    let peak = program.moves[1].peak_joint_acceleration[2];
    assert!(peak <= 1.0 + 1e-6, "{peak}");
    let captions = texts(&acceleration);
    assert!(
        captions
            .iter()
            .any(|t| t.starts_with("joint 3: planned peak") && !t.contains("over amax")),
        "{captions:?}"
    );
}

#[test]
fn a_joint_without_amax_says_so() {
    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(paper_robot(), paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    let program = c.finish();
    let dir = plot(&program, &RunTrace::default(), "no-amax", "goto.pmo");
    let acceleration = read(&dir, "acceleration.svg");
    assert!(acceleration.contains("no amax (velocity-limited only)"));
    assert!(!acceleration.contains("±amax"));
    assert!(read(&dir, "velocity.svg").contains("±vmax 0.5 rad/s"));

    // A program from before the header recorded the robot draws no limits.
    let mut old = program.clone();
    old.header.robot = None;
    let dir = plot(&old, &RunTrace::default(), "no-robot", "old.json");
    let velocity = read(&dir, "velocity.svg");
    assert!(velocity.contains("limits not recorded in the program"));
    assert!(!velocity.contains("±vmax"));
}

/// Bounds like the planner's, from the planned samples themselves: the
/// velocity limit min_j vmax/|Δθ_j/Δλ|, and a stopping bound √(2a(L − λ)).
fn speed_bounds(program: &PulseProgram, index: usize, path_accel: f64) -> Vec<SpeedBound> {
    let m = &program.moves[index];
    let first = m.start_cycle as usize;
    let samples = &program.trajectory[first + 1..=first + m.cycles as usize];
    let length = samples.last().unwrap().lambda.unwrap();
    samples
        .windows(2)
        .step_by(4)
        .filter_map(|w| {
            let dl = w[1].lambda? - w[0].lambda?;
            (dl > 1e-6).then(|| {
                let limit = (1..3)
                    .map(|j| 0.5 / ((w[1].q[j] - w[0].q[j]) / dl).abs())
                    .fold(f64::INFINITY, f64::min);
                let lambda = w[0].lambda.unwrap();
                SpeedBound {
                    lambda,
                    velocity_limit: limit,
                    feasible: limit.min((2.0 * path_accel * (length - lambda)).sqrt()),
                }
            })
        })
        .collect()
}

#[test]
fn the_path_speed_is_drawn_under_the_planners_bounds_with_the_energy() {
    let mut program = fig3_program(Profile::ConstantEnergy {
        energy: EnergyLevel::Max,
        clamp: false,
    });
    program.moves[1].speed_bounds = speed_bounds(&program, 1, 0.2);
    program.moves[1].energy_j = Some(0.108_93);
    let dir = plot(&program, &RunTrace::default(), "speed", "fig3.pmo");
    let speed = read(&dir, "speed.svg");
    let texts = texts(&speed);
    assert!(
        texts.contains(&"move 2: constant_energy, E = 0.1089 J".to_string()),
        "{texts:?}"
    );
    assert!(texts.iter().any(|t| t.starts_with("velocity-limit curve")));
    assert!(texts.contains(&"acceleration-feasible bound".to_string()));
    let bounds = polylines(&speed, LIMIT);
    assert!(bounds.len() > 2, "dashed bounds drawn");

    // Without acceleration limits the two bounds are one: drawn once.
    for b in &mut program.moves[1].speed_bounds {
        b.feasible = b.velocity_limit;
    }
    let dir = plot(
        &program,
        &RunTrace::default(),
        "speed-one-bound",
        "fig3.pmo",
    );
    let speed = read(&dir, "speed.svg");
    assert!(speed.contains("velocity-limit curve"));
    assert!(!speed.contains("acceleration-feasible bound"));
}

#[test]
fn path_error_in_mm_is_drawn_beside_the_following_error_in_pulses() {
    let program = fig3_program(Profile::Cruise);
    let report = simulate(&program, SimParams::default(), &ExecOptions::default()).unwrap();
    let trace = RunTrace::of(&report.traces);
    let dir = plot(&program, &trace, "path-error", "fig3.pmo");
    let fe = read(&dir, "following_error.svg");
    let texts = texts(&fe);
    assert!(texts.contains(&"path error (mm)".to_string()), "{texts:?}");
    assert!(texts.contains(&"error counter (pulses)".to_string()));
    let caption = texts
        .iter()
        .find(|t| t.starts_with("at the wrist centre: off the path peak"))
        .unwrap();
    // The simulated arm stays within a fraction of a millimetre of the seam.
    let peak: f64 = caption.split_whitespace().nth(8).unwrap().parse().unwrap();
    assert!(peak > 0.0 && peak < 1.0, "{caption}");
    assert!(!polylines(&fe, EXECUTED).is_empty());
    // Executed velocity and acceleration come with it.
    assert!(read(&dir, "velocity.svg").contains(EXECUTED));
    assert!(read(&dir, "acceleration.svg").contains(EXECUTED));

    // Joint angles alone (no error counters) still give the path error.
    let angles_only = RunTrace {
        actual_q: Some(&report.traces.joint_angles),
        following_error: None,
        ..RunTrace::default()
    };
    let dir = plot(&program, &angles_only, "path-error-only", "fig3.pmo");
    let fe = read(&dir, "following_error.svg");
    assert!(fe.contains("path error (mm)") && !fe.contains("error counter"));
}

#[test]
fn long_titles_wrap_instead_of_being_clipped() {
    let path = fig3_path().unwrap();
    let mut c = MotionCompiler::new(fig3_robot(), paper_card()).unwrap();
    c.goto_point(&path.start()).unwrap();
    c.move_path(&path, Profile::TimeOptimal).unwrap();
    c.goto_joints(paper_robot().home).unwrap();
    let program = c.finish();
    let script = "a-welding-cell-script-with-a-rather-long-descriptive-name-v2.pmo";
    let dir = plot(&program, &RunTrace::default(), "titles", script);
    for file in [
        "path.svg",
        "joints.svg",
        "velocity.svg",
        "pulses.svg",
        "speed.svg",
    ] {
        let texts = texts(&read(&dir, file));
        assert!(
            texts
                .iter()
                .any(|t| t.ends_with("(goto + time_optimal + goto)")),
            "{file}: {texts:?}"
        );
        assert!(
            texts.iter().any(|t| t.contains(script)),
            "{file}: {texts:?}"
        );
    }
    // A short name keeps the title on one line.
    let dir = plot(&program, &RunTrace::default(), "titles-short", "a.pmo");
    assert!(
        texts(&read(&dir, "joints.svg"))
            .contains(&"Joint angles — a.pmo (goto + time_optimal + goto)".to_string())
    );
}

#[test]
fn long_programs_are_thinned_per_pixel_column_and_keep_their_peaks() {
    let mut c = MotionCompiler::new(fig3_robot(), paper_card()).unwrap();
    let home = c.position();
    c.goto_joints([home[0], home[1] + 0.3, home[2] - 0.2])
        .unwrap();
    c.wait(1600.0).unwrap();
    c.goto_joints(home).unwrap();
    let program = c.finish();
    let cycles = program.cycles() as usize;
    assert!(cycles > 100_000, "{cycles}");
    // One cycle in a hundred thousand with an error on axis 2.
    let spike = cycles / 2 + 17;
    let error: Vec<[i32; 3]> = (0..cycles)
        .map(|k| [0, if k == spike { 900 } else { (k % 7) as i32 }, 0])
        .collect();
    let actual: Vec<[f64; 3]> = program.trajectory[1..].iter().map(|s| s.q).collect();
    let trace = RunTrace {
        actual_q: Some(&actual),
        following_error: Some(&error),
        ..RunTrace::default()
    };
    let dir = plot(&program, &trace, "long", "long.pmo");
    for file in [
        "joints.svg",
        "velocity.svg",
        "acceleration.svg",
        "pulses.svg",
        "following_error.svg",
    ] {
        let svg = read(&dir, file);
        assert!(svg.len() < 1_500_000, "{file}: {} bytes", svg.len());
        for colour in [PLANNED, EXECUTED, "#009E73", "#E69F00"] {
            for line in polylines(&svg, colour) {
                assert!(line.len() <= 4 * 1000, "{file}: {} points", line.len());
            }
        }
    }
    // Axis 2's error counter (blue): the single-cycle spike reaches far above
    // the rest of the curve (SVG y grows downwards).
    let fe = read(&dir, "following_error.svg");
    let axis2 = polylines(&fe, PLANNED);
    let counter = axis2.iter().max_by_key(|l| l.len()).unwrap();
    let mut ys: Vec<f64> = counter.iter().map(|p| p.1).collect();
    ys.sort_by(f64::total_cmp);
    let (top, median) = (ys[0], ys[ys.len() / 2]);
    assert!(median - top > 150.0, "spike at {top}, curve at {median}");
}

#[test]
fn the_robot_recorded_in_the_program_sets_the_plots_kinematics() {
    let program = fig3_program(Profile::Cruise);
    let path_of = |p: &PulseProgram, name: &str| {
        read(&plot(p, &RunTrace::default(), name, "fig3.pmo"), "path.svg")
    };
    let as_compiled = path_of(&program, "dh-default");

    // No robot recorded: the paper's Table 1, the same as the compiler used here.
    let mut old = program.clone();
    old.header.robot = None;
    assert_eq!(path_of(&old, "dh-none"), as_compiled);

    // A `dh` override (a longer upper arm) moves the wrist centre drawn.
    let mut longer = program.clone();
    longer.header.robot.as_mut().unwrap().kinematics.dh[1].a += 0.05;
    assert_ne!(path_of(&longer, "dh-longer"), as_compiled);
}
