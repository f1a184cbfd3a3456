//! Hybrid: a GA explores, then a local method refines its best.
//!
//! Generations of the global phase run the chosen GA ([`GlobalMethod`]) until it has used
//! `global_generations` generations or its next generation would exceed `global_evaluations`
//! (whichever comes first). The next generation builds the local method ([`LocalMethod`]) at the
//! best individual found so far — Nelder-Mead's first simplex around it (its fitness is known, so
//! d new evaluations) or CMA-ES's mean on it with step `sigma0` — and from then on every
//! generation is a local step until the run's budget ends or the local method converges. The run's
//! [`crate::Budget`] bounds both phases together; the records say which method ran each generation.

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, ensure};
use crate::evaluate::Generation;

use super::{
    CmaesParams, CmaesState, FgaParams, FgaState, GaParams, GaState, NelderMeadParams,
    NelderMeadState, StepOutput,
};

/// The GA of the global phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum GlobalMethod {
    /// The report's MATLAB GA.
    Ga(GaParams),
    /// The FGA-style GA.
    Fga(FgaParams),
}

/// The local method of the second phase (its initial point or mean must be unset). CMA-ES keeps
/// its IPOP restarts from random means unless `max_restarts = 0`, which keeps it local.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum LocalMethod {
    /// Bounded Nelder-Mead with restarts.
    NelderMead(NelderMeadParams),
    /// CMA-ES.
    Cmaes(CmaesParams),
}

/// Parameters of the hybrid. Default: the report's GA (its listing's parameters) for 30
/// generations, then Nelder-Mead with its defaults (edge 0.1, restarts around the incumbent).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct HybridParams {
    /// The global phase.
    pub global: GlobalMethod,
    /// Generations of the global phase; >= 1 when set.
    pub global_generations: Option<u64>,
    /// Evaluations of the global phase; at least its first generation's when set.
    pub global_evaluations: Option<u64>,
    /// The local phase.
    pub local: LocalMethod,
}

impl Default for HybridParams {
    fn default() -> Self {
        Self {
            global: GlobalMethod::Ga(GaParams::default()),
            global_generations: Some(30),
            global_evaluations: None,
            local: LocalMethod::NelderMead(NelderMeadParams::default()),
        }
    }
}

/// Which phase a hybrid is in, with that method's state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "phase", rename_all = "kebab-case")]
pub enum HybridPhase {
    /// Global phase, report's GA.
    Ga(GaState),
    /// Global phase, FGA.
    Fga(FgaState),
    /// Local phase, Nelder-Mead.
    NelderMead(NelderMeadState),
    /// Local phase, CMA-ES.
    Cmaes(CmaesState),
}

/// The hybrid's state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HybridState {
    /// The current phase.
    pub phase: HybridPhase,
    /// Generations run by the global phase.
    pub global_generations: u64,
    /// Evaluations used by the global phase.
    pub global_evaluations: u64,
}

impl HybridParams {
    pub(crate) fn validate(&self, dimension: usize) -> Result<()> {
        match &self.global {
            GlobalMethod::Ga(p) => p.validate("hybrid.global")?,
            GlobalMethod::Fga(p) => p.validate("hybrid.global")?,
        }
        let first = self.first_generation();
        ensure(
            self.global_generations.is_some() || self.global_evaluations.is_some(),
            "hybrid",
            "no global limit",
            "set global_generations or global_evaluations",
        )?;
        if let Some(g) = self.global_generations {
            ensure(g >= 1, "hybrid.global_generations", g, "must be >= 1")?;
        }
        if let Some(e) = self.global_evaluations {
            ensure(
                e >= first,
                "hybrid.global_evaluations",
                e,
                format!("must be >= {first}, the GA's first generation"),
            )?;
        }
        match &self.local {
            LocalMethod::NelderMead(p) => p.validate("hybrid.local", dimension, false),
            LocalMethod::Cmaes(p) => p.validate("hybrid.local", dimension, false),
        }
    }

    /// Evaluations of the global phase's first generation (its start population).
    pub fn first_generation(&self) -> u64 {
        (match &self.global {
            GlobalMethod::Ga(p) => p.start_population,
            GlobalMethod::Fga(p) => p.population,
        }) as u64
    }

    pub(crate) fn init(&self, dimension: usize, seed: u64) -> HybridState {
        HybridState {
            phase: match &self.global {
                GlobalMethod::Ga(p) => HybridPhase::Ga(p.init(dimension, seed)),
                GlobalMethod::Fga(p) => HybridPhase::Fga(p.init(dimension, seed)),
            },
            global_generations: 0,
            global_evaluations: 0,
        }
    }

