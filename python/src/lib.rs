//! `spanrod._spanrod`: the extension module under the Python package
//! `spanrod` (python/spanrod/). A thin binding of the `spanrod` library's
//! public API: scenes are read by [`spanrod::scene::Scene`], solved by
//! [`spanrod::scene::Scene::solve`] and viewed through the writers'
//! [`spanrod::output::table::Results`] (the numbers `spanrod solve --json`
//! writes); case tables are solved by [`spanrod::scene::sweep::run_cases`].
//! Every solve runs with the GIL released. The Python classes, the arrays
//! and the documentation are the package's (`__init__.py`); this module hands
//! it plain values: bytes of little-endian `f64`, lists and dicts.

use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList};
use spanrod::Options;
use spanrod::output::table::Results;
use spanrod::scene::sweep::{self, Cases};
use spanrod::scene::{Scene, SceneError, path};

/// A checked scene (`spanrod.Scene` holds one).
#[pyclass(frozen, module = "spanrod._spanrod", name = "_Scene")]
struct PyScene {
    scene: Scene,
}

/// The package's exception `name` (`SceneError`, `SolveError`), built with
/// `args`.
fn exception<'py, A>(py: Python<'py>, name: &str, args: A) -> PyErr
where
    A: pyo3::call::PyCallArgs<'py>,
{
    let built = py
        .import("spanrod._errors")
        .and_then(|m| m.getattr(name))
        .and_then(|cls| cls.call1(args));
    match built {
        Ok(e) => PyErr::from_value(e),
        Err(e) => e,
    }
}

/// The entry at the dotted `key` in `source`, when there is one.
fn value_at<'a>(source: &'a toml::Value, key: &str) -> Option<&'a toml::Value> {
    let mut here = source;
    for part in key.split('.') {
        here = match here {
            toml::Value::Table(t) => t.get(part)?,
            toml::Value::Array(a) => a.get(part.parse::<usize>().ok()?)?,
            _ => return None,
        };
    }
    Some(here)
}

/// A scene error as `spanrod.SceneError(message, key, value, rule)`: the
/// library's message, its key path, the value given at that key in `source`
/// (`None` when the key names no entry) and the rule (the message without the key).
fn scene_error(py: Python<'_>, e: &SceneError, source: Option<&toml::Value>) -> PyErr {
    let value: Option<Bound<'_, PyAny>> = source
        .filter(|_| !e.key.is_empty())
        .and_then(|s| value_at(s, &e.key))
        .and_then(|v| serde_json::to_string(v).ok())
        .and_then(|text| py.import("json").ok()?.call_method1("loads", (text,)).ok());
    exception(
        py,
        "SceneError",
        (e.to_string(), e.key.clone(), value, e.message.clone()),
    )
}

/// A library error as a Python exception: a scene error or a refused model
/// as `SceneError`, a failed solve as `SolveError` with the solver's record.
fn error(py: Python<'_>, e: &spanrod::Error, source: Option<&toml::Value>) -> PyErr {
    match e {
        spanrod::Error::Scene(s) => scene_error(py, s, source),
        spanrod::Error::Solve(s) => {
            let report = s.report();
            let history: Vec<(f64, f64, f64, f64)> = report
                .map(|r| {
                    r.iterations
                        .iter()
                        .map(|i| (i.lambda, i.residual, i.step, i.damping))
                        .collect()
                })
                .unwrap_or_default();
            let stop = report.map(|r| snake(&format!("{:?}", r.stop)));
            let residual = report.map(|r| r.residual);
            let path = report.map(|r| r.path.clone()).unwrap_or_default();
            exception(
                py,
                "SolveError",
                (s.to_string(), stop, residual, history, path),
            )
        }
        spanrod::Error::ModesUnsettled { .. } => exception(py, "SolveError", (e.to_string(),)),
        other => exception(
            py,
            "SceneError",
            (
                other.to_string(),
                String::new(),
                None::<String>,
                other.to_string(),
            ),
        ),
    }
}

/// `MaxIterations` as `max_iterations`.
fn snake(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            out.push('_');
        }
        out.extend(c.to_lowercase());
    }
    out
}

