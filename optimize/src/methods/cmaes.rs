//! CMA-ES (the covariance matrix adaptation evolution strategy) on the unit box [0, 1]^d.
//!
//! The update follows N. Hansen, "The CMA Evolution Strategy: A Tutorial" (arXiv:1604.00772,
//! 2016), with positive recombination weights only, in its symbols (maximising f):
//!
//! ```text
//! sample     z_k ~ N(0, I),  y_k = B D z_k,  x_k = m + sigma y_k          k = 1..lambda  (eq. 38-40)
//! repair     x'_k = clip(x_k, 0, 1); evaluate f_k = f(x'_k)
//! penalise   rank by f_k - gamma |x_k - x'_k|^2,
//!            gamma = 2 IQR(f) / (sigma^2 mean(diag C))                    (Hansen et al. 2009,
//!                                                                          boundary handling)
//! recombine  y_w = sum_i w_i y_{i:lambda};  m' = clip(m + sigma y_w), y_w <- (m' - m) / sigma
//! step path  p_s <- (1 - c_s) p_s + sqrt(c_s (2 - c_s) mu_eff) C^-1/2 y_w              (eq. 43)
//! h_s        = [ |p_s| / sqrt(1 - (1 - c_s)^(2(t+1))) < (1.4 + 2/(d+1)) E|N(0,I)| ]
//! cov path   p_c <- (1 - c_c) p_c + h_s sqrt(c_c (2 - c_c) mu_eff) y_w                 (eq. 45)
//! covariance C <- (1 + c_1 delta(h_s) - c_1 - c_mu) C + c_1 p_c p_c^T
//!                 + c_mu sum_i w_i y_{i:lambda} y_{i:lambda}^T                           (eq. 47)
//! step size  sigma <- sigma exp(c_s/d_s (|p_s| / E|N(0,I)| - 1))                        (eq. 44)
//! decompose  C = B D^2 B^T  (faer's self-adjoint eigen-decomposition, sequential)
//! ```
//!
//! Boundary handling is *repair + penalty*: points are evaluated at their projection onto the
//! box, so every evaluated genome is feasible and an optimum on a bound is reached exactly, and
//! the ranking adds a quadratic penalty on the repair distance scaled to the population's spread
//! of fitness, which keeps the distribution from drifting out of the box. The mean is projected
//! onto the box after recombination. The covariance update uses the unrepaired steps y_k.
//!
//! Default lambda = 4 + floor(3 ln d).
//!
//! Convergence: sigma * max D < `tol_x` (the sampling spread in gene units), or the
//! generation-best fitness over the last 10 + ceil(30 d / lambda) generations and the current
//! generation's fitness both span less than `tol_fun` (so a plateau of failures also converges),
//! or cond(C) > 1e14, or a non-finite update (the state is then left as it was). A converged
//! CMA-ES restarts with twice the population from a uniformly random mean and sigma_0 (IPOP-CMA-ES,
//! Auger and Hansen, CEC 2005), up to `max_restarts` times: the larger population smooths a
//! multimodal landscape such as Rastrigin's. After the last restart the run stops
//! ([`crate::StopReason::Converged`]). Set `max_restarts = 0` for a purely local search.

use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{ComputeEigenvectors, self_adjoint_evd, self_adjoint_evd_scratch};
use faer::{Mat, Par};
use serde::{Deserialize, Serialize};

use crate::error::{OptimizeError, Result, check_unit_point, ensure};
use crate::evaluate::{Generation, rank_descending};
use crate::stream::{Purpose, normal, unit};

use super::{MethodKind, StepOutput};
use crate::record::mean_stdev;

