//! Script → pulse program: lang translates the `.pmo` text into Rhai, Rhai
//! compiles it (its parse errors mapped back through the source map), the
//! session runs it on the motion compiler, and the program is finished.

use pmo_lang::Diagnostic;
use pmo_stdlib::program::{AXES, PulseProgram};
use serde::Serialize;

use crate::diagnostics;
use crate::engine::{Limits, PmoEngine};
use crate::session::Session;

/// How to compile.
#[derive(Debug, Clone, Default)]
pub struct CompileOptions {
    /// Sandbox limits; `None`: the defaults.
    pub limits: Option<Limits>,
    /// Recorded in the program header (e.g. a hash of the source file).
    pub source_hash: Option<String>,
}

/// A compiled script.
#[derive(Debug, Clone)]
pub struct CompileOutput {
    pub program: PulseProgram,
    pub warnings: Vec<Diagnostic>,
    /// The simulator's parameters with the card block's overrides.
    pub sim: crate::sim::SimParams,
    /// The card's I/O base address the script set (`base`), checked.
    pub base: u16,
}

/// Compiles `source` with a fresh engine (see [`compile_with`] to reuse one).
pub fn compile(source: &str, options: &CompileOptions) -> Result<CompileOutput, Vec<Diagnostic>> {
    compile_with(&PmoEngine::new(), source, options)
}

/// Compiles `source` with the modules of `engine`.
pub fn compile_with(
    engine: &PmoEngine,
    source: &str,
    options: &CompileOptions,
) -> Result<CompileOutput, Vec<Diagnostic>> {
    let mut engine = engine.clone();
    if let Some(l) = options.limits {
        engine.limits = l;
    }
    let mut session = Session::new(&engine);
    let out = session.run(source)?;
    let whole = pmo_lang::Span::new(0, source.len().min(1));
    let (sim, base) = {
        let s = session.state().lock();
        (s.sim.clone(), s.base)
    };
    let mut program = session.finish().map_err(|e| {
        vec![diagnostics::from_script_error(
            &e,
            &pmo_lang::SourceMap::default(),
            whole,
        )]
    })?;
    program.header.source_hash = options.source_hash.clone();
    Ok(CompileOutput {
        program,
        warnings: out.warnings,
        sim,
        base,
    })
}

/// A 64-bit FNV-1a hash of the source, hex: enough to tell programs apart.
pub fn source_hash(source: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in source.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("fnv1a64:{h:016x}")
}

/// The figures people look at (DESIGN.md §5), and the JSON summary of `pmo compile`.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    pub duration_s: f64,
    pub cycles: u64,
    pub dda: DdaSummary,
    pub axes: Vec<AxisSummary>,
    pub moves: Vec<MoveSummary>,
}

#[derive(Debug, Clone, Serialize)]
pub struct DdaSummary {
    pub requested_s: f64,
    pub period_s: f64,
    pub divisor: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct AxisSummary {
    pub axis: u8,
    pub joint: u8,
    pub net_pulses: i64,
    pub max_pulses_per_cycle: u32,
}

#[derive(Debug, Clone, Serialize)]
pub struct MoveSummary {
    pub profile: &'static str,
    pub duration_s: f64,
    pub cycles: u64,
    pub net_pulses: [i64; AXES],
    /// (λ in metres, from joint, to joint) where the dominant joint changes.
    pub dominance_switches: Vec<(f64, u8, u8)>,
    /// Peak |θ̇| and |θ̈| of joints 1–3 at the DDA samples (rad/s, rad/s²):
    /// cruise does not bound acceleration during cruising, so this is where
    /// a user sees what it reached.
    pub peak_joint_velocity: [f64; 3],
    pub peak_joint_acceleration: [f64; 3],
}

impl Summary {
    pub fn of(p: &PulseProgram) -> Self {
        let net = p.net_pulses();
        let peak = p.peak_pulses_per_cycle();
        Summary {
            duration_s: p.duration_s(),
            cycles: p.cycles(),
            dda: DdaSummary {
                requested_s: p.header.requested_period_s,
                period_s: p.header.period_s,
                divisor: p.header.divisor,
            },
            axes: p
                .header
                .axes
                .iter()
                .map(|a| {
                    let i = usize::from(a.axis.saturating_sub(1)).min(AXES - 1);
                    AxisSummary {
                        axis: a.axis,
                        joint: a.joint,
                        net_pulses: net[i],
                        max_pulses_per_cycle: peak[i],
                    }
                })
                .collect(),
            moves: p
                .moves
                .iter()
                .map(|m| MoveSummary {
                    profile: m.profile.name(),
                    duration_s: m.duration_s,
                    cycles: m.cycles,
                    net_pulses: m.net_pulses,
                    dominance_switches: m
                        .dominance_switches
                        .iter()
                        .map(|s| (s.lambda, s.from_joint, s.to_joint))
                        .collect(),
                    peak_joint_velocity: m.peak_joint_velocity,
                    peak_joint_acceleration: m.peak_joint_acceleration,
                })
                .collect(),
        }
    }

    /// The plain-text summary `pmo run` prints.
    pub fn to_text(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let _ = writeln!(s, "total time   {:.3} s", self.duration_s);
        let _ = writeln!(s, "DDA cycles   {}", self.cycles);
        let _ = writeln!(
            s,
            "DDA period   {:.4} ms real ({} ticks), {:.4} ms requested",
            self.dda.period_s * 1e3,
            self.dda.divisor,
            self.dda.requested_s * 1e3
        );
        for a in &self.axes {
            let _ = writeln!(
                s,
                "axis {} (joint {})  net {} pulses, peak {} pulses/cycle",
                a.axis, a.joint, a.net_pulses, a.max_pulses_per_cycle
            );
        }
        for (i, m) in self.moves.iter().enumerate() {
            let _ = writeln!(
                s,
                "move {:<2} {:<15} {:>8.3} s {:>6} cycles",
                i + 1,
                m.profile,
                m.duration_s,
                m.cycles
            );
            let moving: Vec<usize> = (0..3).filter(|&j| m.peak_joint_velocity[j] > 0.0).collect();
            if !moving.is_empty() {
                let peaks = |v: &[f64; 3], unit: &str| {
                    moving
                        .iter()
                        .map(|&j| format!("θ{} {:.3} {unit}", j + 1, v[j]))
                        .collect::<Vec<_>>()
                        .join(", ")
                };
                let _ = writeln!(
                    s,
                    "         peak velocity {}; peak acceleration {}",
                    peaks(&m.peak_joint_velocity, "rad/s"),
                    peaks(&m.peak_joint_acceleration, "rad/s²")
                );
            }
            for (lambda, from, to) in &m.dominance_switches {
                let _ = writeln!(
                    s,
                    "         dominant joint {from} → {to} at λ = {:.1} mm",
                    lambda * 1e3
                );
            }
        }
        s
    }
}

/// The JSON `pmo compile` writes: the summary alongside the full program.
pub fn program_json(p: &PulseProgram) -> String {
    #[derive(Serialize)]
    struct Out<'a> {
        summary: Summary,
        program: &'a PulseProgram,
    }
    serde_json::to_string_pretty(&Out {
        summary: Summary::of(p),
        program: p,
    })
    .unwrap_or_else(|_| "{}".into())
}