/// A checked scene from a TOML value.
fn checked(py: Python<'_>, source: toml::Value) -> PyResult<PyScene> {
    match Scene::from_value(source.clone()) {
        Ok(scene) => Ok(PyScene { scene }),
        Err(e) => Err(scene_error(py, &e, Some(&source))),
    }
}

#[pymethods]
impl PyScene {
    /// The scene's source as JSON text (tables as objects).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.scene.source).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// The scene's source as TOML text.
    fn to_toml(&self) -> PyResult<String> {
        toml::to_string(&self.scene.source).map_err(|e| PyValueError::new_err(e.to_string()))
    }

    /// A new scene: this one with each `(key, value)` set in turn, as
    /// `spanrod sweep --set` does, then checked.
    fn with_values(&self, py: Python<'_>, values: Vec<(String, f64)>) -> PyResult<PyScene> {
        let mut source = self.scene.source.clone();
        for (key, v) in &values {
            if let Err(e) = path::set(&mut source, key, *v) {
                return Err(exception(
                    py,
                    "SceneError",
                    (e.to_string(), e.key.clone(), *v, e.message.clone()),
                ));
            }
        }
        checked(py, source)
    }

    /// The dotted key of every number in the scene (what `with_values` and a
    /// case table can set).
    fn numbers(&self) -> Vec<String> {
        path::numbers(&self.scene.source)
    }

    /// The output columns of a sweep of this scene, in order.
    fn output_names(&self) -> Vec<&'static str> {
        sweep::output_names(&self.scene)
    }
}

/// Reads and checks a scene from TOML text.
#[pyfunction]
fn scene_from_toml(py: Python<'_>, text: &str) -> PyResult<PyScene> {
    let table = spanrod::scene::parse_toml(text).map_err(|e| scene_error(py, &e, None))?;
    checked(py, toml::Value::Table(table))
}

/// Reads and checks a scene from JSON text of the same tables.
#[pyfunction]
fn scene_from_json(py: Python<'_>, text: &str) -> PyResult<PyScene> {
    let value: toml::Value = serde_json::from_str(text).map_err(|e| {
        exception(
            py,
            "SceneError",
            (
                format!("not a scene table: {e}"),
                String::new(),
                None::<String>,
                format!("not a scene table: {e}"),
            ),
        )
    })?;
    checked(py, value)
}

/// `values` as bytes of little-endian f64.
fn bytes<'py>(py: Python<'py>, values: impl Iterator<Item = f64>) -> Bound<'py, PyBytes> {
    let raw: Vec<u8> = values.flat_map(f64::to_le_bytes).collect();
    PyBytes::new(py, &raw)
}

/// The node columns of `r` as `{name: (bytes, width)}`: the fields of the
/// JSON nodes, from the same [`Results`] the JSON writer reads.
fn columns<'py>(py: Python<'py>, r: &Results) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let n = r.nodes;
    let put =
        |name: &str, width: usize, v: Vec<f64>| d.set_item(name, (bytes(py, v.into_iter()), width));
    put("s", 1, n.iter().map(|p| p.s).collect())?;
    put("r", 3, n.iter().flat_map(|p| p.r).collect())?;
    put("q", 4, n.iter().flat_map(|p| p.q).collect())?;
    put("force", 3, n.iter().flat_map(|p| p.force).collect())?;
    put("moment", 3, n.iter().flat_map(|p| p.moment).collect())?;
    put(
        "force_body",
        3,
        n.iter().flat_map(|p| p.force_body).collect(),
    )?;
    put(
        "moment_body",
        3,
        n.iter().flat_map(|p| p.moment_body).collect(),
    )?;
    put("curvature", 3, n.iter().flat_map(|p| p.curvature).collect())?;
    if let Some(st) = r.stresses {
        put(
            "effective_tension",
            1,
            st.iter().map(|s| s.effective_tension).collect(),
        )?;
        put(
            "true_tension",
            1,
            st.iter().map(|s| s.true_tension).collect(),
        )?;
        put("mises", 1, st.iter().map(|s| s.mises).collect())?;
        if r.pressures {
            // NaN where the JSON node has no `mises_triaxial`.
            put(
                "mises_triaxial",
                1,
                st.iter()
                    .map(|s| s.mises_triaxial.unwrap_or(f64::NAN))
                    .collect(),
            )?;
        }
    }
    if let Some(c) = r.contact {
        put("contact_force", 1, c.node_force.clone())?;
        put("contact_force_per_length", 1, c.node_per_length.clone())?;
        if let Some(f) = &c.friction {
            put("friction_force", 1, f.force.clone())?;
            put("friction_force_per_length", 1, f.per_length.clone())?;
            if let Some(l) = &f.lateral {
                put("lateral_friction_force", 1, l.force.clone())?;
                put("lateral_friction_force_per_length", 1, l.per_length.clone())?;
            }
        }
    }
    Ok(d)
}