/// Parameters of CMA-ES.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CmaesParams {
    /// Samples per generation, lambda; >= 2. None: 4 + floor(3 ln d).
    pub population: Option<usize>,
    /// Initial step size sigma_0 in gene units (the box is 1 wide); in (0, 1]. Default 0.3.
    pub sigma0: f64,
    /// Initial mean m_0 (d genes in [0, 1]). None: the centre of the box. Must be unset inside a
    /// hybrid, whose local phase starts from the GA's best.
    pub initial_mean: Option<Vec<f64>>,
    /// Stop when sigma * max D falls below this (gene units); >= 0. Default 1e-11.
    pub tol_x: f64,
    /// Stop when recent fitness values span less than this; >= 0 (0 disables). Default 1e-12.
    pub tol_fun: f64,
    /// IPOP restarts after convergence, each doubling lambda. Default 9.
    pub max_restarts: u32,
}

impl Default for CmaesParams {
    fn default() -> Self {
        Self {
            population: None,
            sigma0: 0.3,
            initial_mean: None,
            tol_x: 1e-11,
            tol_fun: 1e-12,
            max_restarts: 9,
        }
    }
}

/// The CMA-ES state between generations.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CmaesState {
    /// Distribution mean m, in [0, 1]^d.
    pub mean: Vec<f64>,
    /// Step size sigma, in gene units.
    pub sigma: f64,
    /// Covariance C, d x d, row-major.
    pub covariance: Vec<f64>,
    /// Eigenvectors B of C, d x d, row-major (column j is eigenvector j).
    pub eigenvectors: Vec<f64>,
    /// Axis lengths D_j = sqrt(eigenvalue j of C).
    pub axis_lengths: Vec<f64>,
    /// Evolution path of sigma, p_s.
    pub path_sigma: Vec<f64>,
    /// Evolution path of C, p_c.
    pub path_c: Vec<f64>,
    /// Generations run by this CMA-ES, t.
    pub iteration: u64,
    /// Best fitness of each recent generation, oldest first (for `tol_fun`).
    pub recent_best: Vec<f64>,
    /// Samples per generation now, lambda_0 * 2^restarts.
    pub lambda: usize,
    /// IPOP restarts so far.
    pub restarts: u32,
}

/// The strategy constants of (d, lambda) (Hansen's tutorial, Table 1).
struct Strategy {
    weights: Vec<f64>,
    mu_eff: f64,
    c_sigma: f64,
    d_sigma: f64,
    c_c: f64,
    c_1: f64,
    c_mu: f64,
    chi_n: f64,
}

impl Strategy {
    fn new(d: usize, lambda: usize) -> Self {
        let n = d as f64;
        let mu = lambda / 2;
        let raw: Vec<f64> = (1..=mu)
            .map(|i| ((lambda as f64 + 1.0) / 2.0).ln() - (i as f64).ln())
            .collect();
        let sum: f64 = raw.iter().sum();
        let weights: Vec<f64> = raw.iter().map(|w| w / sum).collect();
        let mu_eff = 1.0 / weights.iter().map(|w| w * w).sum::<f64>();
        let c_sigma = (mu_eff + 2.0) / (n + mu_eff + 5.0);
        let d_sigma = 1.0 + 2.0 * (((mu_eff - 1.0) / (n + 1.0)).sqrt() - 1.0).max(0.0) + c_sigma;
        let c_c = (4.0 + mu_eff / n) / (n + 4.0 + 2.0 * mu_eff / n);
        let c_1 = 2.0 / ((n + 1.3).powi(2) + mu_eff);
        let c_mu =
            (1.0 - c_1).min(2.0 * (mu_eff - 2.0 + 1.0 / mu_eff) / ((n + 2.0).powi(2) + mu_eff));
        let chi_n = n.sqrt() * (1.0 - 1.0 / (4.0 * n) + 1.0 / (21.0 * n * n));
        Self {
            weights,
            mu_eff,
            c_sigma,
            d_sigma,
            c_c,
            c_1,
            c_mu,
            chi_n,
        }
    }
}

impl CmaesParams {
    /// lambda_0, the first population, for a genome of `d` genes.
    pub fn lambda(&self, d: usize) -> usize {
        self.population
            .unwrap_or_else(|| 4 + (3.0 * (d as f64).ln()).floor() as usize)
    }

