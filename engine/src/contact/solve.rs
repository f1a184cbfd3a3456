//! Impulse solve dispatch: (N, r, contacts, warm start) => lambda, statistics.
//!
//! 1. Guess the active set from the previous step's impulses (matched by feature id): a contact
//!    that pushed last step sticks, a new one sticks if it is closing (r_n < 0).
//! 2. Fast path ([`super::fast_path`]): accepted only if it satisfies the KKT conditions.
//! 3. Otherwise the lagged-cone fixed point in clarabel ([`super::conic`]), started from the
//!    previous step's normal impulses (or the fast path's estimate for new contacts).

use super::conic::ConicSolver;
use super::fast_path::{self, FastPathScratch};
use super::{Contact, ContactParams, QpStatus, SolvePath, SolveStats};
use crate::state::ContactMemory;

/// Scratch of the impulse solve.
#[derive(Default)]
pub(crate) struct SolveScratch {
    pub fast: FastPathScratch,
    pub conic: ConicSolver,
    pub lambda_n_guess: Vec<f64>,
    pub warm: Vec<Option<[f64; 3]>>,
}

/// A failed clarabel solve: (status, iterations).
pub(crate) type SolveFailure = (String, u32);

/// Solves for `lambda` (3 per contact, N s).
pub(crate) fn solve(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    memory: &[ContactMemory],
    params: &ContactParams,
    scratch: &mut SolveScratch,
    lambda: &mut Vec<f64>,
) -> Result<SolveStats, SolveFailure> {
    let m = contacts.len();
    lambda.clear();
    lambda.resize(3 * m, 0.0);
    let mut stats = SolveStats::default();
    if m == 0 {
        return Ok(stats);
    }
    // Warm start by feature id.
    scratch.warm.clear();
    scratch.warm.extend(contacts.iter().map(|c| {
        memory
            .iter()
            .find(|mem| mem.feature == c.feature)
            .map(|mem| mem.impulse)
    }));
    scratch.fast.active.clear();
    scratch
        .fast
        .active
        .extend(scratch.warm.iter().zip(0..m).map(|(w, i)| match w {
            Some(l) => l[0] > 0.0,
            None => r[3 * i] < 0.0,
        }));
    let mut fast_tried = false;
    if params.fast_path {
        let res = fast_path::solve(
            n_mat,
            r,
            contacts,
            params.regularization,
            3,
            &mut scratch.fast,
            lambda,
        );
        stats.fast_path_attempts = res.attempts;
        fast_tried = true;
        if res.accepted {
            stats.path = SolvePath::FastPath;
            finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
            return Ok(stats);
        }
    }
    scratch.lambda_n_guess.clear();
    for i in 0..m {
        let g = match scratch.warm[i] {
            Some(l) => l[0],
            None if fast_tried => lambda[3 * i],
            None => 0.0,
        };
        scratch.lambda_n_guess.push(g.max(0.0));
    }
    let res = scratch
        .conic
        .solve(n_mat, r, contacts, &scratch.lambda_n_guess, params, lambda);
    stats.path = SolvePath::Clarabel;
    stats.status = res.status;
    stats.fixed_point_iterations = res.fixed_point_iterations;
    stats.qp_iterations = res.qp_iterations;
    stats.fixed_point_converged = res.converged;
    stats.fixed_point_residual = res.residual;
    if let Some(failure) = res.failure {
        return Err(failure);
    }
    debug_assert_ne!(stats.status, QpStatus::NotRun);
    finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
    Ok(stats)
}

/// Residuals of the solution: cone violation, complementarity, active count.
fn finish_stats(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    params: &ContactParams,
    lambda: &[f64],
    stats: &mut SolveStats,
) {
    let dim = r.len();
    for (i, c) in contacts.iter().enumerate() {
        let ln = lambda[3 * i];
        let lt = (lambda[3 * i + 1].powi(2) + lambda[3 * i + 2].powi(2)).sqrt();
        stats.cone_violation = stats.cone_violation.max(lt - c.friction * ln).max(-ln);
        let row = 3 * i;
        let mut w = r[row] + params.regularization * n_mat[row * dim + row] * ln;
        for (k, l) in lambda.iter().enumerate() {
            w += n_mat[k * dim + row] * l;
        }
        stats.complementarity = stats.complementarity.max((ln * w).abs());
        if ln > 0.0 {
            stats.active_contacts += 1;
        }
    }
    stats.cone_violation = stats.cone_violation.max(0.0);
}
