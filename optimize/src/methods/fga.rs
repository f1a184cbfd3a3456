//! The FGA-style genetic algorithm of the report's C++ listing ("C++ Code for the Genetic
//! Algorithm with Octagonal Frame"), which drove Alessandro Presta's Fast Genetic Algorithm
//! library with `population_size = 100`, `set_mutation_rate(0.3)`, `random_gene` (uniform in
//! [0, 1]) and `mutate_gene`:
//!
//! ```text
//! delta = U[-0.05, 0.05]
//! gene' = gene - delta   if gene + delta leaves [0, 1]   (reflect at the bound)
//!         gene + delta   otherwise
//! ```
//!
//! The listing passes NULL for the four remaining operator arguments of FGA's `Population`
//! constructor, so the library's default operators ran; the report prints neither them nor FGA's
//! source, so polyroll states its own choices:
//! - selection: tournament of `size` (default 2) drawn with replacement, the fittest winning
//!   (ties: the lower index) — insensitive to the fitness scale and to the failure penalty.
//!   Fitness-proportional ([`Selection::Roulette`]) is available; it weighs f - min f, so with a
//!   penalty of -1e6 in the population every real design is about equally likely: prefer
//!   tournaments;
//! - crossover: uniform, each gene from either parent with probability 1/2;
//! - mutation: each gene independently with probability `mutation_rate` (a per-gene rate),
//!   by `mutate_gene` with width `mutation_width`;
//! - elitism: the best `elites` (default 1) pass unchanged and are evaluated again (for a noisy
//!   objective, a lucky score does not survive forever).
//!
//! FGA's `run(min_tolerated_fitness = 0.2, max_generations = 500)` is
//! [`crate::Budget::generations`]`(500).with_target(0.2)`.
//!
//! One generation: evaluate => rank => elites + (select, select, cross, mutate) children.

use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

use crate::error::{Result, ensure};
use crate::evaluate::{Generation, rank_descending};
use crate::stream::{Purpose, index_below, unit};

use super::ga::random_population;
use super::{MethodKind, StepOutput, check_population};
use crate::record::mean_stdev;

/// How parents are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Selection {
    /// The fittest of `size` uniformly drawn individuals (with replacement); size in [1, population].
    Tournament {
        /// Individuals per tournament; 1 is uniform random selection.
        size: usize,
    },
    /// Probability proportional to f - min f over the population (uniform if all are equal).
    Roulette,
}

impl Default for Selection {
    fn default() -> Self {
        Selection::Tournament { size: 2 }
    }
}

/// Parameters of the FGA-style GA; defaults are the listing's (100, 0.3, 0.05) plus binary
/// tournaments and one elite.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct FgaParams {
    /// Individuals per generation (`population_size`); >= 2.
    pub population: usize,
    /// Probability that a gene of a child mutates (`my_mutation_rate`); in [0, 1].
    pub mutation_rate: f64,
    /// Half-width of `mutate_gene`'s uniform step (`mutate_limit`), in gene units; in (0, 0.5].
    pub mutation_width: f64,
    /// Parent selection.
    pub selection: Selection,
    /// Best individuals copied unchanged into the next generation; in [0, population - 1].
    pub elites: usize,
}

impl Default for FgaParams {
    fn default() -> Self {
        Self {
            population: 100,
            mutation_rate: 0.3,
            mutation_width: 0.05,
            selection: Selection::default(),
            elites: 1,
        }
    }
}

/// The FGA's state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FgaState {
    /// Genomes to evaluate next, elites first.
    pub population: Vec<Vec<f64>>,
}

impl FgaParams {
    pub(crate) fn validate(&self, field: &str) -> Result<()> {
        ensure(
            self.population >= 2,
            format!("{field}.population"),
            self.population,
            "must be >= 2",
        )?;
        ensure(
            (0.0..=1.0).contains(&self.mutation_rate),
            format!("{field}.mutation_rate"),
            self.mutation_rate,
            "must be in [0, 1]",
        )?;
        ensure(
            self.mutation_width > 0.0 && self.mutation_width <= 0.5,
            format!("{field}.mutation_width"),
            self.mutation_width,
            "must be in (0, 0.5] (a reflected step must land inside [0, 1])",
        )?;
        ensure(
            self.elites < self.population,
            format!("{field}.elites"),
            self.elites,
            format!("must be in [0, population - 1 = {}]", self.population - 1),
        )?;
        if let Selection::Tournament { size } = self.selection {
            ensure(
                (1..=self.population).contains(&size),
                format!("{field}.selection.size"),
                size,
                format!("must be in [1, population = {}]", self.population),
            )?;
        }
        Ok(())
    }

    pub(crate) fn init(&self, dimension: usize, seed: u64) -> FgaState {
        FgaState {
            population: random_population(self.population, dimension, seed),
        }
    }