    /// Checks the parameters; `own_start` false inside a hybrid (no initial mean allowed).
    pub(crate) fn validate(&self, field: &str, dimension: usize, own_start: bool) -> Result<()> {
        if let Some(lambda) = self.population {
            ensure(
                lambda >= 2,
                format!("{field}.population"),
                lambda,
                "must be >= 2 (lambda; mu = lambda / 2 parents)",
            )?;
        }
        ensure(
            self.sigma0 > 0.0 && self.sigma0 <= 1.0,
            format!("{field}.sigma0"),
            self.sigma0,
            "must be in (0, 1] (gene units)",
        )?;
        ensure(
            self.tol_x >= 0.0 && self.tol_x.is_finite(),
            format!("{field}.tol_x"),
            self.tol_x,
            "must be finite and >= 0",
        )?;
        ensure(
            self.tol_fun >= 0.0 && self.tol_fun.is_finite(),
            format!("{field}.tol_fun"),
            self.tol_fun,
            "must be finite and >= 0",
        )?;
        match (&self.initial_mean, own_start) {
            (Some(m), true) => check_unit_point(&format!("{field}.initial_mean"), m, dimension),
            (Some(_), false) => Err(crate::error::invalid(
                format!("{field}.initial_mean"),
                "set",
                "must be unset: the local phase starts from the GA's best",
            )),
            (None, _) => Ok(()),
        }
    }

    /// The state before the first generation, centred on `mean` (default: the box's centre).
    pub(crate) fn init(&self, d: usize, mean: Option<Vec<f64>>) -> CmaesState {
        self.start(d, mean.unwrap_or_else(|| vec![0.5; d]), self.lambda(d), 0)
    }

    /// A fresh distribution N(mean, sigma_0^2 I) with `lambda` samples.
    fn start(&self, d: usize, mean: Vec<f64>, lambda: usize, restarts: u32) -> CmaesState {
        let mut identity = vec![0.0; d * d];
        for i in 0..d {
            identity[i * d + i] = 1.0;
        }
        CmaesState {
            mean,
            sigma: self.sigma0,
            covariance: identity.clone(),
            eigenvectors: identity,
            axis_lengths: vec![1.0; d],
            path_sigma: vec![0.0; d],
            path_c: vec![0.0; d],
            iteration: 0,
            recent_best: Vec::new(),
            lambda,
            restarts,
        }
    }

