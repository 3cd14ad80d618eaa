//! A live session: the script session of `pmo run` with a card attached,
//! every statement's motion executed as soon as it compiled.
//!
//! The REPL and embedders that drive the arm statement by statement use this.
//! It is the same [`Session`] (language, sandbox, motion compiler) and the
//! same [`Executor`] as `pmo run`; what it adds is
//! that the card stays between statements (gains, error counters, the
//! simulated arm where it stopped) and that the compiler is kept where the
//! arm really stopped: a held or faulted move is cut to the cycles sent.

mod card;
mod reply;

pub use card::{CardStatus, LiveCard};
pub use reply::{MotionReply, Reply, ReplyStatus};

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::AtomicU64;

use pmo_lang::Diagnostic;
use pmo_stdlib::program::PulseProgram;

use crate::engine::{Limits, PmoEngine};
use crate::exec::{
    DEFAULT_POSITION_TOLERANCE, ExecOptions, ExecutionReport, Executor, Outcome, Pacing,
    StopRequest,
};
use crate::session::Session;
use crate::sim::{SimCard, SimParams};

/// Where a live session's motions run.
#[derive(Debug, Clone, PartialEq)]
pub enum LiveTarget {
    /// The simulator of card, servos and arm.
    Sim,
    /// The real PCL-832, in real time, reached and paced as `pmo run
    /// --card pcl832` does it.
    Pcl832(RealCard),
}

/// How a live session reaches the real card and runs its cycle loop: the
/// same choices as `pmo run --card pcl832` (docs/hardware.md).
#[derive(Debug, Clone, PartialEq)]
pub struct RealCard {
    /// The card's I/O base address, or `None` for the script's `base`
    /// (0x240 by default).
    pub base: Option<u16>,
    /// Port access and cycle source; its own `base` is replaced by the above.
    pub driver: crate::driver::Pcl832Config,
    /// Scheduling, memory locking and pinning of the cycle loop's thread.
    pub realtime: crate::exec::RealtimeOptions,
    /// On the PC clock: the drift assumed against the card's crystal, ppm.
    pub clock_tolerance_ppm: f64,
}

impl Default for RealCard {
    fn default() -> Self {
        let exec = ExecOptions::default();
        RealCard {
            base: None,
            driver: crate::driver::Pcl832Config::default(),
            realtime: exec.realtime,
            clock_tolerance_ppm: exec.clock_tolerance_ppm,
        }
    }
}

/// How a live session runs.
#[derive(Debug, Clone)]
pub struct LiveOptions {
    /// The simulator or the real card.
    pub target: LiveTarget,
    /// The sandbox limits of every statement.
    pub limits: Limits,
    /// Pulses an axis may end from its target after settling; more is a fault.
    pub position_tolerance: u32,
    /// Zero-pulse cycles after each statement's motion, to let the servo settle.
    pub settle_cycles: u32,
    /// Record per-cycle traces (for `:plot`).
    pub record_traces: bool,
}

impl Default for LiveOptions {
    fn default() -> Self {
        LiveOptions {
            target: LiveTarget::Sim,
            limits: Limits::default(),
            position_tolerance: DEFAULT_POSITION_TOLERANCE,
            settle_cycles: ExecOptions::default().settle_cycles,
            record_traces: true,
        }
    }
}

/// Opens the card for the first motion: the program's header says how it is
/// wired, the simulator parameters and base address come from the script.
pub type CardFactory =
    Box<dyn Fn(&PulseProgram, &SimParams, u16) -> Result<Box<dyn LiveCard>, String> + Send>;

/// The motion of the last statement that moved, for `:plot` and `:program`.
#[derive(Debug, Clone)]
pub struct LastMotion {
    /// Its cycles in the session's program.
    pub range: std::ops::Range<u64>,
    /// How the card ran them.
    pub report: ExecutionReport,
}

/// A script session with a card: see the module documentation.
pub struct Live {
    engine: PmoEngine,
    options: LiveOptions,
    session: Session,
    open_card: CardFactory,
    card: Option<Box<dyn LiveCard>>,
    /// Program cycles sent to the card so far.
    executed: u64,
    last: Option<LastMotion>,
    stop: StopRequest,
    progress: Arc<AtomicU64>,
    /// A motion stopped on a fault in this session (the piped protocol's exit code).
    faulted: bool,
}

