//! The driver of Python's distributed run (`polyroll.distributed`): the run of `polyroll
//! optimize --out DIR` (the same folder, settings, checks and files, through
//! `polyroll_optimize::run_files`) whose evaluations the caller farms out, one (genome,
//! condition) rollout at a time, and tells back in index order; and the worker's side, a robot
//! objective that evaluates such rollouts.

use std::ops::ControlFlow;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

use polyroll_optimize::objectives::SimObjective;
use polyroll_optimize::run_files::{OpenRun, Problem, RunDir, RunRequest};
use polyroll_optimize::{AskTell, Batch, Objective};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use crate::value_error;

/// One condition's outcome as it crosses to Python and back: (fitness, None) or (None, the
/// failure's message).
type Outcome = (Option<f64>, Option<String>);

fn to_outcome(r: Result<f64, String>) -> Outcome {
    match r {
        Ok(f) => (Some(f), None),
        Err(m) => (None, Some(m)),
    }
}

fn from_outcome((f, m): Outcome) -> Result<f64, String> {
    match (f, m) {
        (Some(f), None) => Ok(f),
        (_, m) => Err(m.unwrap_or_else(|| "failed".into())),
    }
}

/// The folder's writer, shared with the run's thread, and the first error it met there.
struct Files {
    dir: RunDir,
    error: Option<String>,
    /// The last generation's (generation, best, mean, evaluations so far).
    last: Option<(u64, f64, f64, u64)>,
}

/// A run of `polyroll optimize` whose rollouts the caller evaluates.
#[pyclass(unsendable)]
pub struct Run {
    problem: Problem,
    files: Arc<Mutex<Files>>,
    run: Option<AskTell>,
    pending: Option<usize>,
    out: PathBuf,
}

#[pymethods]
impl Run {
    /// Opens the run in `out` (a new one, or with `resume` the one recorded there), with the
    /// settings of `polyroll optimize`'s flags of the same names; the design is `preset` or
    /// the TOML file `config`, with `overrides`. Errors are the CLI's, as `ValueError`.
    #[new]
    #[pyo3(signature = (out, resume=false, preset=None, config=None, overrides=Vec::new(),
        objective=None, method=None, seed=None, generations=None, budget=None,
        population=None, genes=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        out: PathBuf,
        resume: bool,
        preset: Option<String>,
        config: Option<String>,
        overrides: Vec<String>,
        objective: Option<String>,
        method: Option<String>,
        seed: Option<u64>,
        generations: Option<u64>,
        budget: Option<u64>,
        population: Option<usize>,
        genes: Option<String>,
    ) -> PyResult<Self> {
        let given = RunRequest {
            objective,
            method,
            seed,
            generations,
            budget,
            population,
            genes,
            preset,
            config,
            overrides,
        };
        if !given.needs_design() {
            return Err(PyValueError::new_err(
                "--objective analytic runs no rollouts: run it with polyroll optimize",
            ));
        }
        let OpenRun {
            problem,
            optimizer,
            dir,
            ..
        } = OpenRun::open(&given, &out, resume, |r| {
            polyroll_model::source::load(
                r.preset.as_deref(),
                r.config.as_deref().map(std::path::Path::new),
                &r.overrides,
            )
        })
        .map_err(value_error)?;
        // A resumed folder names its objective: one without rollouts has nothing to farm out
        // (checked before the run's thread starts, so nothing more is written there).
        if problem.sim().is_none() {
            return Err(PyValueError::new_err(
                "--objective analytic runs no rollouts: run it with polyroll optimize",
            ));
        }
        let files = Arc::new(Mutex::new(Files {
            dir,
            error: None,
            last: None,
        }));
        let writer = Arc::clone(&files);
        let run = AskTell::start_observing(optimizer, move |progress| {
            let Ok(mut f) = writer.lock() else {
                return ControlFlow::Break(());
            };
            let r = progress.record();
            f.last = Some((r.generation, r.best, r.mean, r.evaluations));
            match f.dir.after_generation(progress.optimizer()) {
                Ok(()) => ControlFlow::Continue(()),
                Err(e) => {
                    f.error = Some(e.to_string());
                    ControlFlow::Break(())
                }
            }
        });
        Ok(Self {
            problem,
            files,
            run: Some(run),
            pending: None,
            out,
        })
    }

    /// What a worker needs to rebuild the objective: (the design's TOML, the objective's
    /// name, the genes as `path=lo:hi,...`).
    fn worker_spec(&self) -> PyResult<(String, String, String)> {
        let sim = self.sim()?;
        let genes: Vec<String> = sim
            .genes()
            .iter()
            .map(|g| format!("{}={}:{}", g.path, g.lo, g.hi))
            .collect();
        Ok((
            sim.base().to_toml(),
            sim.kind().to_string(),
            genes.join(","),
        ))
    }

    /// Rollouts per evaluation (1 for sim, one per [robust] scenario otherwise).
    fn conditions(&self) -> PyResult<usize> {
        Ok(self.sim()?.conditions())
    }

    /// The next batch, [(genes, seed)], or None when the run has ended.
    fn ask(&mut self, py: Python<'_>) -> PyResult<Option<Batch>> {
        let Some(run) = self.run.as_mut() else {
            return Ok(None);
        };
        let batch = py.detach(|| run.ask()).map_err(value_error)?;
        self.pending = batch.as_ref().map(Vec::len);
        Ok(batch)
    }

    /// For each individual of the asked batch, in order, its conditions' outcomes in order,
    /// each (fitness, None) or (None, message); folded into its fitness as `polyroll optimize`
    /// folds them.
    fn tell(&mut self, outcomes: Vec<Vec<Outcome>>) -> PyResult<()> {
        let n = self
            .pending
            .ok_or_else(|| PyValueError::new_err("tell: no batch was asked"))?;
        let sim = self.sim()?;
        let m = sim.conditions();
        if outcomes.len() != n || outcomes.iter().any(|o| o.len() != m) {
            return Err(PyValueError::new_err(format!(
                "tell: expected {n} individuals of {m} conditions each"
            )));
        }
        let fitness = outcomes
            .into_iter()
            .map(|o| sim.fold(o.into_iter().map(from_outcome)))
            .collect();
        let run = self
            .run
            .as_mut()
            .ok_or_else(|| PyValueError::new_err("the run has ended"))?;
        run.tell(fitness).map_err(value_error)?;
        self.pending = None;
        Ok(())
    }

    /// After `ask()` gave None: writes the final files and returns (the `polyroll optimize
    /// --json` summary, or None when every evaluation failed; the first failure's message).
    fn finish(&mut self, py: Python<'_>) -> PyResult<(Option<String>, Option<String>)> {
        let run = self
            .run
            .take()
            .ok_or_else(|| PyValueError::new_err("the run has ended"))?;
        let (result, optimizer) = py.detach(|| run.finish());
        let mut files = self
            .files
            .lock()
            .map_err(|_| PyValueError::new_err("the run's writer failed"))?;
        if let Some(e) = files.error.take() {
            return Err(PyValueError::new_err(e));
        }
        result.map_err(value_error)?;
        let finished = files
            .dir
            .finish(&optimizer, &self.problem)
            .map_err(value_error)?;
        let first = finished.result.failures.first_message.clone();
        if finished.all_failed {
            return Ok((None, first));
        }
        let summary = serde_json::to_string_pretty(&finished.result.summary_json(&self.problem))
            .map_err(value_error)?;
        Ok((Some(summary), first))
    }

    /// The last completed generation: (generation, best, mean, evaluations so far), or None.
    #[getter]
    fn progress(&self) -> Option<(u64, f64, f64, u64)> {
        self.files.lock().ok().and_then(|f| f.last)
    }

    /// The run's folder.
    #[getter]
    fn out(&self) -> PathBuf {
        self.out.clone()
    }
}

