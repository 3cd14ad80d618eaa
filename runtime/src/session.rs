//! A session: statements run one at a time, keeping variables, functions,
//! paths, robot pose and card settings between them. Compiling a file is one
//! [`Session::run`] of the whole text; the REPL and embedders run one
//! statement at a time.
//!
//! Each run has one sandbox budget ([`Budget`]) and runs on a thread of its
//! own with a [`SCRIPT_STACK`] stack: Rhai's depth limits are counts, and at
//! the limits a debug build needs about 20 MB of stack, more than a REPL's or
//! an embedder's thread may have; on its own stack the limits are always
//! reached first, whatever thread calls.
//!
//! A failed statement leaves the session as it was: the variables, the
//! functions and the robot/card settings are restored, and a move that fails
//! appends nothing (the motion compiler only commits whole moves). One gap
//! remains: a statement that completes a move and then fails keeps that move
//! (the motion compiler cannot be cloned to checkpoint it).

use pmo_lang::codes;
use pmo_lang::{Diagnostic, Span};
use pmo_stdlib::program::PulseProgram;
use rhai::{AST, Dynamic, Engine, Scope};

use crate::diagnostics;
use crate::engine::{Budget, PmoEngine, ScriptError, StateHandle};

/// The stack a script runs on: twice what the deepest script the default
/// limits allow needs in a debug build (64 calls, each 32 expressions deep).
/// Only the pages used are backed by memory.
pub const SCRIPT_STACK: usize = 64 << 20;

/// What one successful [`Session::run`] gives back.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The value of the last statement.
    pub value: Dynamic,
    pub warnings: Vec<Diagnostic>,
}

pub struct Session {
    factory: PmoEngine,
    engine: Engine,
    budget: Budget,
    state: StateHandle,
    scope: Scope<'static>,
    /// Every function defined so far.
    functions: AST,
}

impl Session {
    pub fn new(factory: &PmoEngine) -> Self {
        let state = StateHandle::default();
        let budget = Budget::new(factory.limits);
        Session {
            engine: factory.instance_with(state.clone(), &budget),
            budget,
            factory: factory.clone(),
            state,
            scope: Scope::new(),
            functions: AST::empty(),
        }
    }

    /// The shared motion state (robot, card, compiler).
    pub fn state(&self) -> &StateHandle {
        &self.state
    }

    /// Translates and runs `source` (one statement or a whole file); on
    /// error, diagnostics with spans into `source` and the session unchanged.
    pub fn run(&mut self, source: &str) -> Result<RunOutput, Vec<Diagnostic>> {
        let whole = Span::new(0, source.len().min(1));
        let internal = |what: &str| vec![Diagnostic::new(&codes::INTERNAL, whole, &[what])];
        std::thread::scope(|scope| {
            let thread = std::thread::Builder::new()
                .name("pmo-script".into())
                .stack_size(SCRIPT_STACK)
                .spawn_scoped(scope, || self.run_here(source, whole))
                .map_err(|e| internal(&format!("cannot start the script's thread: {e}")))?;
            thread
                .join()
                .unwrap_or_else(|_| Err(internal("the script's thread panicked")))
        })
    }

    /// [`Session::run`] on the current thread.
    fn run_here(&mut self, source: &str, whole: Span) -> Result<RunOutput, Vec<Diagnostic>> {
        self.budget.restart();
        let t = pmo_lang::translate(source)?;
        let limits = self.factory.limits;
        let ast = self
            .engine
            .compile_with_scope(&self.scope, &t.rhai)
            .map_err(|e| vec![diagnostics::from_parse(&e, &t.map, &limits, whole)])?;
        let ast = self.functions.merge(&ast);
        let scope_before = self.scope.clone();
        let settings_before = self.state.lock().settings_clone();
        // A statement may complete some moves and then fail: the checkpoint
        // holds the compiler as it was, so the failed statement leaves nothing.
        let compiler_before = self.state.lock().compiler.clone();
        let result = self
            .engine
            .eval_ast_with_scope::<Dynamic>(&mut self.scope, &ast)
            .map_err(|e| diagnostics::from_eval(&e, &t.map, &limits, whole))
            // A built-in that swallows its callback's errors may have let the
            // script end after the budget was spent.
            .and_then(|value| match self.budget.spent() {
                Some(e) => Err(diagnostics::from_script_error(&e, &t.map, whole)),
                None => Ok(value),
            });
        match result {
            Ok(value) => {
                self.functions = ast.clone_functions_only();
                let mut warnings = t.warnings;
                if let Some(w) = self.dda_warning(&t.map) {
                    warnings.push(w);
                }
                Ok(RunOutput { value, warnings })
            }
            Err(d) => {
                self.scope = scope_before;
                let mut s = self.state.lock();
                *s = settings_before;
                s.compiler = compiler_before;
                Err(vec![d])
            }
        }
    }

    /// E0802 when the `dda` just set is not a whole number of card ticks.
    fn dda_warning(&self, map: &pmo_lang::SourceMap) -> Option<Diagnostic> {
        let mut s = self.state.lock();
        let id = s.dda_id.take()?;
        let clock = pmo_stdlib::dda::DdaClock::new(s.card.tick, s.card.requested_period).ok()?;
        if (clock.period - clock.requested).abs() <= 1e-9 {
            return None;
        }
        let ms = |v: f64| format!("{:.4} ms", v * 1e3);
        let span = map.span(usize::try_from(id).ok()?)?;
        Some(Diagnostic::new(
            &codes::DDA_NOT_MULTIPLE,
            span,
            &[
                &ms(clock.requested),
                &ms(clock.period),
                &format!("{:.6} ms", clock.tick * 1e3),
            ],
        ))
    }

    /// The program so far (an empty one if nothing moved yet).
    pub fn program(&self) -> Result<PulseProgram, ScriptError> {
        let mut s = self.state.lock();
        Ok(s.compiler()?.program().clone())
    }

    /// Ends the session: the pulse program of everything run.
    pub fn finish(self) -> Result<PulseProgram, ScriptError> {
        let mut s = self.state.lock();
        s.compiler()?;
        s.compiler
            .take()
            .map(|c| c.finish())
            .ok_or_else(|| ScriptError::new(&codes::INTERNAL, &["no compiler"]))
    }
}
