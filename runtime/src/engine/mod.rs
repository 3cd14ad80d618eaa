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
//! The sandbox: operation count, call depth, expression depth, string, array
//! and map sizes are bounded ([`Limits`]); there is no module resolver, so
//! `import` finds nothing, and no function touches files.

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

pub mod error;
mod motion;
pub mod path;
pub mod quantity;
pub mod settings;
mod sim_settings;
pub mod state;

use std::sync::Arc;

use rhai::packages::{Package, StandardPackage};
use rhai::{Engine, Module, OptimizationLevel, Shared};

pub use error::ScriptError;
pub use motion::PROFILES;
pub use state::{MotionState, StateHandle};

/// Bounds on what a script may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Limits {
    pub max_operations: u64,
    pub max_call_levels: usize,
    pub max_expr_depth: usize,
    pub max_function_expr_depth: usize,
    pub max_string_size: usize,
    pub max_array_size: usize,
    pub max_map_size: usize,
    pub max_variables: usize,
}

impl Default for Limits {
    /// Generous for any motion script (a 10⁵-point path is about 10⁶
    /// operations), small enough that a runaway script stops within a second.
    fn default() -> Self {
        Limits {
            max_operations: 5_000_000,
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
    pub limits: Limits,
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
        settings::register(&mut api);
        motion::register(&mut api);
        api.build_index();
        PmoEngine {
            modules: Arc::new(Modules {
                std,
                api: api.into(),
            }),
            limits: Limits::default(),
        }
    }

    /// The API module (for tools that list pmo's functions).
    pub fn api(&self) -> &Shared<Module> {
        &self.modules.api
    }

    /// A Rhai engine acting on `state`.
    pub fn instance(&self, state: StateHandle) -> Engine {
        let mut e = Engine::new_raw();
        e.register_global_module(self.modules.std.clone());
        e.register_global_module(self.modules.api.clone());
        e.set_optimization_level(OptimizationLevel::Simple);
        let l = &self.limits;
        e.set_max_operations(l.max_operations)
            .set_max_call_levels(l.max_call_levels)
            .set_max_expr_depths(l.max_expr_depth, l.max_function_expr_depth)
            .set_max_string_size(l.max_string_size)
            .set_max_array_size(l.max_array_size)
            .set_max_map_size(l.max_map_size)
            .set_max_variables(l.max_variables)
            .set_max_strings_interned(1024);
        e.set_default_tag(rhai::Dynamic::from(state));
        // `print`/`debug` go nowhere by default: a script has no terminal.
        e.on_print(|_| {});
        e.on_debug(|_, _, _| {});
        e
    }
}
