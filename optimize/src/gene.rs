//! One gene's meaning: a name, a physical range [lo, hi] with its unit, and whether the physical
//! value is continuous or an integer (the report's number of sides `n`).
//!
//! The report's encoding (MATLAB `find_vars`, C++ `fitness_function`) maps a gene g in [0, 1]
//! linearly, x = lo + (hi - lo) g, and a fixed parameter is a range with lo = hi. Integers use
//! equal-width bins here, x = lo + min(floor(g (hi - lo + 1)), hi - lo); the report's
//! `n = ceil(lo + (hi - lo) g)` gives the lowest value only at g = 0 exactly, which a GA almost never
//! samples, so its lowest level was in effect unreachable.

use serde::{Deserialize, Serialize};

use crate::error::{Result, ensure};

/// Whether a gene decodes to a continuous value or to an integer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum GeneKind {
    /// x = lo + (hi - lo) g.
    #[default]
    Continuous,
    /// x in {lo, lo + 1, ..., hi}, each level taking an equal share of [0, 1].
    Integer,
}

/// A gene: its name, physical range and unit.
///
/// ```
/// use polyroll_optimize::GeneSpec;
/// let omega = GeneSpec::new("omega", 10.5, 12.5, "rad/s");
/// assert_eq!(omega.decode(0.5), 11.5);
/// let sides = GeneSpec::integer("n", 6, 10);
/// assert_eq!(sides.decode(0.0), 6.0);
/// assert_eq!(sides.decode(1.0), 10.0);
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeneSpec {
    /// Parameter name, e.g. `omega`; non-empty and unique within a [`crate::Bounds`].
    pub name: String,
    /// Physical value at gene 0, in `unit`; finite.
    pub lo: f64,
    /// Physical value at gene 1, in `unit`; finite and >= `lo` (equal: a fixed parameter).
    pub hi: f64,
    /// Unit of `lo` and `hi` (SI), e.g. `m`, `rad/s`, `kg`; may be empty for unitless values.
    #[serde(default)]
    pub unit: String,
    /// Continuous or integer decoding.
    #[serde(default)]
    pub kind: GeneKind,
}

impl GeneSpec {
    /// A continuous gene over [lo, hi] in `unit`.
    pub fn new(name: impl Into<String>, lo: f64, hi: f64, unit: impl Into<String>) -> Self {
        Self {
            name: name.into(),
            lo,
            hi,
            unit: unit.into(),
            kind: GeneKind::Continuous,
        }
    }

    /// An integer gene over {lo, ..., hi} (unitless).
    pub fn integer(name: impl Into<String>, lo: i64, hi: i64) -> Self {
        Self {
            name: name.into(),
            lo: lo as f64,
            hi: hi as f64,
            unit: String::new(),
            kind: GeneKind::Integer,
        }
    }

    /// Checks the spec; `field` names it in errors (e.g. `genes[2]`).
    pub fn validate(&self, field: &str) -> Result<()> {
        ensure(
            !self.name.trim().is_empty(),
            format!("{field}.name"),
            format!("{:?}", self.name),
            "must be a non-empty name",
        )?;
        let name = &self.name;
        ensure(
            self.lo.is_finite(),
            format!("{field}.lo ({name})"),
            self.lo,
            "must be finite",
        )?;
        ensure(
            self.hi.is_finite() && self.hi >= self.lo,
            format!("{field}.hi ({name})"),
            self.hi,
            format!("must be finite and >= lo = {}", self.lo),
        )?;
        if self.kind == GeneKind::Integer {
            for (which, v) in [("lo", self.lo), ("hi", self.hi)] {
                ensure(
                    v.fract() == 0.0 && v.abs() < 2f64.powi(52),
                    format!("{field}.{which} ({name})"),
                    v,
                    "must be a whole number for an integer gene",
                )?;
            }
        }
        Ok(())
    }

    /// True when lo = hi: the gene does not change the physical value.
    pub fn is_fixed(&self) -> bool {
        self.lo == self.hi
    }

    /// Physical value of gene `g`; `g` is clamped to [0, 1] (use [`crate::Bounds::decode`] to
    /// reject genes outside it instead).
    pub fn decode(&self, g: f64) -> f64 {
        let g = if g.is_nan() { 0.0 } else { g.clamp(0.0, 1.0) };
        match self.kind {
            GeneKind::Continuous => self.lo + (self.hi - self.lo) * g,
            GeneKind::Integer => {
                let span = self.hi - self.lo; // number of levels - 1
                self.lo + (g * (span + 1.0)).floor().min(span)
            }
        }
    }

    /// Gene of physical value `x`, clamped to [lo, hi]: the inverse of [`GeneSpec::decode`]. An
    /// integer value maps to the middle of its bin; a fixed gene maps to 0.5.
    pub fn encode(&self, x: f64) -> f64 {
        if self.is_fixed() {
            return 0.5;
        }
        let x = x.clamp(self.lo, self.hi);
        match self.kind {
            GeneKind::Continuous => (x - self.lo) / (self.hi - self.lo),
            GeneKind::Integer => {
                let levels = self.hi - self.lo + 1.0;
                ((x - self.lo).round() + 0.5) / levels
            }
        }
    }
}
