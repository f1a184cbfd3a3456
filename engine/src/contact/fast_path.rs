//! Fast path: guess the active set — for every contact whether it is open, sticks, or slides
//! with a given friction direction — solve the small linear system it implies with faer (LU with
//! partial pivoting), and accept the result only if it satisfies the optimality (KKT) conditions
//! of the lagged-cone QP at its own fixed point (bound = mu lambda_n), i.e. exact Coulomb:
//! - stick: lambda_n > 0, ||lambda_t|| < mu lambda_n, w = (N + R) lambda + r = 0 on its 3 rows;
//! - slide with direction d (unit, tangent plane): lambda_t = mu lambda_n d, lambda_n > 0,
//!   w_n = 0 and the slip velocity w_t = -gamma d with gamma > 0 (maximum dissipation; the
//!   direction must agree to 1e-9 relative);
//! - open: lambda = 0 and w_n >= 0 (it does not close).
//!
//! Such a point satisfies the strictly convex QP's KKT conditions for that bound, so it *is* the
//! QP's unique solution and a fixed point of the lagged-cone iteration. A wrong guess is
//! corrected (stick -> slide when it leaves its cone, slide -> stick when the slip reverses,
//! the slip direction updated, pushing -> open, closing -> stick) for a few attempts, or until
//! the corrections lead back to modes already tried (a cycle); then the Newton iteration
//! takes over. A frictionless contact (mu = 0) sticks only in its normal row.
//!
//! (N, r, mu, guess) => (lambda, accepted)

use super::dense::DenseLu;
use super::{Contact, Refusal};

/// The guessed state of one contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Guess {
    /// No impulse.
    Open,
    /// No slip.
    Stick,
    /// Slipping; friction impulse along this unit direction (t1, t2 components).
    Slide([f64; 2]),
}

/// Scratch for the fast path, reused from step to step.
#[derive(Default)]
pub(crate) struct FastPathScratch {
    /// Per contact: the current guess.
    pub guess: Vec<Guess>,
    /// (row of N, equation) pairs: the unknowns' columns.
    cols: Vec<(usize, Guess)>,
    rows: Vec<usize>,
    lu: DenseLu,
    /// The modes of the guesses tried in this solve, hashed (for [`modes_hash`]).
    tried: Vec<u64>,
}

impl FastPathScratch {
    /// Grows every buffer for up to `m` contacts.
    pub fn reserve(&mut self, m: usize) {
        self.guess.reserve(m);
        self.cols.reserve(3 * m);
        self.rows.reserve(3 * m);
        self.lu.reserve(3 * m);
        // One entry an attempt: the solve allows 4 (room for more).
        self.tried.reserve(32);
    }
}

/// The modes of a guess (open, stick, slide; not the directions) as a number: exact for up to
/// 32 contacts, a hash beyond (where two guesses that collide only end the attempts early).
fn modes_hash(guess: &[Guess]) -> u64 {
    guess.iter().fold(0u64, |h, g| {
        let code = match g {
            Guess::Open => 0,
            Guess::Stick => 1,
            Guess::Slide(_) => 2,
        };
        h.rotate_left(2) ^ code
    })
}

/// Outcome of a fast-path attempt sequence.
pub(crate) struct FastPathResult {
    /// True if the last guess satisfied the KKT conditions (`lambda` is the QP's solution).
    pub accepted: bool,
    /// Guesses tried.
    pub attempts: u32,
    /// The condition that refused the last guess, if one did.
    pub refusal: Option<Refusal>,
    /// Whether every correction of the last guess was a turned slip direction: its modes
    /// were right, so its impulses are near the solution (within the turn).
    pub turned_only: bool,
}

/// Slip speed, relative to the largest free contact velocity |r|, below which a sliding
/// contact counts as at rest (impending slip): the Newton iteration's velocity tolerance.
const IMPENDING_SLIP: f64 = 1e-6;

/// Relative tolerance on the slip direction of a sliding contact: the friction impulse may be
/// this far (rad) from opposing the slip, as far as clarabel's lagged-cone fixed point (1e-6
/// on the normal impulses) is from exact Coulomb friction.
const DIRECTION_TOLERANCE: f64 = 1e-6;