    pub(crate) fn step(
        &self,
        state: &mut CmaesState,
        generation: &mut Generation<'_>,
    ) -> StepOutput {
        let d = state.mean.len();
        let lambda = state.lambda;
        let s = Strategy::new(d, lambda);
        let (b, dd, m, sigma) = (
            &state.eigenvectors,
            &state.axis_lengths,
            &state.mean,
            state.sigma,
        );

        // sample: z_k (own stream each) => y_k = B D z_k => x_k = m + sigma y_k
        let steps: Vec<Vec<f64>> = (0..lambda)
            .map(|k| {
                let mut rng = generation.rng(k as u64, Purpose::Sample);
                let z: Vec<f64> = (0..d).map(|_| normal(&mut rng)).collect();
                (0..d)
                    .map(|i| (0..d).map(|j| b[i * d + j] * dd[j] * z[j]).sum())
                    .collect()
            })
            .collect();
        let points: Vec<Vec<f64>> = steps
            .iter()
            .map(|y| (0..d).map(|i| m[i] + sigma * y[i]).collect())
            .collect();

        // repair and evaluate: x'_k = clip(x_k) => f_k (in parallel, index order)
        let repaired: Vec<Vec<f64>> = points
            .iter()
            .map(|x| x.iter().map(|v| v.clamp(0.0, 1.0)).collect())
            .collect();
        let fitness = generation.evaluate(&repaired);

        // penalise the repair distance and rank
        let distance2: Vec<f64> = points
            .iter()
            .zip(&repaired)
            .map(|(x, r)| x.iter().zip(r).map(|(a, b)| (a - b) * (a - b)).sum())
            .collect();
        let mean_diag = (0..d).map(|i| state.covariance[i * d + i]).sum::<f64>() / d as f64;
        let gamma = 2.0 * interquartile_range(&fitness) / (sigma * sigma * mean_diag);
        let ranked: Vec<f64> = fitness
            .iter()
            .zip(&distance2)
            .map(|(f, q)| if *q > 0.0 { f - gamma * q } else { *f })
            .collect();
        let order = rank_descending(&ranked);

        // recombine, then update paths, covariance and step size into a candidate state
        let mut next = state.clone();
        let mut y_w = vec![0.0; d];
        for (w, &k) in s.weights.iter().zip(&order) {
            for (acc, y) in y_w.iter_mut().zip(&steps[k]) {
                *acc += w * y;
            }
        }
        for i in 0..d {
            next.mean[i] = (m[i] + sigma * y_w[i]).clamp(0.0, 1.0);
            y_w[i] = (next.mean[i] - m[i]) / sigma;
        }
        // C^-1/2 y_w = B D^-1 B^T y_w
        let bt_y: Vec<f64> = (0..d)
            .map(|j| (0..d).map(|i| b[i * d + j] * y_w[i]).sum::<f64>() / dd[j])
            .collect();
        let whitened: Vec<f64> = (0..d)
            .map(|i| (0..d).map(|j| b[i * d + j] * bt_y[j]).sum())
            .collect();
        let c_s = s.c_sigma;
        let ps_gain = (c_s * (2.0 - c_s) * s.mu_eff).sqrt();
        for ((p, old), w) in next
            .path_sigma
            .iter_mut()
            .zip(&state.path_sigma)
            .zip(&whitened)
        {
            *p = (1.0 - c_s) * old + ps_gain * w;
        }
        let ps_norm = norm(&next.path_sigma);
        let t = state.iteration as f64;
        let h_sigma = ps_norm / (1.0 - (1.0 - c_s).powf(2.0 * (t + 1.0))).sqrt()
            < (1.4 + 2.0 / (d as f64 + 1.0)) * s.chi_n;
        let h = if h_sigma { 1.0 } else { 0.0 };
        let pc_gain = (s.c_c * (2.0 - s.c_c) * s.mu_eff).sqrt();
        for ((p, old), y) in next.path_c.iter_mut().zip(&state.path_c).zip(&y_w) {
            *p = (1.0 - s.c_c) * old + h * pc_gain * y;
        }
        let delta_h = (1.0 - h) * s.c_c * (2.0 - s.c_c);
        let keep = 1.0 + s.c_1 * delta_h - s.c_1 - s.c_mu;
        for i in 0..d {
            for j in 0..=i {
                let rank_mu: f64 = s
                    .weights
                    .iter()
                    .zip(&order)
                    .map(|(w, &k)| w * steps[k][i] * steps[k][j])
                    .sum();
                let c = keep * state.covariance[i * d + j]
                    + s.c_1 * next.path_c[i] * next.path_c[j]
                    + s.c_mu * rank_mu;
                next.covariance[i * d + j] = c;
                next.covariance[j * d + i] = c;
            }
        }
        next.sigma = sigma * ((c_s / s.d_sigma) * (ps_norm / s.chi_n - 1.0)).exp();
        next.iteration += 1;

        // decompose C = B D^2 B^T for the next generation
        let generation_best = fitness.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let converged = match eigen(&next.covariance, d) {
            Some((vectors, values)) if finite(&next) && next.sigma.is_finite() => {
                let (lo, hi) = (values[0], values[d - 1]);
                next.eigenvectors = vectors;
                next.axis_lengths = values.iter().map(|v| v.max(0.0).sqrt()).collect();
                next.recent_best.push(generation_best);
                let window = 10 + (30 * d).div_ceil(lambda);
                if next.recent_best.len() > window {
                    next.recent_best.remove(0);
                }
                let spread = next.sigma * next.axis_lengths.iter().copied().fold(0.0, f64::max);
                let history_range = range(&next.recent_best);
                let converged = if spread < self.tol_x {
                    Some(format!(
                        "cmaes: sampling spread sigma*max(D) = {spread:.3e} < tol_x = {:.1e}",
                        self.tol_x
                    ))
                } else if next.recent_best.len() == window
                    && history_range.max(range(&fitness)) < self.tol_fun
                {
                    Some(format!(
                        "cmaes: fitness range over {window} generations {history_range:.3e} < tol_fun = {:.1e}",
                        self.tol_fun
                    ))
                } else if lo <= 0.0 || hi / lo > 1e14 {
                    Some(format!(
                        "cmaes: covariance condition number {:.3e} > 1e14",
                        hi / lo
                    ))
                } else {
                    None
                };
                *state = next;
                converged
            }
            _ => Some(
                "cmaes: numerical breakdown (non-finite update or eigen-decomposition failed)"
                    .into(),
            ),
        };

        // restart (IPOP): twice the population, a uniformly random mean, sigma_0
        let converged = match converged {
            Some(_) if state.restarts < self.max_restarts => {
                let restarts = state.restarts + 1;
                let mut rng = generation.rng(u64::from(restarts), Purpose::Restart);
                let mean = (0..d).map(|_| unit(&mut rng)).collect();
                *state = self.start(d, mean, state.lambda.saturating_mul(2), restarts);
                None
            }
            Some(reason) => Some(format!("{reason}, after {} restarts", state.restarts)),
            None => None,
        };

        StepOutput {
            population: mean_stdev(&fitness),
            kind: MethodKind::Cmaes,
            converged,
        }
    }
}

