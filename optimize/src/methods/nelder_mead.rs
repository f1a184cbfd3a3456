//! Nelder-Mead on the unit box, with restarts.
//!
//! J. A. Nelder and R. Mead, "A simplex method for function minimization" (1965), in the form of
//! Lagarias et al. (SIAM J. Optim. 9, 1998), written for maximisation (vertex 1 is the best):
//!
//! ```text
//! centroid    xbar = mean of the d best vertices
//! reflect     x_r  = P(xbar + alpha (xbar - x_{d+1}))
//! expand      x_e  = P(xbar + alpha beta (xbar - x_{d+1}))  if f_r > f_1: keep the better of e, r
//! accept      x_r                                            if f_1 >= f_r > f_d
//! contract    x_oc = P(xbar + alpha gamma (xbar - x_{d+1})) if f_d >= f_r > f_{d+1}: keep if f_oc >= f_r
//!             x_ic = P(xbar - gamma (xbar - x_{d+1}))        if f_r <= f_{d+1}: keep if f_ic > f_{d+1}
//! shrink      x_i  = x_1 + delta (x_i - x_1), i = 2..d+1     otherwise (evaluated in parallel)
//! ```
//!
//! P is the projection (clipping) onto [0, 1]^d: every evaluated point is feasible. The
//! coefficients are Gao and Han's dimension-adapted ones (Comput. Optim. Appl. 51, 2012):
//! alpha = 1, beta = 1 + 2/d, gamma = 3/4 - 1/(2d), delta = 1 - 1/d for d >= 2 (the classic
//! 1, 2, 1/2, 1/2 at d = 2), and the classic ones for d = 1; they keep the method effective in 10-D.
//!
//! The first simplex is x_0 and x_0 + s e_i (stepping to x_0 - s e_i where that leaves the box),
//! with s = `initial_step`. The simplex has converged when its vertices lie within `x_tol` of the
//! best (max norm) and their fitness within `f_tol`. Nelder-Mead is local: a converged simplex is
//! rebuilt around the best point found so far, up to `max_restarts` times, each time with its own
//! random orientation (signs of the steps) and a step of `initial_step` times a log-uniform factor
//! in [1/2, 4) (at most 0.5), so that a restart explores new directions and scales instead of
//! repeating itself — a larger simplex sees past nearby local optima, a smaller one refines.
//! After the last restart the run stops.
//!
//! One generation is one iteration (1 to d + 2 evaluations, sequential except the shrink), or the
//! construction of a (re)start simplex (d or d + 1 evaluations, in parallel).

use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, check_unit_point, ensure};
use crate::evaluate::Generation;
use crate::stream::{Purpose, unit};

use super::{MethodKind, StepOutput};
use crate::record::mean_stdev;

/// Parameters of bounded Nelder-Mead.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NelderMeadParams {
    /// Starting point x_0 (d genes in [0, 1]). None: the centre of the box. Must be unset inside a
    /// hybrid, whose local phase starts from the GA's best.
    pub initial_point: Option<Vec<f64>>,
    /// Edge s of the first simplex, in gene units; in (0, 0.5]. Default 0.1.
    pub initial_step: f64,
    /// Converged when every vertex is within this of the best, per gene; >= 0. Default 1e-9.
    pub x_tol: f64,
    /// ... and the vertices' fitness spans at most this; >= 0. Default 1e-10.
    pub f_tol: f64,
    /// Restarts after convergence before the run stops. Default 1000 (in effect: until the budget
    /// ends).
    pub max_restarts: u32,
}

impl Default for NelderMeadParams {
    fn default() -> Self {
        Self {
            initial_point: None,
            initial_step: 0.1,
            x_tol: 1e-9,
            f_tol: 1e-10,
            max_restarts: 1000,
        }
    }
}

/// A simplex vertex.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Vertex {
    /// Genes in [0, 1].
    pub genes: Vec<f64>,
    /// Fitness.
    pub fitness: f64,
}

/// The Nelder-Mead state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NelderMeadState {
    /// The d + 1 vertices, best first; empty when the next generation builds a simplex.
    pub simplex: Vec<Vertex>,
    /// Where the next simplex is built, and that point's fitness if already known.
    pub start: Vertex,
    /// Whether `start.fitness` is known (false: the next simplex evaluates it too).
    pub start_known: bool,
    /// Restarts so far.
    pub restarts: u32,
}

