//! Impulse solve dispatch: (N, r, contacts, warm start) => lambda, statistics.
//!
//! 1. Guess the active set from the previous step's impulses (matched by feature id): a contact
//!    that pushed last step sticks, a new one sticks if it is closing (r_n < 0).
//! 2. Fast path ([`super::fast_path`]): accepted only if it satisfies the KKT conditions.
//! 3. Otherwise the semismooth Newton iteration ([`super::newton`]) from the fast path's last
//!    guess if only its slip directions had turned, else from the warm start, projected on the
//!    cones: accepted when the Alart-Curnier residual meets the tolerance (it is zero exactly
//!    at the Coulomb solution). Should it stall (the contacts of a rigid edge or face), the
//!    same equations in the range of N, the bodies' velocities ([`super::factored`]), from its
//!    iterate, accepted by the same residual.
//! 4. Otherwise the lagged-cone fixed point ([`super::lagged`]) with each QP solved by Newton
//!    in the primal velocities ([`super::primal`]): globally convergent, from Newton's iterate.
//! 5. Otherwise the same fixed point in clarabel ([`super::conic`]), the reference, started from
//!    the previous step's normal impulses (or the fast path's estimate for new contacts). Should
//!    clarabel fail too, the Newton iterate with the smaller residual is kept and the solve is
//!    reported as not converged (a counted warning, not an abort).

use super::conic::{ConicResult, ConicSolver};
use super::factored::{self, FactoredScratch};
use super::fast_path::{self, FastPathScratch, Guess};
use super::lagged::{self, LaggedScratch};
use super::newton::{self, NewtonScratch};
use super::primal::{PrimalQp, PrimalScratch};
use super::{Contact, ContactParams, QpStatus, SolvePath, SolveStats};
use crate::state::ContactMemory;

/// Scratch of the impulse solve.
#[derive(Default)]
pub(crate) struct SolveScratch {
    pub fast: FastPathScratch,
    pub newton: NewtonScratch,
    factored: FactoredScratch,
    /// The Newton iterate, kept while clarabel runs.
    newton_lambda: Vec<f64>,
    pub conic: ConicSolver,
    pub primal: PrimalScratch,
    lagged: LaggedScratch,
    friction: Vec<f64>,
    pub lambda_n_guess: Vec<f64>,
    pub warm: Vec<Option<[f64; 3]>>,
    /// Contacts given to the QP, and the reduced problem.
    pub included: Vec<bool>,
    index: Vec<usize>,
    sub_n: Vec<f64>,
    sub_r: Vec<f64>,
    sub_friction: Vec<f64>,
    sub_guess: Vec<f64>,
    sub_lambda: Vec<f64>,
}

impl SolveScratch {
    /// Grows every buffer for up to `m` contacts, and builds clarabel's solvers for up to
    /// `prepared` of them (no allocation in later solves of that size).
    pub(crate) fn reserve(&mut self, m: usize, prepared: usize, params: &ContactParams) {
        self.fast.reserve(m);
        self.newton.reserve(m);
        self.factored.reserve(m);
        self.newton_lambda.reserve(3 * m);
        self.conic.prepare(prepared, params);
        self.primal.reserve(m);
        self.lagged.reserve(m);
        self.friction.reserve(m);
        self.lambda_n_guess.reserve(m);
        self.warm.reserve(m);
        self.included.reserve(m);
        self.index.reserve(m);
        self.sub_n.reserve(9 * m * m);
        self.sub_r.reserve(3 * m);
        self.sub_friction.reserve(m);
        self.sub_guess.reserve(m);
        self.sub_lambda.reserve(3 * m);
    }
}

/// Copies the included contacts' rows of (N, r, mu, guess) into the reduced problem.
fn gather(n_mat: &[f64], r: &[f64], contacts: &[Contact], s: &mut SolveScratch) {
    let dim = r.len();
    s.index.clear();
    s.index
        .extend((0..contacts.len()).filter(|&i| s.included[i]));
    let k = s.index.len();
    s.sub_n.clear();
    s.sub_n.resize(9 * k * k, 0.0);
    s.sub_r.clear();
    s.sub_friction.clear();
    s.sub_guess.clear();
    s.sub_lambda.clear();
    s.sub_lambda.resize(3 * k, 0.0);
    for (cj, &j) in s.index.iter().enumerate() {
        for aj in 0..3 {
            let col = 3 * j + aj;
            for (ci, &i) in s.index.iter().enumerate() {
                for ai in 0..3 {
                    s.sub_n[(3 * cj + aj) * 3 * k + 3 * ci + ai] = n_mat[col * dim + 3 * i + ai];
                }
            }
            s.sub_r.push(r[col]);
        }
        s.sub_friction.push(contacts[j].friction);
        s.sub_guess.push(s.lambda_n_guess[j]);
    }
}

