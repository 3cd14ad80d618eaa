//! The flags of a real-time run: how the loop's thread is set up, and how the real card is
//! reached and paced (`pmo run --card pcl832`, `pmo latency`).

use clap::Args;

use crate::driver::PortBackend;
use crate::exec::realtime::{DEFAULT_PRIORITY, RealtimeOptions};

/// The real-time setup of the cycle loop.
#[derive(Args, Debug, Clone)]
pub struct RealtimeArgs {
    /// SCHED_FIFO priority of the cycle loop, 1–99; 0 leaves the scheduling policy alone.
    /// Refused (no privilege) is a warning, not a failure.
    #[arg(long, value_name = "PRIORITY", default_value_t = DEFAULT_PRIORITY,
          value_parser = clap::value_parser!(u8).range(0..=99))]
    pub rt_priority: u8,
    /// Pin the cycle loop to this CPU.
    #[arg(long, value_name = "CPU", value_parser = parse_cpu)]
    pub cpu: Option<usize>,
}

impl RealtimeArgs {
    pub fn options(&self) -> RealtimeOptions {
        RealtimeOptions {
            priority: (self.rt_priority > 0).then_some(self.rt_priority),
            cpu: self.cpu,
            lock_memory: true,
        }
    }
}

/// A CPU this machine has.
fn parse_cpu(text: &str) -> Result<usize, String> {
    let cpus = std::thread::available_parallelism().map_or(1, |n| n.get());
    match text.parse::<usize>() {
        Ok(c) if c < cpus => Ok(c),
        _ => Err(format!(
            "`{text}` is not a CPU of this machine (0–{})",
            cpus - 1
        )),
    }
}

/// How the real card is reached and paced.
#[derive(Args, Debug, Clone)]
pub struct CardArgs {
    /// Port access to the real card: `ioperm` (16-bit in/out, needs CAP_SYS_RAWIO) or
    /// `dev-port` (/dev/port, byte by byte).
    #[arg(long, value_name = "BACKEND", value_enum, default_value_t = PortIoArg::Ioperm)]
    pub port_io: PortIoArg,
    /// What tells the end of each DDA cycle: the card's interrupt as a UIO device
    /// (`/dev/uioN`), or `pc-clock` (a fallback, bounded by `--clock-tolerance`).
    #[arg(long, value_name = "SOURCE", default_value = "/dev/uio0", value_parser = parse_cycle_source)]
    pub cycle_source: CycleSourceArg,
    /// With `--cycle-source pc-clock`: the drift assumed between the PC's and the card's
    /// crystals, ppm; the run stops before that much drift could cost a cycle.
    #[arg(long, value_name = "PPM", default_value_t = crate::exec::DEFAULT_CLOCK_TOLERANCE_PPM,
          value_parser = parse_ppm)]
    pub clock_tolerance: f64,
}

/// `--port-io` values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PortIoArg {
    Ioperm,
    DevPort,
}

impl From<PortIoArg> for PortBackend {
    fn from(a: PortIoArg) -> Self {
        match a {
            PortIoArg::Ioperm => PortBackend::Ioperm,
            PortIoArg::DevPort => PortBackend::DevPort,
        }
    }
}

/// `--cycle-source`: `/dev/uio<N>` or the PC clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CycleSourceArg {
    Uio(u8),
    PcClock,
}

fn parse_cycle_source(text: &str) -> Result<CycleSourceArg, String> {
    if text == "pc-clock" {
        return Ok(CycleSourceArg::PcClock);
    }
    text.strip_prefix("/dev/uio")
        .and_then(|n| n.parse::<u8>().ok())
        .map(CycleSourceArg::Uio)
        .ok_or_else(|| format!("`{text}` is neither a UIO device (/dev/uio0) nor `pc-clock`"))
}

fn parse_ppm(text: &str) -> Result<f64, String> {
    match text.parse::<f64>() {
        Ok(p) if p.is_finite() && p > 0.0 && p <= 10_000.0 => Ok(p),
        _ => Err(format!(
            "`{text}` is not a drift in ppm above 0 and at most 10000"
        )),
    }
}

impl CardArgs {
    /// The driver's configuration at `base`.
    pub fn config(&self, base: u16) -> crate::driver::Pcl832Config {
        crate::driver::Pcl832Config {
            base,
            port_io: self.port_io.into(),
            uio: match self.cycle_source {
                CycleSourceArg::Uio(n) => Some(n),
                CycleSourceArg::PcClock => None,
            },
            ..crate::driver::Pcl832Config::default()
        }
    }
}
