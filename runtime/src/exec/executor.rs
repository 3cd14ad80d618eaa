//! The cycle loop, on a card the executor keeps between runs.

use std::ops::Range;
use std::sync::Arc;
use std::sync::atomic::Ordering;
use std::time::Instant;

use pmo_stdlib::hold;
use pmo_stdlib::program::{PulseProgram, PulseTriple, Setting};

use super::feed::{Feed, Phase};
use super::report::{AxisReport, ExecutionReport, Fault, FaultKind, HoldReport, Outcome};
use super::timing::CycleTiming;
use super::trace_record::TraceRecorder;
use super::{ExecError, ExecOptions, Pacing, StopLevel, realtime};
use crate::card::{AXES, Card, CardError};

/// What the executor tells an observer after each cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleInfo {
    /// Cycles run so far in this run, this one included.
    pub index: u64,
    /// The program cycle that ran (`None` in a hold or while settling).
    pub program_cycle: Option<u64>,
    /// The pulses the cycle sent, per card axis.
    pub pulses: PulseTriple,
    /// The error counters at its end, per card axis.
    pub error: [i32; AXES],
    /// A feed hold is running.
    pub holding: bool,
}

/// What an observer asks after a cycle.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleControl {
    /// Go on with the next cycle.
    Continue,
    /// A controlled stop along the path (feed hold).
    Hold,
    /// Stop at once.
    Stop,
}

/// A host's per-cycle callback.
#[derive(Clone)]
pub struct CycleObserver(pub Arc<dyn Fn(&CycleInfo) -> CycleControl + Send + Sync>);

impl std::fmt::Debug for CycleObserver {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("CycleObserver")
    }
}

/// A card and what the executor has written to it.
pub struct Executor<C: Card> {
    card: C,
    /// Gains and DDA word on the card, once configured.
    gains: [Option<u8>; AXES],
    divisor: Option<u16>,
    /// The card axes the last program used.
    axes: Vec<u8>,
    /// Zero pulses are loaded and nothing is latched: the DDA is stopped.
    parked: bool,
}

/// Running statistics of the error counters.
#[derive(Default)]
struct Stats {
    max: [u32; AXES],
    sum_sq: [f64; AXES],
    n: u64,
    last: [i32; AXES],
}

impl<C: Card> Executor<C> {
    /// An executor over `card`, nothing configured yet.
    pub fn new(card: C) -> Self {
        Executor {
            card,
            gains: [None; AXES],
            divisor: None,
            axes: Vec::new(),
            parked: false,
        }
    }

    /// The card.
    pub fn card(&self) -> &C {
        &self.card
    }

    /// The card, mutably (a test's emulator, a host's own state).
    pub fn card_mut(&mut self) -> &mut C {
        &mut self.card
    }

    /// Whether [`Executor::configure`] has run since the last reset.
    pub fn configured(&self) -> bool {
        self.divisor.is_some()
    }

    /// Resets the card and writes the gains and DDA word in force at `cycle`.
    pub fn configure(&mut self, program: &PulseProgram, cycle: u64) -> Result<(), ExecError> {
        self.axes = program.header.axes.iter().map(|a| a.axis).collect();
        self.card.reset()?;
        self.gains = [None; AXES];
        self.divisor = None;
        self.apply_settings(program, cycle)?;
        Ok(())
    }

    /// Zero pulses (unless parked so already) and a reset (DDA stopped);
    /// true when both went through.
    pub fn make_safe(&mut self) -> bool {
        let mut safe = true;
        if !self.parked {
            safe &= self.park();
        }
        safe &= self.card.reset().is_ok();
        self.parked = false;
        self.gains = [None; AXES];
        self.divisor = None;
        safe
    }

    /// Zero pulses on every axis in use; nothing latched, so the DDA stops
    /// after the running cycle (or is stopped already).
    fn park(&mut self) -> bool {
        let axes = std::mem::take(&mut self.axes);
        self.parked = axes.iter().all(|&a| self.card.load_pulses(a, 0).is_ok());
        self.axes = axes;
        self.parked
    }