/// Solves `scene` with the GIL released; returns the report's scalars and
/// the node columns.
#[pyfunction]
#[pyo3(signature = (scene, threads = 1))]
fn solve<'py>(py: Python<'py>, scene: &PyScene, threads: usize) -> PyResult<Bound<'py, PyDict>> {
    // As `spanrod solve --threads`: one thread, or two eliminating from both ends.
    if !(1..=2).contains(&threads) {
        return Err(PyValueError::new_err(format!(
            "threads = {threads}: must be 1 or 2 (as spanrod solve --threads)"
        )));
    }
    let options = Options::default()
        .with_threads(threads)
        .map_err(|e| PyValueError::new_err(format!("threads: {e}")))?;
    let scene = &scene.scene;
    let solved = py
        .detach(|| scene.solve(options))
        .map_err(|e| error(py, &e, Some(&scene.source)))?;
    let r = solved.results();
    let d = PyDict::new(py);
    d.set_item("converged", true)?;
    d.set_item("iterations", r.iterations())?;
    d.set_item("residual", r.report.residual)?;
    d.set_item("tolerance", r.tolerance)?;
    d.set_item("seconds", r.seconds)?;
    d.set_item("load_steps", r.report.path.len())?;
    d.set_item("iterations_all_starts", r.report.iterations_all_starts())?;
    d.set_item("load_steps_all_starts", r.report.load_steps_all_starts())?;
    let starts = PyList::empty(py);
    for a in r.report.starts() {
        let item = PyDict::new(py);
        item.set_item("start", a.start())?;
        item.set_item("converged", a.converged())?;
        item.set_item("error", a.error())?;
        item.set_item("iterations", a.iterations())?;
        item.set_item("load_steps", a.load_steps())?;
        item.set_item("reached", a.reached())?;
        starts.append(item)?;
    }
    d.set_item("starts", starts)?;
    d.set_item("warnings", r.warnings())?;
    let crossings = PyList::empty(py);
    for c in &r.report.sign_changes {
        let item = PyDict::new(py);
        item.set_item("from_lambda", c.from_lambda)?;
        item.set_item("to_lambda", c.to_lambda)?;
        item.set_item(
            "test",
            match c.crossing {
                spanrod::Crossing::Determinant => "determinant",
                spanrod::Crossing::PairedEigenvalues => "paired_eigenvalues",
            },
        )?;
        item.set_item("kind", c.kind.name())?;
        item.set_item("located", c.located)?;
        crossings.append(item)?;
    }
    d.set_item("critical_points", crossings)?;
    let switches = PyList::empty(py);
    for b in &r.report.branch_switches {
        let item = PyDict::new(py);
        item.set_item("critical_lambda", b.critical_lambda)?;
        item.set_item("to_lambda", b.to_lambda)?;
        item.set_item("kind", b.kind.name())?;
        item.set_item("change", b.change)?;
        switches.append(item)?;
    }
    d.set_item("branch_switches", switches)?;
    // The answer's stability, as the JSON states it.
    d.set_item("stability", r.report.stability.name())?;
    d.set_item(
        "unstable_directions",
        r.report.stability.unstable_directions(),
    )?;
    d.set_item(
        "stability_reason",
        match r.report.stability {
            spanrod::Stability::Undetermined(why) => Some(why.to_string()),
            _ => None,
        },
    )?;
    d.set_item("unconfirmed_crossings", r.report.unconfirmed_crossings)?;
    d.set_item("crossings_relaxed", r.report.crossings_relaxed)?;
    d.set_item("load_path_scheme", r.load_path_scheme)?;
    d.set_item("correction_iterations", r.correction_iterations)?;
    d.set_item("elimination_threads", r.report.elimination_threads)?;
    let e = r.ends;
    d.set_item(
        "reactions",
        (
            (e.force[0].to_vec(), e.moment[0].to_vec()),
            (e.force[1].to_vec(), e.moment[1].to_vec()),
        ),
    )?;
    // The JSON's `seabed` value, `None` without a seabed.
    match r.contact {
        Some(c) => d.set_item(
            "seabed",
            python_value(py, &spanrod::output::json::seabed(c))?,
        )?,
        None => d.set_item("seabed", py.None())?,
    }
    d.set_item("columns", columns(py, &r)?)?;
    // The solve itself, for what is computed only when asked: the end
    // stiffness (`Solution.stiffness`).
    d.set_item("native", PySolved { solved })?;
    Ok(d)
}

