//! The report's MATLAB genetic algorithm ("Matlab Code for Genetic Algorithm"; the text's
//! "Genetic Algorithm" section and its Figure 3).
//!
//! One generation (the listing's loop body, in its symbols):
//! 1. evaluate  — `iostuff` <= fitness of every row of `inputs` (`start_pop_size` rows in the first
//!    generation, `child_pop_size` after)
//! 2. select    — the fit population: the generation's best `breeder_population` rows
//! 3. archive   — `best_iostuff` <= best `breeder_population` of (fit population ∪ `best_iostuff`):
//!    the elitist archive of the best individuals ever, which are the breeders
//! 4. breed     — each child gene c is gene c of a uniformly drawn breeder, independently per gene
//!    (`inputsnew(pi,c) = breeders(r(c),c)`)
//! 5. mutate    — every gene += `mutation_factor` (u - 1/2), u ~ U[0, 1): uniform of width
//!    `mutation_factor`, then clipped to [0, 1]
//!
//! **The listing's quirk.** Step 4 in the listing reads `inputs(r(c),c)`: rows of the *current,
//! unsorted* population, not of the sorted breeders, so selection never reaches the children and
//! the GA is a mutation random walk whose best-ever archive is only reported. The text says the
//! breeder population "is allowed to breed", so polyroll breeds from the breeders by default
//! ([`ParentPool::Breeders`]); [`ParentPool::CurrentPopulationRows`] reproduces the listing. On
//! the 10-D sphere the quirk leaves the GA at f ~ 16 after 20 000 evaluations where breeding from
//! the breeders reaches f ~ 0.1.
//!
//! The listing plots the mean of the archive (`mean(best_iostuff(:,1))`); the run's
//! [`crate::GenerationRecord::mean`] is the mean of the evaluated generation, as for every method,
//! and the archive is in the checkpointed [`GaState`].

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, ensure};
use crate::evaluate::{Generation, rank_descending};
use crate::record::Individual;
use crate::stream::{Purpose, index_below, stream, unit};

use super::{MethodKind, StepOutput, check_population};
use crate::record::mean_stdev;

/// Where children draw their genes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ParentPool {
    /// The breeders (the archive of the best ever), as the report's text describes.
    #[default]
    Breeders,
    /// The first `breeders` rows of the current population in evaluation order, as the listing's
    /// `inputs(r(c),c)` does (no selection pressure on the children).
    CurrentPopulationRows,
}

/// Parameters of the report's GA. The defaults are the listing's: 200, 200, 40, 0.1 (and its
/// `iterations = 50` is [`crate::Budget::generations`]`(50)`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct GaParams {
    /// Random genomes in the first generation (`start_pop_size`); >= 1.
    pub start_population: usize,
    /// Children bred per later generation (`child_pop_size`); >= 1.
    pub child_population: usize,
    /// Size of the fit population and of the archive (`breeder_population`); in
    /// [1, min(start_population, child_population)].
    pub breeders: usize,
    /// Width of the uniform mutation, in gene units (`mutation_factor`): each gene moves by
    /// U[-w/2, w/2); in [0, 1].
    pub mutation_factor: f64,
    /// Breed from the breeders (default) or, like the listing, from the current population's rows.
    pub parents: ParentPool,
}

impl Default for GaParams {
    fn default() -> Self {
        Self {
            start_population: 200,
            child_population: 200,
            breeders: 40,
            mutation_factor: 0.1,
            parents: ParentPool::Breeders,
        }
    }
}

/// The GA's state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GaState {
    /// Genomes to evaluate next (`inputs`).
    pub population: Vec<Vec<f64>>,
    /// The breeders: the best individuals ever, best first, at most `breeders` (`best_iostuff`).
    pub archive: Vec<Individual>,
}

impl GaParams {
    /// The listing's parameters (the defaults).
    pub fn report() -> Self {
        Self::default()
    }

