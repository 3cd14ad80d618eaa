//! The `pmo` command: `check`, `compile`, `run`, `repl`, `latency`.
//!
//! Exit codes: 0 ok, 1 the script has errors, 2 usage error, unreadable
//! input or unwritable output, 3 (run, repl) an execution stopped on a fault.
//! A script named `-` is read from standard input.

mod card_args;
mod check;
mod compile;
mod files;
mod generate;
mod latency;
mod program_file;
mod progress;
mod run;
mod timing_text;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};
use pmo_lang::Diagnostic;

use crate::engine::Limits;

/// Exit code: the script has errors.
pub const EXIT_SCRIPT: i32 = 1;
/// Exit code: bad usage or an unreadable file.
pub const EXIT_USAGE: i32 = 2;

#[derive(Parser, Debug)]
#[command(
    name = "pmo",
    version,
    about = "pmo: a motion language for the PUMA 560 on a PCL-832 DDA card"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
    #[command(flatten)]
    pub sandbox: Sandbox,
}

/// The script's budget (0: no limit), for every command.
#[derive(clap::Args, Debug, Clone)]
pub struct Sandbox {
    /// Operations the script may run, closures and callbacks included.
    #[arg(long, global = true, value_name = "N", default_value_t = Limits::default().max_operations)]
    pub max_operations: u64,
    /// Seconds the script may run (wall clock).
    #[arg(long, global = true, value_name = "SECONDS", default_value = "10", value_parser = parse_seconds)]
    pub timeout: f64,
    /// Megabytes of memory the script may hold.
    #[arg(long, global = true, value_name = "MB", default_value_t = Limits::default().max_memory >> 20)]
    pub max_memory: usize,
}

impl Sandbox {
    pub fn limits(&self) -> Limits {
        Limits {
            max_operations: self.max_operations,
            timeout: (self.timeout > 0.0).then(|| std::time::Duration::from_secs_f64(self.timeout)),
            max_memory: self.max_memory.saturating_mul(1 << 20),
            ..Limits::default()
        }
    }
}

