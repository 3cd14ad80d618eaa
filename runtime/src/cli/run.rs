//! `pmo run FILE`: compile (or read the program `pmo compile` wrote), execute
//! on the simulator (default) or the real PCL-832, report how well the arm
//! followed, and write the plots.
//!
//! Execution comes strictly after a successful compile, so nothing that
//! failed a check is ever sent to a card; the executor checks the program
//! once more against the card before the first write.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

use super::{EXIT_USAGE, Output, compile_file, display_name, files, program_file, progress};
use crate::compile::Summary;
use crate::driver::regs::DEFAULT_BASE;
use crate::engine::Limits;
use crate::exec::{self, ExecOptions, ExecutionReport, Pacing, StopRequest};
use crate::plots::{self, PlotOptions, RunTrace};
use crate::sim::SimParams;
use pmo_stdlib::program::PulseProgram;

/// Exit code: the program compiled but its execution stopped on a fault.
pub const EXIT_FAULT: i32 = 3;

/// Where `pmo run` executes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Target {
    /// The simulator of card, servos and arm (fast mode).
    Sim,
    /// The real Advantech PCL-832 (real time, in step with its DDA interrupt; docs/hardware.md).
    Pcl832,
}

/// What `pmo run` was asked to do besides executing.
#[derive(Debug, Clone)]
pub struct RunOptions {
    pub target: Target,
    /// I/O base of the real card; `None`: the script's.
    pub base: Option<u16>,
    /// Folder for the plots; `None`: `<script>-plots/` next to the script.
    pub plots: Option<PathBuf>,
    pub no_plots: bool,
    /// Pulses an axis may end from its target after settling; more is a fault.
    pub position_tolerance: u32,
    pub png: bool,
    pub json: bool,
    /// The real card's loop: scheduling, pinning.
    pub realtime: super::card_args::RealtimeArgs,
    /// The real card's ports and cycle source.
    pub card: super::card_args::CardArgs,
}

/// What runs: a compiled script, or a program file with the simulator's
/// defaults (the `card` block's simulator settings live in the script).
struct Loaded {
    program: PulseProgram,
    sim: SimParams,
    base: u16,
    /// How the program was got, for the summary's first line.
    how: &'static str,
}

fn load(path: &Path, limits: &Limits, out: &mut Output) -> Result<Loaded, i32> {
    if program_file::is_program(path) {
        return match program_file::read(path) {
            Ok(program) => Ok(Loaded {
                program,
                sim: SimParams::default(),
                base: DEFAULT_BASE,
                how: "read",
            }),
            Err(message) => {
                out.stderr.push_str(&format!("error: {message}\n"));
                Err(EXIT_USAGE)
            }
        };
    }
    let (_, c) = compile_file(path, limits, out)?;
    Ok(Loaded {
        program: c.program,
        sim: c.sim,
        base: c.base,
        how: "compiled",
    })
}

pub fn run(path: &Path, options: &RunOptions, limits: &Limits, out: &mut Output) -> i32 {
    let loaded = match load(path, limits, out) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let program = &loaded.program;
    let summary = Summary::of(program);
    let base = options.base.unwrap_or(loaded.base);
    let report = match execute(program, loaded.sim, base, options) {
        Ok(r) => r,
        Err(message) => {
            out.stderr.push_str(&format!("error: {message}\n"));
            return EXIT_USAGE;
        }
    };
    let plot_files = if options.no_plots {
        Ok(Vec::new())
    } else {
        write_plots(path, program, &report, options)
    };
    if options.json {
        let files: Vec<String> = plot_files
            .as_ref()
            .map(|f| f.iter().map(|p| p.display().to_string()).collect())
            .unwrap_or_default();
        let mut execution = serde_json::to_value(&report).unwrap_or_default();
        if let Some(map) = execution.as_object_mut() {
            map.remove("traces"); // per-cycle traces belong in the plots, not the summary
        }
        let json =
            serde_json::json!({ "summary": summary, "execution": execution, "plots": files });
        out.stdout
            .push_str(&serde_json::to_string_pretty(&json).unwrap_or_default());
        out.stdout.push('\n');
    } else {
        out.stdout
            .push_str(&format!("{}: {}\n", display_name(path), loaded.how));
        out.stdout.push_str(&summary.to_text());
        out.stdout
            .push_str(&execution_text(&report, options.target));
        if let Ok(files) = &plot_files
            && let Some(first) = files.first()
        {
            let dir = first.parent().unwrap_or(Path::new("."));
            out.stdout.push_str(&format!(
                "plots        {} files in {}\n",
                files.len(),
                dir.display()
            ));
        }
    }
    if let Err(e) = &plot_files {
        out.stderr
            .push_str(&format!("error: the plots could not be written: {e}\n"));
    }
    match (report.completed(), plot_files.is_ok()) {
        (false, _) => EXIT_FAULT,
        (true, false) => EXIT_USAGE,
        (true, true) => 0,
    }
}

