//! The methods and the one `match` that dispatches to them.
//!
//! Each method is a pair (parameters, state) and a step: (parameters, state, generation context) =>
//! (new state, evaluated individuals, population fitness, convergence). Parameters are constant
//! and serde-configurable; the state is everything a checkpoint must hold to continue bit for bit
//! (random streams are keyed by seed and generation, so no generator state is stored).
//!
//! | method | file | one generation |
//! |---|---|---|
//! | [`Method::Ga`] | `ga.rs` | the report's MATLAB GA: evaluate, archive the best ever, breed from it |
//! | [`Method::Fga`] | `fga.rs` | the C++ listing's FGA: evaluate, elitism, tournament, reflecting mutation |
//! | [`Method::Cmaes`] | `cmaes.rs` | sample lambda points, repair + penalty, update mean, paths, C, sigma |
//! | [`Method::NelderMead`] | `nelder_mead.rs` | one reflect/expand/contract/shrink iteration (or a (re)start) |
//! | [`Method::Hybrid`] | `hybrid.rs` | a GA generation, or, once the GA's share is spent, a local step from its best |
//! | [`Method::Grid4`] | `grid4.rs` | the report's 4-value grid: every combination (streamed), then shrink the box |

mod cmaes;
mod fga;
mod ga;
mod grid4;
mod hybrid;
mod nelder_mead;

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, ensure};
use crate::evaluate::Generation;

pub use cmaes::{CmaesParams, CmaesState};
pub use fga::{FgaParams, FgaState, Selection};
pub use ga::{GaParams, GaState, ParentPool};
pub use grid4::{GRID4_MAX_GENES, Grid4Params, Grid4State};
pub use hybrid::{GlobalMethod, HybridParams, HybridPhase, HybridState, LocalMethod};
pub use nelder_mead::{NelderMeadParams, NelderMeadState, Vertex};

/// An optimization method with its parameters. In a config: `method = "ga" | "fga" | "cmaes" |
/// "nelder-mead" | "hybrid" | "grid4"` beside the parameters, each defaulting as documented.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum Method {
    /// The report's MATLAB GA.
    Ga(GaParams),
    /// The FGA-style GA of the report's C++ listing.
    Fga(FgaParams),
    /// CMA-ES on the unit box.
    Cmaes(CmaesParams),
    /// Bounded Nelder-Mead with restarts.
    NelderMead(NelderMeadParams),
    /// A GA, then local search from its best.
    Hybrid(HybridParams),
    /// The report's shrinking 4-value grid.
    Grid4(Grid4Params),
}

impl Method {
    /// The method `name` names (`ga`, `fga`, `cmaes`, `nelder-mead`, `hybrid`, `grid4`, as
    /// `polyroll optimize --method` takes them) with its defaults and, where it has one, the
    /// population `population`: the GA's start and child populations (its breeders a fifth of
    /// it, at least 2), FGA's population, CMA-ES's lambda. None for an unknown name.
    pub fn from_name(name: &str, population: Option<usize>) -> Option<Method> {
        Some(match name {
            "ga" => {
                let mut m = GaParams::default();
                if let Some(p) = population {
                    m.start_population = p;
                    m.child_population = p;
                    m.breeders = (p / 5).max(2);
                }
                Method::Ga(m)
            }
            "fga" => {
                let mut m = FgaParams::default();
                if let Some(p) = population {
                    m.population = p;
                }
                Method::Fga(m)
            }
            "cmaes" => Method::Cmaes(CmaesParams {
                population,
                ..CmaesParams::default()
            }),
            "nelder-mead" => Method::NelderMead(NelderMeadParams::default()),
            "hybrid" => Method::Hybrid(HybridParams::default()),
            "grid4" => Method::Grid4(Grid4Params::default()),
            _ => return None,
        })
    }

    /// The names [`Method::from_name`] takes.
    pub const NAMES: [&'static str; 6] = ["ga", "fga", "cmaes", "nelder-mead", "hybrid", "grid4"];
}

/// Which method ran a generation (recorded in [`crate::GenerationRecord::method`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum MethodKind {
    /// The report's MATLAB GA.
    Ga,
    /// The FGA-style GA.
    Fga,
    /// CMA-ES.
    Cmaes,
    /// Nelder-Mead.
    NelderMead,
    /// The 4-value grid.
    Grid4,
}

impl MethodKind {
    /// The config and CLI name: `ga`, `fga`, `cmaes`, `nelder-mead`.
    pub fn name(self) -> &'static str {
        match self {
            MethodKind::Ga => "ga",
            MethodKind::Fga => "fga",
            MethodKind::Cmaes => "cmaes",
            MethodKind::NelderMead => "nelder-mead",
            MethodKind::Grid4 => "grid4",
        }
    }
}

/// The state of a method between generations: what a [`crate::Checkpoint`] stores.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "method", rename_all = "kebab-case")]
pub enum MethodState {
    /// See [`GaState`].
    Ga(GaState),
    /// See [`FgaState`].
    Fga(FgaState),
    /// See [`CmaesState`].
    Cmaes(CmaesState),
    /// See [`NelderMeadState`].
    NelderMead(NelderMeadState),
    /// See [`HybridState`].
    Hybrid(HybridState),
    /// See [`Grid4State`].
    Grid4(Grid4State),
}

