//! The `pmo` command: `check`, `compile`, `run`.
//!
//! Exit codes: 0 ok, 1 the script has errors, 2 usage error or unreadable file.

mod check;
mod compile;
mod progress;
mod run;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use clap::{Parser, Subcommand, ValueEnum};
use pmo_lang::Diagnostic;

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
    },
    /// Compile a script, execute it (simulator by default), report and plot.
    ///
    /// Exit code 3: the program compiled but its execution stopped on a fault.
    Run {
        file: PathBuf,
        /// Where to execute.
        #[arg(long, value_enum, default_value_t = run::Target::Sim)]
        card: run::Target,
        /// I/O base address of the real card (hexadecimal with 0x).
        #[arg(long, default_value = "0x240", value_parser = parse_port)]
        base: u16,
        /// Folder for the plots (default: `<script>-plots/` next to the script).
        #[arg(long)]
        plots: Option<PathBuf>,
        /// Do not write plots.
        #[arg(long)]
        no_plots: bool,
        /// Also write PNG files beside the SVG plots.
        #[arg(long)]
        png: bool,
        /// Print the summary and the execution report as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum Format {
    Json,
    Csv,
}

/// Where the command's text goes: captured in tests, the terminal otherwise.
#[derive(Debug, Default)]
pub struct Output {
    pub stdout: String,
    pub stderr: String,
    /// Colour in rendered diagnostics.
    pub color: bool,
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
    match cli.command {
        Command::Check { file, json } => check::run(&file, json, out),
        Command::Compile {
            file,
            output,
            format,
        } => compile::run(&file, output.as_deref(), format, out),
        Command::Run {
            file,
            card,
            base,
            plots,
            no_plots,
            png,
            json,
        } => {
            let options = run::RunOptions {
                target: card,
                base,
                plots,
                no_plots,
                png,
                json,
            };
            run::run(&file, &options, out)
        }
    }
}

/// A port address as `0x240` or `576`.
fn parse_port(text: &str) -> Result<u16, String> {
    let parsed = match text.strip_prefix("0x").or_else(|| text.strip_prefix("0X")) {
        Some(hex) => u16::from_str_radix(hex, 16),
        None => text.parse(),
    };
    parsed.map_err(|_| format!("`{text}` is not a port address (e.g. 0x240)"))
}

/// The process entry: real arguments, real terminal.
pub fn main() -> i32 {
    let mut out = Output {
        color: std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
        ..Default::default()
    };
    let code = main_with(std::env::args_os().collect(), &mut out);
    use std::io::Write as _;
    let _ = std::io::stdout().write_all(out.stdout.as_bytes());
    let _ = std::io::stderr().write_all(out.stderr.as_bytes());
    code
}

/// A script file's text; not UTF-8 is read lossily (lang then reports the
/// replacement characters), unreadable is a usage error.
pub(crate) fn read_source(path: &Path, out: &mut Output) -> Option<String> {
    match std::fs::read(path) {
        Ok(bytes) => Some(String::from_utf8_lossy(&bytes).into_owned()),
        Err(e) => {
            out.stderr
                .push_str(&format!("error: cannot read {}: {e}\n", path.display()));
            None
        }
    }
}

pub(crate) fn render(diags: &[Diagnostic], path: &Path, source: &str, out: &mut Output) {
    out.stderr.push_str(&pmo_lang::render::render(
        diags,
        &path.display().to_string(),
        source,
        out.color,
    ));
}

/// Compiles `path`, rendering warnings and errors; `None` when it failed (exit code set).
pub(crate) fn compile_file(
    path: &Path,
    out: &mut Output,
) -> Result<(String, crate::compile::CompileOutput), i32> {
    let source = read_source(path, out).ok_or(EXIT_USAGE)?;
    let options = crate::compile::CompileOptions {
        source_hash: Some(crate::compile::source_hash(&source)),
        ..Default::default()
    };
    match crate::compile::compile(&source, &options) {
        Ok(c) => {
            render(&c.warnings, path, &source, out);
            Ok((source, c))
        }
        Err(diags) => {
            render(&diags, path, &source, out);
            Err(EXIT_SCRIPT)
        }
    }
}
