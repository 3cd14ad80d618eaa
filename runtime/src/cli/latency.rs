//! `pmo latency`: the executor's loop against the emulated card, the lateness and slack
//! histograms, and a verdict on whether this PC can drive the card at that DDA cycle.

use std::path::PathBuf;

use clap::Args;

use super::card_args::RealtimeArgs;
use super::run::EXIT_FAULT;
use super::timing_text::{duration_text, lateness_text};
use super::{EXIT_USAGE, Output};
use crate::latency::{self, LatencySource, LatencyTest, Verdict};

/// `pmo latency`'s flags.
#[derive(Args, Debug, Clone)]
pub struct LatencyArgs {
    /// The DDA period to test, e.g. `15ms`, `2.5ms`, `0.015s` (a bare number is ms); the card
    /// runs the nearest multiple of its 0.511875 ms tick.
    #[arg(long, value_name = "T", default_value = "15ms", value_parser = parse_period)]
    pub dda: f64,
    /// How long to run, e.g. `60`, `60s`, `10min`.
    #[arg(long, value_name = "S", default_value = "10s", value_parser = parse_duration)]
    pub duration: f64,
    /// What paces the emulated card: its own interrupt (read as the real card's UIO device
    /// is) or the PC clock (the fallback).
    #[arg(long, value_enum, default_value_t = SourceArg::Interrupt)]
    pub source: SourceArg,
    #[command(flatten)]
    pub realtime: RealtimeArgs,
    /// Print the result as JSON.
    #[arg(long)]
    pub json: bool,
    /// Also draw the histograms into this SVG file.
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
}

/// `--source` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum SourceArg {
    Interrupt,
    PcClock,
}

/// Runs the test; exit 0 when the PC can drive the card, 3 when it cannot.
pub fn run(args: &LatencyArgs, out: &mut Output) -> i32 {
    let test = LatencyTest {
        period_s: args.dda,
        duration_s: args.duration,
        source: match args.source {
            SourceArg::Interrupt => LatencySource::Interrupt,
            SourceArg::PcClock => LatencySource::PcClock,
        },
        realtime: args.realtime.options(),
    };
    let result = match latency::run(&test) {
        Ok(r) => r,
        Err(e) => {
            out.stderr.push_str(&format!("error: {e}\n"));
            return EXIT_USAGE;
        }
    };
    if let Some(path) = &args.plot
        && let Err(e) = crate::plots::latency::write(&result.execution.lateness, path)
    {
        out.stderr
            .push_str(&format!("error: cannot draw {}: {e}\n", path.display()));
        return EXIT_USAGE;
    }
    if args.json {
        let mut json = serde_json::to_value(&result).unwrap_or_default();
        if let Some(execution) = json.get_mut("execution").and_then(|e| e.as_object_mut()) {
            execution.remove("traces");
        }
        out.stdout
            .push_str(&serde_json::to_string_pretty(&json).unwrap_or_default());
        out.stdout.push('\n');
    } else {
        let source = match test.source {
            LatencySource::Interrupt => "its interrupt",
            LatencySource::PcClock => "the PC clock",
        };
        out.stdout.push_str(&format!(
            "pmo latency  {} cycles of {} (DDA word {}) on the emulated PCL-832, paced by {source}\n",
            result.execution.cycles_run,
            duration_text(result.period_s),
            result.divisor
        ));
        out.stdout
            .push_str(&lateness_text(&result.execution.lateness));
        for f in &result.execution.faults {
            out.stdout.push_str(&format!("fault        {f}\n"));
        }
        let used = format!(
            "the worst cycle had its next load done {} after the boundary, {:.1} % of the {} a load may take",
            duration_text(result.worst_used_s),
            100.0 * result.worst_used_s / result.budget_s,
            duration_text(result.budget_s)
        );
        let verdict = match result.verdict {
            Verdict::WithMargin => format!("yes, with margin: {used}"),
            Verdict::Marginal => format!(
                "marginal: {used}; every cycle was in time, but isolate a CPU or use a real-time kernel before trusting it"
            ),
            Verdict::No => format!(
                "no: {used}{}; not at this DDA cycle on this machine as it is",
                if result.execution.lateness.late_count > 0 {
                    ", and cycles were missed"
                } else {
                    ""
                }
            ),
        };
        out.stdout.push_str(&format!("verdict      {verdict}\n"));
    }
    if result.verdict == Verdict::No {
        EXIT_FAULT
    } else {
        0
    }
}

/// `15ms`, `15 ms`, `0.015s`, `15` (ms) → seconds.
fn parse_period(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(n) = t.strip_suffix("ms") {
        (n, 1e-3)
    } else if let Some(n) = t.strip_suffix('s') {
        (n, 1.0)
    } else {
        (t, 1e-3)
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v * scale),
        _ => Err(format!("`{text}` is not a DDA period (e.g. 15ms, 0.015s)")),
    }
}

/// `60`, `60s`, `10min`, `1h` → seconds, at most a day.
fn parse_duration(text: &str) -> Result<f64, String> {
    let t = text.trim();
    let (number, scale) = if let Some(n) = t.strip_suffix("min") {
        (n, 60.0)
    } else if let Some(n) = t.strip_suffix('h') {
        (n, 3600.0)
    } else if let Some(n) = t.strip_suffix('s') {
        (n, 1.0)
    } else {
        (t, 1.0)
    };
    match number.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 && v * scale <= 86_400.0 => Ok(v * scale),
        _ => Err(format!(
            "`{text}` is not a duration up to a day (e.g. 60, 60s, 10min)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn periods_and_durations_parse_or_say_why() {
        assert_eq!(parse_period("15ms"), Ok(0.015));
        assert_eq!(parse_period("15 ms"), Ok(0.015));
        assert_eq!(parse_period("0.5s"), Ok(0.5));
        assert_eq!(parse_period("15"), Ok(0.015));
        assert!(
            parse_period("-1ms")
                .unwrap_err()
                .contains("not a DDA period")
        );
        assert!(parse_period("fast").is_err());
        assert_eq!(parse_duration("10min"), Ok(600.0));
        assert_eq!(parse_duration("2"), Ok(2.0));
        assert!(parse_duration("0").is_err());
        assert!(parse_duration("2d").is_err());
        assert!(parse_duration("1e9").is_err());
    }
}
