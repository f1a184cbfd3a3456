//! Errors of the model crate: invalid configuration or design (naming the field, its value and
//! the allowed range), and failures of a rollout.

use thiserror::Error;

/// Everything that can go wrong building or running the robot.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// A field is outside its allowed range (or not finite).
    #[error("{field} = {value} is out of range: allowed {allowed}")]
    OutOfRange {
        /// Dotted field name, e.g. `ground.friction`.
        field: String,
        /// The value given, printed.
        value: String,
        /// The allowed range with its unit, e.g. `[0, inf)`.
        allowed: String,
    },
    /// The design is inconsistent (e.g. the ellipse leaves the space inside the frame).
    #[error("inconsistent design: {0}")]
    Inconsistent(String),
    /// A configuration file or override could not be read.
    #[error("{0}")]
    Config(String),
    /// The engine rejected the scene.
    #[error("engine: {0}")]
    Engine(polyroll_engine::BuildError),
    /// A rollout stopped by its wall-clock budget.
    #[error(
        "stopped by the wall-clock budget of {budget_s} s: {simulated_s:.3} of {duration_s} s \
         simulated (the whole run would take about {estimate_s:.1} s)"
    )]
    WallBudget {
        /// The budget, in s.
        budget_s: f64,
        /// Simulated time reached, in s.
        simulated_s: f64,
        /// Duration asked for, in s.
        duration_s: f64,
        /// Wall time the whole run would take at the rate so far, in s.
        estimate_s: f64,
    },
    /// The engine failed during a rollout.
    #[error("rollout: {0}")]
    Step(polyroll_engine::StepError),
    /// A rollout whose state ran away (finite, but faster than any rolling robot moves): an
    /// explicit step above the suspension's stability limit, most often.
    #[error("rollout diverged at t = {time_s:.4} s: {what}{hint}")]
    Diverged {
        /// Simulated time, s.
        time_s: f64,
        /// Which body moves how fast.
        what: String,
        /// What the step size has to do with it (empty if nothing is known).
        hint: String,
    },
}

// By hand rather than `#[from]`: the message already holds the engine's, and a `source` would
// print it twice in an error chain.
impl From<polyroll_engine::BuildError> for ModelError {
    fn from(e: polyroll_engine::BuildError) -> Self {
        Self::Engine(e)
    }
}

impl From<polyroll_engine::StepError> for ModelError {
    fn from(e: polyroll_engine::StepError) -> Self {
        Self::Step(e)
    }
}

impl ModelError {
    /// An out-of-range error for a numeric field.
    pub fn range(
        field: impl Into<String>,
        value: impl ToString,
        allowed: impl Into<String>,
    ) -> Self {
        Self::OutOfRange {
            field: field.into(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }
}

/// Checks that `value` is finite and in `[lo, hi]` (either bound may be infinite).
pub fn check_range(
    field: &str,
    value: f64,
    lo: f64,
    hi: f64,
    unit: &str,
) -> Result<f64, ModelError> {
    if value.is_finite() && value >= lo && value <= hi {
        Ok(value)
    } else {
        Err(ModelError::range(
            field,
            short(value),
            format!("[{}, {}] {unit}", short(lo), short(hi))
                .trim_end()
                .to_string(),
        ))
    }
}

/// A number as a person writes it: `1e308`, not 309 digits; `1e-9`, not `0.000000001`.
pub fn short(v: f64) -> String {
    let a = v.abs();
    if v.is_finite() && a != 0.0 && !(1e-4..1e6).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn check_positive(field: &str, value: f64, unit: &str) -> Result<f64, ModelError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::range(
            field,
            short(value),
            format!("(0, inf) {unit}").trim_end().to_string(),
        ))
    }
}