/// Tries up to `max_attempts` guesses, starting from `scratch.guess`, and stops as soon as
/// the only corrections left are turned slip directions (they are the Newton iteration's).
/// Writes the last attempt's impulses to `lambda` (3 per contact) whether accepted or not.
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
    // A sliding contact slipping slower than this is at rest to the solver's tolerance, with
    // its friction on the cone's edge (impending slip, which Coulomb's law allows): accepted
    // whatever the direction of that residual slip. This is the degenerate case of the
    // contacts of one rigid edge or face, whose friction split is fixed only by R and whose
    // slip is then R-sized.
    let slip_tol = IMPENDING_SLIP * v_scale;
    let mut attempts = 0;
    let mut refusal = None;
    let mut turned_only = false;
    scratch.tried.clear();
    while attempts < max_attempts {
        scratch.tried.push(modes_hash(&scratch.guess));
        attempts += 1;
        lambda.iter_mut().for_each(|l| *l = 0.0);
        if !solve_guess(n_mat, r, dim, contacts, regularization, scratch, lambda) {
            refusal = Some(Refusal::Singular);
            turned_only = false;
            break;
        }
        // KKT check; every violation also corrects the guess for the next attempt.
        turned_only = true;
        refusal = None;
        for (i, c) in contacts.iter().enumerate() {
            let row = 3 * i;
            let w = |k: usize| -> f64 {
                let mut w = r[k] + regularization * n_mat[k * dim + k] * lambda[k];
                for j in 0..dim {
                    w += n_mat[j * dim + k] * lambda[j];
                }
                w
            };
            let ln = lambda[row];
            let correction = match scratch.guess[i] {
                Guess::Open => (w(row) < -v_tol).then_some((Refusal::OpenCloses, Guess::Stick)),
                Guess::Stick if ln <= 0.0 => Some((Refusal::StickPulls, Guess::Open)),
                Guess::Stick if c.friction > 0.0 => {
                    let (t1, t2) = (lambda[row + 1], lambda[row + 2]);
                    let lt = (t1 * t1 + t2 * t2).sqrt();
                    (lt >= c.friction * ln * (1.0 - 1e-12))
                        .then(|| (Refusal::StickSlides, Guess::Slide([t1 / lt, t2 / lt])))
                }
                Guess::Stick => None,
                Guess::Slide(_) if ln <= 0.0 => Some((Refusal::SlidePulls, Guess::Open)),
                Guess::Slide(d) => {
                    let (w1, w2) = (w(row + 1), w(row + 2));
                    let along = w1 * d[0] + w2 * d[1];
                    let (p1, p2) = (w1 - along * d[0], w2 - along * d[1]);
                    let speed = (w1 * w1 + w2 * w2).sqrt();
                    if speed <= slip_tol {
                        // Impending slip: at rest, friction on the cone's edge.
                        None
                    } else if along >= -v_tol {
                        Some((Refusal::SlideSticks, Guess::Stick))
                    } else if (p1 * p1 + p2 * p2).sqrt() > DIRECTION_TOLERANCE * speed {
                        let turned = Guess::Slide([-w1 / speed, -w2 / speed]);
                        Some((Refusal::SlideTurned, turned))
                    } else {
                        None
                    }
                }
            };
            if let Some((why, next)) = correction {
                refusal.get_or_insert(why);
                turned_only &= why == Refusal::SlideTurned;
                scratch.guess[i] = next;
            }
        }
        let ok = refusal.is_none();
        if ok {
            return FastPathResult {
                accepted: true,
                attempts,
                refusal: None,
                turned_only: false,
            };
        }
        // A turned slip direction is a continuous correction: iterated here it converges
        // only linearly (each attempt a new LU), where the Newton iteration that follows
        // converges quadratically from this attempt. The other corrections are discrete
        // (a mode changes) and usually finish within an attempt or two.
        if turned_only {
            break;
        }
        // A mode change back to modes already tried is a cycle (the corrections of the
        // contacts of one rigid face can chase each other: all stick, all slide, one opens,
        // all stick): more attempts repeat it, and the Newton iteration takes over.
        if !turned_only && scratch.tried.contains(&modes_hash(&scratch.guess)) {
            break;
        }
    }
    FastPathResult {
        accepted: false,
        attempts,
        refusal,
        turned_only,
    }
}

