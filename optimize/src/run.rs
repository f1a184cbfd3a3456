//! The run: a loop of generations under a budget, with records, best-ever tracking, a
//! per-generation callback and checkpoints.
//!
//! [`Optimizer::step`] is one generation:
//! 1. stop?     — (budget, counters, method state) => a [`StopReason`] before starting, or go on
//! 2. step      — (method, state, objective, seed, generation) => new state, evaluated individuals
//! 3. best      — (best so far, individuals in index order) => best ever (first among equals)
//! 4. record    — => [`GenerationRecord`]; target fitness and convergence set the stop reason
//!
//! Evaluation runs on the current rayon pool: call inside `pool.install(..)` to choose the
//! threads. Nothing but wall-clock time depends on the pool.

use std::ops::ControlFlow;
use std::time::Instant;

use crate::budget::StopReason;
use crate::checkpoint::{CHECKPOINT_FORMAT, Checkpoint};
use crate::error::{OptimizeError, Result, ensure};
use crate::evaluate::Generation;
use crate::guard::{FailureStats, Guarded};
use crate::methods::{Method, MethodState};
use crate::objective::Objective;
use crate::record::{GenerationRecord, Individual, RunResult};
use crate::settings::RunSettings;

/// A run in progress: method, settings, state and everything recorded so far.
///
/// ```
/// use polyroll_optimize::{Budget, Method, NelderMeadParams, Optimizer, RunSettings};
/// use polyroll_optimize::test_functions::Sphere;
///
/// let sphere = Sphere::new(2)?;
/// let method = Method::NelderMead(NelderMeadParams::default());
/// let mut run = Optimizer::new(&sphere, method, RunSettings::new(1, Budget::evaluations(400)))?;
/// while let Some(record) = run.step(&sphere)? {
///     let _ = (record.generation, record.best); // drive a progress bar, write a checkpoint...
/// }
/// let result = run.result().expect("at least one generation ran");
/// assert!(result.best_fitness > -1e-6);
/// # Ok::<(), polyroll_optimize::OptimizeError>(())
/// ```
#[derive(Debug, Clone)]
pub struct Optimizer {
    method: Method,
    settings: RunSettings,
    dimension: usize,
    state: MethodState,
    generation: u64,
    evaluations: u64,
    failures: FailureStats,
    best: Option<Individual>,
    history: Vec<GenerationRecord>,
    individuals: Option<Vec<Individual>>,
    last_evaluated: Vec<Individual>,
    stop: Option<StopReason>,
    wall_before_s: f64,
    session_start: Option<Instant>,
}

/// What the per-generation callback of [`Optimizer::run_with`] sees.
pub struct Progress<'a> {
    optimizer: &'a Optimizer,
}

impl Progress<'_> {
    /// The generation just completed.
    pub fn record(&self) -> &GenerationRecord {
        self.optimizer
            .history
            .last()
            .expect("progress is reported after a generation")
    }

    /// The individuals evaluated in that generation, in index order (for `individuals.csv`).
    pub fn evaluated(&self) -> &[Individual] {
        &self.optimizer.last_evaluated
    }

    /// The best individual so far.
    pub fn best(&self) -> &Individual {
        self.optimizer
            .best
            .as_ref()
            .expect("progress is reported after a generation")
    }

    /// Fraction of the budget used, in [0, 1] (for an ETA).
    pub fn fraction_done(&self) -> f64 {
        self.optimizer.fraction_done()
    }

    /// A checkpoint of the run as it stands: resuming it continues exactly where this left off.
    /// It holds the whole history (and the individuals, if recorded), so for runs of many cheap
    /// generations (Nelder-Mead: one per iteration) write it every few generations or seconds.
    pub fn checkpoint(&self) -> Checkpoint {
        self.optimizer.checkpoint()
    }

    /// The whole optimizer, read-only.
    pub fn optimizer(&self) -> &Optimizer {
        self.optimizer
    }
}

