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

use super::lagged::{self, BoundedQp, LaggedScratch};
use super::{ContactParams, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Solvers (one per contact count) and buffers, reused from step to step.
#[derive(Default)]
pub(crate) struct ConicSolver {
    solvers: Vec<Option<Box<DefaultSolver<f64>>>>,
    robust: Vec<Option<Box<DefaultSolver<f64>>>>,
    p_vals: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    lagged: LaggedScratch,
}

/// The outcome of the lagged-cone iteration.
pub(crate) struct ConicResult {
    /// Final clarabel status.
    pub status: QpStatus,
    /// Clarabel's status, printed, when it failed.
    pub failure: Option<super::Failure>,
    /// Clarabel solves.
    pub fixed_point_iterations: u32,
    /// Interior-point iterations, summed.
    pub qp_iterations: u32,
    /// Whether the fixed point met its tolerance.
    pub converged: bool,
    /// Last relative change of the normal impulses.
    pub residual: f64,
}

/// One lagged-cone QP in clarabel: P and q are set, the bounds change.
struct ClarabelQp<'a> {
    solver: &'a mut DefaultSolver<f64>,
    b: &'a mut Vec<f64>,
    /// Impulse scale s_lambda, N s.
    s_lambda: f64,
    status: QpStatus,
}

impl BoundedQp for ClarabelQp<'_> {
    fn solve_bounded(
        &mut self,
        bounds: &[f64],
        _accuracy: f64,
        lambda: &mut [f64],
    ) -> Result<u32, super::Failure> {
        let m = bounds.len();
        self.b.clear();
        self.b.resize(4 * m, 0.0);
        for (i, bound) in bounds.iter().enumerate() {
            self.b[m + 3 * i] = bound / self.s_lambda;
        }
        let updated = self.solver.update_b(self.b);
        debug_assert!(updated.is_ok(), "in-place update rejected: {updated:?}");
        self.solver.solve();
        let iterations = self.solver.solution.iterations;
        self.status = match self.solver.solution.status {
            SolverStatus::Solved => QpStatus::Solved,
            SolverStatus::AlmostSolved => QpStatus::AlmostSolved,
            other => {
                self.status = QpStatus::Failed;
                return Err((format!("{other:?}").into(), iterations));
            }
        };
        for (l, xi) in lambda.iter_mut().zip(self.solver.solution.x.iter()) {
            *l = xi * self.s_lambda;
        }
        Ok(iterations)
    }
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
        self.lagged.reserve(max_contacts);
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
            .and_then(|_| solver.update_q(&self.q));
        debug_assert!(updated.is_ok(), "in-place update rejected: {updated:?}");
        let mut qp = ClarabelQp {
            solver,
            b: &mut self.b,
            s_lambda,
            status: QpStatus::NotRun,
        };
        let res = lagged::fixed_point(
            &mut qp,
            friction,
            lambda_n_guess,
            s_lambda,
            params,
            &mut self.lagged,
            lambda,
        );
        ConicResult {
            status: qp.status,
            failure: res.failure,
            fixed_point_iterations: res.fixed_point_iterations,
            qp_iterations: res.qp_iterations,
            converged: res.converged,
            residual: res.residual,
        }
    }
}
