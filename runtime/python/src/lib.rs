//! The `pmo._pmo` extension module: pmo's Rust API for Python hosts
//! (notebooks, test benches). Each `Session` and each `compile` has its own
//! engine instance and motion state, so repeated sessions in one process
//! share nothing but the immutable function modules.

use std::path::Path;

use numpy::IntoPyArray;
use numpy::ndarray::Array2;
use pmo_lang::Diagnostic;
use pmo_runtime::compile::{CompileOptions, compile_with};
use pmo_runtime::engine::PmoEngine;
use pmo_runtime::exec::{ExecOptions, ExecutionReport, simulate};
use pmo_runtime::session;
use pmo_runtime::sim::SimParams;
use pmo_stdlib::program::PulseProgram;
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyOSError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(
    pmo,
    ScriptError,
    PyException,
    "A script with errors: code, message, line, column, help of the first; all in `diagnostics`."
);

/// A ScriptError for `diagnostics` (spans into `source`).
fn script_error(py: Python<'_>, diagnostics: &[Diagnostic], source: &str) -> PyErr {
    let json = pmo_lang::to_json(diagnostics, "<script>", source);
    let list: Vec<serde_json::Value> = serde_json::from_str(&json).unwrap_or_default();
    let first = list
        .iter()
        .find(|d| d["severity"] == "error")
        .or(list.first())
        .cloned()
        .unwrap_or_default();
    let text = |k: &str| first[k].as_str().unwrap_or_default().to_string();
    let err = ScriptError::new_err(format!("error[{}]: {}", text("code"), text("message")));
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("code", text("code"))?;
        value.setattr("message", text("message"))?;
        value.setattr("line", first["line"].as_u64().unwrap_or(0))?;
        value.setattr("column", first["column"].as_u64().unwrap_or(0))?;
        value.setattr("help", first["help"].as_str())?;
        let all = PyList::empty(py);
        for d in &list {
            let entry = PyDict::new(py);
            for key in ["code", "severity", "message", "help"] {
                entry.set_item(key, d[key].as_str())?;
            }
            for key in ["line", "column", "end_line", "end_column"] {
                entry.set_item(key, d[key].as_u64())?;
            }
            all.append(entry)?;
        }
        value.setattr("diagnostics", all)
    };
    set().err().unwrap_or(err)
}

/// A compiled DDA pulse program.
#[pyclass(module = "pmo", frozen)]
struct Program {
    program: PulseProgram,
    sim: SimParams,
}

#[pymethods]
impl Program {
    /// Duration on the card, seconds.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.program.duration_s()
    }

    /// DDA cycles.
    #[getter]
    fn cycles(&self) -> u64 {
        self.program.cycles()
    }

    /// (card axis, joint) of each column of `pulses`.
    #[getter]
    fn axes(&self) -> Vec<(u8, u8)> {
        self.program
            .header
            .axes
            .iter()
            .map(|a| (a.axis, a.joint))
            .collect()
    }

    /// Pulses per cycle, cycles × axes (int32).
    #[getter]
    fn pulses<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let columns: Vec<usize> = self
            .program
            .header
            .axes
            .iter()
            .map(|a| usize::from(a.axis - 1))
            .collect();
        let rows = self.program.cycles() as usize;
        let mut data = Vec::with_capacity(rows * columns.len());
        for p in self.program.pulses() {
            data.extend(columns.iter().map(|&c| p[c]));
        }
        let array = Array2::from_shape_vec((rows, columns.len()), data)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(array.into_pyarray(py).into_any())
    }

    /// Net pulses per program axis.
    #[getter]
    fn net_pulses(&self) -> Vec<i64> {
        let net = self.program.net_pulses();
        self.program
            .header
            .axes
            .iter()
            .map(|a| net[usize::from(a.axis - 1)])
            .collect()
    }

    /// (t, q, λ): times (n), joint angles (n × 3, rad), arc length (n, m; NaN outside paths).
    #[getter]
    fn trajectory<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyAny>, Bound<'py, PyAny>)> {
        let traj = &self.program.trajectory;
        let t: Vec<f64> = traj.iter().map(|s| s.t).collect();
        let lambda: Vec<f64> = traj.iter().map(|s| s.lambda.unwrap_or(f64::NAN)).collect();
        let q: Vec<[f64; 3]> = traj.iter().map(|s| s.q).collect();
        Ok((
            t.into_pyarray(py).into_any(),
            rows_of_three(py, &q)?,
            lambda.into_pyarray(py).into_any(),
        ))
    }

    /// Runs the program on the simulator of card, servos and arm (as `pmo run`).
    fn simulate(&self, py: Python<'_>) -> PyResult<Report> {
        let report = py
            .detach(|| simulate(&self.program, self.sim.clone(), &ExecOptions::default()))
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        Ok(Report { report })
    }

    /// The program as pmo's JSON (docs/program-format.md).
    fn json(&self) -> String {
        self.program.to_json()
    }

    fn __repr__(&self) -> String {
        format!(
            "<pmo.Program {} cycles, {:.3} s, {} moves>",
            self.program.cycles(),
            self.program.duration_s(),
            self.program.moves.len()
        )
    }
}

