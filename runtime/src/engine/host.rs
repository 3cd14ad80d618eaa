//! What an embedding host adds to the script language: functions of its own
//! and named constants (a tool length, a fixture's offset), visible to every
//! session the engine makes, inside script functions too.

use std::collections::BTreeMap;
use std::sync::Arc;

use rhai::{Dynamic, Engine, FuncRegistration, Module, RhaiNativeFunc, Shared};

use super::PmoEngine;

/// The host's functions (one shared module) and constants.
#[derive(Clone, Default)]
pub(super) struct HostItems {
    functions: Option<Shared<Module>>,
    constants: Arc<BTreeMap<String, Dynamic>>,
}

impl HostItems {
    /// Puts the host's functions and constants into a session's engine. A
    /// script's own variable of the same name wins over a host constant.
    pub(super) fn install(&self, e: &mut Engine) {
        if let Some(m) = &self.functions {
            e.register_global_module(m.clone());
        }
        if !self.constants.is_empty() {
            let constants = self.constants.clone();
            // Rhai marks `on_var` "volatile" through `deprecated`; it is not
            // deprecated, and the workspace pins Rhai's minor version.
            #[allow(deprecated)]
            e.on_var(move |name, _, ctx| {
                if ctx.scope().contains(name) {
                    return Ok(None);
                }
                Ok(constants.get(name).cloned())
            });
        }
    }
}

impl PmoEngine {
    /// Registers a function of the host's that scripts call by `name`, as
    /// [`rhai::Engine::register_fn`] does: any Rust function or closure of
    /// up to six arguments whose types Rhai knows (`i64`, `f64`, `bool`,
    /// strings, arrays, and pmo's quantities and points).
    ///
    /// ```
    /// use pmo_runtime::engine::PmoEngine;
    /// use pmo_runtime::session::Session;
    ///
    /// let mut engine = PmoEngine::new();
    /// engine.register_fn("fixture_height", || 0.125_f64);
    /// let mut session = Session::new(&engine);
    /// let out = session.run("fixture_height() * 2.0").unwrap();
    /// assert_eq!(out.value.as_float().unwrap(), 0.25);
    /// ```
    pub fn register_fn<A: 'static, const N: usize, const X: bool, R, const F: bool, FUNC>(
        &mut self,
        name: &str,
        func: FUNC,
    ) -> &mut Self
    where
        R: Clone + Send + Sync + 'static,
        FUNC: RhaiNativeFunc<A, N, X, R, F> + Send + Sync + 'static,
    {
        let module = self.host.functions.get_or_insert_with(Default::default);
        let m = Shared::make_mut(module);
        FuncRegistration::new(name)
            .in_global_namespace()
            .set_into_module(m, func);
        m.build_index();
        self
    }

    /// Defines a constant scripts read by `name` (top level and inside their
    /// functions); a script's own variable of that name shadows it.
    ///
    /// ```
    /// use pmo_runtime::engine::PmoEngine;
    /// use pmo_runtime::session::Session;
    ///
    /// let mut engine = PmoEngine::new();
    /// engine.set_constant("passes", 3_i64);
    /// let mut session = Session::new(&engine);
    /// let out = session.run("fn twice() { passes * 2 } twice()").unwrap();
    /// assert_eq!(out.value.as_int().unwrap(), 6);
    /// ```
    pub fn set_constant(
        &mut self,
        name: &str,
        value: impl Clone + Send + Sync + 'static,
    ) -> &mut Self {
        Arc::make_mut(&mut self.host.constants).insert(name.to_string(), Dynamic::from(value));
        self
    }
}