/// Active-set guesses of the fast path from the warm start: a right guess, or one discrete
/// correction, is the common case; beyond that, or for a turned slip direction, the Newton
/// iteration is cheaper (measured: a turned direction's guesses cost the icosahedron gait's
/// solves at 1/60 s a fifth of their instructions).
const FIRST_GUESS: u32 = 4;

/// Most semismooth Newton steps before the factored iteration takes over: a converging
/// iteration takes 3-5 (quadratic near the answer); one that has not converged by 10 is
/// stalling at a kink (measured on the recorded 1/60 s solves: a limit of 8 is within 1 %, 4
/// costs 27-36 % more).
const NEWTON_MAX_ITERATIONS: u32 = 10;

/// Most steps of the factored Newton iteration ([`super::factored`]): it converges in 7.3 on
/// average from Newton's stalled iterate; the few calls that need more than 20 go to the
/// lagged cone.
const FACTORED_MAX_ITERATIONS: u32 = 20;

/// Newton's tolerance on the contact velocities, relative to the largest free contact
/// velocity |r|: 1e-6, as precise as clarabel's lagged-cone fixed point (1e-6 on the normal
/// impulses) and far above the round-off of the regularised system (N + R has a condition
/// number near 1/eps_R = 1e7 for the contacts of one rigid face).
const NEWTON_TOLERANCE: f64 = 1e-6;

/// The contact mode an impulse (n, t1, t2) shows: open if it does not push, sliding along
/// its friction if that is at the cone's edge, else sticking.
fn guess_from(l: &[f64], mu: f64) -> Guess {
    if l[0] <= 0.0 {
        return Guess::Open;
    }
    let lt = crate::math::planar_norm(l[1], l[2]);
    if mu > 0.0 && lt >= mu * l[0] * (1.0 - 1e-6) {
        Guess::Slide([l[1] / lt, l[2] / lt])
    } else {
        Guess::Stick
    }
}

