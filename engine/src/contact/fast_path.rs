//! Fast path: guess the active set (which contacts stick, which are open), solve the small
//! regularised linear system with faer, and accept the result only if it satisfies the QP's
//! optimality (KKT) conditions:
//! - a sticking contact has lambda_n > 0 and lambda strictly inside its cone,
//!   ||lambda_t|| < mu lambda_n, with w = (N + R) lambda + r = 0 on its rows;
//! - an open contact has lambda = 0 and w_n >= 0 (it does not close).
//!
//! The QP is strictly convex (R > 0), so a point satisfying its KKT conditions *is* its unique
//! solution, for any lagged bound at least ||lambda_t|| / mu: it is the exact-Coulomb fixed
//! point. A frictionless contact (mu = 0) sticks only in its normal row.
//!
//! (N, r, mu, guess) => (lambda, accepted)

use super::Contact;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::{MatMut, Par};

/// Scratch for the fast path, reused from step to step.
#[derive(Default)]
pub(crate) struct FastPathScratch {
    /// Per contact: true = sticking (in the active set).
    pub active: Vec<bool>,
    rows: Vec<usize>,
    k: Vec<f64>,
    rhs: Vec<f64>,
    mem: Option<MemBuffer>,
    mem_dim: usize,
}

/// Outcome of a fast-path attempt sequence.
pub(crate) struct FastPathResult {
    /// True if the last guess satisfied the KKT conditions (`lambda` is the QP's solution).
    pub accepted: bool,
    /// Guesses tried.
    pub attempts: u32,
}

/// Tries up to `max_attempts` active-set guesses, starting from `scratch.active`. Writes the
/// last attempt's impulses to `lambda` (3 per contact) whether accepted or not.
pub(crate) fn solve(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    regularization: f64,
    max_attempts: u32,
    scratch: &mut FastPathScratch,
    lambda: &mut [f64],
) -> FastPathResult {
    let dim = r.len();
    let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
    let v_tol = 1e-9 * v_scale;
    let mut attempts = 0;
    while attempts < max_attempts {
        attempts += 1;
        // Rows of the active set.
        scratch.rows.clear();
        for (i, c) in contacts.iter().enumerate() {
            if scratch.active[i] {
                scratch.rows.push(3 * i);
                if c.friction > 0.0 {
                    scratch.rows.push(3 * i + 1);
                    scratch.rows.push(3 * i + 2);
                }
            }
        }
        lambda.iter_mut().for_each(|l| *l = 0.0);
        let d = scratch.rows.len();
        if d > 0 && !solve_active(n_mat, r, dim, regularization, scratch, lambda) {
            return FastPathResult {
                accepted: false,
                attempts,
            };
        }
        // KKT check and the next guess.
        let mut ok = true;
        let mut changed = false;
        let mut cone_violated = false;
        for (i, c) in contacts.iter().enumerate() {
            let ln = lambda[3 * i];
            if scratch.active[i] {
                if ln <= 0.0 {
                    ok = false;
                    scratch.active[i] = false;
                    changed = true;
                } else if c.friction > 0.0 {
                    let lt = (lambda[3 * i + 1].powi(2) + lambda[3 * i + 2].powi(2)).sqrt();
                    if lt >= c.friction * ln * (1.0 - 1e-12) {
                        ok = false;
                        cone_violated = true;
                    }
                }
            } else {
                // w_n = (N lambda + r)_n over the active rows (lambda is zero elsewhere).
                let row = 3 * i;
                let mut w = r[row];
                for &k in &scratch.rows {
                    w += n_mat[k * dim + row] * lambda[k];
                }
                if w < -v_tol {
                    ok = false;
                    scratch.active[i] = true;
                    changed = true;
                }
            }
        }
        if ok {
            return FastPathResult {
                accepted: true,
                attempts,
            };
        }
        // Sliding cannot be fixed by a different sticking set: leave it to clarabel.
        if cone_violated || !changed {
            break;
        }
    }
    FastPathResult {
        accepted: false,
        attempts,
    }
}

/// Solves (N + R)_AA lambda_A = -r_A by Cholesky (faer, in place, no allocation once the
/// scratch has grown to the largest system seen). False if the factorisation fails.
fn solve_active(
    n_mat: &[f64],
    r: &[f64],
    dim: usize,
    regularization: f64,
    scratch: &mut FastPathScratch,
    lambda: &mut [f64],
) -> bool {
    let d = scratch.rows.len();
    scratch.k.clear();
    scratch.k.resize(d * d, 0.0);
    scratch.rhs.clear();
    for (cj, &j) in scratch.rows.iter().enumerate() {
        for (ci, &i) in scratch.rows.iter().enumerate() {
            scratch.k[cj * d + ci] = n_mat[j * dim + i];
        }
        scratch.k[cj * d + cj] += regularization * n_mat[j * dim + j];
        scratch.rhs.push(-r[j]);
    }
    if scratch.mem.is_none() || scratch.mem_dim < d {
        let req = llt::factor::cholesky_in_place_scratch::<f64>(d, Par::Seq, Default::default())
            .or(llt::solve::solve_in_place_scratch::<f64>(d, 1, Par::Seq));
        scratch.mem = Some(MemBuffer::new(req));
        scratch.mem_dim = d;
    }
    let Some(mem) = scratch.mem.as_mut() else {
        return false;
    };
    let stack = MemStack::new(mem);
    let mut kmat = MatMut::from_column_major_slice_mut(&mut scratch.k[..], d, d);
    if llt::factor::cholesky_in_place(
        kmat.as_mut(),
        Default::default(),
        Par::Seq,
        stack,
        Default::default(),
    )
    .is_err()
    {
        return false;
    }
    let rhs = MatMut::from_column_major_slice_mut(&mut scratch.rhs[..], d, 1);
    llt::solve::solve_in_place(kmat.as_ref(), rhs, Par::Seq, stack);
    for (c, &i) in scratch.rows.iter().enumerate() {
        lambda[i] = scratch.rhs[c];
    }
    lambda.iter().all(|l| l.is_finite())
}