/// One converged solve, held by its `Solution` for what is computed only
/// when asked for.
#[pyclass(frozen, module = "spanrod._spanrod", name = "_Solved")]
struct PySolved {
    solved: spanrod::output::table::Solved,
}

#[pymethods]
impl PySolved {
    /// The JSON's `stiffness` value as Python objects (so that `to_dict` is
    /// the document `spanrod solve --json` writes, number for number),
    /// computed with the GIL released the first time it is asked for.
    fn stiffness<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let solved = &self.solved;
        let value = py.detach(|| spanrod::output::json::stiffness(solved.stiffness()));
        python_value(py, &value)
    }
}

/// `value` as the Python objects `json.loads` makes of its text (dict,
/// list, str, int, float, bool, None), without the text: a JSON number
/// that is an integer becomes an `int`, any other a `float` of the same
/// `f64` (the text is the shortest that reads back as it).
fn python_value<'py>(py: Python<'py>, value: &serde_json::Value) -> PyResult<Bound<'py, PyAny>> {
    use pyo3::IntoPyObjectExt;
    use serde_json::Value;
    match value {
        Value::Null => Ok(py.None().into_bound(py)),
        Value::Bool(b) => b.into_bound_py_any(py),
        Value::Number(n) => match (n.as_u64(), n.as_i64()) {
            (Some(u), _) => u.into_bound_py_any(py),
            (None, Some(i)) => i.into_bound_py_any(py),
            _ => n.as_f64().unwrap_or(f64::NAN).into_bound_py_any(py),
        },
        Value::String(s) => s.into_bound_py_any(py),
        Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(python_value(py, item)?)?;
            }
            Ok(list.into_any())
        }
        Value::Object(map) => {
            let dict = PyDict::new(py);
            for (k, v) in map {
                dict.set_item(k, python_value(py, v)?)?;
            }
            Ok(dict.into_any())
        }
    }
}

/// Solves a case table (`keys`, one row of values per case) in chains of
/// `chain` consecutive cases on up to `threads` threads, with the GIL
/// released; returns `{column: list}`: the keys, `converged`, the outputs,
/// `iterations`, `warm` and `error`.
#[pyfunction]
#[pyo3(signature = (scene, keys, rows, chain = sweep::CHAIN, threads = 1))]
fn sweep_cases<'py>(
    py: Python<'py>,
    scene: &PyScene,
    keys: Vec<String>,
    rows: Vec<Vec<f64>>,
    chain: usize,
    threads: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if chain == 0 || threads == 0 {
        return Err(PyValueError::new_err(format!(
            "chain = {chain}, threads = {threads}: both must be at least 1"
        )));
    }
    let cases = Cases::new(keys, rows).map_err(|m| {
        exception(
            py,
            "SceneError",
            (m.clone(), String::new(), None::<String>, m),
        )
    })?;
    let base = &scene.scene;
    let scenes = cases
        .scenes(&base.source)
        .map_err(|e| scene_error(py, &e, Some(&base.source)))?;
    let points = py.detach(|| sweep::run_cases(&scenes, &cases, chain, threads, &|| {}));
    let d = PyDict::new(py);
    for (k, key) in cases.keys.iter().enumerate() {
        d.set_item(key, cases.rows.iter().map(|r| r[k]).collect::<Vec<f64>>())?;
    }
    d.set_item(
        "converged",
        points.iter().map(|p| p.converged).collect::<Vec<_>>(),
    )?;
    let names = sweep::output_names(base);
    for (k, name) in names.iter().enumerate() {
        let column: Vec<f64> = points
            .iter()
            .map(|p| p.outputs.get(k).copied().unwrap_or(f64::NAN))
            .collect();
        d.set_item(*name, column)?;
    }
    d.set_item(
        "iterations",
        points.iter().map(|p| p.iterations).collect::<Vec<_>>(),
    )?;
    d.set_item("warm", points.iter().map(|p| p.warm).collect::<Vec<_>>())?;
    // As the CSV's: empty (None) where the point failed or is undetermined.
    d.set_item(
        "stability",
        points
            .iter()
            .map(|p| p.stability.map(|s| s.name()))
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "unstable_directions",
        points
            .iter()
            .map(|p| p.stability.and_then(|s| s.unstable_directions()))
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "error",
        points.iter().map(|p| p.error.clone()).collect::<Vec<_>>(),
    )?;
    Ok(d)
}

