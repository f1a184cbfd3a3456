//! The robot's objectives: genes mapped onto configuration fields, scored by the report's
//! analytical test (`analytic`), a rollout's rolling fitness (`sim`), or its worst case over
//! friction, step size and mass scenarios (`robust`).

mod analytic;
mod genes;
mod sim;

pub use analytic::AnalyticObjective;
pub use genes::{
    ConfigGene, GENE_PATHS, check_genes, default_prototype_genes, default_sim_genes, genes_for,
    parse_genes,
};
pub use sim::{
    PROTOTYPE_MARGIN, PROTOTYPE_PENALTY, PrototypeHardware, SimObjective, SimScore,
    prototype_fitness, scenarios,
};