/// A time limit in seconds: finite and not negative.
fn parse_seconds(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(s) if s.is_finite() && (0.0..=1e9).contains(&s) => Ok(s),
        _ => Err(format!(
            "`{text}` is not a number of seconds from 0 to 1e9 (0: no limit)"
        )),
    }
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check a script: translate, plan every move, report errors; write nothing.
    Check {
        file: PathBuf,
        /// Diagnostics as a JSON array (for editors and CI).
        #[arg(long)]
        json: bool,
    },
    /// Compile a script into a DDA pulse program.
    Compile {
        file: PathBuf,
        /// Output file (default: standard output).
        #[arg(short, long)]
        output: Option<PathBuf>,
        #[arg(long, value_enum, default_value_t = Format::Json)]
        format: Format,
        /// Also write the planned state (time, θ1–θ3, arc length) of every
        /// cycle: most of a long program's size. Without it, a reader
        /// rebuilds the planned angles from the pulses.
        #[arg(long)]
        trajectory: bool,
    },
    /// Compile a script, execute it (simulator by default), report and plot.
    /// FILE may also be a program `pmo compile` wrote (JSON named `*.json`,
    /// or binary): it runs as compiled, on the simulator's defaults.
    ///
    /// Exit code 3: the program compiled but its execution stopped on a fault.
    Run {
        file: PathBuf,
        /// Where to execute.
        #[arg(long, value_enum, default_value_t = run::Target::Sim)]
        card: run::Target,
        /// I/O base address of the real card (hexadecimal with 0x); default:
        /// the script's `base` (0x240 if it sets none).
        #[arg(long, value_parser = parse_port)]
        base: Option<u16>,
        /// Folder for the plots (default: `<script>-plots/` next to the script).
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Do not write plots.
        #[arg(long)]
        no_plots: bool,
        /// Pulses an axis may end from its target after the settling cycles
        /// (0–2047); farther is a fault, exit 3.
        #[arg(long, value_name = "PULSES", default_value_t = crate::exec::DEFAULT_POSITION_TOLERANCE,
              value_parser = clap::value_parser!(u32).range(0..=2047))]
        position_tolerance: u32,
        /// Also write PNG files beside the SVG plots.
        #[arg(long)]
        png: bool,
        /// Print the summary and the execution report as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        realtime: card_args::RealtimeArgs,
        #[command(flatten)]
        card_args: card_args::CardArgs,
    },
    /// Run the executor's real-time loop against the emulated card and tell whether this PC
    /// can drive the PCL-832 at a DDA cycle with margin (like LinuxCNC's latency test).
    ///
    /// Exit code 3: it cannot (a missed cycle, or a worst cycle over half its budget).
    Latency(latency::LatencyArgs),
    /// The interactive REPL at the robot (simulator by default); each
    /// statement runs at once. With standard input not a terminal (or
    /// `--json`), the protocol for other programs: one answer per entry.
    ///
    /// Exit code 3: a motion stopped on a fault.
    Repl {
        /// Run first, keeping its definitions.
        file: Option<PathBuf>,
        /// Where motions run.
        #[arg(long, value_enum, default_value_t = run::Target::Sim)]
        card: run::Target,
        /// I/O base address of the real card (hexadecimal with 0x); default:
        /// the script's `base` (0x240 if it sets none).
        #[arg(long, value_parser = parse_port)]
        base: Option<u16>,
        /// One JSON object per answer, one per line.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        realtime: card_args::RealtimeArgs,
        #[command(flatten)]
        card_args: card_args::CardArgs,
    },
    /// Print a completion script for a shell, e.g.
    /// `pmo completions bash > /etc/bash_completion.d/pmo`.
    Completions {
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
    /// Print the man page (roff), e.g. `pmo man > ~/.local/share/man/man1/pmo.1`.
    Man,
    /// Serve the Language Server Protocol on stdin/stdout, for editors:
    /// diagnostics as you type (the same as `pmo check`), hover, completion,
    /// symbols, go to definition. See docs/editors.md.
    Lsp {
        /// Accepted for clients that pass it; stdio is the only transport.
        #[arg(long)]
        stdio: bool,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// The summary and the program (read back by `pmo run`).
    Json,
    /// One row per cycle: pulses and planned angles (not read back).
    Csv,
    /// The program in pmo's little-endian layout (docs/program-format.md),
    /// for long programs (read back by `pmo run`).
    Binary,
}

/// Where the command's text goes: captured in tests, the terminal otherwise.
#[derive(Debug, Default)]
pub struct Output {
    pub stdout: String,
    pub stderr: String,
    /// Colour in rendered diagnostics.
    pub color: bool,
    /// Results of any size ([`Output::stream_stdout`]) go straight to the
    /// process's standard output (the `pmo` process), not into `stdout`.
    pub direct: bool,
}

impl Output {
    /// Streams a result that may be large (a long program) to standard
    /// output through a buffer, or into `stdout` when captured (lossily if
    /// not UTF-8).
    pub(crate) fn stream_stdout(
        &mut self,
        write: impl FnOnce(&mut dyn std::io::Write) -> std::io::Result<()>,
    ) -> std::io::Result<()> {
        use std::io::Write as _;
        if self.direct {
            let mut w = std::io::BufWriter::with_capacity(1 << 16, std::io::stdout().lock());
            write(&mut w)?;
            return w.flush();
        }
        let mut bytes = Vec::new();
        write(&mut bytes)?;
        self.stdout.push_str(&String::from_utf8_lossy(&bytes));
        Ok(())
    }
}

/// Runs the command line `args` (program name first); returns the exit code.
pub fn main_with(args: Vec<std::ffi::OsString>, out: &mut Output) -> i32 {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let code = if e.use_stderr() { EXIT_USAGE } else { 0 };
            let text = e.render().to_string();
            if e.use_stderr() {
                out.stderr.push_str(&text);
            } else {
                out.stdout.push_str(&text);
            }
            return code;
        }
    };
    let limits = cli.sandbox.limits();
    match cli.command {
        Command::Check { file, json } => check::run(&file, json, &limits, out),
        Command::Compile {
            file,
            output,
            format,
            trajectory,
        } => {
            let flags = compile::CompileFlags { format, trajectory };
            compile::run(&file, output.as_deref(), flags, &limits, out)
        }
        Command::Run {
            file,
            card,
            base,
            plots,
            no_plots,
            position_tolerance,
            png,
            json,
            realtime,
            card_args,
        } => {
            let options = run::RunOptions {
                target: card,
                base,
                plots,
                no_plots,
                position_tolerance,
                png,
                json,
                realtime,
                card: card_args,
            };
            run::run(&file, &options, &limits, out)
        }
        Command::Latency(args) => latency::run(&args, out),
        Command::Completions { shell } => generate::completions(shell, out),
        Command::Man => generate::man_page(out),
        // The REPL and the language server talk to the terminal or the
        // editor as they go: nothing is captured.
        Command::Lsp { .. } => crate::lsp::serve(
            std::io::BufReader::new(std::io::stdin()),
            std::io::stdout(),
            limits,
        ),
        Command::Repl {
            file,
            card,
            base,
            json,
            realtime,
            card_args,
        } => crate::repl::run(&crate::repl::ReplOptions {
            file,
            target: match card {
                run::Target::Sim => crate::live::LiveTarget::Sim,
                run::Target::Pcl832 => crate::live::LiveTarget::Pcl832(crate::live::RealCard {
                    base,
                    driver: card_args.config(base.unwrap_or(crate::driver::regs::DEFAULT_BASE)),
                    realtime: realtime.options(),
                    clock_tolerance_ppm: card_args.clock_tolerance,
                }),
            },
            limits,
            json,
        }),
    }
}