impl Run {
    fn sim(&self) -> PyResult<&SimObjective> {
        self.problem
            .sim()
            .ok_or_else(|| PyValueError::new_err("not a robot objective"))
    }
}

/// A worker's robot objective: the `sim`, `robust` or `prototype` objective of a design over
/// genes, evaluating one (genome, condition) rollout at a time.
#[pyclass(frozen)]
pub struct RobotObjective {
    objective: SimObjective,
}

#[pymethods]
impl RobotObjective {
    /// The objective `objective` of the design `toml` over `genes` (`path=lo:hi,...`).
    #[new]
    fn new(toml: &str, objective: &str, genes: &str) -> PyResult<Self> {
        let config = polyroll_model::config::from_toml_str(toml, &[]).map_err(value_error)?;
        let objective = SimObjective::for_kind(config, objective, Some(genes))
            .map_err(PyValueError::new_err)?;
        Ok(Self { objective })
    }

    /// Rollouts per evaluation.
    fn conditions(&self) -> usize {
        self.objective.conditions()
    }

    /// Genes of a genome.
    fn dimension(&self) -> usize {
        self.objective.dimension()
    }

    /// Each (genes, condition) of `items`, in order: (fitness, None) or (None, message). Runs
    /// with the interpreter released; a panic is a failure, as in `polyroll optimize`.
    fn evaluate(&self, py: Python<'_>, items: Vec<(Vec<f64>, usize)>) -> Vec<Outcome> {
        py.detach(|| {
            items
                .iter()
                .map(|(genes, k)| {
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        self.objective.evaluate_condition(genes, *k)
                    }));
                    to_outcome(r.unwrap_or_else(|_| Err("the evaluation panicked".into())))
                })
                .collect()
        })
    }
}
