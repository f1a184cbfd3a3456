//! The genome's physical meaning: an ordered list of [`GeneSpec`]s mapping [0, 1]^d to the
//! parameters an objective simulates. Built once and validated; decoding then trusts it.

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, check_unit_point, ensure};
use crate::gene::GeneSpec;

/// Validated gene specifications, one per gene, in genome order.
///
/// ```
/// use polyroll_optimize::{Bounds, GeneSpec};
/// let bounds = Bounds::new(vec![
///     GeneSpec::new("phi", 0.09, 0.2, "rad"),
///     GeneSpec::new("omega", 10.5, 12.5, "rad/s"),
/// ])?;
/// assert_eq!(bounds.decode(&[0.0, 1.0])?, vec![0.09, 12.5]);
/// assert!(bounds.decode(&[0.0, 1.5]).is_err());
/// # Ok::<(), polyroll_optimize::OptimizeError>(())
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<GeneSpec>", into = "Vec<GeneSpec>")]
pub struct Bounds {
    genes: Vec<GeneSpec>,
}

impl Bounds {
    /// Validates every spec (see [`GeneSpec::validate`]), at least one gene, unique names.
    pub fn new(genes: Vec<GeneSpec>) -> Result<Self> {
        ensure(
            !genes.is_empty(),
            "genes",
            "[]",
            "must list at least one gene",
        )?;
        for (i, gene) in genes.iter().enumerate() {
            gene.validate(&format!("genes[{i}]"))?;
            if let Some(j) = genes[..i].iter().position(|g| g.name == gene.name) {
                return Err(crate::error::invalid(
                    format!("genes[{i}].name"),
                    &gene.name,
                    format!("must be unique (genes[{j}] has the same name)"),
                ));
            }
        }
        Ok(Self { genes })
    }

    /// `dimension` continuous genes named `{prefix}0`, `{prefix}1`, ... over the same [lo, hi].
    pub fn uniform(prefix: &str, dimension: usize, lo: f64, hi: f64, unit: &str) -> Result<Self> {
        Self::new(
            (0..dimension)
                .map(|i| GeneSpec::new(format!("{prefix}{i}"), lo, hi, unit))
                .collect(),
        )
    }

    /// Number of genes d.
    pub fn dimension(&self) -> usize {
        self.genes.len()
    }

    /// The specs in genome order.
    pub fn genes(&self) -> &[GeneSpec] {
        &self.genes
    }

    /// Index of the gene called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.genes.iter().position(|g| g.name == name)
    }

    /// Physical values of a genome; every gene must be finite and in [0, 1].
    pub fn decode(&self, genes: &[f64]) -> Result<Vec<f64>> {
        let mut values = vec![0.0; self.genes.len()];
        self.decode_into(genes, &mut values)?;
        Ok(values)
    }

    /// [`Bounds::decode`] into a caller's buffer of length d (no allocation).
    pub fn decode_into(&self, genes: &[f64], values: &mut [f64]) -> Result<()> {
        check_unit_point("genome", genes, self.genes.len())?;
        if values.len() != self.genes.len() {
            return Err(OptimizeError::DimensionMismatch {
                what: "decode output buffer".into(),
                expected: self.genes.len(),
                got: values.len(),
            });
        }
        for ((spec, &g), x) in self.genes.iter().zip(genes).zip(values.iter_mut()) {
            *x = spec.decode(g);
        }
        Ok(())
    }

    /// `(name, physical value)` pairs of a genome, for reports and presets.
    pub fn decode_named(&self, genes: &[f64]) -> Result<Vec<(&str, f64)>> {
        let values = self.decode(genes)?;
        Ok(self
            .genes
            .iter()
            .map(|g| g.name.as_str())
            .zip(values)
            .collect())
    }

    /// Genome of physical values; each value must lie in its gene's [lo, hi].
    pub fn encode(&self, values: &[f64]) -> Result<Vec<f64>> {
        if values.len() != self.genes.len() {
            return Err(OptimizeError::DimensionMismatch {
                what: "physical values".into(),
                expected: self.genes.len(),
                got: values.len(),
            });
        }
        self.genes
            .iter()
            .zip(values)
            .enumerate()
            .map(|(i, (spec, &x))| {
                ensure(
                    x.is_finite() && x >= spec.lo && x <= spec.hi,
                    format!("values[{i}] ({})", spec.name),
                    x,
                    format!("must be in [{}, {}] {}", spec.lo, spec.hi, spec.unit),
                )?;
                Ok(spec.encode(x))
            })
            .collect()
    }
}

impl TryFrom<Vec<GeneSpec>> for Bounds {
    type Error = OptimizeError;
    fn try_from(genes: Vec<GeneSpec>) -> Result<Self> {
        Self::new(genes)
    }
}

impl From<Bounds> for Vec<GeneSpec> {
    fn from(bounds: Bounds) -> Self {
        bounds.genes
    }
}