/// The critical loads of `scene` by `method` ("nonlinear", "linear" or
/// "both", as `spanrod buckle --method`), with the GIL released; returns the
/// JSON text `spanrod buckle --json` writes.
#[pyfunction]
#[pyo3(signature = (scene, up_to, modes = 1, method = "nonlinear", reference_multiplier = 0.0))]
fn buckle(
    py: Python<'_>,
    scene: &PyScene,
    up_to: f64,
    modes: usize,
    method: &str,
    reference_multiplier: f64,
) -> PyResult<String> {
    let (nonlinear, linear) = match method {
        "nonlinear" => (true, false),
        "linear" => (false, true),
        "both" => (true, true),
        other => {
            return Err(PyValueError::new_err(format!(
                "method = {other:?}: must be \"nonlinear\", \"linear\" or \"both\" (as spanrod buckle --method)"
            )));
        }
    };
    if linear && modes == 0 {
        return Err(PyValueError::new_err(format!(
            "modes = {modes}: the linearised method computes the lowest `modes` critical loads; at least 1"
        )));
    }
    let s = &scene.scene;
    let result = py.detach(|| -> Result<String, spanrod::Error> {
        let n = nonlinear
            .then(|| spanrod::buckle::critical_loads(s, up_to, modes, Options::default()))
            .transpose()?;
        let l = linear
            .then(|| {
                spanrod::buckle::linearised_critical_loads(
                    s,
                    up_to,
                    reference_multiplier,
                    modes,
                    Options::default(),
                )
            })
            .transpose()?;
        Ok(spanrod::buckle::render_json_of(n.as_ref(), l.as_ref()))
    });
    result.map_err(|e| error(py, &e, Some(&s.source)))
}

/// The `count` lowest natural modes of `scene` about its static equilibrium
/// ([`spanrod::modes::natural_modes`]), each inertia part given replacing the
/// scene's along the whole rod, with the GIL released; returns the JSON text
/// `spanrod modes --json` writes.
#[pyfunction]
#[pyo3(signature = (scene, count = 6, mass_per_length = None, added_mass_per_length = None, rotary_per_length = None))]
fn modes(
    py: Python<'_>,
    scene: &PyScene,
    count: usize,
    mass_per_length: Option<f64>,
    added_mass_per_length: Option<f64>,
    rotary_per_length: Option<Vec<f64>>,
) -> PyResult<String> {
    let rotary_per_length = match rotary_per_length.as_deref() {
        None => None,
        Some(&[i1, i2, j]) => Some([i1, i2, j]),
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "rotary_per_length: {} values; give three, (I1, I2, J) in kg m (as spanrod modes --rotary-per-length)",
                other.len()
            )));
        }
    };
    let given = spanrod::scene::inertia::Given {
        mass_per_length,
        added_mass_per_length,
        rotary_per_length,
    };
    let s = &scene.scene;
    let result = py.detach(|| {
        spanrod::modes::natural_modes(s, &given, count, Options::default())
            .map(|answer| spanrod::modes::render_json(&answer))
    });
    result.map_err(|e| error(py, &e, Some(&s.source)))
}

#[pymodule]
fn _spanrod(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyScene>()?;
    m.add_class::<PySolved>()?;
    m.add_function(wrap_pyfunction!(scene_from_toml, m)?)?;
    m.add_function(wrap_pyfunction!(scene_from_json, m)?)?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(sweep_cases, m)?)?;
    m.add_function(wrap_pyfunction!(buckle, m)?)?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add("CHAIN", sweep::CHAIN)?;
    Ok(())
}