/// A failed clarabel solve: (status, iterations).
pub(crate) type SolveFailure = super::Failure;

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
    // A non-finite free velocity or Delassus entry (a force that blew up) has no answer: every
    // path below would compare NaN as "converged" somewhere. An error naming it, not NaN
    // impulses integrated.
    if !(r.iter().all(|x| x.is_finite()) && n_mat.iter().all(|x| x.is_finite())) {
        return Err((
            "a non-finite free contact velocity or Delassus entry".into(),
            0,
        ));
    }
    // Warm start by feature id.
    scratch.warm.clear();
    scratch.warm.extend(contacts.iter().map(|c| {
        memory
            .iter()
            .find(|mem| mem.feature == c.feature)
            .map(|mem| mem.impulse)
    }));
    scratch.fast.guess.clear();
    scratch.fast.guess.extend(
        scratch
            .warm
            .iter()
            .zip(contacts)
            .enumerate()
            .map(|(i, (w, c))| match w {
                Some(l) => guess_from(l, c.friction),
                None if r[3 * i] < 0.0 => Guess::Stick,
                None => Guess::Open,
            }),
    );
    let mut fast_tried = false;
    let mut fast_turned_only = false;
    if params.fast_path {
        let res = fast_path::solve(
            n_mat,
            r,
            contacts,
            params.regularization,
            FIRST_GUESS,
            &mut scratch.fast,
            lambda,
        );
        stats.fast_path_attempts = res.attempts;
        stats.fast_path_refusal = res.refusal;
        fast_tried = true;
        fast_turned_only = res.turned_only;
        if res.accepted {
            // A KKT point of the QP at its own bound: a fixed point of the lagged cone.
            stats.path = SolvePath::FastPath;
            stats.fixed_point_converged = true;
            finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
            return Ok(stats);
        }
    }
    scratch.newton_lambda.clear();
    if params.newton {
        // The start, inside the cones: the fast path's last guess when its modes were right and
        // only slip directions had turned (it is then within the turn of the solution), else
        // the previous step's impulses. A guess refused for a mode that changed solved the
        // equations of the wrong modes, and its impulses are often far off, at a kink of the
        // Alart-Curnier function where the iteration stalls (measured on the icosahedron
        // gait's recorded solves at 1/60 s: 9.5 % fewer instructions a solve, and the primal
        // lagged cone's share 2.6 -> 1.7 %).
        start_in_cones(contacts, &scratch.warm, fast_turned_only, lambda);
        let tolerance = NEWTON_TOLERANCE * r.iter().fold(0.0f64, |a, b| a.max(b.abs())) + 1e-12;
        let res = newton::solve(
            n_mat,
            r,
            contacts,
            params.regularization,
            NEWTON_MAX_ITERATIONS,
            tolerance,
            &mut scratch.newton,
            lambda,
        );
        stats.newton_iterations = res.iterations;
        if res.converged {
            stats.path = SolvePath::Newton;
            stats.fixed_point_converged = true;
            finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
            return Ok(stats);
        }
        if lambda.iter().all(|l| l.is_finite()) {
            scratch.newton_lambda.extend_from_slice(lambda);
            // Where Newton on the impulses stalled (the contacts of a rigid edge or face,
            // whose coupled slips make its Jacobian singular but for R), the same equations
            // in the bodies' velocities, from its iterate.
            start_in_cones(contacts, &scratch.warm, true, lambda);
            let res = factored::solve(
                n_mat,
                r,
                contacts,
                params.regularization,
                FACTORED_MAX_ITERATIONS,
                tolerance,
                &mut scratch.factored,
                &mut scratch.primal,
                lambda,
            );
            stats.newton_iterations += res.iterations;
            stats.factored_iterations = res.iterations;
            if res.converged {
                stats.path = SolvePath::Newton;
                stats.fixed_point_converged = true;
                finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
                return Ok(stats);
            }
            lambda.copy_from_slice(&scratch.newton_lambda);
        }
    }
    if params.primal {
        // The lagged-cone fixed point with primal Newton QPs, from Newton's iterate (the
        // nearest to the solution) or else the fast path's guess or the warm start.
        let from_newton = scratch.newton_lambda.len() == 3 * m;
        if from_newton {
            lambda.copy_from_slice(&scratch.newton_lambda);
        }
        start_in_cones(contacts, &scratch.warm, fast_tried || from_newton, lambda);
        scratch.friction.clear();
        scratch.friction.extend(contacts.iter().map(|c| c.friction));
        scratch.lambda_n_guess.clear();
        scratch.lambda_n_guess.extend((0..m).map(|i| lambda[3 * i]));
        scratch
            .primal
            .prepare(n_mat, r, params.regularization, lambda);
        let dim = r.len();
        let d_mean = (0..dim).map(|i| n_mat[i * dim + i]).sum::<f64>() / dim as f64;
        let unit = r.iter().fold(0.0f64, |a, b| a.max(b.abs())) / d_mean;
        let res = lagged::fixed_point(
            &mut PrimalQp {
                scratch: &mut scratch.primal,
            },
            &scratch.friction,
            &scratch.lambda_n_guess,
            unit,
            params,
            &mut scratch.lagged,
            lambda,
        );
        stats.fixed_point_iterations += res.fixed_point_iterations;
        stats.qp_iterations += res.qp_iterations;
        stats.fixed_point_residual = res.residual;
        if res.converged && lambda.iter().all(|l| l.is_finite()) {
            stats.path = SolvePath::Primal;
            stats.fixed_point_converged = true;
            finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
            return Ok(stats);
        }
        // Clarabel's guess below: Newton's iterate if it ran, else the primal's last one.
        if from_newton {
            lambda.copy_from_slice(&scratch.newton_lambda);
        }
    }
    // Initial guess of the normal impulses, and the contacts given to the QP: those that pushed
    // last step, that are closing, or that the fast path found pushing. The others are checked
    // afterwards (w_n >= 0) and added if they would close.
    let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
    let v_tol = 1e-9 * v_scale;
    scratch.lambda_n_guess.clear();
    scratch.included.clear();
    for i in 0..m {
        // Newton's iterate, when it ran, is the nearest to the fixed point: the lagged bound
        // then starts almost right.
        let g = if scratch.newton_lambda.len() == 3 * m {
            scratch.newton_lambda[3 * i]
        } else {
            match scratch.warm[i] {
                Some(l) => l[0],
                None if fast_tried => lambda[3 * i],
                None => 0.0,
            }
        };
        scratch.lambda_n_guess.push(g.max(0.0));
        scratch
            .included
            .push(g > 0.0 || r[3 * i] < v_tol || (fast_tried && lambda[3 * i] > 0.0));
    }
    stats.path = SolvePath::Clarabel;
    for _round in 0..4 {
        gather(n_mat, r, contacts, scratch);
        if scratch.index.is_empty() {
            // Nothing pushes and nothing closes: lambda = 0 is the solution.
            lambda.iter_mut().for_each(|l| *l = 0.0);
            stats.status = QpStatus::Solved;
            stats.fixed_point_converged = true;
            break;
        }
        let mut res = scratch.conic.solve(
            &scratch.sub_n,
            &scratch.sub_r,
            &scratch.sub_friction,
            &scratch.sub_guess,
            params,
            false,
            &mut scratch.sub_lambda,
        );
        if res.failure.is_some() {
            let retry = scratch.conic.solve(
                &scratch.sub_n,
                &scratch.sub_r,
                &scratch.sub_friction,
                &scratch.sub_guess,
                params,
                true,
                &mut scratch.sub_lambda,
            );
            stats.robust_retries += 1;
            res.fixed_point_iterations += retry.fixed_point_iterations;
            res.qp_iterations += retry.qp_iterations;
            res = ConicResult {
                fixed_point_iterations: res.fixed_point_iterations,
                qp_iterations: res.qp_iterations,
                ..retry
            };
        }
        stats.status = res.status;
        stats.fixed_point_iterations += res.fixed_point_iterations;
        stats.qp_iterations += res.qp_iterations;
        stats.fixed_point_converged = res.converged;
        stats.fixed_point_residual = res.residual;
        if let Some(failure) = res.failure {
            if scratch.newton_lambda.len() == lambda.len() {
                // Keep the Newton iterate: reported, not converged.
                lambda.copy_from_slice(&scratch.newton_lambda);
                stats.fixed_point_converged = false;
                finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
                return Ok(stats);
            }
            return Err(failure);
        }
        // Scatter, then check the excluded contacts.
        lambda.iter_mut().for_each(|l| *l = 0.0);
        for (k, &i) in scratch.index.iter().enumerate() {
            lambda[3 * i..3 * i + 3].copy_from_slice(&scratch.sub_lambda[3 * k..3 * k + 3]);
        }
        let mut added = false;
        for i in 0..m {
            if scratch.included[i] {
                continue;
            }
            let row = 3 * i;
            let mut w = r[row];
            for (k, l) in lambda.iter().enumerate() {
                w += n_mat[k * 3 * m + row] * l;
            }
            if w < -v_tol {
                scratch.included[i] = true;
                added = true;
            }
        }
        if !added {
            break;
        }
        for (k, &i) in scratch.index.iter().enumerate() {
            scratch.lambda_n_guess[i] = scratch.sub_lambda[3 * k].max(0.0);
        }
    }
    debug_assert_ne!(stats.status, QpStatus::NotRun);
    finish_stats(n_mat, r, contacts, params, lambda, &mut stats);
    Ok(stats)
}

/// Writes a start inside the friction cones to `lambda`: its own value (the fast path's last
/// guess, or Newton's iterate) when `keep` and it is finite, else the warm start, with
/// lambda_n >= 0 and the friction scaled onto mu lambda_n.
fn start_in_cones(contacts: &[Contact], warm: &[Option<[f64; 3]>], keep: bool, lambda: &mut [f64]) {
    for (i, c) in contacts.iter().enumerate() {
        let k = 3 * i;
        if !keep || !lambda[k..k + 3].iter().all(|l| l.is_finite()) {
            lambda[k..k + 3].copy_from_slice(&warm[i].unwrap_or([0.0; 3]));
        }
        lambda[k] = lambda[k].max(0.0);
        let lt = crate::math::planar_norm(lambda[k + 1], lambda[k + 2]);
        let bound = c.friction * lambda[k];
        if lt > bound {
            let f = if lt > 0.0 { bound / lt } else { 0.0 };
            lambda[k + 1] *= f;
            lambda[k + 2] *= f;
        }
    }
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