impl Live {
    /// A live session on `options.target`.
    pub fn new(options: LiveOptions) -> Self {
        let open_card: CardFactory = match options.target.clone() {
            LiveTarget::Sim => Box::new(|program, params, _| {
                let card = SimCard::for_program(program, params.clone());
                Ok(Box::new(Executor::new(card)) as Box<dyn LiveCard>)
            }),
            LiveTarget::Pcl832(real) => Box::new(move |_, _, script_base| {
                let config = crate::driver::Pcl832Config {
                    base: real.base.unwrap_or(script_base),
                    ..real.driver
                };
                let card = crate::driver::Pcl832::open(config).map_err(|e| e.to_string())?;
                Ok(Box::new(Executor::new(card)) as Box<dyn LiveCard>)
            }),
        };
        Self::with_card(options, open_card)
    }

    /// A live session on a card of the caller's (an emulator in tests, a host's own card).
    pub fn with_card(options: LiveOptions, open_card: CardFactory) -> Self {
        let mut engine = PmoEngine::new();
        engine.limits = options.limits;
        Live {
            session: Session::new(&engine),
            engine,
            options,
            open_card,
            card: None,
            executed: 0,
            last: None,
            stop: StopRequest::new(),
            progress: Arc::new(AtomicU64::new(0)),
            faulted: false,
        }
    }

    /// Pressed from Ctrl-C (or a host): holds the running motion, then stops it at once.
    pub fn stop_request(&self) -> StopRequest {
        self.stop.clone()
    }

    /// Cycles run of the motion in progress (for a progress display).
    pub fn progress(&self) -> Arc<AtomicU64> {
        self.progress.clone()
    }

    /// The script session underneath (names, transcript, program so far).
    pub fn session(&self) -> &Session {
        &self.session
    }

    /// Everything submitted so far: the text every reply's diagnostics point into.
    pub fn transcript(&self) -> &str {
        self.session.transcript()
    }

    /// Whether a motion stopped on a fault in this session.
    pub fn faulted(&self) -> bool {
        self.faulted
    }

    /// The last statement's motion, if one moved.
    pub fn last_motion(&self) -> Option<&LastMotion> {
        self.last.as_ref()
    }

    /// Runs one statement (or a whole file's text) and executes what it moved.
    ///
    /// The card (the simulator by default) is opened at the first motion
    /// and kept: the next statement's cycles start where this one's arm stopped.
    ///
    /// ```rust
    /// use pmo_runtime::live::{Live, LiveOptions, ReplyStatus};
    ///
    /// let mut live = Live::new(LiveOptions::default());
    /// let reply = live.submit("goto (300 mm, 300 mm);");
    /// assert_eq!(reply.status, ReplyStatus::Ok, "{}", reply.headline);
    /// assert!(reply.motion.unwrap().cycles > 0);
    ///
    /// let reply = live.submit("goto (nope, 300 mm);");
    /// assert_eq!(reply.status, ReplyStatus::Error);
    /// ```
    pub fn submit(&mut self, text: &str) -> Reply {
        self.stop.clear();
        let out = match self.session.run(text) {
            Ok(out) => out,
            Err(failure) => return Reply::error(failure.diagnostics, failure.printed),
        };
        let value = reply::value_text(&out.value);
        let reply = match self.execute_new_cycles() {
            Ok(None) => Reply::ok(value, out.warnings),
            Ok(Some(motion)) => Reply::motion(motion, out.warnings),
            Err(message) => {
                let d = Diagnostic::new(&pmo_lang::codes::CARD_NOT_CHECKED, out.entry, &[&message]);
                Reply::error(vec![d], Vec::new())
            }
        };
        reply.with_printed(out.printed)
    }

