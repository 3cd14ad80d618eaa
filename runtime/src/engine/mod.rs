//! The Rhai engine with pmo's motion API.
//!
//! `Engine::new()` costs about 0.4 ms, mostly building the standard package.
//! [`PmoEngine`] builds the standard package and pmo's API module once and
//! shares them: [`PmoEngine::instance`] is `Engine::new_raw()` plus two
//! shared modules and the sandbox limits, a few microseconds. Per-session
//! state ([`StateHandle`]) is the instance's default tag, which every
//! registered function reads from its call context — no function is
//! registered per session.
//!
//! The sandbox: one [`Budget`] per run bounds operations, wall-clock time and
//! memory, counting closures called from Rust and built-ins too; call depth
//! and expression depth are Rhai's limits ([`Limits`]); there is no module
//! resolver, so `import` finds nothing, no function touches files, and
//! `sleep` is refused.

/// Registers a native function of pmo's API in the shared module, in the
/// global namespace so scripts call it without a module prefix. Defined
/// before the submodules that use it.
macro_rules! reg {
    ($m:expr, $name:expr, $f:expr) => {
        rhai::FuncRegistration::new($name)
            .in_global_namespace()
            .set_into_module($m, $f);
    };
}

mod at_hand;
pub mod budget;
pub mod error;
mod host;
pub mod memory;
mod motion;
pub mod path;
mod point_math;
pub mod printed;
pub mod quantity;
mod sandbox;
pub(crate) mod settings;
mod sim_settings;
pub mod state;

use std::sync::Arc;
use std::time::Duration;

use rhai::packages::{Package, StandardPackage};
use rhai::{Engine, Module, OptimizationLevel, Shared};

pub use at_hand::VALUES_AT_HAND;
pub use budget::{Budget, Interrupt};
pub use error::ScriptError;
pub use motion::PROFILES;
pub use printed::Printed;
pub use state::{MotionState, StateHandle};

/// Bounds on what a script may use. A zero (or `None`) means no bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    /// Operations per run, closures and callbacks included (E0902).
    pub max_operations: u64,
    /// Wall-clock time per run (E0909).
    pub timeout: Option<Duration>,
    /// Heap bytes a run may add (E0908); enforced when the process counts its
    /// allocations ([`memory::CountingAllocator`], installed by `pmo`).
    pub max_memory: usize,
    /// Nested function calls (a deeper recursion is E0903).
    pub max_call_levels: usize,
    /// Nesting depth of one expression at the top level (E0903).
    pub max_expr_depth: usize,
    /// Nesting depth of one expression inside a function (E0903).
    pub max_function_expr_depth: usize,
    /// Sizes one built-in may create at once (`pad`, `blob`); without the
    /// counting allocator Rhai also checks them after every change (E0904).
    pub max_string_size: usize,
    /// Elements of an array.
    pub max_array_size: usize,
    /// Entries of an object map.
    pub max_map_size: usize,
    /// Variables in scope at once.
    pub max_variables: usize,
}

impl Default for Limits {
    /// Generous for any motion script (a 10⁵-point path is about 10⁶
    /// operations), small enough that a runaway script stops within seconds.
    fn default() -> Self {
        Limits {
            max_operations: 5_000_000,
            timeout: Some(Duration::from_secs(10)),
            max_memory: 256 << 20,
            max_call_levels: 64,
            max_expr_depth: 64,
            max_function_expr_depth: 32,
            max_string_size: 1 << 20,
            max_array_size: 1 << 20,
            max_map_size: 1 << 16,
            max_variables: 10_000,
        }
    }
}

struct Modules {
    std: Shared<Module>,
    api: Shared<Module>,
}