impl Optimizer {
    /// Validates the method for `objective`'s dimension and the settings, and prepares the first
    /// generation (nothing is evaluated yet).
    pub fn new(objective: &dyn Objective, method: Method, settings: RunSettings) -> Result<Self> {
        let dimension = objective.dimension();
        method.validate(dimension)?;
        settings.validate()?;
        let state = method.init(dimension, settings.seed);
        let first = method.max_next_evaluations(&state);
        if let Some(max) = settings.budget.max_evaluations {
            ensure(
                max >= first,
                "budget.max_evaluations",
                max,
                format!(
                    "must be >= {first}, the evaluations of {}'s first generation",
                    method.name()
                ),
            )?;
        }
        Ok(Self {
            individuals: settings.record_individuals.then(Vec::new),
            method,
            settings,
            dimension,
            state,
            generation: 0,
            evaluations: 0,
            failures: FailureStats::default(),
            best: None,
            history: Vec::new(),
            last_evaluated: Vec::new(),
            stop: None,
            wall_before_s: 0.0,
            session_start: None,
        })
    }

    /// Rebuilds a run from a checkpoint (validated against its own method and settings). A run
    /// stopped by budget, target or callback is re-examined at the next step, so a checkpoint
    /// whose budget was raised continues; a converged run stays finished.
    pub fn from_checkpoint(checkpoint: Checkpoint) -> Result<Self> {
        let c = checkpoint;
        let bad = |m: String| Err(OptimizeError::Checkpoint(m));
        if c.format != CHECKPOINT_FORMAT {
            return bad(format!(
                "format {} is not the supported format {CHECKPOINT_FORMAT}",
                c.format
            ));
        }
        c.method.validate(c.dimension)?;
        c.settings.validate()?;
        c.method.check_state(&c.state, c.dimension)?;
        if c.history.len() as u64 != c.generation {
            return bad(format!(
                "{} history records for {} generations",
                c.history.len(),
                c.generation
            ));
        }
        if c.best.is_some() != (c.generation > 0) {
            return bad("a best individual exists exactly when a generation has run".into());
        }
        if let Some(last) = c.history.last()
            && last.evaluations != c.evaluations
        {
            return bad(format!(
                "evaluations {} differ from the last record's {}",
                c.evaluations, last.evaluations
            ));
        }
        if c.individuals.is_some() != c.settings.record_individuals {
            return bad("individuals are present exactly when record_individuals is set".into());
        }
        let stop = c
            .stop
            .filter(|reason| matches!(reason, StopReason::Converged(_)));
        Ok(Self {
            method: c.method,
            settings: c.settings,
            dimension: c.dimension,
            state: c.state,
            generation: c.generation,
            evaluations: c.evaluations,
            failures: c.failures,
            best: c.best,
            history: c.history,
            individuals: c.individuals,
            last_evaluated: Vec::new(),
            stop,
            wall_before_s: c.wall_s,
            session_start: None,
        })
    }

    /// Runs one generation. `Ok(None)` when the run has ended (see [`Optimizer::stop_reason`]).
    pub fn step(&mut self, objective: &dyn Objective) -> Result<Option<&GenerationRecord>> {
        self.step_observing(objective, &mut |_, _| {})
    }