    /// Evaluations of the global phase's next generation, if it is still in it and has quota left.
    fn next_global(&self, state: &HybridState) -> Option<u64> {
        let next = match &state.phase {
            HybridPhase::Ga(s) => s.population.len() as u64,
            HybridPhase::Fga(s) => s.population.len() as u64,
            _ => return None,
        };
        let generations_left = self
            .global_generations
            .is_none_or(|g| state.global_generations < g);
        let evaluations_left = self
            .global_evaluations
            .is_none_or(|e| state.global_evaluations + next <= e);
        (generations_left && evaluations_left).then_some(next)
    }

    pub(crate) fn max_next_evaluations(&self, state: &HybridState) -> u64 {
        if let Some(next) = self.next_global(state) {
            return next;
        }
        match (&state.phase, &self.local) {
            (HybridPhase::NelderMead(s), _) => s.max_next_evaluations(),
            (HybridPhase::Cmaes(s), LocalMethod::Cmaes(_)) => s.lambda as u64,
            // about to switch: the local method's first generation
            (_, LocalMethod::NelderMead(_)) => self.dimension(state) as u64,
            (_, LocalMethod::Cmaes(p)) => p.lambda(self.dimension(state)) as u64,
        }
    }

    fn dimension(&self, state: &HybridState) -> usize {
        match &state.phase {
            HybridPhase::Ga(s) => s.population[0].len(),
            HybridPhase::Fga(s) => s.population[0].len(),
            HybridPhase::NelderMead(s) => s.start.genes.len(),
            HybridPhase::Cmaes(s) => s.mean.len(),
        }
    }

    pub(crate) fn step(
        &self,
        state: &mut HybridState,
        generation: &mut Generation<'_>,
    ) -> Result<StepOutput> {
        if self.next_global(state).is_none() {
            self.switch_to_local(state, generation)?;
        }
        let before = generation.evaluated.len() as u64;
        let output = match (&mut state.phase, &self.global, &self.local) {
            (HybridPhase::Ga(s), GlobalMethod::Ga(p), _) => p.step(s, generation),
            (HybridPhase::Fga(s), GlobalMethod::Fga(p), _) => p.step(s, generation),
            (HybridPhase::NelderMead(s), _, LocalMethod::NelderMead(p)) => p.step(s, generation),
            (HybridPhase::Cmaes(s), _, LocalMethod::Cmaes(p)) => p.step(s, generation),
            _ => return Err(mismatch()),
        };
        if matches!(state.phase, HybridPhase::Ga(_) | HybridPhase::Fga(_)) {
            state.global_generations += 1;
            state.global_evaluations += generation.evaluated.len() as u64 - before;
        }
        Ok(output)
    }

    /// Global phase over: start the local method at the best individual so far.
    fn switch_to_local(&self, state: &mut HybridState, generation: &Generation<'_>) -> Result<()> {
        if !matches!(state.phase, HybridPhase::Ga(_) | HybridPhase::Fga(_)) {
            return Ok(());
        }
        let d = self.dimension(state);
        let best = generation.best.ok_or_else(|| {
            OptimizeError::Checkpoint("hybrid: the global phase ended before any evaluation".into())
        })?;
        state.phase = match &self.local {
            LocalMethod::NelderMead(p) => {
                HybridPhase::NelderMead(p.init(d, Some(best.genes.clone()), Some(best.fitness)))
            }
            LocalMethod::Cmaes(p) => HybridPhase::Cmaes(p.init(d, Some(best.genes.clone()))),
        };
        Ok(())
    }
}

fn mismatch() -> OptimizeError {
    OptimizeError::Checkpoint("hybrid: the phase's state does not match the parameters".into())
}

impl HybridState {
    pub(crate) fn check(&self, params: &HybridParams, d: usize) -> Result<()> {
        match (&self.phase, &params.global, &params.local) {
            (HybridPhase::Ga(s), GlobalMethod::Ga(p), _) => s.check(p, d),
            (HybridPhase::Fga(s), GlobalMethod::Fga(p), _) => s.check(p, d),
            (HybridPhase::NelderMead(s), _, LocalMethod::NelderMead(_)) => s.check(d),
            (HybridPhase::Cmaes(s), _, LocalMethod::Cmaes(p)) => s.check(p, d),
            _ => Err(mismatch()),
        }
    }
}
