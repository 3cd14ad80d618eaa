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
//! Every text run is appended to the session's transcript (see
//! [`pmo_lang::transcript`]); all diagnostics are spans into it, so an error
//! inside a function an earlier run defined points into that earlier text.
//!
//! A failed statement leaves the session as it was, but for its text in the
//! transcript: the variables, the functions, the robot/card settings and the
//! motion compiler (moves it completed before failing included) are restored.

use std::collections::HashMap;

use pmo_lang::codes;
use pmo_lang::transcript::Entry;
use pmo_lang::{Diagnostic, Span, Transcript, Translation};
use pmo_stdlib::program::PulseProgram;
use rhai::{AST, Dynamic, Engine, Scope};

use crate::diagnostics::{self, Maps};
use crate::engine::path::ScriptPath;
use crate::engine::{Budget, PmoEngine, Printed, ScriptError, StateHandle};
use crate::facts::{Facts, MotionFact, PathFact};

/// The stack a script runs on: twice what the deepest script the default
/// limits allow needs in a debug build (64 calls, each 32 expressions deep).
/// Only the pages used are backed by memory.
pub const SCRIPT_STACK: usize = 64 << 20;

/// What one successful [`Session::run`] gives back.
#[derive(Debug, Clone)]
pub struct RunOutput {
    /// The value of the last statement.
    pub value: Dynamic,
    /// Spans into [`Session::transcript`].
    pub warnings: Vec<Diagnostic>,
    /// What the script printed, line by line (see [`crate::engine::printed`]).
    pub printed: Vec<String>,
    /// Where this run's text is in [`Session::transcript`].
    pub entry: Span,
}

/// Why a [`Session::run`] failed, and what the script printed before.
#[derive(Debug, Clone)]
pub struct RunFailure {
    /// Errors (and the warnings found with them), spans into
    /// [`Session::transcript`].
    pub diagnostics: Vec<Diagnostic>,
    /// What the script printed before it failed, line by line.
    pub printed: Vec<String>,
    /// Where this run's text is in [`Session::transcript`].
    pub entry: Span,
}

/// A script session: the engine, its variables and functions, the robot
/// and card settings and the motion compiler, kept between runs (see the
/// module documentation). [`Session::run`] runs text in it.
pub struct Session {
    factory: PmoEngine,
    engine: Engine,
    budget: Budget,
    state: StateHandle,
    printed: Printed,
    scope: Scope<'static>,
    /// Every function defined so far.
    functions: AST,
    /// Every text run so far, failed ones too, with their source maps.
    transcript: Transcript,
    /// Function name → the transcript entry that defined it last.
    defined_in: HashMap<String, usize>,
}

impl Session {
    /// A fresh session on an engine made by `factory` (its modules, host
    /// functions and limits), the robot and card at their defaults.
    pub fn new(factory: &PmoEngine) -> Self {
        let state = StateHandle::default();
        let budget = Budget::watching(factory.limits, factory.interrupt.clone());
        let printed = Printed::default();
        Session {
            engine: factory.instance_printing(state.clone(), &budget, &printed),
            budget,
            factory: factory.clone(),
            state,
            printed,
            scope: Scope::new(),
            functions: AST::empty(),
            transcript: Transcript::default(),
            defined_in: HashMap::new(),
        }
    }

    /// A fresh session with the host's own robot and card instead of the
    /// defaults (a later `robot` or `card` block still changes them). Fails
    /// with E0920 once a motion ran: they fixed the pulses sent.
    ///
    /// ```
    /// use pmo_runtime::engine::PmoEngine;
    /// use pmo_runtime::session::Session;
    /// use pmo_stdlib::reference::{paper_robot, space_card};
    ///
    /// let mut session = Session::new(&PmoEngine::new());
    /// session.configure(paper_robot(), space_card()).unwrap();
    /// // With joint 1 on a card axis, points are (x, y, z).
    /// session.run("goto (200 mm, 400 mm, 300 mm);").unwrap();
    /// assert!(session.configure(paper_robot(), space_card()).is_err());
    /// ```
    pub fn configure(
        &mut self,
        robot: pmo_stdlib::robot::Robot,
        card: pmo_stdlib::compiler::CardSetup,
    ) -> Result<(), crate::engine::ScriptError> {
        let mut s = self.state.lock();
        s.fixed_after_motion(
            "the robot and card set by the host",
            pmo_stdlib::compiler::COUNTS_PULSES,
        )?;
        s.robot = robot;
        s.card = card;
        Ok(())
    }

