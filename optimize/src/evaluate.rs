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
    /// Individuals evaluated so far in this generation, in index order (for a streamed batch,
    /// only its best).
    pub(crate) evaluated: Vec<Individual>,
    failures: &'a mut FailureStats,
    progress: &'a mut dyn FnMut(u64, u64),
}

/// Evaluations per task of a streamed batch: each task reduces its block on one thread.
const BLOCK: u64 = 1024;
/// Blocks evaluated in parallel before their summaries are folded (and progress is reported):
/// the memory of a streamed batch, whatever its size.
const WINDOW: u64 = 64;

/// What a streamed batch leaves besides its best individual (in [`Generation::evaluated`]).
#[derive(Debug, Clone)]
pub(crate) struct Streamed {
    /// Index of the best in the batch: the highest fitness, the first among equals.
    pub(crate) best_index: u64,
    /// Mean and sample standard deviation of every fitness of the batch.
    pub(crate) population: (f64, f64),
}

/// A block's (or a prefix's) reduction: count, Welford mean and sum of squared deviations, the
/// best (fitness, index, seed) and the failures in index order.
struct Summary {
    n: u64,
    mean: f64,
    m2: f64,
    best: (f64, u64, u64),
    failures: FailureStats,
}

impl Summary {
    /// No evaluation yet.
    fn empty() -> Self {
        Self {
            n: 0,
            mean: 0.0,
            m2: 0.0,
            best: (f64::NEG_INFINITY, 0, 0),
            failures: FailureStats::default(),
        }
    }

    fn push(&mut self, fitness: f64, index: u64, seed: u64) {
        self.n += 1;
        let delta = fitness - self.mean;
        self.mean += delta / self.n as f64;
        self.m2 += delta * (fitness - self.mean);
        if self.n == 1 || fitness > self.best.0 {
            self.best = (fitness, index, seed);
        }
    }

    /// Appends `next`, which follows `self` in index order (Chan et al.'s pairwise update).
    fn append(&mut self, next: Summary) {
        if next.n == 0 {
            return;
        }
        if self.n == 0 {
            *self = next;
            return;
        }
        let (na, nb) = (self.n as f64, next.n as f64);
        let n = na + nb;
        let delta = next.mean - self.mean;
        self.mean += delta * nb / n;
        self.m2 += next.m2 + delta * delta * na * nb / n;
        self.n += next.n;
        if next.best.0 > self.best.0 {
            self.best = next.best;
        }
        self.failures.merge(&next.failures);
    }
}

impl<'a> Generation<'a> {
    pub(crate) fn new(
        guard: &'a Guarded<'a>,
        seed: u64,
        number: u64,
        best: Option<&'a Individual>,
        failures: &'a mut FailureStats,
        progress: &'a mut dyn FnMut(u64, u64),
    ) -> Self {
        Self {
            guard,
            seed,
            number,
            best,
            next_index: 0,
            evaluated: Vec::new(),
            failures,
            progress,
        }
    }

    /// Evaluations so far in this generation (streamed ones included).
    pub(crate) fn count(&self) -> u64 {
        self.next_index
    }

