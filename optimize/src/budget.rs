//! When a run stops: a budget of evaluations and/or generations, an optional target fitness, and
//! the reason the run ended.

use serde::{Deserialize, Serialize};

use crate::error::{Result, ensure};

/// Limits of a run. At least one of `max_evaluations` and `max_generations` must be set.
///
/// A generation starts only if its worst-case number of evaluations fits in what is left of
/// `max_evaluations` (a GA generation evaluates its population, CMA-ES its lambda samples, a
/// Nelder-Mead iteration at most d + 2 points), so a run never exceeds the budget and may leave a
/// few evaluations unused.
///
/// ```
/// use polyroll_optimize::Budget;
/// let report = Budget::generations(50); // the MATLAB listing's `iterations = 50`
/// let fga = Budget::generations(500).with_target(0.2); // FGA's run(min_tolerated_fitness, max_generations)
/// let both = Budget::evaluations(20_000).with_generations(100);
/// # let _ = (report, fga, both);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    /// At most this many objective evaluations; >= 1 when set.
    #[serde(default)]
    pub max_evaluations: Option<u64>,
    /// At most this many generations (GA generations, CMA-ES iterations, Nelder-Mead iterations);
    /// >= 1 when set.
    #[serde(default)]
    pub max_generations: Option<u64>,
    /// Stop as soon as the best fitness reaches this value (finite when set).
    #[serde(default)]
    pub target_fitness: Option<f64>,
}

impl Budget {
    /// At most `n` evaluations.
    pub fn evaluations(n: u64) -> Self {
        Self {
            max_evaluations: Some(n),
            max_generations: None,
            target_fitness: None,
        }
    }

    /// At most `n` generations.
    pub fn generations(n: u64) -> Self {
        Self {
            max_evaluations: None,
            max_generations: Some(n),
            target_fitness: None,
        }
    }

    /// Also at most `n` generations.
    pub fn with_generations(mut self, n: u64) -> Self {
        self.max_generations = Some(n);
        self
    }

    /// Also at most `n` evaluations.
    pub fn with_evaluations(mut self, n: u64) -> Self {
        self.max_evaluations = Some(n);
        self
    }

    /// Also stop once the best fitness is >= `fitness`.
    pub fn with_target(mut self, fitness: f64) -> Self {
        self.target_fitness = Some(fitness);
        self
    }

    /// Checks the limits.
    pub fn validate(&self) -> Result<()> {
        ensure(
            self.max_evaluations.is_some() || self.max_generations.is_some(),
            "budget",
            "no limit",
            "set max_evaluations or max_generations (or both)",
        )?;
        if let Some(n) = self.max_evaluations {
            ensure(n >= 1, "budget.max_evaluations", n, "must be >= 1")?;
        }
        if let Some(n) = self.max_generations {
            ensure(n >= 1, "budget.max_generations", n, "must be >= 1")?;
        }
        if let Some(f) = self.target_fitness {
            ensure(f.is_finite(), "budget.target_fitness", f, "must be finite")?;
        }
        Ok(())
    }
}

/// Why a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "reason", content = "detail")]
pub enum StopReason {
    /// The next generation would have exceeded [`Budget::max_evaluations`].
    MaxEvaluations,
    /// [`Budget::max_generations`] generations ran.
    MaxGenerations,
    /// The best fitness reached [`Budget::target_fitness`].
    TargetReached,
    /// The method has nothing left to do (CMA-ES step size or fitness range below tolerance,
    /// Nelder-Mead converged with no restarts left, or a numerical breakdown); the text says which.
    Converged(String),
    /// The per-generation callback asked to stop. A run resumed from a checkpoint continues.
    Interrupted,
}
