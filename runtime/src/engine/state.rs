//! The motion state one session's script acts on: robot and card settings,
//! and the compiler holding where the robot is and the pulses so far.
//!
//! Registered functions reach it through the engine's default tag (a
//! [`StateHandle`]), so one shared module serves every session.

use std::sync::{Arc, Mutex, MutexGuard};

use pmo_stdlib::compiler::{CardSetup, MotionCompiler};
use pmo_stdlib::robot::{Robot, Workspace};
use rhai::NativeCallContext;

use pmo_lang::codes;

use super::Limits;
use super::error::ScriptError;

/// Robot and card as the script has set them, and the compiler once motion began.
pub struct MotionState {
    /// The robot: geometry, joint limits, elbow/arm choice, resolution.
    pub robot: Robot,
    /// The card: model, DDA period, axes with their joints, gears and gains.
    pub card: CardSetup,
    /// x of the plane planar points (y, z) lie in, metres.
    pub plane_x: f64,
    /// I/O base address of the card (kept for the executor).
    pub base: u16,
    /// Span id of the last `dda` setting, until its warning is given.
    pub dda_id: Option<i64>,
    /// Created at the first motion statement from the settings then.
    pub compiler: Option<MotionCompiler>,
    /// Simulator parameters the card block overrides (used by `pmo run`).
    pub sim: crate::sim::SimParams,
    /// The span id of the statement that made each of the compiler's moves,
    /// in order (−1 for a move made outside a statement): what an editor
    /// shows a move's duration against.
    pub origins: Vec<i64>,
    /// Bytes a move's planning may hold: the sandbox's memory limit (0: no
    /// bound), which Rhai's operation hook cannot check inside one move.
    pub memory_budget: usize,
}

impl Default for MotionState {
    fn default() -> Self {
        let robot = Robot::default();
        let plane_x = -robot.kinematics.dh[1].d;
        MotionState {
            robot,
            // The paper's card when a script has no `card` block.
            card: pmo_stdlib::reference::paper_card(),
            plane_x,
            base: 0x240,
            dda_id: None,
            compiler: None,
            sim: crate::sim::SimParams::default(),
            origins: Vec::new(),
            memory_budget: 0,
        }
    }
}

impl MotionState {
    /// The settings without the compiler (for a session's checkpoint).
    pub(crate) fn settings_clone(&self) -> MotionState {
        MotionState {
            robot: self.robot.clone(),
            card: self.card.clone(),
            plane_x: self.plane_x,
            base: self.base,
            dda_id: self.dda_id,
            compiler: None,
            sim: self.sim.clone(),
            origins: self.origins.clone(),
            memory_budget: self.memory_budget,
        }
    }

    /// Whether points are (x, y, z): joint 1 is on a card axis.
    pub(crate) fn in_space(&self) -> bool {
        self.card.axes.iter().any(|a| a.joint == 1)
    }

    /// How many moves the compiler holds.
    fn moves(&self) -> usize {
        self.compiler
            .as_ref()
            .map_or(0, |c| c.program().moves.len())
    }

    /// Whether the first motion statement has run (the compiler exists).
    pub(crate) fn started(&self) -> bool {
        self.compiler.is_some()
    }

    /// Fails once motion has begun for a setting that cannot change then:
    /// `what` names it, `why` says what it fixed (see
    /// [`pmo_stdlib::compiler::fixed_difference`]).
    pub(crate) fn fixed_after_motion(&self, what: &str, why: &str) -> Result<(), ScriptError> {
        if self.started() {
            Err(ScriptError::new(&codes::SETTING_FIXED, &[what, why]))
        } else {
            Ok(())
        }
    }

    /// The compiler, created from the current settings at the first motion;
    /// later, it takes the settings changed since the last move (a gain, the
    /// DDA period, the joint limits), recorded at the cycle they apply from.
    pub(crate) fn compiler(&mut self) -> Result<&mut MotionCompiler, ScriptError> {
        let budget = (self.memory_budget > 0).then_some(self.memory_budget);
        if let Some(c) = self.compiler.as_mut() {
            c.apply_settings(&self.robot, &self.card)
                .map_err(|e| ScriptError::motion(&e.error))?;
            c.set_memory_budget(budget);
        } else {
            let mut robot = self.robot.clone();
            robot.workspace = if self.in_space() {
                Workspace::Space
            } else {
                Workspace::Plane
            };
            let mut compiler = MotionCompiler::new(robot, self.card.clone())
                .map_err(|e| ScriptError::motion(&e.error))?;
            compiler.set_memory_budget(budget);
            self.compiler = Some(compiler);
        }
        self.compiler
            .as_mut()
            .ok_or_else(|| ScriptError::new(&codes::INTERNAL, &["no compiler"]))
    }
}

/// A session's motion state, shared between the session and its engine, and
/// the sandbox limits of that engine (for the built-ins that check sizes).
#[derive(Clone, Default)]
pub struct StateHandle(pub Arc<Mutex<MotionState>>, pub Limits);

impl std::fmt::Debug for StateHandle {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str("StateHandle")
    }
}

impl StateHandle {
    /// Locks the state (a poisoned lock is taken over: the state stays usable).
    pub fn lock(&self) -> MutexGuard<'_, MotionState> {
        match self.0.lock() {
            Ok(g) => g,
            Err(poisoned) => poisoned.into_inner(),
        }
    }

    /// The state of the session running `ctx`; fails inside a speed law,
    /// where the move being planned holds it.
    pub(crate) fn of(ctx: &NativeCallContext) -> Result<StateHandle, ScriptError> {
        ctx.tag()
            .and_then(|t| t.clone().try_cast::<StateHandle>())
            .ok_or_else(|| ScriptError::new(&codes::INTERNAL, &["this engine has no motion state"]))
    }

    /// The limits of the engine running `ctx` (the defaults if it has no state).
    pub(crate) fn limits(ctx: &NativeCallContext) -> Limits {
        Self::of(ctx).map(|h| h.1).unwrap_or_default()
    }

    /// Runs `f` on the locked state; a motion statement inside a speed law
    /// (the state is locked by the move) is an error instead of a deadlock.
    pub(crate) fn with<T>(
        ctx: &NativeCallContext,
        f: impl FnOnce(&mut MotionState) -> Result<T, ScriptError>,
    ) -> Result<T, ScriptError> {
        let handle = Self::of(ctx)?;
        let mut guard = match handle.0.try_lock() {
            Ok(g) => g,
            Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
            Err(std::sync::TryLockError::WouldBlock) => {
                return Err(ScriptError::new(
                    &codes::NOT_PERMITTED,
                    &["a robot, card or motion statement inside a speed law"],
                )
                .help("a speed law only computes the path speed from s; move other statements out of the closure"));
            }
        };
        guard.memory_budget = handle.1.max_memory;
        f(&mut guard)
    }

    /// [`StateHandle::with`] for a motion statement with span id `id`: the
    /// moves `f` adds to the compiler are recorded as made by `id`.
    pub(crate) fn motion<T>(
        ctx: &NativeCallContext,
        id: i64,
        f: impl FnOnce(&mut MotionState) -> Result<T, ScriptError>,
    ) -> Result<T, ScriptError> {
        Self::with(ctx, |s| {
            let before = s.moves();
            let out = f(s)?;
            let after = s.moves();
            s.origins.resize(before, -1);
            s.origins.resize(after, id);
            Ok(out)
        })
    }
}