/// Per-cycle triples (joint angles, error counters) as an n × 3 numpy array.
fn rows_of_three<'py, T: numpy::Element + Copy>(
    py: Python<'py>,
    rows: &[[T; 3]],
) -> PyResult<Bound<'py, PyAny>> {
    let a = Array2::from_shape_vec((rows.len(), 3), rows.iter().flatten().copied().collect())
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(a.into_pyarray(py).into_any())
}

/// How the simulator executed a program.
#[pyclass(module = "pmo", frozen)]
struct Report {
    report: ExecutionReport,
}

#[pymethods]
impl Report {
    /// `completed`, `stopped`, `off_target` or `held`.
    #[getter]
    fn outcome(&self) -> String {
        serde_json::to_value(&self.report.outcome)
            .ok()
            .and_then(|v| v.as_str().map(str::to_string))
            .unwrap_or_default()
    }

    #[getter]
    fn completed(&self) -> bool {
        self.report.completed()
    }

    #[getter]
    fn cycles_run(&self) -> u64 {
        self.report.cycles_run
    }

    /// Largest |following error| over the axes, pulses.
    #[getter]
    fn max_following_error(&self) -> u32 {
        self.report.max_following_error()
    }

    /// The one-line summary `pmo repl` prints.
    #[getter]
    fn summary(&self) -> String {
        self.report.summary()
    }

    /// Error counters per cycle, cycles × 3 (card axes 1–3), pulses.
    #[getter]
    fn following_error<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows_of_three(py, &self.report.traces.error)
    }

    /// Simulated θ1–θ3 at the end of each cycle, cycles × 3, rad.
    #[getter]
    fn joint_angles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        rows_of_three(py, &self.report.traces.joint_angles)
    }

    /// The report as JSON, without the per-cycle traces.
    fn json(&self) -> String {
        let mut value = serde_json::to_value(&self.report).unwrap_or_default();
        if let Some(map) = value.as_object_mut() {
            map.remove("traces");
        }
        value.to_string()
    }

    fn __repr__(&self) -> String {
        format!("<pmo.Report {}>", self.report.summary())
    }
}

/// Statements one at a time; variables, functions, paths and the robot's pose carry over.
#[pyclass(module = "pmo")]
struct Session {
    session: session::Session,
}

#[pymethods]
impl Session {
    #[new]
    fn new() -> Self {
        Session {
            session: session::Session::new(engine()),
        }
    }

    /// Runs statements; returns the last value's text (None for none); raises ScriptError.
    fn run(&mut self, py: Python<'_>, statements: &str) -> PyResult<Option<String>> {
        match self.session.run(statements) {
            Ok(out) => Ok((!out.value.is_unit()).then(|| out.value.to_string())),
            // Spans point into the transcript of every statement run so far.
            Err(failure) => Err(script_error(
                py,
                &failure.diagnostics,
                self.session.transcript(),
            )),
        }
    }

    /// Every motion run so far.
    fn program(&self) -> PyResult<Program> {
        let program = self
            .session
            .program()
            .map_err(|e| PyRuntimeError::new_err(format!("{e:?}")))?;
        let sim = self.session.state().lock().sim.clone();
        Ok(Program { program, sim })
    }
}

/// Compiles a script given as text, or as a path to a `.pmo` file.
#[pyfunction]
fn compile(py: Python<'_>, script: &Bound<'_, PyAny>) -> PyResult<Program> {
    let source = match script.extract::<std::path::PathBuf>() {
        Ok(path) if names_a_file(&path) => {
            let bytes = std::fs::read(&path)
                .map_err(|e| PyOSError::new_err(format!("cannot read {}: {e}", path.display())))?;
            String::from_utf8_lossy(&bytes).into_owned()
        }
        _ => script.extract::<String>()?,
    };
    let options = CompileOptions::default();
    match py.detach(|| compile_with(engine(), &source, &options)) {
        Ok(c) => Ok(Program {
            program: c.program,
            sim: c.sim,
        }),
        Err(failure) => Err(script_error(py, &failure.diagnostics, &source)),
    }
}

/// The engine factory every `compile` and `Session` starts from: immutable
/// shared modules (building them costs about 0.4 ms), no script state — each
/// compile and each session gets a fresh engine instance and motion state.
fn engine() -> &'static PmoEngine {
    static ENGINE: std::sync::OnceLock<PmoEngine> = std::sync::OnceLock::new();
    ENGINE.get_or_init(PmoEngine::new)
}

/// A one-line text that names an existing file, or ends in `.pmo`, is a path, not a script.
fn names_a_file(path: &Path) -> bool {
    let one_line = path.to_str().is_some_and(|s| !s.contains(['\n', ';']));
    one_line && (path.is_file() || path.extension().is_some_and(|e| e == "pmo"))
}

#[pymodule]
fn _pmo(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("ScriptError", m.py().get_type::<ScriptError>())?;
    m.add_class::<Program>()?;
    m.add_class::<Report>()?;
    m.add_class::<Session>()?;
    m.add_function(wrap_pyfunction!(compile, m)?)?;
    Ok(())
}