    /// The shared motion state (robot, card, compiler).
    pub fn state(&self) -> &StateHandle {
        &self.state
    }

    /// Every text [`Session::run`] was given, in order: the spans of all
    /// diagnostics point into it. After one run of a file, the file.
    pub fn transcript(&self) -> &str {
        self.transcript.text()
    }

    /// The names the session has defined and a later statement can use:
    /// its variables and constants (paths among them) and its functions,
    /// sorted, without pmo's generated `__` names.
    pub fn names(&self) -> Vec<String> {
        let mut names: Vec<String> = self
            .scope
            .iter_raw()
            .map(|(name, _, _)| name.to_string())
            .chain(self.functions.iter_functions().map(|f| f.name.to_string()))
            .filter(|n| !n.starts_with("__"))
            .collect();
        names.sort();
        names.dedup();
        names
    }

    /// The transcript's entries: one per run, its byte span and source map.
    pub fn entries(&self) -> &[Entry] {
        self.transcript.entries()
    }

    /// The entry holding byte `offset` of the transcript, and its index (to
    /// show a diagnostic against the text of the run it points into).
    pub fn entry_at(&self, offset: usize) -> Option<(usize, &Entry)> {
        self.transcript.entry_at(offset)
    }

    /// Appends `source` (one statement or a whole file) to the transcript,
    /// translates and runs it. On error the session is as it was, except
    /// that the transcript keeps the failed text (its diagnostics point there).
    ///
    /// ```rust
    /// use pmo_runtime::engine::PmoEngine;
    /// use pmo_runtime::session::Session;
    ///
    /// let mut session = Session::new(&PmoEngine::new());
    /// session.run("let y = 300 mm;").unwrap();
    /// session.run("goto (y, 300 mm);").unwrap();
    /// // An error names its code and leaves `y` and the pose as they were.
    /// let failure = session.run("goto (y, nope);").unwrap_err();
    /// assert!(failure.diagnostics[0].code.starts_with('E'));
    /// assert!(session.run("y").is_ok());
    /// // The motion so far is a pulse program: DDA cycles of pulse numbers.
    /// assert!(session.program().unwrap().cycles() > 0);
    /// ```
    pub fn run(&mut self, source: &str) -> Result<RunOutput, RunFailure> {
        let translated = self.transcript.translate(source);
        let index = self.transcript.entries().len() - 1;
        let entry = self.transcript.entries()[index].span;
        let first = source.chars().next().map_or(0, char::len_utf8);
        let whole = Span::new(entry.start, entry.start + first);
        let internal = |what: &str| vec![Diagnostic::new(&codes::INTERNAL, whole, &[what])];
        let result = translated.and_then(|t| {
            std::thread::scope(|scope| {
                let thread = std::thread::Builder::new()
                    .name("pmo-script".into())
                    .stack_size(SCRIPT_STACK)
                    .spawn_scoped(scope, || self.run_here(t, index, whole))
                    .map_err(|e| internal(&format!("cannot start the script's thread: {e}")))?;
                thread
                    .join()
                    .unwrap_or_else(|_| Err(internal("the script's thread panicked")))
            })
        });
        let printed = self.printed.take();
        match result {
            Ok((value, warnings)) => Ok(RunOutput {
                value,
                warnings,
                printed,
                entry,
            }),
            Err(diagnostics) => Err(RunFailure {
                diagnostics,
                printed,
                entry,
            }),
        }
    }

