//! The results table: one [`CaseResult`] per case, step size and quantity, serialised as the
//! JSON `polyroll validate --json` prints and the CSV `--out` writes.

use serde::Serialize;

/// Steps longer than this (s) are "large": a case may declare a looser tolerance there, with a
/// reason ([`Tolerance::at_large_steps`]).
pub const LARGE_STEP: f64 = 2e-3;

/// A value of the table: a number, or an outcome such as `"tip"` or `"rocks back"`.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number, in the row's unit.
    Number(f64),
    /// A discrete outcome.
    Outcome(String),
}

impl Value {
    /// The outcome `name`.
    pub fn outcome(name: impl Into<String>) -> Self {
        Value::Outcome(name.into())
    }
    /// The number, if it is one.
    pub fn number(&self) -> Option<f64> {
        match self {
            Value::Number(x) => Some(*x),
            Value::Outcome(_) => None,
        }
    }
}

impl std::fmt::Display for Value {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Value::Number(x) => write!(f, "{}", format_number(*x)),
            Value::Outcome(s) => write!(f, "{s}"),
        }
    }
}

/// A number with 5 significant digits (scientific notation outside [1e-3, 1e5)).
pub fn format_number(x: f64) -> String {
    if !x.is_finite() {
        return format!("{x}");
    }
    if x == 0.0 {
        return "0".into();
    }
    let a = x.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{x:.4e}");
    }
    let digits = (4 - a.log10().floor() as i32).max(0) as usize;
    format!("{x:.digits$}")
}

/// A bound as written: 0.5, 2, 1e-6 (at most 4 significant digits, no trailing zeros).
fn short(x: f64) -> String {
    let v: f64 = format!("{x:.3e}").parse().unwrap_or(x);
    if v != 0.0 && v.abs() < 1e-3 {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// How a row passes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ToleranceKind {
    /// |simulated - analytic| <= tolerance |analytic|.
    Relative,
    /// |simulated - analytic| <= tolerance, in the row's unit.
    Absolute,
    /// The simulated outcome equals the analytic one.
    Outcome,
}

/// A row's tolerance, and why it is looser than the family's, if it is.
#[derive(Debug, Clone, PartialEq)]
pub struct Tolerance {
    /// Relative, absolute or outcome.
    pub kind: ToleranceKind,
    /// The bound (a fraction, or in the row's unit; 0 for outcomes).
    pub value: f64,
    /// Why a looser bound applies (large steps only).
    pub reason: Option<String>,
}

impl Tolerance {
    /// A relative tolerance (0.01 = 1 %).
    pub fn relative(value: f64) -> Self {
        Self {
            kind: ToleranceKind::Relative,
            value,
            reason: None,
        }
    }
    /// An absolute tolerance, in the row's unit.
    pub fn absolute(value: f64) -> Self {
        Self {
            kind: ToleranceKind::Absolute,
            value,
            reason: None,
        }
    }
    /// The outcomes must agree.
    pub fn outcome() -> Self {
        Self {
            kind: ToleranceKind::Outcome,
            value: 0.0,
            reason: None,
        }
    }
    /// The same kind of tolerance with bound `value` and its `reason` when `dt` is a large
    /// step (> [`LARGE_STEP`]); unchanged otherwise.
    pub fn at_large_steps(self, dt: f64, value: f64, reason: &str) -> Self {
        if dt > LARGE_STEP {
            Self {
                value,
                reason: Some(reason.to_string()),
                ..self
            }
        } else {
            self
        }
    }

    /// Whether `simulated` agrees with `analytic` within this tolerance.
    pub fn accepts(&self, analytic: &Value, simulated: &Value) -> bool {
        match (self.kind, analytic, simulated) {
            (ToleranceKind::Outcome, Value::Outcome(a), Value::Outcome(s)) => a == s,
            (ToleranceKind::Relative, Value::Number(a), Value::Number(s)) => {
                s.is_finite() && (s - a).abs() <= self.value * a.abs()
            }
            (ToleranceKind::Absolute, Value::Number(a), Value::Number(s)) => {
                s.is_finite() && (s - a).abs() <= self.value
            }
            _ => false,
        }
    }

    /// The tolerance as the table prints it: `1 %`, `± 0.3 deg`, `=`.
    pub fn display(&self, unit: &str) -> String {
        match self.kind {
            ToleranceKind::Relative => format!("{} %", short(100.0 * self.value)),
            ToleranceKind::Absolute => format!("± {} {unit}", short(self.value))
                .trim_end()
                .to_string(),
            ToleranceKind::Outcome => "=".into(),
        }
    }
}

/// Where a row goes in its family's figure: `panel`, `series` (a curve's label) and (x, y).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PlotPoint {
    /// The panel's key (see [`super::plot`]).
    pub panel: String,
    /// The analytic curve this point belongs to (its label).
    pub series: String,
    /// Abscissa, in the panel's x unit.
    pub x: f64,
    /// Simulated ordinate, in the panel's y unit.
    pub y: f64,
}

