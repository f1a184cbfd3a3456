//! The lagged-cone fixed point, whatever solves its QPs.
//!
//! Iteration k solves the convex QP
//!     minimise 1/2 lambda^T (N + R) lambda + r^T lambda
//!     subject to lambda_n,i >= 0,  ||lambda_t,i|| <= b_i = mu_i lambda_n,i^(k)
//! and takes its normal impulses as the next lagged bound. At the fixed point
//! lambda_n^(k+1) = lambda_n^(k) the QP's KKT conditions are exact Coulomb friction (see
//! [`super::conic`]). The map x -> g(x) (lagged normals to new normals) is accelerated with
//! Anderson's method. Two inner solvers exist: clarabel's interior point ([`super::conic`], the
//! reference) and Newton in the primal velocities ([`super::primal`], the fast one).
//!
//! (QP solver, mu, lambda_n start) => (lambda, converged, iterations)

use super::ContactParams;

/// Smallest friction bound, relative to the largest bound (and at least 1e-12 of the impulse
/// unit): keeps every cone's interior non-empty without letting an open contact rub.
const BOUND_FLOOR: f64 = 1e-8;

/// Impulse (in units of the impulse that cancels the largest free contact velocity) below
/// which the fixed-point residual is measured absolutely: an impulse that small is zero to the
/// solver's accuracy.
const IMPULSE_RESOLUTION: f64 = 1.0;

/// Anderson acceleration memory (iterates kept).
const ANDERSON_MEMORY: usize = 3;

/// A QP needs to be solved only this much finer than the fixed point's last residual (an
/// inexact fixed point: early iterates move the bounds far more than the QP's error).
const INEXACT_FACTOR: f64 = 1e-3;

/// A solver of the QP with fixed friction bounds.
pub(crate) trait BoundedQp {
    /// Whether the solver uses `accuracy` (stops early when asked); one that does not always
    /// solves to its best.
    const INEXACT: bool = false;

    /// Solves the QP with bounds `bounds` (N s, one per contact), writing `lambda` (N s, 3 per
    /// contact; on entry the previous iterate, a warm start the solver may use). `accuracy` is
    /// the relative accuracy the fixed point needs of this QP now (an iterative solver may stop
    /// there; the last QPs ask for the solver's best). Returns the inner iterations, or the
    /// failing status and its iterations.
    fn solve_bounded(
        &mut self,
        bounds: &[f64],
        accuracy: f64,
        lambda: &mut [f64],
    ) -> Result<u32, super::Failure>;
}

/// Buffers of the fixed point, reused from step to step.
#[derive(Default)]
pub(crate) struct LaggedScratch {
    /// Current lagged normal impulses x_k, in impulse units.
    x: Vec<f64>,
    next_x: Vec<f64>,
    bounds: Vec<f64>,
    /// Anderson history: residuals f = g(x) - x and images g(x), newest last.
    hist_f: Vec<Vec<f64>>,
    hist_g: Vec<Vec<f64>>,
}

impl LaggedScratch {
    /// Grows every buffer for up to `m` contacts.
    pub(crate) fn reserve(&mut self, m: usize) {
        for v in [&mut self.x, &mut self.next_x, &mut self.bounds] {
            v.reserve(m);
        }
        self.hist_f.resize_with(ANDERSON_MEMORY + 1, Vec::new);
        self.hist_g.resize_with(ANDERSON_MEMORY + 1, Vec::new);
        for h in self.hist_f.iter_mut().chain(self.hist_g.iter_mut()) {
            h.reserve(m);
        }
    }
}

/// The outcome of the fixed point.
#[derive(Debug, Default)]
pub(crate) struct LaggedResult {
    /// The inner solver's failing status and iterations, when it failed.
    pub failure: Option<super::Failure>,
    /// QPs solved.
    pub fixed_point_iterations: u32,
    /// Inner iterations, summed.
    pub qp_iterations: u32,
    /// Whether the residual met `params.fixed_point_tolerance`.
    pub converged: bool,
    /// Last relative change of the normal impulses.
    pub residual: f64,
}

