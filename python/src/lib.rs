//! `polyroll._polyroll`: the Rust side of the Python package (`python/polyroll/`). Thin: each
//! function loads a configuration exactly as the CLI does (a preset or TOML text, then
//! `key=value` overrides), calls the same library function as the CLI, and hands back what the
//! CLI prints with `--json` (serde_json text, which Python's `json` reads to the same floats).
//! Rollouts and validation run with the interpreter released (`Python::detach`), so Python
//! threads and Ray workers run them in parallel. Every bad input is a `ValueError` whose message
//! is the CLI's error line without its `error: ` prefix.

// pyo3's macros expand to the unsafe FFI glue of a CPython extension module.
#![allow(unsafe_code)]

use polyroll_hardware::{ScheduleRequest, ServoId, schedule_design};
use polyroll_model::validate::{self, Level, Options};
use polyroll_model::{Config, Robot, rollout};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

mod run;

fn value_error(e: impl std::fmt::Display) -> PyErr {
    PyValueError::new_err(e.to_string())
}

/// The configuration of `preset` or `toml` with `overrides` (`key=value`), validated.
fn load(preset: Option<&str>, toml: Option<&str>, overrides: &[String]) -> PyResult<Config> {
    match (preset, toml) {
        (Some(name), None) => polyroll_model::presets::preset(name, overrides).map_err(value_error),
        (None, Some(text)) => {
            polyroll_model::config::from_toml_str(text, overrides).map_err(value_error)
        }
        _ => Err(PyValueError::new_err(
            "give a preset name or TOML text, not both",
        )),
    }
}

/// Loads and validates a configuration; returns it as TOML.
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, overrides=Vec::new()))]
fn load_config(
    preset: Option<&str>,
    toml: Option<&str>,
    overrides: Vec<String>,
) -> PyResult<String> {
    Ok(load(preset, toml, &overrides)?.to_toml())
}

/// Runs the configuration's rollout: (the summary as `simulate --json` prints it, the
/// trajectory as `simulate --out` writes trajectory.csv, or None without `record`).
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, overrides=Vec::new(), record=false))]
fn simulate(
    py: Python<'_>,
    preset: Option<&str>,
    toml: Option<&str>,
    overrides: Vec<String>,
    record: bool,
) -> PyResult<(String, Option<String>)> {
    let config = load(preset, toml, &overrides)?;
    py.detach(move || {
        let robot = Robot::build(&config).map_err(value_error)?;
        let run = rollout::run(&robot, record).map_err(value_error)?;
        let summary = serde_json::to_string_pretty(&run.summary).map_err(value_error)?;
        let trajectory = record.then(|| rollout::trajectory_csv(&run.trajectory));
        Ok((summary, trajectory))
    })
}

/// Validates the engine against the closed forms: the report as `validate --json` prints it.
#[pyfunction]
#[pyo3(signature = (quick=true, dt=Vec::new(), cases=Vec::new()))]
fn validate_engine(
    py: Python<'_>,
    quick: bool,
    dt: Vec<f64>,
    cases: Vec<String>,
) -> PyResult<String> {
    let options = Options {
        steps: dt,
        filters: cases,
        level: if quick { Level::Quick } else { Level::Full },
    };
    py.detach(move || {
        let report = validate::run(&options, |_, _, _| {}).map_err(value_error)?;
        serde_json::to_string_pretty(&report).map_err(value_error)
    })
}

/// The design's AX-12+ schedule report (feasibility, sizing, closed loop), as `schedule --json`
/// prints it; the options are `schedule`'s flags.
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, overrides=Vec::new(), ids=None, pulley_radius_m=None,
    voltage_v=None, load_derating=1.0, steps_per_cycle=None,
    cycles=1, exit_radius_m=None, no_speed_control=false, closed_loop=true, servo=None))]
#[allow(clippy::too_many_arguments)]
fn schedule(
    py: Python<'_>,
    preset: Option<&str>,
    toml: Option<&str>,
    overrides: Vec<String>,
    ids: Option<Vec<u8>>,
    pulley_radius_m: Option<f64>,
    voltage_v: Option<f64>,
    load_derating: f64,
    steps_per_cycle: Option<usize>,
    cycles: usize,
    exit_radius_m: Option<f64>,
    no_speed_control: bool,
    closed_loop: bool,
    servo: Option<String>,
) -> PyResult<String> {
    let config = load(preset, toml, &overrides)?;
    let ids = ids
        .map(|ids| {
            ids.into_iter()
                .map(ServoId::new)
                .collect::<Result<Vec<_>, _>>()
        })
        .transpose()
        .map_err(value_error)?;
    let request = ScheduleRequest {
        ids,
        servo,
        pulley_radius_m,
        voltage_v,
        load_derating,
        steps_per_cycle,
        cycles,
        exit_radius_m,
        no_speed_control,
        closed_loop,
    };
    py.detach(move || {
        let built = schedule_design(&config, &request).map_err(value_error)?;
        serde_json::to_string_pretty(&built.report).map_err(value_error)
    })
}

