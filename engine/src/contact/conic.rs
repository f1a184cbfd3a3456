//! The conic QP of the contact impulses, solved by clarabel, and the lagged-cone fixed point
//! that makes its solution exact Coulomb friction.
//!
//! Dual form, one QP per lagged-cone iteration k:
//!     minimise 1/2 lambda^T (N + R) lambda + r^T lambda
//!     subject to lambda_n,i >= 0,  ||lambda_t,i|| <= mu_i lambda_n,i^(k)
//! The friction bound uses the previous iterate's normal impulse, so the cone constraint is a
//! ball of fixed radius (still convex). Its KKT conditions: w = (N + R) lambda + r with
//! 0 <= lambda_n _|_ w_n >= 0 (no penetration, no pull), and w_t = -gamma lambda_t, gamma >= 0,
//! zero unless ||lambda_t|| is at the bound (maximum dissipation). At the fixed point
//! lambda_n^(k+1) = lambda_n^(k) this is exact Coulomb friction: no normal velocity from sliding,
//! hence no kick at slip onset and no gliding (the Anitescu relaxation's artifacts).
//!
//! In clarabel's form min 1/2 x^T P x + q^T x, A x + s = b, s in K: x = lambda / s_lambda,
//! P = (N + R) / D, q = r / s_v with D = mean diag N, s_v = max |r| and s_lambda = s_v / D (the
//! problem is scaled to O(1) so that clarabel's tolerances are relative), and
//! K = R+^m x SOC(3)^m with rows s_i = lambda_n,i (nonnegative) and
//! (b_i, lambda_t1,i, lambda_t2,i) in SOC(3), b_i = mu_i lambda_n,i^(k) / s_lambda.
//! One solver per contact count m is kept and updated in place (P, q, b change; A never does).

use super::{ContactParams, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Smallest friction bound, relative to the largest bound (and at least 1e-12 in scaled impulse
/// units): keeps every cone's interior non-empty without letting an open contact rub.
const BOUND_FLOOR: f64 = 1e-8;

/// Scaled impulse below which the lagged-cone residual is measured absolutely: the scaled unit
/// is the impulse that cancels the largest free contact velocity.
const IMPULSE_RESOLUTION: f64 = 1.0;

/// Anderson acceleration memory (iterates kept) of the lagged-cone fixed point.
const ANDERSON_MEMORY: usize = 3;

/// Solvers (one per contact count) and buffers, reused from step to step.
#[derive(Default)]
pub(crate) struct ConicSolver {
    solvers: Vec<Option<Box<DefaultSolver<f64>>>>,
    robust: Vec<Option<Box<DefaultSolver<f64>>>>,
    p_vals: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    /// Current iterate x_k of the lagged normal impulses (scaled units), one per contact.
    x: Vec<f64>,
    /// Anderson acceleration history: residuals f = g(x) - x and images g(x), newest last.
    hist_f: Vec<Vec<f64>>,
    hist_g: Vec<Vec<f64>>,
    next_x: Vec<f64>,
}

/// The outcome of the lagged-cone iteration.
pub(crate) struct ConicResult {
    /// Final clarabel status.
    pub status: QpStatus,
    /// Clarabel's status, printed, when it failed.
    pub failure: Option<(String, u32)>,
    /// Clarabel solves.
    pub fixed_point_iterations: u32,
    /// Interior-point iterations, summed.
    pub qp_iterations: u32,
    /// Whether the fixed point met its tolerance.
    pub converged: bool,
    /// Last relative change of the normal impulses.
    pub residual: f64,
}

fn settings(params: &ContactParams, robust: bool) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        equilibrate_enable: robust,
        input_sparse_dropzeros: false,
        iterative_refinement_enable: robust,
        max_iter: params.solver_max_iterations * if robust { 2 } else { 1 },
        tol_gap_abs: params.solver_tolerance,
        tol_gap_rel: params.solver_tolerance,
        tol_feas: params.solver_tolerance,
        tol_ktratio: 1e-7,
        ..DefaultSettings::default()
    }
}

/// Dense upper triangle of a dim x dim matrix in CSC order: (colptr, rowval).
fn upper_pattern(dim: usize) -> (Vec<usize>, Vec<usize>) {
    let mut colptr = Vec::with_capacity(dim + 1);
    let mut rowval = Vec::with_capacity(dim * (dim + 1) / 2);
    colptr.push(0);
    for j in 0..dim {
        rowval.extend(0..=j);
        colptr.push(rowval.len());
    }
    (colptr, rowval)
}