/// A port address as `0x240` or `576`, one the card can have.
fn parse_port(text: &str) -> Result<u16, String> {
    let parsed = match text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        Some(hex) => u16::from_str_radix(hex, 16),
        None => text.parse(),
    };
    let base = parsed.map_err(|_| format!("`{text}` is not a port address (e.g. 0x240)"))?;
    pmo_stdlib::dda::check_pcl832_base(base)
        .map_err(|range| format!("{base:#x} is not a PCL-832 base address ({range})"))?;
    Ok(base)
}

/// The process entry: real arguments, real terminal.
pub fn main() -> i32 {
    let mut out = Output {
        color: std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
        direct: true,
        ..Default::default()
    };
    let code = main_with(std::env::args_os().collect(), &mut out);
    use std::io::Write as _;
    // Standard output may be a file on a full disk: a failed write is an error.
    let written = std::io::stdout()
        .write_all(out.stdout.as_bytes())
        .and_then(|()| std::io::stdout().flush());
    let _ = std::io::stderr().write_all(out.stderr.as_bytes());
    match written {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            eprintln!("error: cannot write the standard output: {e}");
            EXIT_USAGE
        }
        _ => code,
    }
}

/// The name diagnostics show for a script path (`-` is standard input).
pub(crate) fn display_name(path: &Path) -> String {
    if is_stdin(path) {
        "<stdin>".into()
    } else {
        path.display().to_string()
    }
}

fn is_stdin(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// A script's text; not UTF-8 is read lossily (lang then reports the
/// replacement characters), unreadable is a usage error.
pub(crate) fn read_source(path: &Path, out: &mut Output) -> Option<String> {
    let bytes = if is_stdin(path) {
        let mut b = Vec::new();
        std::io::Read::read_to_end(&mut std::io::stdin(), &mut b).map(|_| b)
    } else {
        std::fs::read(path)
    };
    match bytes {
        Ok(bytes) => Some(String::from_utf8_lossy(&bytes).into_owned()),
        Err(e) => {
            out.stderr
                .push_str(&format!("error: cannot read {}: {e}\n", display_name(path)));
            None
        }
    }
}

pub(crate) fn render(diags: &[Diagnostic], path: &Path, source: &str, out: &mut Output) {
    out.stderr.push_str(&pmo_lang::render::render(
        diags,
        &display_name(path),
        source,
        out.color,
    ));
}

/// Compiles `path`, rendering warnings and errors; `None` when it failed (exit code set).
pub(crate) fn compile_file(
    path: &Path,
    limits: &Limits,
    out: &mut Output,
) -> Result<(String, crate::compile::CompileOutput), i32> {
    let source = read_source(path, out).ok_or(EXIT_USAGE)?;
    let options = crate::compile::CompileOptions {
        source_hash: Some(crate::compile::source_hash(&source)),
        limits: Some(*limits),
        ..Default::default()
    };
    match crate::compile::compile(&source, &options) {
        Ok(c) => {
            show_printed(&c.printed, out);
            render(&c.warnings, path, &source, out);
            Ok((source, c))
        }
        Err(f) => {
            show_printed(&f.printed, out);
            render(&f.diagnostics, path, &source, out);
            Err(EXIT_SCRIPT)
        }
    }
}

/// What the script printed, on stderr before its diagnostics: standard
/// output carries only the command's own result (a program, JSON).
pub(crate) fn show_printed(lines: &[String], out: &mut Output) {
    for line in lines {
        out.stderr.push_str(line);
        out.stderr.push('\n');
    }
}