impl NelderMeadParams {
    pub(crate) fn validate(&self, field: &str, dimension: usize, own_start: bool) -> Result<()> {
        ensure(
            self.initial_step > 0.0 && self.initial_step <= 0.5,
            format!("{field}.initial_step"),
            self.initial_step,
            "must be in (0, 0.5] (gene units)",
        )?;
        ensure(
            self.x_tol >= 0.0 && self.x_tol.is_finite(),
            format!("{field}.x_tol"),
            self.x_tol,
            "must be finite and >= 0",
        )?;
        ensure(
            self.f_tol >= 0.0 && self.f_tol.is_finite(),
            format!("{field}.f_tol"),
            self.f_tol,
            "must be finite and >= 0",
        )?;
        match (&self.initial_point, own_start) {
            (Some(x), true) => check_unit_point(&format!("{field}.initial_point"), x, dimension),
            (Some(_), false) => Err(crate::error::invalid(
                format!("{field}.initial_point"),
                "set",
                "must be unset: the local phase starts from the GA's best",
            )),
            (None, _) => Ok(()),
        }
    }

    /// The state before the first generation: a simplex to build around `point` (default: the
    /// centre), whose fitness is `known` or to be evaluated.
    pub(crate) fn init(
        &self,
        dimension: usize,
        point: Option<Vec<f64>>,
        known: Option<f64>,
    ) -> NelderMeadState {
        NelderMeadState {
            simplex: Vec::new(),
            start: Vertex {
                genes: point.unwrap_or_else(|| vec![0.5; dimension]),
                fitness: known.unwrap_or(0.0),
            },
            start_known: known.is_some(),
            restarts: 0,
        }
    }

    pub(crate) fn step(
        &self,
        state: &mut NelderMeadState,
        generation: &mut Generation<'_>,
    ) -> StepOutput {
        if state.simplex.is_empty() {
            self.build_simplex(state, generation);
        } else {
            iterate(&mut state.simplex, generation);
        }
        let fitness: Vec<f64> = state.simplex.iter().map(|v| v.fitness).collect();
        let population = mean_stdev(&fitness);

        // converged? then restart around the best point so far, or stop
        let mut converged = None;
        if has_converged(&state.simplex, self.x_tol, self.f_tol) {
            if state.restarts < self.max_restarts {
                let mut best = state.simplex[0].clone();
                if let Some(b) = generation.best
                    && b.fitness > best.fitness
                {
                    best = Vertex {
                        genes: b.genes.clone(),
                        fitness: b.fitness,
                    };
                }
                state.restarts += 1;
                state.start = best;
                state.start_known = true;
                state.simplex.clear();
            } else {
                converged = Some(format!(
                    "nelder-mead: simplex converged (x_tol {:.1e}, f_tol {:.1e}) after {} restarts",
                    self.x_tol, self.f_tol, state.restarts
                ));
            }
        }
        StepOutput {
            population,
            kind: MethodKind::NelderMead,
            converged,
        }
    }

    /// x_0 and x_0 +- s_i e_i; a restart draws the signs and scales from its own stream.
    fn build_simplex(&self, state: &mut NelderMeadState, generation: &mut Generation<'_>) {
        let x0 = state.start.genes.clone();
        let d = x0.len();
        let mut rng = generation.rng(u64::from(state.restarts), Purpose::Restart);
        let vertices: Vec<Vec<f64>> = (0..d)
            .map(|i| {
                let (sign, scale) = if state.restarts == 0 {
                    (1.0, 1.0)
                } else {
                    let sign = if unit(&mut rng) < 0.5 { -1.0 } else { 1.0 };
                    (sign, 2f64.powf(3.0 * unit(&mut rng) - 1.0))
                };
                // at most 0.5, so that x0 + step or x0 - step lies in [0, 1]
                let step = sign * (scale * self.initial_step).min(0.5);
                let mut v = x0.clone();
                v[i] = if (0.0..=1.0).contains(&(x0[i] + step)) {
                    x0[i] + step
                } else {
                    (x0[i] - step).clamp(0.0, 1.0)
                };
                v
            })
            .collect();
        let mut batch = Vec::with_capacity(d + 1);
        if !state.start_known {
            batch.push(x0.clone());
        }
        batch.extend(vertices);
        let fitness = generation.evaluate(&batch);
        let mut simplex: Vec<Vertex> = batch
            .into_iter()
            .zip(fitness)
            .map(|(genes, fitness)| Vertex { genes, fitness })
            .collect();
        if state.start_known {
            simplex.insert(0, state.start.clone());
        }
        sort(&mut simplex);
        state.simplex = simplex;
    }
}