/// The constant constraint matrix A for m contacts (rows: m nonnegative, then 3 per cone).
fn constraint_matrix(m: usize) -> CscMatrix<f64> {
    let dim = 3 * m;
    let mut colptr = Vec::with_capacity(dim + 1);
    let mut rowval = Vec::with_capacity(dim);
    colptr.push(0);
    for i in 0..m {
        rowval.push(i); // s_i = lambda_n,i
        colptr.push(rowval.len());
        rowval.push(m + 3 * i + 1); // cone row 1 = lambda_t1,i
        colptr.push(rowval.len());
        rowval.push(m + 3 * i + 2); // cone row 2 = lambda_t2,i
        colptr.push(rowval.len());
    }
    let nz = vec![-1.0; rowval.len()];
    CscMatrix::new(4 * m, dim, colptr, rowval, nz)
}

/// A solver for m contacts with placeholder data (P = I, q = 0, bounds 1), its data to be
/// updated in place before each solve: the sparsity patterns never change.
fn new_solver(m: usize, params: &ContactParams, robust: bool) -> Box<DefaultSolver<f64>> {
    let dim = 3 * m;
    let (colptr, rowval) = upper_pattern(dim);
    // Column j holds rows 0..=j, its diagonal last.
    let p_vals = (0..dim)
        .flat_map(|j| (0..=j).map(move |i| if i == j { 1.0 } else { 0.0 }))
        .collect();
    let p = CscMatrix::new(dim, dim, colptr, rowval, p_vals);
    let a = constraint_matrix(m);
    let mut cones = Vec::with_capacity(m + 1);
    cones.push(SupportedConeT::NonnegativeConeT(m));
    cones.extend((0..m).map(|_| SupportedConeT::SecondOrderConeT(3)));
    let q = vec![0.0; dim];
    let mut b = vec![0.0; 4 * m];
    for i in 0..m {
        b[m + 3 * i] = 1.0;
    }
    Box::new(
        DefaultSolver::new(&p, &q, &a, &b, &cones, settings(params, robust))
            .expect("contact QP dimensions are consistent by construction"),
    )
}

impl ConicSolver {
    /// Builds the solvers for 1 to `max_contacts` contacts now, so that the step does not
    /// allocate them when it first meets a contact count.
    pub(crate) fn prepare(&mut self, max_contacts: usize, params: &ContactParams) {
        let d = 3 * max_contacts;
        self.p_vals.reserve(d * (d + 1) / 2);
        self.q.reserve(d);
        self.b.reserve(4 * max_contacts);
        self.x.reserve(max_contacts);
        self.next_x.reserve(max_contacts);
        self.hist_f.resize_with(ANDERSON_MEMORY + 1, Vec::new);
        self.hist_g.resize_with(ANDERSON_MEMORY + 1, Vec::new);
        for h in self.hist_f.iter_mut().chain(self.hist_g.iter_mut()) {
            h.reserve(max_contacts);
        }
        if self.solvers.len() <= max_contacts {
            self.solvers.resize_with(max_contacts + 1, || None);
            self.robust.resize_with(max_contacts + 1, || None);
        }
        for m in 1..=max_contacts {
            self.solvers[m].get_or_insert_with(|| new_solver(m, params, false));
            self.robust[m].get_or_insert_with(|| new_solver(m, params, true));
        }
    }

    /// Writes P = (N + R)/D (upper triangle, CSC order), q = r/s_v and returns (D, s_v).
    fn fill_objective(&mut self, n_mat: &[f64], r: &[f64], regularization: f64) -> (f64, f64) {
        let dim = r.len();
        let d_scale = (0..dim).map(|i| n_mat[i * dim + i]).sum::<f64>() / dim as f64;
        let d_scale = if d_scale > 0.0 { d_scale } else { 1.0 };
        let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
        self.p_vals.clear();
        for j in 0..dim {
            for i in 0..=j {
                let mut v = n_mat[j * dim + i];
                if i == j {
                    v += regularization * v;
                }
                self.p_vals.push(v / d_scale);
            }
        }
        self.q.clear();
        self.q.extend(r.iter().map(|x| x / v_scale));
        (d_scale, v_scale)
    }