/// The engine factory: cheap to clone, shared modules inside.
#[derive(Clone)]
pub struct PmoEngine {
    modules: Arc<Modules>,
    /// The embedding host's functions and constants ([`PmoEngine::register_fn`]).
    host: host::HostItems,
    /// The sandbox limits every session made from this factory gets.
    pub limits: Limits,
    /// Raised, it stops the runs of every session made from this factory
    /// (see [`Interrupt`]).
    pub interrupt: Interrupt,
}

impl Default for PmoEngine {
    fn default() -> Self {
        Self::new()
    }
}

impl PmoEngine {
    /// Builds the standard package and the pmo API module (once per process is enough).
    pub fn new() -> Self {
        let std = StandardPackage::new().as_shared_module();
        let mut api = Module::new();
        quantity::register(&mut api);
        path::register(&mut api);
        point_math::register(&mut api);
        settings::register(&mut api);
        motion::register(&mut api);
        sandbox::register(&mut api);
        api.build_index();
        PmoEngine {
            modules: Arc::new(Modules {
                std,
                api: api.into(),
            }),
            host: host::HostItems::default(),
            limits: Limits::default(),
            interrupt: Interrupt::default(),
        }
    }

    /// The API module (for tools that list pmo's functions).
    pub fn api(&self) -> &Shared<Module> {
        &self.modules.api
    }

    /// A Rhai engine acting on `state`, with one budget for its whole life
    /// started now (a [`crate::session::Session`] refills its budget at every
    /// run; an embedder evaluating repeatedly uses [`Self::instance_with`] and
    /// [`Budget::restart`]). The caller's stack must hold Rhai's depth limits
    /// (a session runs on its own).
    pub fn instance(&self, state: StateHandle) -> Engine {
        self.instance_with(state, &Budget::new(self.limits))
    }

    /// A Rhai engine acting on `state` that spends `budget` (a session
    /// restarts it at every run); what the script prints is dropped.
    pub fn instance_with(&self, state: StateHandle, budget: &Budget) -> Engine {
        let mut e = self.instance_printing(state, budget, &Printed::default());
        e.on_print(|_| {});
        e.on_debug(|_, _, _| {});
        e
    }

    /// [`Self::instance_with`] whose `print` and `debug` lines go to
    /// `printed` (`debug` lines marked with [`printed::DEBUG_PREFIX`]).
    pub fn instance_printing(
        &self,
        state: StateHandle,
        budget: &Budget,
        printed: &Printed,
    ) -> Engine {
        let mut e = Engine::new_raw();
        e.register_global_module(self.modules.std.clone());
        e.register_global_module(self.modules.api.clone());
        self.host.install(&mut e);
        e.set_optimization_level(OptimizationLevel::Simple);
        let l = &self.limits;
        e.set_max_call_levels(l.max_call_levels)
            .set_max_expr_depths(l.max_expr_depth, l.max_function_expr_depth)
            .set_max_variables(l.max_variables)
            .set_max_strings_interned(1024);
        if !memory::counting() {
            // Rhai's checks walk a value after each change (quadratic), but
            // without the allocator's count they are the only memory bound.
            e.set_max_string_size(l.max_string_size)
                .set_max_array_size(l.max_array_size)
                .set_max_map_size(l.max_map_size);
        }
        let budget = budget.clone();
        e.on_progress(move |_| budget.tick());
        e.set_default_tag(rhai::Dynamic::from(StateHandle(state.0, self.limits)));
        // `on_var` is marked deprecated only as "volatile"; it is the one
        // hook that resolves a name in every scope (functions, closures):
        // the host's constants and the values at hand (`here`, `joints`).
        let host = self.host.clone();
        #[allow(deprecated)]
        e.on_var(move |name, index, ctx| match host.constant(name, &ctx) {
            Some(v) => Ok(Some(v)),
            None => at_hand::resolve(name, index, ctx),
        });
        let out = printed.clone();
        e.on_print(move |text| out.push(text));
        let out = printed.clone();
        e.on_debug(move |text, _, _| out.push(&format!("{}{text}", printed::DEBUG_PREFIX)));
        e
    }
}