/// One comparison a case makes: a quantity, its closed-form and simulated values, the
/// tolerance.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// What is compared, e.g. "back edge lifts at p_x".
    pub quantity: String,
    /// Unit of the values (`""` for outcomes and ratios).
    pub unit: String,
    /// The closed form's value.
    pub analytic: Value,
    /// The engine's value.
    pub simulated: Value,
    /// How they must agree.
    pub tolerance: Tolerance,
    /// Where the simulated value goes in the family's figure.
    pub plot: Option<PlotPoint>,
    /// What went wrong, when the simulated value is missing.
    pub note: Option<String>,
}

impl Check {
    /// A numeric comparison.
    pub fn number(
        quantity: impl Into<String>,
        unit: &str,
        analytic: f64,
        simulated: f64,
        tolerance: Tolerance,
    ) -> Self {
        Self {
            quantity: quantity.into(),
            unit: unit.into(),
            analytic: Value::Number(analytic),
            simulated: Value::Number(simulated),
            tolerance,
            plot: None,
            note: None,
        }
    }
    /// An outcome comparison.
    pub fn outcome(quantity: impl Into<String>, expected: &str, observed: &str) -> Self {
        Self {
            quantity: quantity.into(),
            unit: String::new(),
            analytic: Value::outcome(expected),
            simulated: Value::outcome(observed),
            tolerance: Tolerance::outcome(),
            plot: None,
            note: None,
        }
    }
    /// The same check with a note.
    pub fn noted(mut self, note: impl Into<String>) -> Self {
        self.note = Some(note.into());
        self
    }
    /// The same check, drawn at (x, simulated value) on `series` of `panel`.
    pub fn plotted(mut self, panel: &str, series: &str, x: f64) -> Self {
        let y = self.simulated.number().unwrap_or(f64::NAN);
        self.plot = Some(PlotPoint {
            panel: panel.into(),
            series: series.into(),
            x,
            y,
        });
        self
    }
    /// The same check, drawn at (x, y) on `series` of `panel`.
    pub fn plotted_at(mut self, panel: &str, series: &str, x: f64, y: f64) -> Self {
        self.plot = Some(PlotPoint {
            panel: panel.into(),
            series: series.into(),
            x,
            y,
        });
        self
    }
}

/// One row of the table (the JSON's `cases[i]`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseResult {
    /// Case name, starting with its family (`tip_onset/octagon_w10_d0`).
    pub name: String,
    /// The family.
    pub family: String,
    /// Time step, s.
    pub dt: f64,
    /// The quantity compared.
    pub quantity: String,
    /// Unit of analytic and simulated.
    pub unit: String,
    /// The closed form's value.
    pub analytic: Value,
    /// The engine's value.
    pub simulated: Value,
    /// |simulated - analytic| / |analytic| (null for outcomes and a zero analytic value).
    pub rel_error: Option<f64>,
    /// |simulated - analytic|, in the unit (null for outcomes).
    pub abs_error: Option<f64>,
    /// The bound: a fraction (relative), in the unit (absolute), or 0 (outcome).
    pub tolerance: f64,
    /// `relative`, `absolute` or `outcome`.
    pub tolerance_kind: ToleranceKind,
    /// Whether the row passes.
    pub pass: bool,
    /// Why the tolerance is looser at this step, or what went wrong.
    pub note: Option<String>,
    /// The case's parameters (SI units).
    pub parameters: serde_json::Value,
    /// The configuration of the case's scene as TOML, at this step (`polyroll simulate
    /// --config`), when the case is one; `parameters.varies` names what the case changes.
    pub config: Option<String>,
    /// Rollouts the case ran at this step (all its rows share them).
    pub rollouts: usize,
    /// Steps of the case's rollouts whose contact solve did not converge.
    pub solver_not_converged_steps: u64,
    /// Largest friction-cone violation of any accepted impulse, N s.
    pub max_cone_violation: f64,
    /// Largest complementarity |lambda_n w_n| of any accepted impulse, N s m/s.
    pub max_complementarity: f64,
    /// Wall time of the case at this step, s (all its rows share it).
    pub wall_time_s: f64,
    /// Where the simulated value goes in the family's figure (not serialised).
    #[serde(skip)]
    pub plot: Option<PlotPoint>,
}