    /// [`Optimizer::step`], calling `progress(done, total)` during a generation that evaluates
    /// in windows (a grid4 round of 4^d combinations), for a progress bar with an ETA.
    pub fn step_observing(
        &mut self,
        objective: &dyn Objective,
        progress: &mut dyn FnMut(u64, u64),
    ) -> Result<Option<&GenerationRecord>> {
        if objective.dimension() != self.dimension {
            return Err(OptimizeError::DimensionMismatch {
                what: "objective.dimension()".into(),
                expected: self.dimension,
                got: objective.dimension(),
            });
        }
        // 1. stop? (budget, counters, method state) => reason, before any evaluation
        if self.stop.is_none() {
            self.stop = self.stop_before_next();
        }
        if self.stop.is_some() {
            return Ok(None);
        }
        let started = *self.session_start.get_or_insert_with(Instant::now);

        // 2. step: (method, state, objective, seed, generation) => state, evaluated individuals
        let guard = Guarded::new(objective, self.settings.failure_penalty)?;
        let mut generation = Generation::new(
            &guard,
            self.settings.seed,
            self.generation,
            self.best.as_ref(),
            &mut self.failures,
            progress,
        );
        let output = self.method.step(&mut self.state, &mut generation)?;
        let evaluated = std::mem::take(&mut generation.evaluated);
        let count = generation.count();

        // 3. best: first strictly better individual in index order replaces it
        let mut generation_best = f64::NEG_INFINITY;
        for individual in &evaluated {
            generation_best = generation_best.max(individual.fitness);
            if self
                .best
                .as_ref()
                .is_none_or(|b| individual.fitness > b.fitness)
            {
                self.best = Some(individual.clone());
            }
        }
        let best = self.best.as_ref().map_or(generation_best, |b| b.fitness);

        // 4. record
        self.evaluations += count;
        let (mean, stdev) = output.population;
        self.history.push(GenerationRecord {
            generation: self.generation,
            method: output.kind,
            best,
            generation_best: if evaluated.is_empty() {
                best
            } else {
                generation_best
            },
            mean,
            stdev,
            evaluations: self.evaluations,
            failures: self.failures.total,
            wall_s: self.wall_before_s + started.elapsed().as_secs_f64(),
        });
        if let Some(all) = &mut self.individuals {
            all.extend(evaluated.iter().cloned());
        }
        self.last_evaluated = evaluated;
        self.generation += 1;
        if self
            .settings
            .budget
            .target_fitness
            .is_some_and(|target| best >= target)
        {
            self.stop = Some(StopReason::TargetReached);
        } else if let Some(detail) = output.converged {
            self.stop = Some(StopReason::Converged(detail));
        }
        Ok(self.history.last())
    }

    fn stop_before_next(&self) -> Option<StopReason> {
        let budget = &self.settings.budget;
        if let (Some(target), Some(best)) = (budget.target_fitness, &self.best)
            && best.fitness >= target
        {
            return Some(StopReason::TargetReached);
        }
        if budget
            .max_generations
            .is_some_and(|max| self.generation >= max)
        {
            return Some(StopReason::MaxGenerations);
        }
        let next = self.method.max_next_evaluations(&self.state);
        if budget
            .max_evaluations
            .is_some_and(|max| self.evaluations + next > max)
        {
            return Some(StopReason::MaxEvaluations);
        }
        None
    }

    /// Runs to the end.
    pub fn run(&mut self, objective: &dyn Objective) -> Result<RunResult> {
        self.run_with(objective, |_| ControlFlow::Continue(()))
    }

