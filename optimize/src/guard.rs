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
        let failure = |kind, message| Scored {
            fitness: self.penalty,
            failure: Some(Failure { kind, message }),
        };
        match catch_unwind(AssertUnwindSafe(|| {
            self.objective.evaluate(genes, rng_seed)
        })) {
            Ok(Ok(f)) if f.is_finite() => Scored {
                fitness: f,
                failure: None,
            },
            Ok(Ok(f)) => failure(FailureKind::NonFinite, format!("fitness {f}")),
            Ok(Err(message)) => failure(FailureKind::Error, message),
            Err(payload) => {
                let message = payload
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| payload.downcast_ref::<String>().cloned())
                    .unwrap_or_else(|| "panic with a non-string payload".to_string());
                failure(FailureKind::Panic, message)
            }
        }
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
