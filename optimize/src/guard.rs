//! The penalty wrapper: (objective, genes, seed) => a finite fitness, whatever happens.
//!
//! An overnight run must never abort because one rollout diverged. [`Guarded::evaluate`] maps
//! - `Ok(f)` with f finite => f,
//! - `Ok(f)` with f NaN or infinite => the penalty ([`FailureKind::NonFinite`]),
//! - `Err(message)` => the penalty ([`FailureKind::Error`]),
//! - a panic inside the objective => the penalty ([`FailureKind::Panic`]; caught, not propagated),
//!
//! and reports which. The optimizer tallies failures in [`FailureStats`] in individual order after
//! each parallel batch, so the counts and the first message are the same on any number of threads.

use std::panic::{AssertUnwindSafe, catch_unwind};

use serde::{Deserialize, Serialize};

use crate::error::{Result, ensure};
use crate::objective::Objective;

/// Why an evaluation scored the penalty.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FailureKind {
    /// The objective returned `Err`.
    Error,
    /// The objective returned NaN or an infinity.
    NonFinite,
    /// The objective panicked.
    Panic,
}

/// One failed evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// What went wrong.
    pub kind: FailureKind,
    /// The objective's message, the non-finite value, or the panic payload.
    pub message: String,
}

/// The outcome of one guarded evaluation.
#[derive(Debug, Clone, PartialEq)]
pub struct Scored {
    /// The fitness, or the penalty when `failure` is set; always finite.
    pub fitness: f64,
    /// Set when the objective failed.
    pub failure: Option<Failure>,
}

/// An objective behind a finite penalty. See the module docs.
pub struct Guarded<'a> {
    objective: &'a dyn Objective,
    penalty: f64,
}

impl<'a> Guarded<'a> {
    /// Wraps `objective`; `penalty` must be finite and should be below every real fitness.
    pub fn new(objective: &'a dyn Objective, penalty: f64) -> Result<Self> {
        ensure(
            penalty.is_finite(),
            "failure_penalty",
            penalty,
            "must be finite",
        )?;
        Ok(Self { objective, penalty })
    }

    /// The penalty a failure scores.
    pub fn penalty(&self) -> f64 {
        self.penalty
    }

    /// The wrapped objective's dimension.
    pub fn dimension(&self) -> usize {
        self.objective.dimension()
    }

    /// Evaluates `genes` with `rng_seed`; never panics, always finite.
    pub fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Scored {
        match catch_unwind(AssertUnwindSafe(|| {
            self.objective.evaluate(genes, rng_seed)
        })) {
            Ok(result) => self.score(result),
            Err(payload) => self.panicked(payload),
        }
    }

    /// Whether the objective takes whole batches ([`Objective::batched`]).
    pub fn batched(&self) -> bool {
        self.objective.batched()
    }

    /// Evaluates a batch through [`Objective::evaluate_batch`], one [`Scored`] per entry in
    /// order; a panic, or a batch of the wrong length, scores every entry the penalty.
    pub fn evaluate_batch(&self, batch: &[(Vec<f64>, u64)]) -> Vec<Scored> {
        match catch_unwind(AssertUnwindSafe(|| self.objective.evaluate_batch(batch))) {
            Ok(results) if results.len() == batch.len() => {
                results.into_iter().map(|r| self.score(r)).collect()
            }
            Ok(results) => {
                let message = format!("{} results for a batch of {}", results.len(), batch.len());
                batch
                    .iter()
                    .map(|_| self.failed(FailureKind::Error, message.clone()))
                    .collect()
            }
            Err(payload) => {
                let scored = self.panicked(payload);
                batch.iter().map(|_| scored.clone()).collect()
            }
        }
    }

    fn failed(&self, kind: FailureKind, message: String) -> Scored {
        Scored {
            fitness: self.penalty,
            failure: Some(Failure { kind, message }),
        }
    }

    fn score(&self, result: std::result::Result<f64, String>) -> Scored {
        match result {
            Ok(f) if f.is_finite() => Scored {
                fitness: f,
                failure: None,
            },
            Ok(f) => self.failed(FailureKind::NonFinite, format!("fitness {f}")),
            Err(message) => self.failed(FailureKind::Error, message),
        }
    }

    fn panicked(&self, payload: Box<dyn std::any::Any + Send>) -> Scored {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic with a non-string payload".to_string());
        self.failed(FailureKind::Panic, message)
    }
}

/// Failure counts of a run (cumulative, checkpointed).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct FailureStats {
    /// All failed evaluations.
    pub total: u64,
    /// Of which the objective returned `Err`.
    pub errors: u64,
    /// Of which the objective returned NaN or an infinity.
    pub non_finite: u64,
    /// Of which the objective panicked.
    pub panics: u64,
    /// The first failure's message, prefixed with its kind, for diagnosis.
    pub first_message: Option<String>,
}

impl FailureStats {
    /// Adds `later`'s counts; its first message counts only if this has none (`later` comes
    /// after this in index order).
    pub fn merge(&mut self, later: &FailureStats) {
        self.total += later.total;
        self.errors += later.errors;
        self.non_finite += later.non_finite;
        self.panics += later.panics;
        if self.first_message.is_none() {
            self.first_message.clone_from(&later.first_message);
        }
    }

    /// Counts one failure.
    pub fn record(&mut self, failure: &Failure) {
        self.total += 1;
        match failure.kind {
            FailureKind::Error => self.errors += 1,
            FailureKind::NonFinite => self.non_finite += 1,
            FailureKind::Panic => self.panics += 1,
        }
        if self.first_message.is_none() {
            let kind = match failure.kind {
                FailureKind::Error => "error",
                FailureKind::NonFinite => "non-finite",
                FailureKind::Panic => "panic",
            };
            self.first_message = Some(format!("{kind}: {}", failure.message));
        }
    }
}
