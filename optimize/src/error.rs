//! Errors of polyroll-optimize. Bad input is a typed error whose message names the field, the
//! value it had and the range it must lie in; numerical trouble inside a run is never an error
//! (a failed evaluation scores a penalty, a breakdown of CMA-ES is a [`crate::StopReason`]).

use std::fmt::Display;

/// Everything that can go wrong when building, stepping, checkpointing or resuming a run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptimizeError {
    /// A parameter lies outside its allowed range, e.g. `fga.mutation_rate = 1.5: must be in [0, 1]`.
    #[error("{field} = {value}: {expected}")]
    InvalidParameter {
        /// Dotted path of the parameter, e.g. `cmaes.sigma0` or `genes[3].hi`.
        field: String,
        /// The offending value as written.
        value: String,
        /// What it must be, e.g. `must be in (0, 1]`.
        expected: String,
    },
    /// A genome, point or objective has the wrong number of genes.
    #[error("{what}: expected {expected} genes, got {got}")]
    DimensionMismatch {
        /// What was being checked, e.g. `objective.dimension()` or `nelder_mead.initial_point`.
        what: String,
        /// The dimension the run was built with.
        expected: usize,
        /// The dimension found.
        got: usize,
    },
    /// A checkpoint could not be parsed or does not describe a consistent run.
    #[error("checkpoint: {0}")]
    Checkpoint(String),
    /// A run's settings or folder: a setting that differs from the recorded run's, a design
    /// that cannot be loaded, a method that does not take a setting.
    #[error("{0}")]
    Run(String),
    /// Reading or writing a checkpoint file failed.
    #[error("{path}: {message}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's message.
        message: String,
    },
}

/// Result alias of this crate.
pub type Result<T, E = OptimizeError> = std::result::Result<T, E>;

/// Builds an [`OptimizeError::InvalidParameter`].
pub(crate) fn invalid(
    field: impl Into<String>,
    value: impl Display,
    expected: impl Into<String>,
) -> OptimizeError {
    OptimizeError::InvalidParameter {
        field: field.into(),
        value: value.to_string(),
        expected: expected.into(),
    }
}

/// `Ok(())` when `ok`, else the [`OptimizeError::InvalidParameter`] naming `field`.
pub(crate) fn ensure(
    ok: bool,
    field: impl Into<String>,
    value: impl Display,
    expected: impl Into<String>,
) -> Result<()> {
    if ok {
        Ok(())
    } else {
        Err(invalid(field, value, expected))
    }
}

/// Checks that every entry of a point is finite and in [0, 1] and that it has `dimension` entries.
pub(crate) fn check_unit_point(field: &str, point: &[f64], dimension: usize) -> Result<()> {
    if point.len() != dimension {
        return Err(OptimizeError::DimensionMismatch {
            what: field.to_string(),
            expected: dimension,
            got: point.len(),
        });
    }
    for (i, &g) in point.iter().enumerate() {
        ensure(
            g.is_finite() && (0.0..=1.0).contains(&g),
            format!("{field}[{i}]"),
            g,
            "must be a gene in [0, 1]",
        )?;
    }
    Ok(())
}