/// The analytical model of a design, as `analyze --json` prints it: the corrected model, or
/// with `faithful` the report's single-value MATLAB listing.
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, overrides=Vec::new(), faithful=false))]
fn analyze(
    preset: Option<&str>,
    toml: Option<&str>,
    overrides: Vec<String>,
    faithful: bool,
) -> PyResult<String> {
    use polyroll_model::analytic::{self, from_config, summary};
    let config = load(preset, toml, &overrides)?;
    let out = if faithful {
        let inputs = from_config::single_value_inputs(&config).map_err(value_error)?;
        summary::single_value_json(&analytic::faithful::single_value(&inputs).map_err(value_error)?)
    } else {
        let (geometry, inputs) = from_config::corrected_inputs(&config).map_err(value_error)?;
        summary::corrected_json(
            &analytic::evaluate_corrected(geometry, inputs).map_err(value_error)?,
        )
    };
    serde_json::to_string_pretty(&out).map_err(value_error)
}

/// The report's `rolling_check_general` of 12 genes in [0, 1], as `analyze --seed-genes
/// --json` prints it.
#[pyfunction]
fn analyze_genes(genes: Vec<f64>) -> PyResult<String> {
    use polyroll_model::analytic::{faithful, summary};
    let genes: [f64; 12] = genes
        .as_slice()
        .try_into()
        .map_err(|_| PyValueError::new_err("genes: exactly 12 values"))?;
    for (i, g) in genes.iter().enumerate() {
        if !(0.0..=1.0).contains(g) {
            return Err(PyValueError::new_err(format!(
                "g{} = {g} is out of range: allowed [0, 1]",
                i + 1
            )));
        }
    }
    let r = faithful::rolling_check_general(&genes).map_err(value_error)?;
    serde_json::to_string_pretty(&summary::general_json(&r)).map_err(value_error)
}

/// A frame's geometry, as `geometry --json` prints it.
#[pyfunction]
#[pyo3(signature = (shape, edge, sides=None, length=None))]
fn geometry(shape: &str, edge: f64, sides: Option<usize>, length: Option<f64>) -> PyResult<String> {
    use polyroll_model::frame::{FrameGeometry, FrameShape, geometry_report};
    let shape = FrameShape::from_name(shape, sides, length).map_err(value_error)?;
    let g = FrameGeometry::new(&shape, edge).map_err(value_error)?;
    serde_json::to_string_pretty(&geometry_report::rows(&g)).map_err(value_error)
}

/// The fitness the robot objective `objective` (`sim`, `robust`, `prototype`) of a design gives
/// `genes` (in [0, 1], over `genes_spec`, `--genes` text, default the objective's) with
/// `rng_seed`: what `polyroll optimize` evaluates.
#[pyfunction]
#[pyo3(signature = (preset=None, toml=None, overrides=Vec::new(), objective="sim",
    genes_spec=None, genes=Vec::new(), rng_seed=0))]
#[allow(clippy::too_many_arguments)]
fn objective_fitness(
    py: Python<'_>,
    preset: Option<&str>,
    toml: Option<&str>,
    overrides: Vec<String>,
    objective: &str,
    genes_spec: Option<&str>,
    genes: Vec<f64>,
    rng_seed: u64,
) -> PyResult<f64> {
    use polyroll_optimize::Objective;
    let config = load(preset, toml, &overrides)?;
    let objective =
        polyroll_optimize::objectives::SimObjective::for_kind(config, objective, genes_spec)
            .map_err(PyValueError::new_err)?;
    if genes.len() != objective.dimension() {
        return Err(PyValueError::new_err(format!(
            "genes: {} values for {} genes",
            genes.len(),
            objective.dimension()
        )));
    }
    py.detach(move || objective.evaluate(&genes, rng_seed))
        .map_err(PyValueError::new_err)
}

/// The genes of a robot objective: (config path, lo, hi) each, in order.
#[pyfunction]
#[pyo3(signature = (objective="sim", genes_spec=None))]
fn objective_genes(objective: &str, genes_spec: Option<&str>) -> PyResult<Vec<(String, f64, f64)>> {
    let genes = polyroll_optimize::objectives::genes_for(objective, genes_spec)
        .map_err(PyValueError::new_err)?;
    Ok(genes.into_iter().map(|g| (g.path, g.lo, g.hi)).collect())
}