    /// Runs translation `t` of transcript entry `index` on the current thread.
    fn run_here(
        &mut self,
        t: Translation,
        index: usize,
        whole: Span,
    ) -> Result<(Dynamic, Vec<Diagnostic>), Vec<Diagnostic>> {
        self.budget.restart();
        let limits = self.factory.limits;
        let mut defined_in = self.defined_in.clone();
        let ast = self
            .engine
            .compile_with_scope(&self.scope, &t.rhai)
            .map_err(|e| {
                let maps = Maps {
                    transcript: &self.transcript,
                    entry: index,
                    functions: &self.defined_in,
                };
                vec![diagnostics::from_parse(&e, &maps, &limits, whole)]
            })?;
        for f in ast.iter_functions() {
            defined_in.insert(f.name.to_string(), index);
        }
        let ast = self.functions.merge(&ast);
        let scope_before = self.scope.clone();
        let settings_before = self.state.lock().settings_clone();
        // A statement may complete some moves and then fail: the checkpoint
        // holds the compiler as it was, so the failed statement leaves nothing.
        let compiler_before = self.state.lock().compiler.clone();
        let result = self
            .engine
            .eval_ast_with_scope::<Dynamic>(&mut self.scope, &ast)
            .map_err(|e| {
                let maps = Maps {
                    transcript: &self.transcript,
                    entry: index,
                    functions: &defined_in,
                };
                diagnostics::from_eval(&e, &maps, &limits, whole)
            })
            // A built-in that swallows its callback's errors may have let the
            // script end after the budget was spent.
            .and_then(|value| match self.budget.spent() {
                Some(e) => Err(diagnostics::from_script_error(&e, &self.transcript, whole)),
                None => Ok(value),
            });
        match result {
            Ok(value) => {
                self.functions = ast.clone_functions_only();
                self.defined_in = defined_in;
                self.scope = latest_only(&self.scope);
                let mut warnings = t.warnings;
                if let Some(w) = self.dda_warning() {
                    warnings.push(w);
                }
                Ok((value, warnings))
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
    fn dda_warning(&self) -> Option<Diagnostic> {
        let mut s = self.state.lock();
        let id = s.dda_id.take()?;
        let clock = pmo_stdlib::dda::DdaClock::new(s.card.tick, s.card.requested_period).ok()?;
        if (clock.period - clock.requested).abs() <= 1e-9 {
            return None;
        }
        let ms = |v: f64| format!("{:.4} ms", v * 1e3);
        let span = self.transcript.span(usize::try_from(id).ok()?)?;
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

    /// The moves so far with the statements that made them, and the paths
    /// in scope (see [`crate::facts`]).
    pub fn facts(&self) -> Facts {
        let s = self.state.lock();
        let moves = s
            .compiler
            .as_ref()
            .map_or(&[][..], |c| &c.program().moves[..]);
        let motions = moves
            .iter()
            .zip(&s.origins)
            .filter_map(|(record, &id)| {
                let span = self.transcript.span(usize::try_from(id).ok()?)?;
                Some(MotionFact {
                    span,
                    record: record.clone(),
                })
            })
            .collect();
        let mut paths: Vec<PathFact> = latest_only(&self.scope)
            .iter_raw()
            .filter_map(|(name, _, value)| {
                let p = value.read_lock::<ScriptPath>()?;
                Some(PathFact::of(name, &p.path))
            })
            .collect();
        paths.sort_by(|a, b| a.name.cmp(&b.name));
        Facts { motions, paths }
    }

    /// The program so far (an empty one if nothing moved yet).
    pub fn program(&self) -> Result<PulseProgram, ScriptError> {
        let mut s = self.state.lock();
        Ok(s.compiler()?.program().clone())
    }

    /// Ends the session: the pulse program of everything run.
    pub fn finish(&mut self) -> Result<PulseProgram, ScriptError> {
        let mut s = self.state.lock();
        s.compiler()?;
        s.compiler
            .take()
            .map(|c| c.finish())
            .ok_or_else(|| ScriptError::new(&codes::INTERNAL, &["no compiler"]))
    }
}

/// `scope` with one entry per name, the latest: Rhai's `let` pushes a new
/// variable even when the name exists, so a REPL user retyping `let x = …;`
/// would otherwise grow the scope (and every later lookup) without end.
fn latest_only(scope: &Scope<'static>) -> Scope<'static> {
    let mut seen = std::collections::HashSet::new();
    // `iter_raw` goes from the latest entry back: keep each name's first.
    let mut kept: Vec<_> = scope
        .iter_raw()
        .filter(|(name, _, _)| seen.insert(*name))
        .collect();
    kept.reverse();
    let mut out = Scope::new();
    for (name, constant, value) in kept {
        if constant {
            out.push_constant_dynamic(name.to_string(), value.clone());
        } else {
            out.push_dynamic(name.to_string(), value.clone());
        }
    }
    out
}