    /// Writes the gains and DDA word in force at `cycle` where they differ from the card's.
    fn apply_settings(&mut self, program: &PulseProgram, cycle: u64) -> Result<(), CardError> {
        let mut gains = [None; AXES];
        for a in &program.header.axes {
            gains[usize::from(a.axis - 1)] = Some(a.gain);
        }
        for c in program.changes.iter().take_while(|c| c.cycle <= cycle) {
            if let Setting::Gain { axis, gain } = c.setting {
                gains[usize::from(axis - 1)] = Some(gain);
            }
        }
        for (i, g) in gains.iter().enumerate() {
            if let Some(g) = *g
                && self.gains[i] != Some(g)
            {
                self.card.set_gain(i as u8 + 1, g)?;
                self.gains[i] = Some(g);
            }
        }
        let divisor = u16::try_from(program.divisor_at(cycle)).unwrap_or(u16::MAX);
        if self.divisor != Some(divisor) {
            self.card.set_dda_time(divisor)?;
            self.divisor = Some(divisor);
        }
        Ok(())
    }

    /// Runs the program cycles `range` and then `options.settle_cycles` of
    /// zero pulses, and leaves the card with the DDA stopped but configured
    /// (gains, counters and arm as they are). Call [`Executor::configure`]
    /// first; after a fault the card was reset ([`Executor::make_safe`]).
    pub fn run(
        &mut self,
        program: &PulseProgram,
        range: Range<u64>,
        options: &ExecOptions,
    ) -> Result<ExecutionReport, ExecError> {
        super::check_program(program)?;
        if !self.configured() {
            self.configure(program, range.start)?;
        }
        let axes: Vec<u8> = program.header.axes.iter().map(|a| a.axis).collect();
        let program_cycles = range.end.saturating_sub(range.start);
        let mut feed = Feed::new(program, range.clone(), options.settle_cycles);
        let boundaries: Vec<u64> = program
            .changes
            .iter()
            .map(|c| c.cycle)
            .filter(|&c| c > range.start && c < range.end)
            .collect();
        // Everything the loop writes is allocated here: the traces for every cycle planned
        // (a hold's cycles past them may still grow them), the timing histograms.
        let planned = usize::try_from(program_cycles + u64::from(options.settle_cycles))
            .unwrap_or(0)
            .min(MAX_RESERVED_CYCLES);
        let mut run = Run {
            stats: Stats::default(),
            traces: TraceRecorder::new(
                (options.record_traces, options.trace_buckets),
                program,
                &range,
                options.settle_cycles,
                (planned, self.card.joint_angles().is_some()),
            ),
            timing: CycleTiming::new(program.period_at(range.start), options.clock_tolerance_ppm),
            done: 0,
            program_run: 0,
            settled: 0,
            timed: Vec::with_capacity(boundaries.len() + 1),
            hold: None,
        };
        let real_time = options.pacing == Pacing::RealTime;
        let rt = real_time.then(|| realtime::enter(&options.realtime));
        let result = self.cycles(program, &axes, &mut feed, &boundaries, options, &mut run);
        let realtime = rt.map(|(_guard, setup)| setup).unwrap_or_default();
        let mut faults = Vec::new();
        if let Err(f) = result {
            faults.push(f);
        }
        if faults.is_empty()
            && run.done > 0
            && let Some(tolerance) = options.position_tolerance
            && let Some(i) = (0..AXES).find(|&i| run.stats.last[i].unsigned_abs() > tolerance)
        {
            faults.push(Fault {
                cycle: range.start + run.done.saturating_sub(1),
                kind: FaultKind::OffTarget {
                    axis: i as u8 + 1,
                    error: run.stats.last[i],
                    tolerance,
                },
            });
        }
        let stopped = faults
            .first()
            .is_some_and(|f| !matches!(f.kind, FaultKind::OffTarget { .. }));
        let card_left_safe = if stopped {
            self.make_safe()
        } else {
            self.park()
        };
        let lateness = super::report::Lateness {
            realtime,
            ..run.timing.report()
        };
        let end_q = run.hold.as_ref().and_then(|h| h.end_q).or_else(|| {
            let end = (range.start + run.program_run) as usize;
            program.trajectory.get(end).map(|s| s.q)
        });
        let final_joint_error_rad = match (self.card.joint_angles(), end_q) {
            (Some(q), Some(plan)) => Some(std::array::from_fn(|j| q[j] - plan[j])),
            _ => None,
        };
        let axes_report = program
            .header
            .axes
            .iter()
            .map(|a| {
                let i = usize::from(a.axis - 1);
                let s = &run.stats;
                AxisReport {
                    axis: a.axis,
                    joint: a.joint,
                    max_abs_error: s.max[i],
                    rms_error: if s.n > 0 {
                        (s.sum_sq[i] / s.n as f64).sqrt()
                    } else {
                        0.0
                    },
                    final_error: s.last[i],
                }
            })
            .collect();
        Ok(ExecutionReport {
            outcome: match faults.first().map(|f| &f.kind) {
                None if run.hold.is_some() => Outcome::Held,
                None => Outcome::Completed,
                Some(FaultKind::OffTarget { .. }) => Outcome::OffTarget,
                Some(_) => Outcome::Stopped,
            },
            period_s: program.period_at(range.start),
            program_cycles,
            cycles_run: run.program_run,
            executed_time_s: run.timed.iter().map(|&(p, n)| n as f64 * p).sum(),
            settle_cycles_run: run.settled,
            axes: axes_report,
            faults,
            lateness,
            final_joint_error_rad,
            card_left_safe,
            hold: run.hold,
            traces: run.traces.finish(),
        })
    }

