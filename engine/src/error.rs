//! Errors of the engine: invalid input when building (a [`BuildError`] names the field, its value
//! and the allowed range) and numerical failure inside [`crate::World::step`] (a [`StepError`]
//! with the step, the time and the body or solver involved). Neither ever panics.

use thiserror::Error;

/// Invalid input given to a constructor or a builder.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum BuildError {
    /// A scalar is outside its allowed range (or not finite).
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Which field, e.g. `body[1].mass`.
        field: String,
        /// The value given.
        value: f64,
        /// The allowed range in words, e.g. `(0, inf) kg`.
        allowed: String,
    },
    /// A vector or matrix has a non-finite component.
    #[error("{field} has a non-finite component: {value}")]
    NotFinite {
        /// Which field.
        field: String,
        /// The value given, printed.
        value: String,
    },
    /// A shape cannot be built from the input (too few points, coplanar points, ...).
    #[error("degenerate shape: {0}")]
    DegenerateShape(String),
    /// An inertia tensor that is not symmetric positive definite or violates the triangle
    /// inequality of principal moments.
    #[error("{field}: {reason}")]
    BadInertia {
        /// Which field.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
    /// A reference to a body or shape that does not exist, or of the wrong kind.
    #[error("{field}: {reason}")]
    BadReference {
        /// Which field.
        field: String,
        /// Why it was rejected.
        reason: String,
    },
}

/// Helpers that validate scalars and vectors and produce a [`BuildError`] naming the field.
pub(crate) mod check {
    use super::BuildError;
    use glam::{DMat3, DVec3};

    /// `value` must be finite and strictly positive.
    pub fn positive(field: impl Into<String>, value: f64, unit: &str) -> Result<f64, BuildError> {
        if value.is_finite() && value > 0.0 {
            Ok(value)
        } else {
            Err(BuildError::OutOfRange {
                field: field.into(),
                value,
                allowed: format!("(0, inf) {unit}"),
            })
        }
    }

    /// `value` must be finite and >= 0.
    pub fn non_negative(
        field: impl Into<String>,
        value: f64,
        unit: &str,
    ) -> Result<f64, BuildError> {
        if value.is_finite() && value >= 0.0 {
            Ok(value)
        } else {
            Err(BuildError::OutOfRange {
                field: field.into(),
                value,
                allowed: format!("[0, inf) {unit}"),
            })
        }
    }

    /// `value` must be finite and inside `[lo, hi]`.
    pub fn within(
        field: impl Into<String>,
        value: f64,
        lo: f64,
        hi: f64,
        unit: &str,
    ) -> Result<f64, BuildError> {
        if value.is_finite() && value >= lo && value <= hi {
            Ok(value)
        } else {
            Err(BuildError::OutOfRange {
                field: field.into(),
                value,
                allowed: format!("[{lo}, {hi}] {unit}"),
            })
        }
    }

    /// Every component of `v` must be finite.
    pub fn finite_vec(field: impl Into<String>, v: DVec3) -> Result<DVec3, BuildError> {
        if v.is_finite() {
            Ok(v)
        } else {
            Err(BuildError::NotFinite {
                field: field.into(),
                value: format!("{v:?}"),
            })
        }
    }

    /// Every entry of `m` must be finite.
    pub fn finite_mat(field: impl Into<String>, m: DMat3) -> Result<DMat3, BuildError> {
        if m.is_finite() {
            Ok(m)
        } else {
            Err(BuildError::NotFinite {
                field: field.into(),
                value: format!("{m:?}"),
            })
        }
    }
}

/// A failure inside [`crate::World::step`]. The state is left as it was before the step.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StepError {
    /// A position, orientation or velocity is NaN or infinite (on entry, or after integration).
    #[error("step {step} (t = {time} s): body {body} has non-finite {quantity}")]
    NonFinite {
        /// Index of the step that failed (the step counter before the step).
        step: u64,
        /// Simulated time at the start of the step, in s.
        time: f64,
        /// Index (and name) of the body.
        body: String,
        /// Which quantity: `position`, `orientation`, `velocity`, `angular velocity`, `force`.
        quantity: &'static str,
    },
    /// The conic QP of the contact impulses did not solve.
    #[error(
        "step {step} (t = {time} s): contact solve failed with clarabel status {status} \
         ({contacts} contacts, {iterations} iterations)"
    )]
    ContactSolve {
        /// Index of the step that failed.
        step: u64,
        /// Simulated time at the start of the step, in s.
        time: f64,
        /// Clarabel's status, printed.
        status: String,
        /// Number of contacts in the problem.
        contacts: usize,
        /// Interior-point iterations of the failing solve.
        iterations: u32,
    },
    /// The time step is not a finite positive number.
    #[error("time step h = {0} s is out of range: allowed (0, inf) s")]
    BadTimeStep(f64),
}
