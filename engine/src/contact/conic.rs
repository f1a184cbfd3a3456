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

use super::{Contact, ContactParams, QpStatus};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// Smallest friction bound, in scaled impulse units: keeps every cone's interior non-empty.
const BOUND_FLOOR: f64 = 1e-10;

/// Solvers (one per contact count) and buffers, reused from step to step.
#[derive(Default)]
pub(crate) struct ConicSolver {
    solvers: Vec<Option<Box<DefaultSolver<f64>>>>,
    p_vals: Vec<f64>,
    q: Vec<f64>,
    b: Vec<f64>,
    lambda_n_prev: Vec<f64>,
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

fn settings(params: &ContactParams) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        presolve_enable: false,
        equilibrate_enable: false,
        input_sparse_dropzeros: false,
        iterative_refinement_enable: false,
        max_iter: params.solver_max_iterations,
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

impl ConicSolver {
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
    pub(crate) fn solve(
        &mut self,
        n_mat: &[f64],
        r: &[f64],
        contacts: &[Contact],
        lambda_n_guess: &[f64],
        params: &ContactParams,
        lambda: &mut [f64],
    ) -> ConicResult {
        let m = contacts.len();
        let (d_scale, v_scale) = self.fill_objective(n_mat, r, params.regularization);
        let s_lambda = v_scale / d_scale;
        self.lambda_n_prev.clear();
        self.lambda_n_prev
            .extend(lambda_n_guess.iter().map(|l| l.max(0.0) / s_lambda));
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
            for (i, c) in contacts.iter().enumerate() {
                self.b[m + 3 * i] = (c.friction * self.lambda_n_prev[i]).max(BOUND_FLOOR);
            }
            if self.solvers.len() <= m {
                self.solvers.resize_with(m + 1, || None);
            }
            let solver: &mut DefaultSolver<f64> = match &mut self.solvers[m] {
                Some(solver) => {
                    let updated = solver
                        .update_P(&self.p_vals)
                        .and_then(|_| solver.update_q(&self.q))
                        .and_then(|_| solver.update_b(&self.b));
                    debug_assert!(updated.is_ok(), "in-place update rejected: {updated:?}");
                    solver
                }
                slot @ None => {
                    let dim = 3 * m;
                    let (colptr, rowval) = upper_pattern(dim);
                    let p = CscMatrix::new(dim, dim, colptr, rowval, self.p_vals.clone());
                    let a = constraint_matrix(m);
                    let mut cones = Vec::with_capacity(m + 1);
                    cones.push(SupportedConeT::NonnegativeConeT(m));
                    cones.extend((0..m).map(|_| SupportedConeT::SecondOrderConeT(3)));
                    let solver =
                        DefaultSolver::new(&p, &self.q, &a, &self.b, &cones, settings(params))
                            .expect("contact QP dimensions are consistent by construction");
                    slot.insert(Box::new(solver))
                }
            };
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
            // Convergence of the normal impulses of the contacts with friction.
            let x = &solver.solution.x;
            let mut max_ln = 0.0f64;
            let mut max_change = 0.0f64;
            for (i, c) in contacts.iter().enumerate() {
                let ln = x[3 * i].max(0.0);
                max_ln = max_ln.max(ln);
                if c.friction > 0.0 {
                    max_change = max_change.max((ln - self.lambda_n_prev[i]).abs());
                }
            }
            for (l, xi) in lambda.iter_mut().zip(x.iter()) {
                *l = xi * s_lambda;
            }
            for (i, prev) in self.lambda_n_prev.iter_mut().enumerate() {
                *prev = x[3 * i].max(0.0);
            }
            result.residual = max_change / max_ln.max(1e-12);
            if result.residual <= params.fixed_point_tolerance {
                result.converged = true;
                break;
            }
        }
        result
    }
}