    pub(crate) fn validate(&self, field: &str) -> Result<()> {
        ensure(
            self.start_population >= 1,
            format!("{field}.start_population"),
            self.start_population,
            "must be >= 1",
        )?;
        ensure(
            self.child_population >= 1,
            format!("{field}.child_population"),
            self.child_population,
            "must be >= 1",
        )?;
        let most = self.start_population.min(self.child_population);
        ensure(
            (1..=most).contains(&self.breeders),
            format!("{field}.breeders"),
            self.breeders,
            format!("must be in [1, min(start_population, child_population) = {most}]"),
        )?;
        ensure(
            (0.0..=1.0).contains(&self.mutation_factor),
            format!("{field}.mutation_factor"),
            self.mutation_factor,
            "must be in [0, 1]",
        )
    }

    /// `inputs = rand(start_pop_size, d)`.
    pub(crate) fn init(&self, dimension: usize, seed: u64) -> GaState {
        GaState {
            population: random_population(self.start_population, dimension, seed),
            archive: Vec::new(),
        }
    }

    pub(crate) fn step(&self, state: &mut GaState, generation: &mut Generation<'_>) -> StepOutput {
        // 1. evaluate: inputs => fitness (in parallel, index order)
        let fitness = generation.evaluate(&state.population);
        let evaluated = &generation.evaluated[generation.evaluated.len() - fitness.len()..];

        // 2. select: the generation's best `breeders`
        let order = rank_descending(&fitness);
        let mut pool: Vec<Individual> = order
            .iter()
            .take(self.breeders)
            .map(|&i| evaluated[i].clone())
            .collect();

        // 3. archive: best `breeders` of (fit ∪ archive); a stable sort keeps new before old on ties
        pool.append(&mut state.archive);
        pool.sort_by(|a, b| b.fitness.total_cmp(&a.fitness));
        pool.truncate(self.breeders);
        state.archive = pool;

        // 4-5. breed and mutate: per-gene uniform crossover from the parents, uniform mutation, clip
        let parents: Vec<&[f64]> = match self.parents {
            ParentPool::Breeders => state.archive.iter().map(|b| b.genes.as_slice()).collect(),
            ParentPool::CurrentPopulationRows => state
                .population
                .iter()
                .take(self.breeders)
                .map(Vec::as_slice)
                .collect(),
        };
        let dimension = parents[0].len();
        let children = (0..self.child_population)
            .map(|child| {
                let mut rng = generation.rng(child as u64, Purpose::Breed);
                (0..dimension)
                    .map(|c| {
                        let inherited = parents[index_below(&mut rng, parents.len())][c];
                        let mutated = inherited + self.mutation_factor * (unit(&mut rng) - 0.5);
                        mutated.clamp(0.0, 1.0)
                    })
                    .collect()
            })
            .collect();
        state.population = children;

        StepOutput {
            population: mean_stdev(&fitness),
            kind: MethodKind::Ga,
            converged: None,
        }
    }
}

impl GaState {
    pub(crate) fn check(&self, params: &GaParams, dimension: usize) -> Result<()> {
        check_population("ga.population", &self.population, None, dimension)?;
        let sizes = [params.start_population, params.child_population];
        if !sizes.contains(&self.population.len()) {
            return Err(OptimizeError::Checkpoint(format!(
                "ga.population has {} genomes, the parameters say {} or {}",
                self.population.len(),
                sizes[0],
                sizes[1]
            )));
        }
        if self.archive.len() > params.breeders {
            return Err(OptimizeError::Checkpoint(format!(
                "ga.archive has {} individuals, more than breeders = {}",
                self.archive.len(),
                params.breeders
            )));
        }
        let genomes: Vec<Vec<f64>> = self.archive.iter().map(|b| b.genes.clone()).collect();
        check_population("ga.archive", &genomes, None, dimension)
    }
}

/// `n` genomes of `dimension` genes uniform in [0, 1) (`rand(n, d)`, C++ `random_gene`), genome i
/// from its own stream.
pub(crate) fn random_population(n: usize, dimension: usize, seed: u64) -> Vec<Vec<f64>> {
    (0..n)
        .map(|i| {
            let mut rng = stream(seed, 0, i as u64, Purpose::Init);
            (0..dimension).map(|_| unit(&mut rng)).collect()
        })
        .collect()
}