/// What a step reports besides the individuals it evaluated.
pub(crate) struct StepOutput {
    /// Mean and sample standard deviation of the fitness of the method's population after the
    /// step (for grid4: of every combination of the round), for the record.
    pub(crate) population: (f64, f64),
    /// Which method ran the step.
    pub(crate) kind: MethodKind,
    /// Set when the method has nothing left to do.
    pub(crate) converged: Option<String>,
}

fn state_mismatch(method: &str) -> OptimizeError {
    OptimizeError::Checkpoint(format!("the state does not belong to method {method:?}"))
}

impl Method {
    /// The config and CLI name: `ga`, `fga`, `cmaes`, `nelder-mead`, `hybrid`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Ga(_) => "ga",
            Method::Fga(_) => "fga",
            Method::Cmaes(_) => "cmaes",
            Method::NelderMead(_) => "nelder-mead",
            Method::Hybrid(_) => "hybrid",
            Method::Grid4(_) => "grid4",
        }
    }

    /// Checks the parameters for a genome of `dimension` genes.
    pub fn validate(&self, dimension: usize) -> Result<()> {
        ensure(
            dimension >= 1,
            "objective.dimension()",
            dimension,
            "must be >= 1",
        )?;
        match self {
            Method::Ga(p) => p.validate("ga"),
            Method::Fga(p) => p.validate("fga"),
            Method::Cmaes(p) => p.validate("cmaes", dimension, true),
            Method::NelderMead(p) => p.validate("nelder_mead", dimension, true),
            Method::Hybrid(p) => p.validate(dimension),
            Method::Grid4(p) => p.validate(dimension),
        }
    }

    /// The state before the first generation (nothing evaluated yet).
    pub(crate) fn init(&self, dimension: usize, seed: u64) -> MethodState {
        match self {
            Method::Ga(p) => MethodState::Ga(p.init(dimension, seed)),
            Method::Fga(p) => MethodState::Fga(p.init(dimension, seed)),
            Method::Cmaes(p) => MethodState::Cmaes(p.init(dimension, p.initial_mean.clone())),
            Method::NelderMead(p) => {
                MethodState::NelderMead(p.init(dimension, p.initial_point.clone(), None))
            }
            Method::Hybrid(p) => MethodState::Hybrid(p.init(dimension, seed)),
            Method::Grid4(p) => MethodState::Grid4(p.init(dimension)),
        }
    }

    /// Runs one generation.
    pub(crate) fn step(
        &self,
        state: &mut MethodState,
        generation: &mut Generation<'_>,
    ) -> Result<StepOutput> {
        match (self, state) {
            (Method::Ga(p), MethodState::Ga(s)) => Ok(p.step(s, generation)),
            (Method::Fga(p), MethodState::Fga(s)) => Ok(p.step(s, generation)),
            (Method::Cmaes(p), MethodState::Cmaes(s)) => Ok(p.step(s, generation)),
            (Method::NelderMead(p), MethodState::NelderMead(s)) => Ok(p.step(s, generation)),
            (Method::Hybrid(p), MethodState::Hybrid(s)) => p.step(s, generation),
            (Method::Grid4(p), MethodState::Grid4(s)) => Ok(p.step(s, generation)),
            _ => Err(state_mismatch(self.name())),
        }
    }

    /// The most evaluations the next generation can use (for the budget check).
    pub(crate) fn max_next_evaluations(&self, state: &MethodState) -> u64 {
        match (self, state) {
            (Method::Ga(_), MethodState::Ga(s)) => s.population.len() as u64,
            (Method::Fga(_), MethodState::Fga(s)) => s.population.len() as u64,
            (Method::Cmaes(_), MethodState::Cmaes(s)) => s.lambda as u64,
            (Method::NelderMead(_), MethodState::NelderMead(s)) => s.max_next_evaluations(),
            (Method::Hybrid(p), MethodState::Hybrid(s)) => p.max_next_evaluations(s),
            (Method::Grid4(_), MethodState::Grid4(s)) => grid4::combinations(s.lo.len()),
            _ => 0,
        }
    }

    /// Checks that a checkpointed state fits these parameters and `dimension`.
    pub(crate) fn check_state(&self, state: &MethodState, dimension: usize) -> Result<()> {
        match (self, state) {
            (Method::Ga(p), MethodState::Ga(s)) => s.check(p, dimension),
            (Method::Fga(p), MethodState::Fga(s)) => s.check(p, dimension),
            (Method::Cmaes(p), MethodState::Cmaes(s)) => s.check(p, dimension),
            (Method::NelderMead(_), MethodState::NelderMead(s)) => s.check(dimension),
            (Method::Hybrid(p), MethodState::Hybrid(s)) => s.check(p, dimension),
            (Method::Grid4(_), MethodState::Grid4(s)) => s.check(dimension),
            _ => Err(state_mismatch(self.name())),
        }
    }
}

/// Checks a checkpointed population: `expected` genomes (when given) of `dimension` genes in [0, 1].
pub(crate) fn check_population(
    what: &str,
    population: &[Vec<f64>],
    expected: Option<usize>,
    dimension: usize,
) -> Result<()> {
    if let Some(n) = expected
        && population.len() != n
    {
        return Err(OptimizeError::Checkpoint(format!(
            "{what} has {} genomes, the parameters say {n}",
            population.len()
        )));
    }
    for (i, genes) in population.iter().enumerate() {
        crate::error::check_unit_point(&format!("{what}[{i}]"), genes, dimension)
            .map_err(|e| OptimizeError::Checkpoint(e.to_string()))?;
    }
    Ok(())
}