    /// Runs to the end, calling `observer` after every generation (progress bars, checkpoint
    /// files via [`Progress::checkpoint`]); `ControlFlow::Break(())` stops the run with
    /// [`StopReason::Interrupted`].
    pub fn run_with(
        &mut self,
        objective: &dyn Objective,
        mut observer: impl FnMut(&Progress<'_>) -> ControlFlow<()>,
    ) -> Result<RunResult> {
        while self.step(objective)?.is_some() {
            if observer(&Progress { optimizer: self }).is_break() {
                self.stop = Some(StopReason::Interrupted);
                break;
            }
        }
        self.result().ok_or_else(|| {
            OptimizeError::Checkpoint("the run ended before its first generation".into())
        })
    }

    /// The result so far; None before the first generation. While the run has not ended its
    /// stop reason reads [`StopReason::Interrupted`].
    pub fn result(&self) -> Option<RunResult> {
        let best = self.best.clone()?;
        Some(RunResult {
            best_genes: best.genes.clone(),
            best_fitness: best.fitness,
            best,
            evaluations: self.evaluations,
            generations: self.generation,
            failures: self.failures.clone(),
            history: self.history.clone(),
            individuals: self.individuals.clone(),
            stop_reason: self.stop.clone().unwrap_or(StopReason::Interrupted),
            wall_s: self.wall_s(),
        })
    }

    /// The complete state of the run, to write as JSON and [`Optimizer::from_checkpoint`] later.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            format: CHECKPOINT_FORMAT,
            method: self.method.clone(),
            settings: self.settings.clone(),
            dimension: self.dimension,
            generation: self.generation,
            evaluations: self.evaluations,
            failures: self.failures.clone(),
            best: self.best.clone(),
            history: self.history.clone(),
            individuals: self.individuals.clone(),
            state: self.state.clone(),
            stop: self.stop.clone(),
            wall_s: self.wall_s(),
        }
    }

    /// Fraction of the budget used, in [0, 1]: the larger of evaluations / max_evaluations and
    /// generations / max_generations.
    pub fn fraction_done(&self) -> f64 {
        let budget = &self.settings.budget;
        let by_evaluations = budget
            .max_evaluations
            .map_or(0.0, |m| self.evaluations as f64 / m as f64);
        let by_generations = budget
            .max_generations
            .map_or(0.0, |m| self.generation as f64 / m as f64);
        by_evaluations.max(by_generations).clamp(0.0, 1.0)
    }

    /// The share of the budget the next generation will use at most, in [0, 1] (to move a
    /// progress bar within a long generation).
    pub fn next_share(&self) -> f64 {
        let budget = &self.settings.budget;
        let by_evaluations = budget.max_evaluations.map_or(0.0, |m| {
            self.method.max_next_evaluations(&self.state) as f64 / m as f64
        });
        let by_generations = budget.max_generations.map_or(0.0, |m| 1.0 / m as f64);
        by_evaluations.max(by_generations).clamp(0.0, 1.0)
    }

    /// Wall-clock seconds so far, over all sessions.
    pub fn wall_s(&self) -> f64 {
        self.wall_before_s
            + self
                .session_start
                .map_or(0.0, |s| s.elapsed().as_secs_f64())
    }

    /// The method and its parameters.
    pub fn method(&self) -> &Method {
        &self.method
    }

    /// The settings.
    pub fn settings(&self) -> &RunSettings {
        &self.settings
    }

    /// The method's current state.
    pub fn state(&self) -> &MethodState {
        &self.state
    }

    /// Number of genes.
    pub fn dimension(&self) -> usize {
        self.dimension
    }

    /// Generations run.
    pub fn generation(&self) -> u64 {
        self.generation
    }

    /// Evaluations used.
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// The best individual so far.
    pub fn best(&self) -> Option<&Individual> {
        self.best.as_ref()
    }

    /// One record per generation so far.
    pub fn history(&self) -> &[GenerationRecord] {
        &self.history
    }

    /// The individuals of the last generation run (in this session), in index order.
    pub fn last_evaluated(&self) -> &[Individual] {
        &self.last_evaluated
    }

    /// Failure counts so far.
    pub fn failures(&self) -> &FailureStats {
        &self.failures
    }

    /// Why the run ended, once it has.
    pub fn stop_reason(&self) -> Option<&StopReason> {
        self.stop.as_ref()
    }
}

/// Runs `method` on `objective` to the end: [`Optimizer::new`] then [`Optimizer::run`].
///
/// ```
/// use polyroll_optimize::{optimize, Budget, CmaesParams, Method, RunSettings};
/// use polyroll_optimize::test_functions::Sphere;
///
/// let sphere = Sphere::new(3)?; // maximises -|x - 1|^2 over [-5.12, 5.12]^3
/// let method = Method::Cmaes(CmaesParams::default());
/// let result = optimize(&sphere, method, RunSettings::new(7, Budget::evaluations(2_000)))?;
/// assert!(result.best_fitness > -1e-8);
/// let x = sphere.bounds().decode(&result.best_genes)?;
/// assert!((x[0] - 1.0).abs() < 1e-3);
/// # Ok::<(), polyroll_optimize::OptimizeError>(())
/// ```
pub fn optimize(
    objective: &dyn Objective,
    method: Method,
    settings: RunSettings,
) -> Result<RunResult> {
    Optimizer::new(objective, method, settings)?.run(objective)
}

/// Continues a checkpointed run to the end: the same result as the uninterrupted run (bit for
/// bit, wall-clock times aside).
pub fn resume(objective: &dyn Objective, checkpoint: Checkpoint) -> Result<RunResult> {
    Optimizer::from_checkpoint(checkpoint)?.run(objective)
}