/// An optimizer run whose evaluations the caller does: `ask()` a batch of (genes, seed),
/// `tell()` their fitness (None for a failed evaluation), until `ask()` gives None; the same
/// run as `polyroll optimize` with the same method, seed and fitness values.
#[pyclass(unsendable)]
struct Optimizer {
    run: Option<polyroll_optimize::AskTell>,
    done: Option<(
        Result<polyroll_optimize::RunResult, String>,
        polyroll_optimize::Optimizer,
    )>,
}

#[pymethods]
impl Optimizer {
    #[new]
    #[pyo3(signature = (method, dimension, seed=1, max_evaluations=None, max_generations=None,
        population=None, failure_penalty=-1e6))]
    fn new(
        method: &str,
        dimension: usize,
        seed: u64,
        max_evaluations: Option<u64>,
        max_generations: Option<u64>,
        population: Option<usize>,
        failure_penalty: f64,
    ) -> PyResult<Self> {
        use polyroll_optimize::{Budget, FnObjective, Method, RunSettings};
        let method = Method::from_name(method, population).ok_or_else(|| {
            PyValueError::new_err(format!(
                "method {method:?}: allowed {}",
                Method::NAMES.join(", ")
            ))
        })?;
        let budget = Budget {
            max_evaluations,
            max_generations,
            target_fitness: None,
        };
        let settings = RunSettings::new(seed, budget).with_penalty(failure_penalty);
        // The dimension check only: the run's evaluations come from the caller.
        let shape = FnObjective::new(dimension, |_: &[f64], _| Ok(0.0));
        let optimizer =
            polyroll_optimize::Optimizer::new(&shape, method, settings).map_err(value_error)?;
        Ok(Self {
            run: Some(polyroll_optimize::AskTell::start(optimizer)),
            done: None,
        })
    }

    /// The next batch, [(genes, seed)], or None when the run has ended.
    fn ask(&mut self, py: Python<'_>) -> PyResult<Option<polyroll_optimize::Batch>> {
        let Some(run) = self.run.as_mut() else {
            return Ok(None);
        };
        let batch = py.detach(|| run.ask()).map_err(value_error)?;
        if batch.is_none()
            && let Some(run) = self.run.take()
        {
            let (result, optimizer) = run.finish();
            self.done = Some((result.map_err(|e| e.to_string()), optimizer));
        }
        Ok(batch)
    }

    /// The fitness of the asked batch, in order (None: a failed evaluation, scored as the
    /// run's penalty and counted).
    fn tell(&mut self, fitness: Vec<Option<f64>>) -> PyResult<()> {
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the run has ended"))?;
        run.tell(
            fitness
                .into_iter()
                .map(|f| f.ok_or_else(|| "failed".to_string()))
                .collect(),
        )
        .map_err(value_error)
    }

    /// After the run: its history as JSON ({"history": [...], "best_fitness", "best_genes",
    /// "evaluations"}).
    fn result(&self) -> PyResult<String> {
        let (result, optimizer) = self
            .done
            .as_ref()
            .ok_or_else(|| PyValueError::new_err("ask until it gives None first"))?;
        let result = result
            .as_ref()
            .map_err(|e| PyValueError::new_err(e.clone()))?;
        let out = serde_json::json!({
            "history": optimizer.history(),
            "best_fitness": result.best_fitness,
            "best_genes": result.best_genes,
            "evaluations": optimizer.evaluations(),
        });
        serde_json::to_string_pretty(&out).map_err(value_error)
    }
}

/// The built-in presets: (name, description).
#[pyfunction]
fn presets() -> Vec<(String, String)> {
    polyroll_model::presets::PRESETS
        .iter()
        .map(|(name, description, _)| (name.to_string(), description.to_string()))
        .collect()
}

/// The module.
#[pymodule]
fn _polyroll(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(load_config, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(validate_engine, m)?)?;
    m.add_function(wrap_pyfunction!(schedule, m)?)?;
    m.add_function(wrap_pyfunction!(analyze, m)?)?;
    m.add_function(wrap_pyfunction!(analyze_genes, m)?)?;
    m.add_function(wrap_pyfunction!(geometry, m)?)?;
    m.add_function(wrap_pyfunction!(objective_fitness, m)?)?;
    m.add_function(wrap_pyfunction!(objective_genes, m)?)?;
    m.add_class::<Optimizer>()?;
    m.add_class::<run::Run>()?;
    m.add_class::<run::RobotObjective>()?;
    m.add_function(wrap_pyfunction!(presets, m)?)?;
    Ok(())
}