    /// Lagged-cone fixed point starting from the normal impulse guess `lambda_n_guess` (N s, one
    /// per contact). Writes the impulses to `lambda` (N s, 3 per contact).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn solve(
        &mut self,
        n_mat: &[f64],
        r: &[f64],
        friction: &[f64],
        lambda_n_guess: &[f64],
        params: &ContactParams,
        robust: bool,
        lambda: &mut [f64],
    ) -> ConicResult {
        let m = friction.len();
        let (d_scale, v_scale) = self.fill_objective(n_mat, r, params.regularization);
        let s_lambda = v_scale / d_scale;
        self.x.clear();
        self.x
            .extend(lambda_n_guess.iter().map(|l| l.max(0.0) / s_lambda));
        for h in self.hist_f.iter_mut().chain(self.hist_g.iter_mut()) {
            h.clear();
        }
        let mut hist_len = 0usize;
        let mut result = ConicResult {
            status: QpStatus::NotRun,
            failure: None,
            fixed_point_iterations: 0,
            qp_iterations: 0,
            converged: false,
            residual: f64::INFINITY,
        };
        for _ in 0..params.max_fixed_point_iterations {
            self.b.clear();
            self.b.resize(4 * m, 0.0);
            let max_bound = friction
                .iter()
                .zip(&self.x)
                .fold(0.0f64, |a, (mu, x)| a.max(mu * x));
            let floor = (BOUND_FLOOR * max_bound).max(1e-12);
            for (i, mu) in friction.iter().enumerate() {
                self.b[m + 3 * i] = (mu * self.x[i]).max(floor);
            }
            if self.solvers.len() <= m {
                self.solvers.resize_with(m + 1, || None);
                self.robust.resize_with(m + 1, || None);
            }
            let slot = if robust {
                // Rare fallback: a solver with equilibration and iterative refinement.
                &mut self.robust[m]
            } else {
                &mut self.solvers[m]
            };
            let solver: &mut DefaultSolver<f64> =
                slot.get_or_insert_with(|| new_solver(m, params, robust));
            let updated = solver
                .update_P(&self.p_vals)
                .and_then(|_| solver.update_q(&self.q))
                .and_then(|_| solver.update_b(&self.b));
            debug_assert!(updated.is_ok(), "in-place update rejected: {updated:?}");
            solver.solve();
            result.fixed_point_iterations += 1;
            result.qp_iterations += solver.solution.iterations;
            result.status = match solver.solution.status {
                SolverStatus::Solved => QpStatus::Solved,
                SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
                other => {
                    result.failure = Some((format!("{other:?}"), solver.solution.iterations));
                    QpStatus::Failed
                }
            };
            if result.status == QpStatus::Failed {
                return result;
            }
            // g(x_k): the normal impulses of this QP. Residual f = g - x over contacts with
            // friction (a frictionless contact's bound does not depend on x).
            let x_sol = &solver.solution.x;
            for (l, xi) in lambda.iter_mut().zip(x_sol.iter()) {
                *l = xi * s_lambda;
            }
            let mut max_g = 0.0f64;
            let mut max_f = 0.0f64;
            if self.hist_f.len() < ANDERSON_MEMORY + 1 {
                self.hist_f.resize_with(ANDERSON_MEMORY + 1, Vec::new);
                self.hist_g.resize_with(ANDERSON_MEMORY + 1, Vec::new);
            }
            // Rotate the history so that slot `hist_len` (or the last) receives the newest.
            if hist_len == ANDERSON_MEMORY + 1 {
                self.hist_f.rotate_left(1);
                self.hist_g.rotate_left(1);
                hist_len -= 1;
            }
            {
                let (f, g) = (&mut self.hist_f[hist_len], &mut self.hist_g[hist_len]);
                f.clear();
                g.clear();
                for (i, mu) in friction.iter().enumerate() {
                    let gi = x_sol[3 * i].max(0.0);
                    let fi = if *mu > 0.0 { gi - self.x[i] } else { 0.0 };
                    max_g = max_g.max(gi);
                    max_f = max_f.max(fi.abs());
                    g.push(gi);
                    f.push(fi);
                }
            }
            hist_len += 1;
            // Relative to the largest normal impulse, but never finer than IMPULSE_RESOLUTION
            // of the scaled unit (an impulse that small is zero to the solver's accuracy).
            result.residual = max_f / max_g.max(IMPULSE_RESOLUTION);
            if result.residual <= params.fixed_point_tolerance {
                result.converged = true;
                break;
            }
            anderson_step(
                &self.hist_f[..hist_len],
                &self.hist_g[..hist_len],
                &mut self.next_x,
            );
            std::mem::swap(&mut self.x, &mut self.next_x);
        }
        result
    }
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