/// Builds and solves the guess's linear system A x = -r_rows (faer LU, in place, no allocation
/// once the scratch has grown), and writes lambda. False if the system is singular.
fn solve_guess(
    n_mat: &[f64],
    r: &[f64],
    dim: usize,
    contacts: &[Contact],
    regularization: f64,
    s: &mut FastPathScratch,
    lambda: &mut [f64],
) -> bool {
    // Unknowns (one column each) and equations (rows of N).
    s.cols.clear();
    s.rows.clear();
    for (i, c) in contacts.iter().enumerate() {
        let row = 3 * i;
        match s.guess[i] {
            Guess::Open => {}
            Guess::Stick if c.friction > 0.0 => {
                for k in 0..3 {
                    s.cols.push((row + k, Guess::Stick));
                    s.rows.push(row + k);
                }
            }
            Guess::Stick => {
                s.cols.push((row, Guess::Stick));
                s.rows.push(row);
            }
            Guess::Slide(d) => {
                s.cols.push((row, Guess::Slide(d)));
                s.rows.push(row);
            }
        }
    }
    let d = s.rows.len();
    if d == 0 {
        return true;
    }
    // A[e, u] = (N + R)[row_e, col_u], a sliding unknown lambda_n carrying mu d along t1, t2.
    s.lu.reset(d);
    let entry = |k: usize, j: usize| super::regularised(n_mat, dim, regularization, k, j);
    for (u, &(col, kind)) in s.cols.iter().enumerate() {
        for (e, &row) in s.rows.iter().enumerate() {
            s.lu.a[u * d + e] = match kind {
                Guess::Slide(dir) => {
                    let mu = contacts[col / 3].friction;
                    entry(row, col)
                        + mu * (dir[0] * entry(row, col + 1) + dir[1] * entry(row, col + 2))
                }
                _ => entry(row, col),
            };
        }
    }
    for &row in &s.rows {
        s.lu.rhs.push(-r[row]);
    }
    if !s.lu.solve(d) {
        return false;
    }
    for (u, &(col, kind)) in s.cols.iter().enumerate() {
        let x = s.lu.rhs[u];
        lambda[col] = x;
        if let Guess::Slide(dir) = kind {
            let mu = contacts[col / 3].friction;
            lambda[col + 1] = mu * x * dir[0];
            lambda[col + 2] = mu * x * dir[1];
        }
    }
    lambda.iter().all(|l| l.is_finite())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The modes' number tells every pattern of up to 32 contacts apart, and ignores the
    /// slip directions (a turned direction is not a change of modes).
    #[test]
    fn the_modes_number_tells_patterns_apart_but_not_directions() {
        let (o, s, d) = (Guess::Open, Guess::Stick, Guess::Slide([1.0, 0.0]));
        let patterns = [
            [s, s, s],
            [d, d, d],
            [s, o, s],
            [o, s, s],
            [s, s, o],
            [d, s, s],
        ];
        for (i, a) in patterns.iter().enumerate() {
            for b in &patterns[i + 1..] {
                assert_ne!(modes_hash(a), modes_hash(b), "{a:?} and {b:?}");
            }
        }
        let turned = [Guess::Slide([0.0, 1.0]), d, d];
        assert_eq!(modes_hash(&turned), modes_hash(&[d, d, d]));
        let long: Vec<Guess> = (0..32).map(|k| if k == 31 { o } else { s }).collect();
        let other: Vec<Guess> = (0..32).map(|k| if k == 0 { o } else { s }).collect();
        assert_ne!(modes_hash(&long), modes_hash(&other));
    }

    /// One contact with N = I (1/kg), closing at 1 m/s and slipping at 2 m/s along t1, mu 0.5:
    /// the solution slides with lambda = (1, -0.5, 0) N s. A slide guess whose direction is
    /// off is refused for the turn alone (`turned_only`: its impulses are within the turn of
    /// the solution); a stick guess is refused because its friction leaves the cone, a mode
    /// that changed, and is not; the right guess is accepted and is not refused at all.
    #[test]
    fn only_a_guess_refused_for_a_turned_direction_alone_is_turned_only() {
        let n_mat = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let r = [-1.0, 2.0, 0.0];
        let contacts = [Contact {
            pair: 0,
            body_a: 1,
            body_b: 0,
            point: glam::DVec3::ZERO,
            normal: glam::DVec3::Z,
            tangents: [glam::DVec3::X, glam::DVec3::Y],
            gap: 0.0,
            feature: 0,
            friction: 0.5,
            restitution: 0.0,
        }];
        let run = |guess: Guess| {
            let mut scratch = FastPathScratch::default();
            scratch.reserve(1);
            scratch.guess.push(guess);
            let mut lambda = [0.0; 3];
            let res = solve(&n_mat, &r, &contacts, 0.0, 1, &mut scratch, &mut lambda);
            (res, lambda)
        };
        let (turned, _) = run(Guess::Slide([-0.8, -0.6]));
        assert_eq!(turned.refusal, Some(Refusal::SlideTurned));
        assert!(turned.turned_only);
        let (stick, _) = run(Guess::Stick);
        assert_eq!(stick.refusal, Some(Refusal::StickSlides));
        assert!(!stick.turned_only);
        let (right, lambda) = run(Guess::Slide([-1.0, 0.0]));
        assert!(right.accepted && !right.turned_only);
        assert_eq!(lambda, [1.0, -0.5, 0.0]);
    }
}
