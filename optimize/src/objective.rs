//! What the optimizers maximise: a fitness over a genome in [0, 1]^d.

/// A fitness function over genes g in [0, 1]^d. **Higher is better**: the report maximises its
/// fitness (the MATLAB GA sorts descending, FGA keeps the highest score), and so does every method
/// here; minimise a cost by returning its negative.
///
/// `evaluate` returns `Ok(fitness)` or `Err(message)` for a failed evaluation (a diverging rollout,
/// an infeasible design). The optimizer never sees either failure directly: [`crate::Guarded`]
/// turns an `Err`, a non-finite `Ok` and even a panic into the run's finite
/// [`crate::RunSettings::failure_penalty`] and counts it in [`crate::FailureStats`]. A `Result`
/// rather than a bare `f64` lets the objective say *why* it failed; the first message is kept.
///
/// `rng_seed` seeds any randomness of one evaluation (a noisy rollout, a random disturbance). The
/// optimizer derives it from (run seed, generation, index), so an evaluation is reproducible: the
/// seed of each individual is stored in [`crate::Individual::seed`]. A deterministic objective
/// ignores it.
///
/// The genes handed to `evaluate` always lie in [0, 1] (every method clips, reflects or projects
/// onto the box). Evaluations run in parallel on the current rayon pool, hence `Sync`; they must
/// not depend on each other or on the order in which they run.
pub trait Objective: Sync {
    /// Number of genes d >= 1.
    fn dimension(&self) -> usize;

    /// Fitness of `genes` (length d, each in [0, 1]); higher is better.
    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Result<f64, String>;

    /// Whether the optimizer should hand this objective whole batches ([`Self::evaluate_batch`])
    /// instead of evaluating genomes one by one on its rayon pool: for an objective evaluated
    /// elsewhere (the caller of an ask/tell run, a cluster). False by default.
    fn batched(&self) -> bool {
        false
    }

    /// Fitness of every `(genes, rng_seed)` of `batch`, in order; used only when
    /// [`Self::batched`]. The default evaluates them one by one.
    fn evaluate_batch(&self, batch: &[(Vec<f64>, u64)]) -> Vec<Result<f64, String>> {
        batch.iter().map(|(g, s)| self.evaluate(g, *s)).collect()
    }
}

impl<T: Objective + ?Sized> Objective for &T {
    fn dimension(&self) -> usize {
        (**self).dimension()
    }
    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Result<f64, String> {
        (**self).evaluate(genes, rng_seed)
    }
    fn batched(&self) -> bool {
        (**self).batched()
    }
    fn evaluate_batch(&self, batch: &[(Vec<f64>, u64)]) -> Vec<Result<f64, String>> {
        (**self).evaluate_batch(batch)
    }
}

impl<T: Objective + ?Sized> Objective for Box<T> {
    fn dimension(&self) -> usize {
        (**self).dimension()
    }
    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Result<f64, String> {
        (**self).evaluate(genes, rng_seed)
    }
    fn batched(&self) -> bool {
        (**self).batched()
    }
    fn evaluate_batch(&self, batch: &[(Vec<f64>, u64)]) -> Vec<Result<f64, String>> {
        (**self).evaluate_batch(batch)
    }
}

/// An [`Objective`] from a closure `(genes, rng_seed) -> Result<fitness, message>`.
///
/// ```
/// use polyroll_optimize::{FnObjective, Objective};
/// let peak = FnObjective::new(2, |g: &[f64], _seed| Ok(-(g[0] - 0.3).powi(2) - (g[1] - 0.7).powi(2)));
/// assert_eq!(peak.evaluate(&[0.3, 0.7], 0), Ok(0.0));
/// ```
pub struct FnObjective<F> {
    dimension: usize,
    function: F,
}

impl<F> FnObjective<F>
where
    F: Fn(&[f64], u64) -> Result<f64, String> + Sync,
{
    /// Wraps `function` over `dimension` genes.
    pub fn new(dimension: usize, function: F) -> Self {
        Self {
            dimension,
            function,
        }
    }
}

impl<F> Objective for FnObjective<F>
where
    F: Fn(&[f64], u64) -> Result<f64, String> + Sync,
{
    fn dimension(&self) -> usize {
        self.dimension
    }
    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Result<f64, String> {
        (self.function)(genes, rng_seed)
    }
}