    /// The cycle loop: spans between setting changes, each primed, latched
    /// ahead cycle by cycle and run out.
    fn cycles(
        &mut self,
        program: &PulseProgram,
        axes: &[u8],
        feed: &mut Feed,
        boundaries: &[u64],
        options: &ExecOptions,
        run: &mut Run,
    ) -> Result<(), Fault> {
        let fault_at = |run: &Run, e: CardError| card_fault(run.done, e);
        self.parked = false;
        let load = |card: &mut C, p: &PulseTriple| -> Result<(), CardError> {
            for &a in axes {
                card.load_pulses(a, p[usize::from(a - 1)])?;
            }
            card.enable_dda()
        };
        // Where the next span starts a new setting, the DDA must run out first.
        let starts_span = |phase: Option<Phase>| match phase {
            Some(Phase::Program(c)) => boundaries.contains(&c),
            _ => false,
        };
        while let Some((first, phase)) = feed.next() {
            if let Phase::Program(c) = phase {
                self.apply_settings(program, c)
                    .map_err(|e| fault_at(run, e))?;
            }
            let period = self.card.period_s();
            load(&mut self.card, &first).map_err(|e| fault_at(run, e))?;
            run.timing.restart(period);
            let mut running = (first, phase);
            loop {
                self.check_stop(program, feed, options, run)?;
                let next_phase = feed.peek();
                let last = next_phase.is_none() || starts_span(next_phase);
                if last {
                    // Zero the registers, latch nothing: the DDA stops at the end of this cycle.
                    for &a in axes {
                        self.card.load_pulses(a, 0).map_err(|e| fault_at(run, e))?;
                    }
                }
                let next = if last { None } else { feed.next() };
                if let Some((p, _)) = &next {
                    load(&mut self.card, p).map_err(|e| fault_at(run, e))?;
                }
                let loaded = Instant::now();
                self.card.wait_cycle().map_err(|e| fault_at(run, e))?;
                if options.pacing == Pacing::RealTime
                    && let Some(boundary) = self.card.last_boundary()
                    && let Err(kind) = run.timing.record(loaded, boundary)
                {
                    let counted = !options.stop_on_missed_cycle
                        && matches!(kind, FaultKind::MissedCycle { .. });
                    if !counted {
                        return Err(Fault {
                            cycle: run.done,
                            kind,
                        });
                    }
                    // The card ran out and our load restarted it: its boundaries moved.
                    run.timing.resync();
                }
                self.cycle_done(axes, running, period, options, run)?;
                match next {
                    Some(n) => running = n,
                    None => break,
                }
            }
        }
        Ok(())
    }

