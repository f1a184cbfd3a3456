//! The report's shrinking 4-value grid ("one method of automatic iteration uses 4 values for
//! each parameter", analytical chapter), streamed and parallel.
//!
//! One generation is one round over the current box [lo_j, hi_j] of each gene j (gene units; the
//! first box is the whole [0, 1]^d):
//!
//! ```text
//! values      v_jk = lo_j + (hi_j - lo_j) k / 3,  k = 0..3   (v_j0 = lo_j, v_j3 = hi_j exactly)
//! evaluate    every combination (k_1 .. k_d): 4^d evaluations
//! best        the combination of highest fitness; each gene's best value is its v_jk there
//! shrink      k in {1, 2} (a middle value): [v_j(k-1), v_j(k+1)], 2/3 of the range
//!             k = 0 or 3 (an edge value):   [v_j0, v_j1] or [v_j2, v_j3], 1/3 of the range
//! ```
//!
//! How the text is read where it is silent:
//! - "the best value of each" variable is its value in the single best combination (the report's
//!   MATLAB keeps one best point of its array), not a per-variable marginal best;
//! - ties: combination i = sum_j k_j 4^(j-1) (gene 1 the fastest digit, the last gene the
//!   slowest) is enumerated in increasing i, and the first of equal fitness wins. A gene that
//!   changes nothing (an inert gene, or one whose range has shrunk to a point) therefore keeps
//!   k = 0 and shrinks to its lower third;
//! - "edge" means k = 0 or k = 3 of the current four values, whether or not that is an edge of
//!   the original box.
//!
//! Nothing is held per combination: the round is evaluated in blocks folded in index order
//! ([`crate::evaluate::Generation::evaluate_streamed`]), so memory is constant in 4^d and the
//! result is the same on any number of threads. The record of a round holds its best, the mean
//! and standard deviation over all 4^d fitness values, and the round's best individual.

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, ensure};
use crate::evaluate::Generation;

use super::{MethodKind, StepOutput};

/// The most genes grid4 accepts: 4^24 = 2.8e14 evaluations a round is already far beyond any
/// budget; more would overflow the combination index.
pub const GRID4_MAX_GENES: usize = 24;

/// Parameters of the 4-value grid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Grid4Params {
    /// The run has converged once every gene's range is at most this wide, in gene units;
    /// in [0, 1). Default 1e-12.
    pub min_width: f64,
}

impl Default for Grid4Params {
    fn default() -> Self {
        Self { min_width: 1e-12 }
    }
}

/// The box of the next round, in gene units.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Grid4State {
    /// Lower bound of each gene.
    pub lo: Vec<f64>,
    /// Upper bound of each gene.
    pub hi: Vec<f64>,
}

/// 4^d, the evaluations of one round.
pub(crate) fn combinations(d: usize) -> u64 {
    4u64.pow(d as u32)
}

/// The k-th of the four values of [lo, hi]; the ends are exact.
fn level(lo: f64, hi: f64, k: u64) -> f64 {
    match k {
        0 => lo,
        3 => hi,
        _ => lo + (hi - lo) * k as f64 / 3.0,
    }
}

/// Digit j of combination `index`: which of gene j's four values it takes.
fn digit(index: u64, j: usize) -> u64 {
    (index >> (2 * j)) & 3
}

impl Grid4Params {
    pub(crate) fn validate(&self, dimension: usize) -> Result<()> {
        ensure(
            (0.0..1.0).contains(&self.min_width),
            "grid4.min_width",
            self.min_width,
            "must be in [0, 1)",
        )?;
        ensure(
            dimension <= GRID4_MAX_GENES,
            "grid4 genes",
            dimension,
            format!(
                "grid4 evaluates 4^d combinations a round: at most {GRID4_MAX_GENES} genes \
                 (4^{GRID4_MAX_GENES} = {:.1e})",
                combinations(GRID4_MAX_GENES) as f64
            ),
        )
    }

    pub(crate) fn init(&self, dimension: usize) -> Grid4State {
        Grid4State {
            lo: vec![0.0; dimension],
            hi: vec![1.0; dimension],
        }
    }

    pub(crate) fn step(
        &self,
        state: &mut Grid4State,
        generation: &mut Generation<'_>,
    ) -> StepOutput {
        let d = state.lo.len();
        let (lo, hi) = (&state.lo, &state.hi);
        let round = generation
            .evaluate_streamed(combinations(d), |i, genes| {
                for (j, g) in genes.iter_mut().enumerate() {
                    *g = level(lo[j], hi[j], digit(i, j));
                }
            })
            .expect("a round has 4^d >= 1 combinations");
        let (mut lo_next, mut hi_next) = (vec![0.0; d], vec![0.0; d]);
        for j in 0..d {
            let k = digit(round.best_index, j);
            lo_next[j] = level(lo[j], hi[j], k.max(1) - 1);
            hi_next[j] = level(lo[j], hi[j], k.min(2) + 1);
        }
        state.lo = lo_next;
        state.hi = hi_next;
        let widest = (0..d)
            .map(|j| state.hi[j] - state.lo[j])
            .fold(0.0, f64::max);
        let converged = (widest <= self.min_width).then(|| {
            format!(
                "grid4: every range is at most {:.1e} wide (min_width {:.1e})",
                widest, self.min_width
            )
        });
        StepOutput {
            population: round.population,
            kind: MethodKind::Grid4,
            converged,
        }
    }
}

impl Grid4State {
    pub(crate) fn check(&self, dimension: usize) -> Result<()> {
        let bad = |m: String| Err(OptimizeError::Checkpoint(m));
        if self.lo.len() != dimension || self.hi.len() != dimension {
            return bad(format!(
                "grid4 box has {} / {} bounds, the objective has {dimension} genes",
                self.lo.len(),
                self.hi.len()
            ));
        }
        for (j, (&lo, &hi)) in self.lo.iter().zip(&self.hi).enumerate() {
            if !(0.0 <= lo && lo <= hi && hi <= 1.0) {
                return bad(format!(
                    "grid4 box of gene {j} is [{lo}, {hi}], not inside [0, 1] with lo <= hi"
                ));
            }
        }
        Ok(())
    }
}