/// (alpha, beta, gamma, delta) for dimension d.
fn coefficients(d: usize) -> (f64, f64, f64, f64) {
    if d >= 2 {
        let n = d as f64;
        (1.0, 1.0 + 2.0 / n, 0.75 - 0.5 / n, 1.0 - 1.0 / n)
    } else {
        (1.0, 2.0, 0.5, 0.5)
    }
}

/// One Nelder-Mead iteration on a sorted simplex; leaves it sorted.
fn iterate(simplex: &mut [Vertex], generation: &mut Generation<'_>) {
    let d = simplex.len() - 1;
    let (alpha, beta, gamma, delta) = coefficients(d);
    let centroid: Vec<f64> = (0..d)
        .map(|i| simplex[..d].iter().map(|v| v.genes[i]).sum::<f64>() / d as f64)
        .collect();
    let worst = simplex[d].clone();
    let (f_best, f_second_worst) = (simplex[0].fitness, simplex[d - 1].fitness);
    // xbar + t (xbar - x_worst), projected onto the box
    let along = |t: f64| -> Vec<f64> {
        centroid
            .iter()
            .zip(&worst.genes)
            .map(|(c, w)| (c + t * (c - w)).clamp(0.0, 1.0))
            .collect()
    };

    let reflected = along(alpha);
    let f_r = generation.evaluate_one(&reflected);
    let replacement = if f_r > f_best {
        let expanded = along(alpha * beta);
        let f_e = generation.evaluate_one(&expanded);
        Some(if f_e > f_r {
            (expanded, f_e)
        } else {
            (reflected, f_r)
        })
    } else if f_r > f_second_worst {
        Some((reflected, f_r))
    } else if f_r > worst.fitness {
        let outside = along(alpha * gamma);
        let f_oc = generation.evaluate_one(&outside);
        (f_oc >= f_r).then_some((outside, f_oc))
    } else {
        let inside = along(-gamma);
        let f_ic = generation.evaluate_one(&inside);
        (f_ic > worst.fitness).then_some((inside, f_ic))
    };

    match replacement {
        Some((genes, fitness)) => simplex[d] = Vertex { genes, fitness },
        None => {
            // shrink towards the best vertex
            let best = simplex[0].genes.clone();
            let shrunk: Vec<Vec<f64>> = simplex[1..]
                .iter()
                .map(|v| {
                    best.iter()
                        .zip(&v.genes)
                        .map(|(b, x)| b + delta * (x - b))
                        .collect()
                })
                .collect();
            let fitness = generation.evaluate(&shrunk);
            for ((v, genes), f) in simplex[1..].iter_mut().zip(shrunk).zip(fitness) {
                *v = Vertex { genes, fitness: f };
            }
        }
    }
    sort(simplex);
}

/// Best first; equal fitness keeps the older vertex first (a stable sort).
fn sort(simplex: &mut [Vertex]) {
    simplex.sort_by(|a, b| b.fitness.total_cmp(&a.fitness));
}

fn has_converged(simplex: &[Vertex], x_tol: f64, f_tol: f64) -> bool {
    let best = &simplex[0];
    let spread = simplex[1..]
        .iter()
        .flat_map(|v| v.genes.iter().zip(&best.genes).map(|(a, b)| (a - b).abs()))
        .fold(0.0, f64::max);
    let f_range = best.fitness - simplex[simplex.len() - 1].fitness;
    spread <= x_tol && f_range <= f_tol
}

impl NelderMeadState {
    /// Worst case of the next generation: a (re)start simplex, or reflect + contract + shrink.
    pub(crate) fn max_next_evaluations(&self) -> u64 {
        let d = self.start.genes.len() as u64;
        if self.simplex.is_empty() {
            d + u64::from(!self.start_known)
        } else {
            d + 2
        }
    }

    pub(crate) fn check(&self, d: usize) -> Result<()> {
        let as_checkpoint = |e: OptimizeError| OptimizeError::Checkpoint(e.to_string());
        check_unit_point("nelder_mead.start", &self.start.genes, d).map_err(as_checkpoint)?;
        if !self.simplex.is_empty() && self.simplex.len() != d + 1 {
            return Err(OptimizeError::Checkpoint(format!(
                "nelder_mead.simplex has {} vertices, expected {} (or none)",
                self.simplex.len(),
                d + 1
            )));
        }
        for (i, v) in self.simplex.iter().enumerate() {
            check_unit_point(&format!("nelder_mead.simplex[{i}]"), &v.genes, d)
                .map_err(as_checkpoint)?;
            if !v.fitness.is_finite() {
                return Err(OptimizeError::Checkpoint(format!(
                    "nelder_mead.simplex[{i}].fitness is not finite"
                )));
            }
        }
        Ok(())
    }
}