impl CmaesState {
    pub(crate) fn check(&self, params: &CmaesParams, d: usize) -> Result<()> {
        let bad = |what: String| Err(OptimizeError::Checkpoint(format!("cmaes: {what}")));
        for (name, len, want) in [
            ("mean", self.mean.len(), d),
            ("covariance", self.covariance.len(), d * d),
            ("eigenvectors", self.eigenvectors.len(), d * d),
            ("axis_lengths", self.axis_lengths.len(), d),
            ("path_sigma", self.path_sigma.len(), d),
            ("path_c", self.path_c.len(), d),
        ] {
            if len != want {
                return bad(format!("{name} has {len} entries, expected {want}"));
            }
        }
        if !(finite(self) && self.sigma > 0.0 && self.sigma.is_finite()) {
            return bad("non-finite or non-positive values".into());
        }
        if self.axis_lengths.iter().any(|&v| v <= 0.0) {
            return bad("an axis length is not positive".into());
        }
        if self.sigma > MAX_SIGMA {
            return bad(format!(
                "sigma {:e} is above {MAX_SIGMA} (the box is 1 wide)",
                self.sigma
            ));
        }
        // C must be the symmetric positive-definite B D^2 B^T of its own eigen-decomposition.
        let (c, b, dl) = (&self.covariance, &self.eigenvectors, &self.axis_lengths);
        let scale = c
            .iter()
            .fold(0.0f64, |m, v| m.max(v.abs()))
            .max(f64::MIN_POSITIVE);
        for i in 0..d {
            for j in 0..d {
                let rebuilt: f64 = (0..d)
                    .map(|k| b[i * d + k] * dl[k] * dl[k] * b[j * d + k])
                    .sum();
                if (c[i * d + j] - c[j * d + i]).abs() > 1e-9 * scale
                    || (rebuilt - c[i * d + j]).abs() > 1e-6 * scale
                {
                    return bad(format!(
                        "the covariance is not the positive-definite B D^2 B^T of its \
                         eigen-decomposition (entry {i}, {j})"
                    ));
                }
            }
        }
        let expected = (0..self.restarts).fold(params.lambda(d), |l, _| l.saturating_mul(2));
        if expected != self.lambda || self.restarts > params.max_restarts {
            return bad(format!(
                "lambda {} after {} restarts does not follow from the parameters",
                self.lambda, self.restarts
            ));
        }
        let window = 10 + (30 * d).div_ceil(self.lambda);
        if self.recent_best.len() > window {
            return bad(format!(
                "recent_best has {} entries, more than the window {window}",
                self.recent_best.len()
            ));
        }
        check_unit_point("cmaes.mean", &self.mean, d)
            .map_err(|e| OptimizeError::Checkpoint(e.to_string()))
    }
}

