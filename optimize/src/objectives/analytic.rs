//! The `analytic` objective: the report's continuous test, `rolling_check_general` with
//! `find_vars` (12 genes, the listing's own fixed ranges), fitness = work + idealness / 160,
//! through its one-pass form `general_fitness` (the same double, no allocation).

use crate::objective::Objective;
use polyroll_model::analytic::faithful::general_fitness;

/// The report's 12-gene analytical fitness, exactly as its MATLAB GA evaluates it.
#[derive(Debug, Clone, Copy, Default)]
pub struct AnalyticObjective;

impl Objective for AnalyticObjective {
    fn dimension(&self) -> usize {
        12
    }

    fn evaluate(&self, genes: &[f64], _rng_seed: u64) -> Result<f64, String> {
        let g: [f64; 12] = genes
            .try_into()
            .map_err(|_| format!("the analytic objective has 12 genes, got {}", genes.len()))?;
        general_fitness(&g).map_err(|e| e.to_string())
    }
}
