//! What a run reports: evaluated individuals, one record per generation, and the final result.
//!
//! Every field is a deterministic function of (objective, method, settings) except the wall-clock
//! times `wall_s`; [`GenerationRecord::same_outcome`], [`RunResult::same_outcome`] and
//! [`RunResult::fingerprint`] compare or hash everything else, bit for bit.

use serde::{Deserialize, Serialize};

use crate::budget::StopReason;
use crate::guard::FailureStats;
use crate::methods::MethodKind;

/// One evaluated genome (a row of the report's `output_text_file.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Individual {
    /// Generation it was evaluated in (the first is 0).
    pub generation: u64,
    /// The `rng_seed` it was evaluated with: `objective.evaluate(&genes, seed)` reproduces
    /// `fitness` (or the failure that scored the penalty).
    pub seed: u64,
    /// Its fitness (higher is better), or the failure penalty.
    pub fitness: f64,
    /// Its genes, each in [0, 1].
    pub genes: Vec<f64>,
}

/// Statistics of one generation (a row of the report's `result_text_file.csv`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GenerationRecord {
    /// Generation number; the first is 0.
    pub generation: u64,
    /// Which method ran it (a hybrid switches from a GA to a local method).
    pub method: MethodKind,
    /// Best fitness ever, up to and including this generation.
    pub best: f64,
    /// Best fitness evaluated in this generation.
    pub generation_best: f64,
    /// Mean fitness of the method's population after this generation: the GA's evaluated
    /// generation, CMA-ES's lambda samples (unpenalised), Nelder-Mead's simplex.
    pub mean: f64,
    /// Sample standard deviation (n - 1, like MATLAB's `std`; 0 for one member) of the same.
    pub stdev: f64,
    /// Evaluations so far (cumulative).
    pub evaluations: u64,
    /// Failed evaluations so far (cumulative).
    pub failures: u64,
    /// Wall-clock seconds since the run started, summed over resumed sessions. Not deterministic.
    pub wall_s: f64,
}

impl GenerationRecord {
    /// Equal in every field but `wall_s`, comparing floats by their bits.
    pub fn same_outcome(&self, other: &Self) -> bool {
        self.generation == other.generation
            && self.method == other.method
            && self.best.to_bits() == other.best.to_bits()
            && self.generation_best.to_bits() == other.generation_best.to_bits()
            && self.mean.to_bits() == other.mean.to_bits()
            && self.stdev.to_bits() == other.stdev.to_bits()
            && self.evaluations == other.evaluations
            && self.failures == other.failures
    }
}

/// The outcome of a run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Genes of the best individual ever evaluated (first found among equals), each in [0, 1];
    /// decode them with [`crate::Bounds::decode`].
    pub best_genes: Vec<f64>,
    /// Its fitness.
    pub best_fitness: f64,
    /// The best individual with its generation and evaluation seed.
    pub best: Individual,
    /// Objective evaluations used.
    pub evaluations: u64,
    /// Generations run.
    pub generations: u64,
    /// Failed evaluations (scored as the penalty).
    pub failures: FailureStats,
    /// One record per generation.
    pub history: Vec<GenerationRecord>,
    /// Every evaluated individual in evaluation order, when
    /// [`crate::RunSettings::record_individuals`] is set.
    pub individuals: Option<Vec<Individual>>,
    /// Why the run ended.
    pub stop_reason: StopReason,
    /// Wall-clock seconds, summed over resumed sessions. Not deterministic.
    pub wall_s: f64,
}

impl RunResult {
    /// Equal in everything but wall-clock times, floats compared by their bits.
    pub fn same_outcome(&self, other: &Self) -> bool {
        self.fingerprint() == other.fingerprint()
            && self.history.len() == other.history.len()
            && self
                .history
                .iter()
                .zip(&other.history)
                .all(|(a, b)| a.same_outcome(b))
            && self.best == other.best
            && self.failures == other.failures
            && self.individuals == other.individuals
            && self.stop_reason == other.stop_reason
    }

    /// A 64-bit FNV-1a hash of the deterministic outcome (history without `wall_s`, best
    /// individual, counters): a golden value to pin determinism with.
    pub fn fingerprint(&self) -> u64 {
        let mut hash = Fnv1a::new();
        for r in &self.history {
            hash.word(r.generation);
            hash.word(r.method as u64);
            for v in [r.best, r.generation_best, r.mean, r.stdev] {
                hash.word(v.to_bits());
            }
            hash.word(r.evaluations);
            hash.word(r.failures);
        }
        hash.word(self.best.generation);
        hash.word(self.best.seed);
        hash.word(self.best.fitness.to_bits());
        for g in &self.best.genes {
            hash.word(g.to_bits());
        }
        hash.word(self.evaluations);
        hash.word(self.generations);
        hash.word(self.failures.total);
        hash.finish()
    }
}

/// 64-bit FNV-1a over little-endian words.
struct Fnv1a(u64);

impl Fnv1a {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn word(&mut self, w: u64) {
        for byte in w.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    fn finish(&self) -> u64 {
        self.0
    }
}

/// Mean and sample standard deviation (n - 1) of `values`; (0, 0) when empty.
pub(crate) fn mean_stdev(values: &[f64]) -> (f64, f64) {
    let n = values.len();
    if n == 0 {
        return (0.0, 0.0);
    }
    let mean = values.iter().sum::<f64>() / n as f64;
    if n == 1 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1) as f64;
    (mean, var.sqrt())
}
