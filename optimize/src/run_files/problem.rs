//! The objective of a run with what its folder needs of it: the names and values of the decoded
//! genes (individuals.csv's columns, the printed best) and the best design as a loadable
//! configuration (best.toml).

use super::request::RunRequest;
use crate::error::{OptimizeError, Result};
use crate::objective::Objective;
use crate::objectives::{AnalyticObjective, SimObjective};
use polyroll_model::Config;

/// The report's analytical objective or a robot objective (`sim`, `robust`, `prototype`).
pub enum Problem {
    /// The report's 12 `find_vars` genes.
    Analytic(AnalyticObjective),
    /// Genes over a design's configuration fields.
    Sim(Box<SimObjective>),
}

impl Problem {
    /// The objective `request` names; `design` is the loaded configuration (needed by every
    /// objective but `analytic`, see [`RunRequest::needs_design`]).
    pub fn build(request: &RunRequest, design: Option<Config>) -> Result<Problem> {
        if !request.needs_design() {
            if request.genes.is_some() {
                return Err(OptimizeError::Run(
                    "--genes applies to the sim and robust objectives (analytic has find_vars' 12)"
                        .into(),
                ));
            }
            return Ok(Problem::Analytic(AnalyticObjective));
        }
        let base = design.ok_or_else(|| {
            OptimizeError::Run(format!(
                "--objective {} needs a design",
                request.objective()
            ))
        })?;
        let objective = SimObjective::for_kind(base, request.objective(), request.genes.as_deref())
            .map_err(OptimizeError::Run)?;
        Ok(Problem::Sim(Box::new(objective)))
    }

    /// The objective.
    pub fn objective(&self) -> &dyn Objective {
        match self {
            Problem::Analytic(o) => o,
            Problem::Sim(o) => o.as_ref(),
        }
    }

    /// The robot objective, if this is one.
    pub fn sim(&self) -> Option<&SimObjective> {
        match self {
            Problem::Analytic(_) => None,
            Problem::Sim(o) => Some(o),
        }
    }

    /// (name, value) of each decoded gene: `find_vars`' names for `analytic`, the config paths
    /// (in their units) otherwise.
    pub fn params(&self, genes: &[f64]) -> Vec<(String, f64)> {
        match self {
            Problem::Analytic(_) => analytic_params(genes),
            Problem::Sim(o) => o.params(genes),
        }
    }

    /// The decoded genes' values as [`Problem::params`] gives them, by a function that owns what
    /// it needs (for individuals.csv's writer, which outlives a borrow of the problem).
    pub fn decoder(&self) -> Decoder {
        match self {
            Problem::Analytic(_) => Box::new(|genes: &[f64]| {
                analytic_params(genes).into_iter().map(|(_, v)| v).collect()
            }),
            Problem::Sim(o) => {
                let specs = o.genes().to_vec();
                Box::new(move |genes: &[f64]| {
                    specs.iter().zip(genes).map(|(g, x)| g.value(*x)).collect()
                })
            }
        }
    }

    /// The genes' names, in order.
    pub fn names(&self) -> Vec<String> {
        self.params(&vec![0.5; self.objective().dimension()])
            .into_iter()
            .map(|(k, _)| k)
            .collect()
    }

    /// The best design as a loadable configuration.
    pub fn best_toml(&self, genes: &[f64]) -> Result<String> {
        match self {
            Problem::Sim(o) => Ok(o.config(genes).map_err(OptimizeError::Run)?.to_toml()),
            Problem::Analytic(_) => {
                let g: [f64; 12] =
                    genes
                        .try_into()
                        .map_err(|_| OptimizeError::DimensionMismatch {
                            what: "best genes".into(),
                            expected: 12,
                            got: genes.len(),
                        })?;
                let v = polyroll_model::analytic::faithful::find_vars(&g);
                let c = polyroll_model::analytic::from_config::find_vars_config(&v)
                    .map_err(|e| OptimizeError::Run(e.to_string()))?;
                Ok(c.to_toml())
            }
        }
    }
}

/// A run's decoded genes, in their units, by a function that owns what it needs.
pub type Decoder = Box<dyn Fn(&[f64]) -> Vec<f64> + Send + Sync>;

/// (name, value) of the report's 12 `find_vars` genes (each in [0, 1]) decoded.
fn analytic_params(genes: &[f64]) -> Vec<(String, f64)> {
    let g: [f64; 12] = genes.try_into().unwrap_or([0.0; 12]);
    let v = polyroll_model::analytic::faithful::find_vars(&g);
    [
        ("mf", v.mf),
        ("mm", v.mm),
        ("pox", v.pox),
        ("poy", v.poy),
        ("l", v.l),
        ("n", v.n),
        ("r1_frac", v.r1_frac),
        ("r2_frac", v.r2_frac),
        ("rm", v.rm),
        ("mu", v.mu),
        ("phi", v.phi),
        ("omega", v.omega),
    ]
    .into_iter()
    .map(|(k, x)| (k.to_string(), x))
    .collect()
}
