//! polyroll-optimize: objectives over a genome in [0, 1]^d and the methods that maximise them —
//! the report's MATLAB genetic algorithm, the FGA-style GA of its C++ listing, CMA-ES, bounded
//! Nelder-Mead and a hybrid (GA, then local search from its best) — with parallel, seeded,
//! thread-count-independent evaluation, per-generation records, callbacks and checkpoints that
//! resume bit for bit.
//!
//! # Shape of the API
//! - [`Objective`]: `dimension()` and `evaluate(genes, rng_seed) -> Result<f64, String>`, **higher
//!   is better**. [`Bounds`] / [`GeneSpec`] map genes to named physical values (`decode`).
//!   Failures (an `Err`, NaN, a panic) score [`RunSettings::failure_penalty`] and are counted
//!   ([`Guarded`], [`FailureStats`]).
//! - [`Method`]: one of [`GaParams`], [`FgaParams`], [`CmaesParams`], [`NelderMeadParams`],
//!   [`HybridParams`], [`Grid4Params`] (the report's 4-value grid); serde-configurable (`method = "cmaes"` beside the parameters).
//! - [`RunSettings`]: seed, [`Budget`] (evaluations and/or generations, optional target), penalty.
//! - [`optimize`] runs to the end; [`Optimizer`] steps generation by generation or runs with a
//!   callback ([`Progress`]); [`Checkpoint`] (JSON) and [`resume`] continue a killed run.
//! - [`RunResult`]: best genes and fitness, evaluations, one [`GenerationRecord`] per generation
//!   (generation, best, mean, stdev, evaluations, wall_s — like the report's
//!   `result_text_file.csv`), optionally every [`Individual`] (like its `output_text_file.csv`).
//!
//! ```
//! use polyroll_optimize::{optimize, Budget, HybridParams, Method, RunSettings};
//! use polyroll_optimize::test_functions::Rastrigin;
//!
//! let rastrigin = Rastrigin::new(4)?;
//! let settings = RunSettings::new(42, Budget::evaluations(12_000));
//! let result = optimize(&rastrigin, Method::Hybrid(HybridParams::default()), settings)?;
//! println!("best {} after {} evaluations", result.best_fitness, result.evaluations);
//! # Ok::<(), polyroll_optimize::OptimizeError>(())
//! ```
//!
//! # Determinism
//! Every random draw comes from a ChaCha8 stream keyed by (run seed, generation, index, purpose)
//! and every batch is evaluated on the current rayon pool and collected in index order, so a seed
//! gives the same run on any number of threads (`pool.install(|| optimize(..))`), and a checkpoint
//! needs no generator state. Only the wall-clock fields differ; compare runs with
//! [`RunResult::same_outcome`] or [`RunResult::fingerprint`].
//!
//! # Symbols
//! | symbol | meaning | unit |
//! |---|---|---|
//! | d | number of genes (dimension) | — |
//! | g, genes | a genome, g in [0, 1]^d | gene units (the box is 1 wide) |
//! | x | physical values decoded from g: x = lo + (hi - lo) g | the gene's unit |
//! | f | fitness, maximised; failures score the penalty | objective's |
//! | lambda | CMA-ES samples per generation | — |
//! | mu, w_i, mu_eff | CMA-ES parents, recombination weights, variance-effective selection mass | — |
//! | m, sigma, C = B D^2 B^T | CMA-ES mean, step size, covariance and its eigen-decomposition | gene units |
//! | p_s, p_c | CMA-ES evolution paths of sigma and C | — |
//! | alpha, beta, gamma, delta | Nelder-Mead reflection, expansion, contraction, shrink | — |
//! | `mutation_factor` | report GA's uniform mutation width | gene units |
//! | `mutation_rate`, `mutation_width` | FGA's per-gene mutation probability, half-width | —, gene units |

pub mod ask_tell;
mod bounds;
mod budget;
mod checkpoint;
mod error;
mod evaluate;
mod gene;
mod guard;
pub mod hardware_sweep;
pub mod methods;
mod objective;
pub mod objectives;
mod record;
mod run;
pub mod run_files;
mod settings;
mod stream;
pub mod sweep;
pub mod test_functions;

pub use ask_tell::{AskTell, Batch};
pub use bounds::Bounds;
pub use budget::{Budget, StopReason};
pub use checkpoint::{CHECKPOINT_FORMAT, Checkpoint};
pub use error::{OptimizeError, Result};
pub use gene::{GeneKind, GeneSpec};
pub use guard::{Failure, FailureKind, FailureStats, Guarded, Scored};
pub use methods::{
    CmaesParams, FgaParams, GRID4_MAX_GENES, GaParams, GlobalMethod, Grid4Params, Grid4State,
    HybridParams, LocalMethod, Method, MethodKind, MethodState, NelderMeadParams, ParentPool,
    Selection,
};
pub use objective::{FnObjective, Objective};
pub use record::{GenerationRecord, Individual, RunResult};
pub use run::{Optimizer, Progress, optimize, resume};
pub use settings::RunSettings;
pub use stream::individual_seed;

/// The robot model, re-exported for objectives built on it (this crate itself uses no robot code).
pub use polyroll_model as model;