    /// Fitness of `count` genomes, genome `i` written by `genome(i, genes)`, without holding
    /// them: blocks of [`BLOCK`] are reduced in parallel, [`WINDOW`] blocks at a time, and folded
    /// in index order, so memory is constant in `count` and every output (best, mean, stdev,
    /// failures) is the same on any number of threads. Only the best individual is kept in
    /// [`Generation::evaluated`]. Reports (done, count) after each window. None if `count` is 0.
    pub(crate) fn evaluate_streamed(
        &mut self,
        count: u64,
        genome: impl Fn(u64, &mut [f64]) + Sync,
    ) -> Option<Streamed> {
        let (seed, number, guard) = (self.seed, self.number, self.guard);
        let first = self.next_index;
        let d = guard.dimension();
        let blocks = count.div_ceil(BLOCK);
        let mut total = Summary::empty();
        for window in (0..blocks).step_by(WINDOW as usize) {
            let end = (window + WINDOW).min(blocks);
            if guard.batched() {
                // The window as one batch, then each block reduced in order exactly as below.
                let range = window * BLOCK..(end * BLOCK).min(count);
                let batch: Vec<(Vec<f64>, u64)> = range
                    .clone()
                    .map(|i| {
                        let mut genes = vec![0.0; d];
                        genome(i, &mut genes);
                        (genes, individual_seed(seed, number, first + i))
                    })
                    .collect();
                let scored = guard.evaluate_batch(&batch);
                for b in window..end {
                    let mut s = Summary::empty();
                    for i in b * BLOCK..((b + 1) * BLOCK).min(count) {
                        let k = (i - range.start) as usize;
                        if let Some(failure) = &scored[k].failure {
                            s.failures.record(failure);
                        }
                        s.push(scored[k].fitness, i, batch[k].1);
                    }
                    total.append(s);
                }
                (self.progress)(total.n, count);
                continue;
            }
            let summaries: Vec<Summary> = (window..end)
                .into_par_iter()
                .map(|b| {
                    let mut genes = vec![0.0; d];
                    let mut s = Summary::empty();
                    for i in b * BLOCK..((b + 1) * BLOCK).min(count) {
                        genome(i, &mut genes);
                        let ind_seed = individual_seed(seed, number, first + i);
                        let scored = guard.evaluate(&genes, ind_seed);
                        if let Some(failure) = &scored.failure {
                            s.failures.record(failure);
                        }
                        s.push(scored.fitness, i, ind_seed);
                    }
                    s
                })
                .collect();
            summaries.into_iter().for_each(|s| total.append(s));
            (self.progress)(total.n, count);
        }
        self.next_index += count;
        if total.n == 0 {
            return None;
        }
        self.failures.merge(&total.failures);
        let (fitness, best_index, best_seed) = total.best;
        let mut genes = vec![0.0; d];
        genome(best_index, &mut genes);
        let best = Individual {
            generation: number,
            seed: best_seed,
            fitness,
            genes,
        };
        self.evaluated.push(best);
        let stdev = if total.n > 1 {
            (total.m2 / (total.n - 1) as f64).sqrt()
        } else {
            0.0
        };
        Some(Streamed {
            best_index,
            population: (total.mean, stdev),
        })
    }

    /// The random stream of `index`'s `purpose` in this generation.
    pub(crate) fn rng(&self, index: u64, purpose: Purpose) -> ChaCha8Rng {
        stream(self.seed, self.number, index, purpose)
    }

    /// Fitness of each genome, in parallel (or as one batch for a batched objective), in the
    /// order given.
    pub(crate) fn evaluate(&mut self, genomes: &[Vec<f64>]) -> Vec<f64> {
        let first = self.next_index;
        let (seed, number, guard) = (self.seed, self.number, self.guard);
        let scored: Vec<(u64, Scored)> = if guard.batched() {
            let batch: Vec<(Vec<f64>, u64)> = genomes
                .iter()
                .enumerate()
                .map(|(i, g)| (g.clone(), individual_seed(seed, number, first + i as u64)))
                .collect();
            let seeds: Vec<u64> = batch.iter().map(|(_, s)| *s).collect();
            seeds
                .into_iter()
                .zip(guard.evaluate_batch(&batch))
                .collect()
        } else {
            genomes
                .par_iter()
                .enumerate()
                .map(|(i, genes)| {
                    let s = individual_seed(seed, number, first + i as u64);
                    (s, guard.evaluate(genes, s))
                })
                .collect()
        };
        self.next_index += genomes.len() as u64;
        scored
            .into_iter()
            .zip(genomes)
            .map(|((s, scored), genes)| self.keep(s, scored, genes))
            .collect()
    }

    /// Fitness of one genome, on the calling thread (a batch of one for a batched objective).
    pub(crate) fn evaluate_one(&mut self, genes: &[f64]) -> f64 {
        let s = individual_seed(self.seed, self.number, self.next_index);
        self.next_index += 1;
        let scored = if self.guard.batched() {
            let mut one = self.guard.evaluate_batch(&[(genes.to_vec(), s)]);
            one.pop().expect("a batch of one scores one")
        } else {
            self.guard.evaluate(genes, s)
        };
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