    /// Turns a pressed stop into a hold of the program's rest, or a fault.
    fn check_stop(
        &mut self,
        program: &PulseProgram,
        feed: &mut Feed,
        options: &ExecOptions,
        run: &mut Run,
    ) -> Result<(), Fault> {
        let Some(stop) = &options.stop else {
            return Ok(());
        };
        let level = stop.level();
        let interrupted = Fault {
            cycle: run.done,
            kind: FaultKind::Interrupted,
        };
        if level == StopLevel::Now {
            return Err(interrupted);
        }
        if level == StopLevel::Hold
            && run.hold.is_none()
            && let Some(from) = feed.next_program_cycle()
        {
            match hold::plan(program, from) {
                Ok(h) => {
                    run.hold = Some(HoldReport {
                        from_cycle: from,
                        cycles: h.pulses.len() as u64,
                        progress_cycles: h.progress_cycles,
                        excess: h.excess,
                        end_q: h
                            .end()
                            .or_else(|| program.trajectory.get(from as usize).map(|s| s.q)),
                        pulses: h.pulses.clone(),
                        q: h.q.clone(),
                    });
                    feed.hold(h);
                }
                // No controlled stop possible: stop at once.
                Err(_) => return Err(interrupted),
            }
        }
        Ok(())
    }

    /// Reads the counters after a cycle, records and checks them.
    fn cycle_done(
        &mut self,
        axes: &[u8],
        (pulses, phase): (PulseTriple, Phase),
        period: f64,
        options: &ExecOptions,
        run: &mut Run,
    ) -> Result<(), Fault> {
        let k = run.done;
        run.done += 1;
        match phase {
            Phase::Program(_) => run.program_run += 1,
            Phase::Hold(_) => {}
            Phase::Settle => run.settled += 1,
        }
        if phase != Phase::Settle {
            match run.timed.last_mut() {
                Some((p, n)) if *p == period => *n += 1,
                _ => run.timed.push((period, 1)),
            }
        }
        if let Some(p) = &options.progress {
            p.store(run.done, Ordering::Relaxed);
        }
        let mut e = [0i32; AXES];
        for &a in axes {
            e[usize::from(a - 1)] = self
                .card
                .read_error_counter(a)
                .map_err(|err| card_fault(k, err))?;
        }
        let s = &mut run.stats;
        s.n += 1;
        s.last = e;
        for i in 0..AXES {
            s.max[i] = s.max[i].max(e[i].unsigned_abs());
            s.sum_sq[i] += f64::from(e[i]) * f64::from(e[i]);
        }
        run.traces.record(e, self.card.joint_angles(), period);
        if let Some(limit) = options.following_error_limit
            && let Some(i) = (0..AXES).find(|&i| e[i].unsigned_abs() > limit)
        {
            return Err(Fault {
                cycle: k,
                kind: FaultKind::FollowingError {
                    axis: i as u8 + 1,
                    error: e[i],
                    limit,
                },
            });
        }
        if let Some(observer) = &options.observer {
            let info = CycleInfo {
                index: run.done,
                program_cycle: match phase {
                    Phase::Program(c) => Some(c),
                    _ => None,
                },
                pulses,
                error: e,
                holding: matches!(phase, Phase::Hold(_)),
            };
            let asked = (observer.0)(&info);
            if let Some(stop) = &options.stop {
                match asked {
                    CycleControl::Continue => {}
                    CycleControl::Hold => stop.request(StopLevel::Hold),
                    CycleControl::Stop => stop.request(StopLevel::Now),
                }
            } else if asked != CycleControl::Continue {
                // Without a stop request to escalate, any request stops at once.
                return Err(Fault {
                    cycle: k,
                    kind: FaultKind::Interrupted,
                });
            }
        }
        Ok(())
    }
}

/// Most cycles whose traces are allocated before a run (≈ 4 h at 15 ms; longer runs grow them).
const MAX_RESERVED_CYCLES: usize = 1 << 20;

/// The counters of one run.
struct Run {
    stats: Stats,
    traces: TraceRecorder,
    timing: CycleTiming,
    /// Cycles run (program, hold and settling).
    done: u64,
    program_run: u64,
    settled: u64,
    /// Program and hold cycles run, as (period, count) in order.
    timed: Vec<(f64, u64)>,
    hold: Option<HoldReport>,
}

fn card_fault(cycle: u64, e: CardError) -> Fault {
    match e {
        CardError::Overflow { axis, cycle } => Fault {
            cycle,
            kind: FaultKind::Overflow { axis },
        },
        CardError::EarlyInterrupt { cycle, after_s } => Fault {
            cycle,
            kind: FaultKind::OverflowInterrupt { after_s },
        },
        other => Fault {
            cycle,
            kind: FaultKind::Card {
                message: other.to_string(),
            },
        },
    }
}