/// The largest step size a checkpoint may hold, in gene units.
const MAX_SIGMA: f64 = 1e3;

/// Eigenvectors (row-major, column j = vector j) and eigenvalues (ascending) of the symmetric
/// `matrix`, computed sequentially so the result cannot depend on a thread count.
fn eigen(matrix: &[f64], d: usize) -> Option<(Vec<f64>, Vec<f64>)> {
    let a = Mat::<f64>::from_fn(d, d, |i, j| matrix[i * d + j]);
    let mut values = Diag::<f64>::zeros(d);
    let mut vectors = Mat::<f64>::zeros(d, d);
    let par = Par::Seq;
    let mut buffer = MemBuffer::new(self_adjoint_evd_scratch::<f64>(
        d,
        ComputeEigenvectors::Yes,
        par,
        Default::default(),
    ));
    self_adjoint_evd(
        a.as_ref(),
        values.as_mut(),
        Some(vectors.as_mut()),
        par,
        MemStack::new(&mut buffer),
        Default::default(),
    )
    .ok()?;
    let values: Vec<f64> = (0..d).map(|j| values.column_vector()[j]).collect();
    let vectors: Vec<f64> = (0..d * d).map(|k| vectors[(k / d, k % d)]).collect();
    (values.iter().chain(&vectors).all(|v| v.is_finite())).then_some((vectors, values))
}

fn finite(s: &CmaesState) -> bool {
    s.mean
        .iter()
        .chain(&s.covariance)
        .chain(&s.path_sigma)
        .chain(&s.path_c)
        .all(|v| v.is_finite())
}

fn norm(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn range(values: &[f64]) -> f64 {
    let max = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = values.iter().copied().fold(f64::INFINITY, f64::min);
    max - min
}

/// The interquartile range of `values` (linear interpolation between order statistics).
fn interquartile_range(values: &[f64]) -> f64 {
    let mut sorted = values.to_vec();
    sorted.sort_by(f64::total_cmp);
    let quantile = |q: f64| {
        let pos = q * (sorted.len() - 1) as f64;
        let (lo, frac) = (pos.floor() as usize, pos.fract());
        let hi = (lo + 1).min(sorted.len() - 1);
        sorted[lo] + frac * (sorted[hi] - sorted[lo])
    };
    quantile(0.75) - quantile(0.25)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn strategy_constants_match_the_tutorial_for_d10() {
        // d = 10: lambda = 4 + floor(3 ln 10) = 10, mu = 5.
        let params = CmaesParams::default();
        assert_eq!(params.lambda(10), 10);
        let s = Strategy::new(10, 10);
        assert_eq!(s.weights.len(), 5);
        assert!((s.weights.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((s.mu_eff - 3.1672).abs() < 1e-3, "mu_eff {}", s.mu_eff);
        assert!(s.c_1 + s.c_mu <= 1.0);
    }

    #[test]
    fn eigen_decomposes_a_symmetric_matrix() {
        let m = [2.0, 1.0, 1.0, 2.0];
        let (vectors, values) = eigen(&m, 2).expect("decomposition");
        assert!((values[0] - 1.0).abs() < 1e-12 && (values[1] - 3.0).abs() < 1e-12);
        // B diag(values) B^T == m
        for i in 0..2 {
            for j in 0..2 {
                let r: f64 = (0..2)
                    .map(|k| vectors[i * 2 + k] * values[k] * vectors[j * 2 + k])
                    .sum();
                assert!((r - m[i * 2 + j]).abs() < 1e-12);
            }
        }
    }

    #[test]
    fn interquartile_range_of_a_ramp() {
        assert_eq!(interquartile_range(&[0.0, 1.0, 2.0, 3.0, 4.0]), 2.0);
        assert_eq!(interquartile_range(&[5.0]), 0.0);
    }
}
