//! Parallel evaluation of one generation: genomes => fitness, in index order.
//!
//! (guarded objective, genomes, run seed, generation) => fitness values, [`Individual`]s and
//! failure counts. The batch is mapped on the current rayon pool and collected in index order;
//! individual i of generation g is evaluated with `individual_seed(seed, g, i)`. Failures are
//! tallied afterwards, sequentially, so every output is independent of the thread count.

use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

use crate::guard::{FailureStats, Guarded, Scored};
use crate::record::Individual;
use crate::stream::{Purpose, individual_seed, stream};

/// The context a method's step runs in: one generation of one run.
pub(crate) struct Generation<'a> {
    guard: &'a Guarded<'a>,
    seed: u64,
    /// This generation's number (the first is 0).
    pub(crate) number: u64,
    /// The best individual of all previous generations, if any.
    pub(crate) best: Option<&'a Individual>,
    next_index: u64,
    /// Individuals evaluated so far in this generation, in index order.
    pub(crate) evaluated: Vec<Individual>,
    failures: &'a mut FailureStats,
}

impl<'a> Generation<'a> {
    pub(crate) fn new(
        guard: &'a Guarded<'a>,
        seed: u64,
        number: u64,
        best: Option<&'a Individual>,
        failures: &'a mut FailureStats,
    ) -> Self {
        Self {
            guard,
            seed,
            number,
            best,
            next_index: 0,
            evaluated: Vec::new(),
            failures,
        }
    }

    /// The random stream of `index`'s `purpose` in this generation.
    pub(crate) fn rng(&self, index: u64, purpose: Purpose) -> ChaCha8Rng {
        stream(self.seed, self.number, index, purpose)
    }

    /// Fitness of each genome, in parallel, in the order given.
    pub(crate) fn evaluate(&mut self, genomes: &[Vec<f64>]) -> Vec<f64> {
        let first = self.next_index;
        let (seed, number, guard) = (self.seed, self.number, self.guard);
        let scored: Vec<(u64, Scored)> = genomes
            .par_iter()
            .enumerate()
            .map(|(i, genes)| {
                let s = individual_seed(seed, number, first + i as u64);
                (s, guard.evaluate(genes, s))
            })
            .collect();
        self.next_index += genomes.len() as u64;
        scored
            .into_iter()
            .zip(genomes)
            .map(|((s, scored), genes)| self.keep(s, scored, genes))
            .collect()
    }

    /// Fitness of one genome, on the calling thread.
    pub(crate) fn evaluate_one(&mut self, genes: &[f64]) -> f64 {
        let s = individual_seed(self.seed, self.number, self.next_index);
        self.next_index += 1;
        let scored = self.guard.evaluate(genes, s);
        self.keep(s, scored, genes)
    }

    fn keep(&mut self, seed: u64, scored: Scored, genes: &[f64]) -> f64 {
        if let Some(failure) = &scored.failure {
            self.failures.record(failure);
        }
        self.evaluated.push(Individual {
            generation: self.number,
            seed,
            fitness: scored.fitness,
            genes: genes.to_vec(),
        });
        scored.fitness
    }
}

/// Indices of `fitness` from best (highest) to worst; equal values keep index order.
pub(crate) fn rank_descending(fitness: &[f64]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..fitness.len()).collect();
    order.sort_by(|&a, &b| fitness[b].total_cmp(&fitness[a]));
    order
}