/// Lagged-cone fixed point from the normal impulses `lambda_n_guess` (N s). `unit` (N s) is
/// the impulse that cancels the largest free contact velocity (the residual's floor).
/// Writes the last QP's impulses to `lambda` (N s, 3 per contact; on entry a warm start).
pub(crate) fn fixed_point<Q: BoundedQp>(
    qp: &mut Q,
    friction: &[f64],
    lambda_n_guess: &[f64],
    unit: f64,
    params: &ContactParams,
    s: &mut LaggedScratch,
    lambda: &mut [f64],
) -> LaggedResult {
    let unit = if unit > 0.0 && unit.is_finite() {
        unit
    } else {
        1.0
    };
    s.reserve(friction.len());
    s.x.clear();
    s.x.extend(lambda_n_guess.iter().map(|l| l.max(0.0) / unit));
    let mut hist_len = 0usize;
    let mut result = LaggedResult {
        residual: f64::INFINITY,
        ..LaggedResult::default()
    };
    for iteration in 0..params.max_fixed_point_iterations {
        let max_bound = friction
            .iter()
            .zip(&s.x)
            .fold(0.0f64, |a, (mu, x)| a.max(mu * x));
        let floor = (BOUND_FLOOR * max_bound).max(1e-12);
        s.bounds.clear();
        s.bounds.extend(
            friction
                .iter()
                .zip(&s.x)
                .map(|(mu, x)| (mu * x).max(floor) * unit),
        );
        result.fixed_point_iterations += 1;
        // Near the fixed point, at the last iteration allowed, and always for a solver that
        // does not stop early, the QP is solved to the solver's best (so the answer returned
        // is); before, to INEXACT_FACTOR of the last residual.
        let last = iteration + 1 == params.max_fixed_point_iterations;
        let accuracy =
            if !Q::INEXACT || last || result.residual <= 10.0 * params.fixed_point_tolerance {
                0.0
            } else if result.residual.is_finite() {
                INEXACT_FACTOR * result.residual
            } else {
                INEXACT_FACTOR
            };
        match qp.solve_bounded(&s.bounds, accuracy, lambda) {
            Ok(iterations) => result.qp_iterations += iterations,
            Err((status, iterations)) => {
                result.qp_iterations += iterations;
                result.failure = Some((status, iterations));
                return result;
            }
        }
        // Rotate the history so that slot `hist_len` receives the newest iterate.
        if hist_len == ANDERSON_MEMORY + 1 {
            s.hist_f.rotate_left(1);
            s.hist_g.rotate_left(1);
            hist_len -= 1;
        }
        let mut max_g = 0.0f64;
        let mut max_f = 0.0f64;
        {
            let (f, g) = (&mut s.hist_f[hist_len], &mut s.hist_g[hist_len]);
            f.clear();
            g.clear();
            // g(x_k): this QP's normal impulses. The residual f = g - x counts only contacts
            // with friction (a frictionless contact's bound does not depend on x).
            for (i, mu) in friction.iter().enumerate() {
                let gi = (lambda[3 * i] / unit).max(0.0);
                let fi = if *mu > 0.0 { gi - s.x[i] } else { 0.0 };
                max_g = max_g.max(gi);
                max_f = max_f.max(fi.abs());
                g.push(gi);
                f.push(fi);
            }
        }
        hist_len += 1;
        result.residual = max_f / max_g.max(IMPULSE_RESOLUTION);
        if result.residual <= params.fixed_point_tolerance && accuracy == 0.0 {
            result.converged = true;
            break;
        }
        anderson_step(&s.hist_f[..hist_len], &s.hist_g[..hist_len], &mut s.next_x);
        std::mem::swap(&mut s.x, &mut s.next_x);
    }
    result
}

/// Anderson acceleration (type II, Walker & Ni 2011) of x = g(x) from the newest iterates:
/// with dF, dG the differences of successive residuals f = g - x and images g,
/// gamma = argmin ||f_k - dF gamma||, x_{k+1} = max(0, g_k - dG gamma). With one iterate this is
/// the plain fixed-point step x_{k+1} = g_k. The least-squares problem (at most
/// ANDERSON_MEMORY unknowns) is solved through its regularised normal equations.
fn anderson_step(f: &[Vec<f64>], g: &[Vec<f64>], out: &mut Vec<f64>) {
    let k = f.len() - 1;
    let (fk, gk) = (&f[k], &g[k]);
    out.clear();
    out.extend_from_slice(gk);
    if k == 0 {
        return;
    }
    let n = fk.len();
    let d = |h: &[Vec<f64>], j: usize, i: usize| h[j + 1][i] - h[j][i];
    let mut a = [[0.0f64; ANDERSON_MEMORY]; ANDERSON_MEMORY];
    let mut rhs = [0.0f64; ANDERSON_MEMORY];
    for p in 0..k {
        for (q, apq) in a[p].iter_mut().enumerate().take(k) {
            *apq = (0..n).map(|i| d(f, p, i) * d(f, q, i)).sum();
        }
        rhs[p] = (0..n).map(|i| d(f, p, i) * fk[i]).sum();
    }
    let trace: f64 = (0..k).map(|p| a[p][p]).sum();
    if trace.is_nan() || trace <= 0.0 {
        return;
    }
    for (p, row) in a.iter_mut().enumerate().take(k) {
        row[p] += 1e-12 * trace;
    }
    let Some(gamma) = solve_small(&mut a, &mut rhs, k) else {
        return;
    };
    for (i, o) in out.iter_mut().enumerate() {
        let mut v = gk[i];
        for (p, gp) in gamma.iter().enumerate().take(k) {
            v -= gp * d(g, p, i);
        }
        *o = v.max(0.0);
    }
}

/// Gaussian elimination with partial pivoting on the leading k x k block.
fn solve_small(
    a: &mut [[f64; ANDERSON_MEMORY]; ANDERSON_MEMORY],
    b: &mut [f64; ANDERSON_MEMORY],
    k: usize,
) -> Option<[f64; ANDERSON_MEMORY]> {
    for c in 0..k {
        let p = (c..k).max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))?;
        if a[p][c].abs() < 1e-300 {
            return None;
        }
        a.swap(c, p);
        b.swap(c, p);
        let pivot_row = a[c];
        for r in (c + 1)..k {
            let factor = a[r][c] / pivot_row[c];
            for (arj, pj) in a[r].iter_mut().zip(pivot_row.iter()).take(k).skip(c) {
                *arj -= factor * pj;
            }
            b[r] -= factor * b[c];
        }
    }
    let mut x = [0.0; ANDERSON_MEMORY];
    for c in (0..k).rev() {
        let s: f64 = ((c + 1)..k).map(|j| a[c][j] * x[j]).sum();
        x[c] = (b[c] - s) / a[c][c];
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}