fn execute(
    program: &PulseProgram,
    sim: SimParams,
    base: u16,
    options: &RunOptions,
) -> Result<ExecutionReport, String> {
    let progress = Arc::new(AtomicU64::new(0));
    let _bar = progress::Bar::start(
        program.cycles(),
        program.header.period_s,
        options.target,
        progress.clone(),
    );
    let stop = StopRequest::new();
    let press = stop.clone();
    // Ctrl-C holds the motion (a controlled stop along the path), a second
    // one stops at once; either leaves the card safe. A second handler cannot
    // be installed (embedding), which is not an error.
    let _ = ctrlc::set_handler(move || press.press());
    match options.target {
        Target::Sim => {
            let opts = ExecOptions {
                stop: Some(stop),
                progress: Some(progress),
                position_tolerance: Some(options.position_tolerance),
                trace_buckets: Some(plots::PLOT_BUCKETS),
                ..ExecOptions::default()
            };
            exec::simulate(program, sim, &opts).map_err(|e| e.to_string())
        }
        Target::Pcl832 => {
            let opts = ExecOptions {
                pacing: Pacing::RealTime,
                stop: Some(stop),
                progress: Some(progress),
                position_tolerance: Some(options.position_tolerance),
                trace_buckets: Some(plots::PLOT_BUCKETS),
                realtime: options.realtime.options(),
                clock_tolerance_ppm: options.card.clock_tolerance,
                ..ExecOptions::default()
            };
            let config = options.card.config(base);
            exec::run_on_pcl832(program, config, &opts).map_err(|e| e.to_string())
        }
    }
}

fn execution_text(report: &ExecutionReport, target: Target) -> String {
    let mut s = String::new();
    let on = match target {
        Target::Sim => "the simulator",
        Target::Pcl832 => "the PCL-832",
    };
    s.push_str(&format!(
        "executed     on {on}: {} of {} cycles, {:.3} s, then {} settling cycles\n",
        report.cycles_run.min(report.program_cycles),
        report.program_cycles,
        report.executed_time_s,
        report.settle_cycles_run
    ));
    for a in &report.axes {
        s.push_str(&format!(
            "axis {} (joint {})  following error max {} pulses, RMS {:.1}, after settling {}\n",
            a.axis, a.joint, a.max_abs_error, a.rms_error, a.final_error
        ));
    }
    if target == Target::Pcl832 {
        s.push_str(&super::timing_text::lateness_text(&report.lateness));
    }
    if let Some(h) = &report.hold {
        s.push_str(&format!("held         {}\n", hold_text(h)));
    }
    for f in &report.faults {
        s.push_str(&format!("fault        {f}\n"));
    }
    s.push_str(&format!("result       {}\n", report.summary()));
    s
}

/// Where a feed hold began and where the arm stopped, for the summary.
pub(crate) fn hold_text(h: &exec::HoldReport) -> String {
    let at = h
        .end_q
        .map(|q| {
            format!(
                ", stopped at θ = ({:.3}°, {:.3}°, {:.3}°)",
                q[0].to_degrees(),
                q[1].to_degrees(),
                q[2].to_degrees()
            )
        })
        .unwrap_or_default();
    format!(
        "controlled stop from program cycle {} in {} cycles{at}",
        h.from_cycle, h.cycles
    )
}

/// Draws the plots into a staging folder beside the plot folder and moves
/// them in only when all are written: a failure leaves no half-written file.
fn write_plots(
    script: &Path,
    program: &PulseProgram,
    report: &ExecutionReport,
    options: &RunOptions,
) -> Result<Vec<PathBuf>, String> {
    let dir = options
        .plots
        .clone()
        .unwrap_or_else(|| default_plot_dir(script));
    let title = script
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let trace = RunTrace::of(&report.traces);
    let staging = files::Staging::beside(&dir)
        .map_err(|e| format!("cannot write plots beside {}: {e}", dir.display()))?;
    let opts = PlotOptions {
        dir: staging.path.clone(),
        png: options.png,
        title,
    };
    let mut drawn =
        plots::write_plots(program, &trace, &opts).map_err(|e: plots::PlotError| e.to_string())?;
    if options.target == Target::Pcl832 {
        let file = staging.path.join("latency.svg");
        plots::latency::write(&report.lateness, &file).map_err(|e| e.to_string())?;
        drawn.push(file);
    }
    staging
        .publish(&drawn, &dir)
        .map_err(|e| format!("cannot write plots to {}: {e}", dir.display()))
}

/// `examples/fig3.pmo` → `examples/fig3-plots/`; standard input → `stdin-plots/`.
fn default_plot_dir(script: &Path) -> PathBuf {
    if script.as_os_str() == "-" {
        return PathBuf::from("stdin-plots");
    }
    let stem = script
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "pmo".into());
    script.with_file_name(format!("{stem}-plots"))
}
