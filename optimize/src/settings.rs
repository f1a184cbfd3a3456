//! Settings common to every method: seed, budget, failure penalty, what to record.

use serde::{Deserialize, Serialize};

use crate::budget::Budget;
use crate::error::{Result, ensure};

/// Settings of one run, independent of the method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSettings {
    /// Run seed: with the generation and index it keys every random stream (see
    /// [`crate::individual_seed`]). The same seed gives the same run on any number of threads.
    pub seed: u64,
    /// When to stop.
    pub budget: Budget,
    /// Fitness scored by a failed evaluation (error, NaN or infinity, panic); finite. Choose it
    /// below every fitness a real design can score, so failures rank last. Default -1e6.
    #[serde(default = "default_penalty")]
    pub failure_penalty: f64,
    /// Keep every evaluated individual in [`crate::RunResult::individuals`] (and in checkpoints,
    /// which then grow with the run). Default false; a progress callback sees each generation's
    /// individuals anyway ([`crate::Progress::evaluated`]) and can stream them to a file.
    #[serde(default)]
    pub record_individuals: bool,
}

fn default_penalty() -> f64 {
    -1e6
}

impl RunSettings {
    /// Seed and budget; penalty -1e6, individuals not recorded.
    pub fn new(seed: u64, budget: Budget) -> Self {
        Self {
            seed,
            budget,
            failure_penalty: default_penalty(),
            record_individuals: false,
        }
    }

    /// With a failure penalty.
    pub fn with_penalty(mut self, failure_penalty: f64) -> Self {
        self.failure_penalty = failure_penalty;
        self
    }

    /// Recording every individual.
    pub fn recording_individuals(mut self) -> Self {
        self.record_individuals = true;
        self
    }

    /// Checks the budget and the penalty.
    pub fn validate(&self) -> Result<()> {
        self.budget.validate()?;
        ensure(
            self.failure_penalty.is_finite(),
            "failure_penalty",
            self.failure_penalty,
            "must be finite",
        )
    }
}