    /// Sends the cycles the last statement added to the card; cuts the
    /// program where a hold or a fault stopped the arm.
    fn execute_new_cycles(&mut self) -> Result<Option<MotionReply>, String> {
        let state = self.session.state().clone();
        let mut s = state.lock();
        let (sim, base) = (s.sim.clone(), s.base);
        let Some(compiler) = s.compiler.as_mut() else {
            return Ok(None);
        };
        let end = compiler.program().cycles();
        if end <= self.executed {
            return Ok(None);
        }
        let range = self.executed..end;
        if self.card.is_none() {
            self.card = Some((self.open_card)(compiler.program(), &sim, base)?);
        }
        let card = self.card.as_mut().expect("just opened");
        self.progress.store(0, std::sync::atomic::Ordering::Relaxed);
        let (pacing, realtime, clock_tolerance_ppm) = match &self.options.target {
            LiveTarget::Sim => {
                let d = ExecOptions::default();
                (Pacing::Fast, d.realtime, d.clock_tolerance_ppm)
            }
            LiveTarget::Pcl832(real) => (
                Pacing::RealTime,
                real.realtime.clone(),
                real.clock_tolerance_ppm,
            ),
        };
        let options = ExecOptions {
            pacing,
            realtime,
            clock_tolerance_ppm,
            settle_cycles: self.options.settle_cycles,
            position_tolerance: Some(self.options.position_tolerance),
            record_traces: self.options.record_traces,
            stop: Some(self.stop.clone()),
            progress: Some(self.progress.clone()),
            ..ExecOptions::default()
        };
        let report = match card.run(compiler.program(), range.clone(), &options) {
            Ok(r) => r,
            Err(e) => {
                // Nothing was sent: the statement's moves go.
                compiler.cut(range.start, &[]);
                return Err(e.to_string());
            }
        };
        match report.outcome {
            Outcome::Held => {
                if let Some(h) = &report.hold {
                    let from = h.from_cycle;
                    let tail: Vec<_> = h.pulses.iter().copied().zip(h.q.iter().copied()).collect();
                    compiler.cut(from, &tail);
                }
            }
            Outcome::Stopped => {
                compiler.cut(range.start + report.cycles_run, &[]);
                self.faulted = true;
            }
            Outcome::OffTarget => self.faulted = true,
            Outcome::Completed => {}
        }
        self.executed = compiler.program().cycles();
        let range = range.start..self.executed;
        let motion = MotionReply::of(&report, compiler.program(), range.clone());
        self.last = Some(LastMotion { range, report });
        Ok(Some(motion))
    }

    /// Runs a file's text, keeping its definitions (`:load`, `pmo repl FILE`).
    pub fn load(&mut self, path: &Path) -> Result<Reply, String> {
        let text =
            std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Ok(self.submit(&String::from_utf8_lossy(&text)))
    }

    /// The whole program so far (every statement's motion).
    pub fn program(&self) -> Option<PulseProgram> {
        let s = self.session.state().lock();
        s.compiler.as_ref().map(|c| c.program().clone())
    }

    /// The program of the last statement that moved.
    pub fn last_program(&self) -> Option<PulseProgram> {
        let last = self.last.as_ref()?;
        let s = self.session.state().lock();
        Some(s.compiler.as_ref()?.program().slice(last.range.clone()))
    }

    /// Writes the plots of the last motion into `dir`, as `pmo run` does.
    pub fn write_plots(&self, dir: &Path) -> Result<Vec<PathBuf>, String> {
        let (Some(last), Some(program)) = (&self.last, self.last_program()) else {
            return Err("nothing has moved yet".into());
        };
        let trace = crate::plots::RunTrace::of(&last.report.traces);
        let opts = crate::plots::PlotOptions {
            dir: dir.to_path_buf(),
            png: false,
            title: "pmo repl: last motion".into(),
        };
        crate::plots::write_plots(&program, &trace, &opts).map_err(|e| e.to_string())
    }

    /// Where the robot and the card are (`:status`).
    pub fn status(&mut self) -> status::Status {
        let state = self.session.state().clone();
        let s = state.lock();
        let axes: Vec<u8> = s.card.axes.iter().map(|a| a.axis).collect();
        let card = self.card.as_mut().map(|c| c.status(&axes));
        status::Status::of(&s, card, self.executed)
    }

    /// The settings in force (`:card`).
    pub fn settings(&self) -> status::Settings {
        status::Settings::of(&self.session.state().lock())
    }

    /// Starts over: card safe and closed, a new session (`:reset`).
    pub fn reset(&mut self) {
        if let Some(mut card) = self.card.take() {
            card.make_safe();
        }
        self.session = Session::new(&self.engine);
        self.executed = 0;
        self.last = None;
        self.faulted = false;
    }
}

impl Drop for Live {
    /// Whatever happened, the card is left with zero pulses and reset.
    fn drop(&mut self) {
        if let Some(card) = self.card.as_mut() {
            card.make_safe();
        }
    }
}

pub mod status;