impl CaseResult {
    /// The tolerance as printed.
    pub fn tolerance_display(&self) -> String {
        Tolerance {
            kind: self.tolerance_kind,
            value: self.tolerance,
            reason: None,
        }
        .display(&self.unit)
    }
}

/// The whole run (the JSON `polyroll validate --json` prints).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// Every row.
    pub cases: Vec<CaseResult>,
    /// Rows that pass.
    pub passed: usize,
    /// Rows that fail.
    pub failed: usize,
    /// Wall time of the whole run, s.
    pub wall_time_s: f64,
}

impl Report {
    /// A report of `cases`, counting passes and failures.
    pub fn new(cases: Vec<CaseResult>, wall_time_s: f64) -> Self {
        let passed = cases.iter().filter(|c| c.pass).count();
        let failed = cases.len() - passed;
        Self {
            cases,
            passed,
            failed,
            wall_time_s,
        }
    }

    /// The table as CSV text (one line per row; parameters as JSON text).
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "name,family,dt,quantity,unit,analytic,simulated,rel_error,abs_error,tolerance,\
             tolerance_kind,pass,note,parameters\n",
        );
        let quote = |s: &str| format!("\"{}\"", s.replace('"', "\"\""));
        let opt = |x: Option<f64>| x.map(|v| format!("{v:e}")).unwrap_or_default();
        let value = |v: &Value| match v {
            Value::Number(x) => format!("{x:e}"),
            Value::Outcome(s) => quote(s),
        };
        for c in &self.cases {
            let kind = match c.tolerance_kind {
                ToleranceKind::Relative => "relative",
                ToleranceKind::Absolute => "absolute",
                ToleranceKind::Outcome => "outcome",
            };
            out.push_str(&format!(
                "{},{},{:e},{},{},{},{},{},{},{:e},{},{},{},{}\n",
                quote(&c.name),
                c.family,
                c.dt,
                quote(&c.quantity),
                quote(&c.unit),
                value(&c.analytic),
                value(&c.simulated),
                opt(c.rel_error),
                opt(c.abs_error),
                c.tolerance,
                kind,
                c.pass,
                quote(c.note.as_deref().unwrap_or("")),
                quote(&c.parameters.to_string()),
            ));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tolerances_accept_and_reject() {
        let a = Value::Number(2.0);
        assert!(Tolerance::relative(0.01).accepts(&a, &Value::Number(2.019)));
        assert!(!Tolerance::relative(0.01).accepts(&a, &Value::Number(2.021)));
        assert!(!Tolerance::relative(0.01).accepts(&a, &Value::Number(f64::NAN)));
        assert!(Tolerance::absolute(0.3).accepts(&a, &Value::Number(1.75)));
        let o = Tolerance::outcome();
        assert!(o.accepts(&Value::outcome("tip"), &Value::outcome("tip")));
        assert!(!o.accepts(&Value::outcome("tip"), &Value::outcome("slide")));
        let loose = Tolerance::relative(0.01).at_large_steps(1.0 / 60.0, 0.05, "why");
        assert_eq!(loose.value, 0.05);
        assert_eq!(loose.reason.as_deref(), Some("why"));
        let tight = Tolerance::relative(0.01).at_large_steps(1e-3, 0.05, "why");
        assert_eq!(tight.value, 0.01);
        assert!(tight.reason.is_none());
    }

    #[test]
    fn numbers_print_with_five_digits() {
        assert_eq!(format_number(0.16667), "0.16667");
        assert_eq!(format_number(12.0), "12.000");
        assert_eq!(format_number(3.2e-7), "3.2000e-7");
        assert_eq!(format_number(0.0), "0");
    }
}