    pub(crate) fn step(&self, state: &mut FgaState, generation: &mut Generation<'_>) -> StepOutput {
        // evaluate: population => fitness (in parallel, index order)
        let fitness = generation.evaluate(&state.population);
        let order = rank_descending(&fitness);
        let dimension = state.population[0].len();

        // elites pass unchanged
        let mut next: Vec<Vec<f64>> = order
            .iter()
            .take(self.elites)
            .map(|&i| state.population[i].clone())
            .collect();

        // children: select two parents, uniform crossover, per-gene reflecting mutation
        let roulette = RouletteWheel::new(&fitness);
        for child in self.elites..self.population {
            let mut rng = generation.rng(child as u64, Purpose::Breed);
            let a = self.select(&mut rng, &fitness, &roulette);
            let b = self.select(&mut rng, &fitness, &roulette);
            let genes = (0..dimension)
                .map(|c| {
                    let parent = if unit(&mut rng) < 0.5 { a } else { b };
                    let gene = state.population[parent][c];
                    if unit(&mut rng) < self.mutation_rate {
                        mutate_gene(gene, self.mutation_width, unit(&mut rng))
                    } else {
                        gene
                    }
                })
                .collect();
            next.push(genes);
        }
        state.population = next;

        StepOutput {
            population: mean_stdev(&fitness),
            kind: MethodKind::Fga,
            converged: None,
        }
    }

    fn select(&self, rng: &mut ChaCha8Rng, fitness: &[f64], roulette: &RouletteWheel) -> usize {
        match self.selection {
            Selection::Tournament { size } => {
                let mut winner = index_below(rng, fitness.len());
                for _ in 1..size {
                    let rival = index_below(rng, fitness.len());
                    if fitness[rival] > fitness[winner]
                        || (fitness[rival] == fitness[winner] && rival < winner)
                    {
                        winner = rival;
                    }
                }
                winner
            }
            Selection::Roulette => roulette.spin(unit(rng)),
        }
    }
}

/// The listing's `mutate_gene` with `u` ~ U[0, 1): delta = width (2u - 1); step back instead when
/// gene + delta leaves [0, 1]. The final clamp only absorbs rounding.
pub(crate) fn mutate_gene(gene: f64, width: f64, u: f64) -> f64 {
    let delta = width * (2.0 * u - 1.0);
    let stepped = gene + delta;
    let mutated = if !(0.0..=1.0).contains(&stepped) {
        gene - delta
    } else {
        stepped
    };
    mutated.clamp(0.0, 1.0)
}

/// Cumulative weights f_i - min f for fitness-proportional selection.
struct RouletteWheel {
    cumulative: Vec<f64>,
}

impl RouletteWheel {
    fn new(fitness: &[f64]) -> Self {
        let min = fitness.iter().copied().fold(f64::INFINITY, f64::min);
        let mut total = 0.0;
        let cumulative = fitness
            .iter()
            .map(|f| {
                total += f - min;
                total
            })
            .collect();
        Self { cumulative }
    }

    /// The index whose share of the wheel contains u in [0, 1); uniform when all weights are 0.
    fn spin(&self, u: f64) -> usize {
        let n = self.cumulative.len();
        let total = self.cumulative[n - 1];
        if !(total > 0.0 && total.is_finite()) {
            return ((u * n as f64) as usize).min(n - 1);
        }
        let target = u * total;
        self.cumulative.partition_point(|&c| c <= target).min(n - 1)
    }
}

impl FgaState {
    pub(crate) fn check(&self, params: &FgaParams, dimension: usize) -> Result<()> {
        check_population(
            "fga.population",
            &self.population,
            Some(params.population),
            dimension,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mutate_gene_reflects_at_the_bounds() {
        // u = 1 - eps: delta ~ +0.05; near the top bound the step is taken downwards instead.
        let up = 1.0 - f64::EPSILON;
        assert!((mutate_gene(0.98, 0.05, up) - 0.93).abs() < 1e-9);
        assert!((mutate_gene(0.5, 0.05, up) - 0.55).abs() < 1e-9);
        assert!((mutate_gene(0.01, 0.05, 0.0) - 0.06).abs() < 1e-12);
        for i in 0..=100 {
            let g = i as f64 / 100.0;
            for u in [0.0, 0.25, 0.5, 0.75, up] {
                let m = mutate_gene(g, 0.5, u);
                assert!((0.0..=1.0).contains(&m), "{g} {u} -> {m}");
            }
        }
    }

    #[test]
    fn roulette_weighs_by_fitness_above_the_minimum() {
        let wheel = RouletteWheel::new(&[0.0, 1.0, 3.0]);
        assert_eq!(wheel.spin(0.0), 1); // index 0 has no share
        assert_eq!(wheel.spin(0.24), 1);
        assert_eq!(wheel.spin(0.26), 2);
        let flat = RouletteWheel::new(&[2.0, 2.0]);
        assert_eq!(flat.spin(0.1), 0);
        assert_eq!(flat.spin(0.9), 1);
    }
}
