//! Semismooth Newton in the range of the Delassus operator: exact Coulomb friction solved in
//! the bodies' velocities, for the contacts of a rigid edge or face, where Newton on the
//! impulses stalls (their slips are coupled by the body's rotation, and N is singular but for
//! R: docs/performance.md, session 12).
//!
//! The formulation is the primal solver's ([`super::primal`]): N = A A^T (A: 3m x k, k the
//! rank, at most 6 a moving body, below the 3m rows of an edge or a face), u = A^T lambda the
//! bodies' velocity change M^1/2 dv, y = A u + r the contact velocity without the compliance
//! R = eps diag N, and each contact's impulse the R-weighted projection
//! lambda_i(y) = P_b(-R^-1 y_i) on the cone of bound b. The lagged cone fixes b and solves a
//! convex QP; exact Coulomb takes b = mu lambda_n(y) = mu max(0, -y_n / R_n), the contact's own
//! normal impulse, and solves the k equations
//!     grad(u) = u - A^T lambda(A u + r) = 0
//! in one Newton iteration. Its generalised Jacobian is the primal Hessian I + A^T G A plus,
//! for each slide, the bound's coupling d lambda_t / d(-y_n) = (lambda_t / b) mu / R_n in G's
//! normal column (exact when R_t1 = R_t2; R's 1e-7 anisotropy only moves the rate). That
//! makes G non-symmetric: when the direction does not descend on the frozen bounds' convex
//! potential f_b, the frozen bounds' own direction (H >= I) is taken. A full step is kept when
//! it halves the velocity error |A grad|_inf (the quadratic phase, where f_b's minimum, blind to
//! the moving bounds, would hold a slide to linear convergence); else the exact line search on
//! f_b, which lands across the stiff kinks where a contact closes or starts to slide instead of
//! stopping short of them.
//!
//! The answer is audited as a solve in the impulses is: the Alart-Curnier residual of
//! lambda on N + R ([`super::kkt`]) against the same tolerance.
//!
//! (N, r, mu, eps, lambda start) => (lambda, converged)

use super::Contact;
use super::kkt::{self, AuditScratch};
use super::primal::PrimalScratch;

/// A full Newton step is kept when it cuts the velocity error by at least this factor.
const FULL_STEP_GAIN: f64 = 0.5;

/// Scratch of the factored iteration, reused from step to step.
#[derive(Default)]
pub(crate) struct FactoredScratch {
    /// The exact Coulomb bounds mu lambda_n of the iterate (N s).
    bounds: Vec<f64>,
    /// The bounds at the full step's end.
    trial_bounds: Vec<f64>,
    /// Per contact, the bound's coupling (lambda_t / b) mu / R_n in G (0 unless sliding).
    coupling: Vec<[f64; 2]>,
    /// u, y and grad at the step's start.
    u: Vec<f64>,
    y: Vec<f64>,
    grad: Vec<f64>,
    audit: AuditScratch,
}

impl FactoredScratch {
    /// Grows every buffer for up to `m` contacts.
    pub fn reserve(&mut self, m: usize) {
        self.bounds.reserve(m);
        self.trial_bounds.reserve(m);
        self.coupling.reserve(m);
        self.u.reserve(3 * m);
        self.y.reserve(3 * m);
        self.grad.reserve(3 * m);
        self.audit.reserve(m);
    }
}

/// Outcome of the factored iteration.
pub(crate) struct FactoredResult {
    /// The audited residual met the tolerance; `lambda` holds the answer.
    pub converged: bool,
    /// Newton steps taken.
    pub iterations: u32,
}

/// The exact Coulomb bounds b_i = mu_i max(0, -y_n / R_n) at the primal's u (y computed).
fn coulomb_bounds(p: &mut PrimalScratch, contacts: &[Contact], bounds: &mut Vec<f64>) {
    p.contact_velocity();
    bounds.clear();
    bounds.extend(
        contacts
            .iter()
            .enumerate()
            .map(|(i, c)| c.friction * (-p.y[3 * i] / p.reg[3 * i]).max(0.0)),
    );
}

/// The factored Newton iteration from `lambda` (in: the start, inside the cones; out: the
/// answer when converged, else unchanged), at most `max_iterations` steps, accepted by the
/// audit at `tolerance` (m/s). Does nothing when N has full rank (Newton on the impulses is
/// then as well posed).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    eps: f64,
    max_iterations: u32,
    tolerance: f64,
    s: &mut FactoredScratch,
    p: &mut PrimalScratch,
    lambda: &mut [f64],
) -> FactoredResult {
    let dim = r.len();
    let mut result = FactoredResult {
        converged: false,
        iterations: 0,
    };
    p.prepare(n_mat, r, eps, lambda);
    if p.rank() >= dim {
        return result;
    }
    let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
    // The velocity error at u, once p holds u's evaluation (its bounds in `s.bounds`).
    let mut evaluated = None;
    loop {
        let error = match evaluated.take() {
            Some(error) => error,
            None => {
                coulomb_bounds(p, contacts, &mut s.bounds);
                p.evaluate(&s.bounds, true)
            }
        };
        if !error.is_finite() {
            return result;
        }
        if error <= tolerance
            && kkt::relative_residual(n_mat, r, contacts, eps, &p.lam, &mut s.audit) * v_scale
                <= tolerance
        {
            lambda.copy_from_slice(&p.lam);
            result.converged = true;
            return result;
        }
        if result.iterations >= max_iterations {
            return result;
        }
        result.iterations += 1;
        s.coupling.clear();
        s.coupling.extend(contacts.iter().enumerate().map(|(i, c)| {
            let (b, l) = (s.bounds[i], &p.lam[3 * i..3 * i + 3]);
            let lt = crate::math::planar_norm(l[1], l[2]);
            if b > 0.0 && lt >= b * (1.0 - 1e-12) {
                let q = c.friction / (b * p.reg[3 * i]);
                [q * l[1], q * l[2]]
            } else {
                [0.0; 2]
            }
        }));
        if !p.direction(Some(&s.coupling)) {
            return result;
        }
        if p.direction_slope() >= 0.0 && !p.direction(None) {
            return result;
        }
        // The full step first; if it does not cut the error enough, the line search from
        // the iterate, whose y and grad are put back.
        s.u.clear();
        s.u.extend_from_slice(&p.u);
        s.y.clear();
        s.y.extend_from_slice(&p.y);
        s.grad.clear();
        s.grad.extend_from_slice(&p.grad);
        p.move_along(1.0);
        coulomb_bounds(p, contacts, &mut s.trial_bounds);
        let trial = p.evaluate(&s.trial_bounds, true);
        if trial <= FULL_STEP_GAIN * error {
            // Kept: its evaluation is the next iteration's.
            std::mem::swap(&mut s.bounds, &mut s.trial_bounds);
            evaluated = Some(trial);
            continue;
        }
        p.u.copy_from_slice(&s.u);
        p.y.copy_from_slice(&s.y);
        p.grad.copy_from_slice(&s.grad);
        let alpha = p.line_search(&s.bounds);
        p.move_along(alpha);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::{ContactParams, ImpulseProblem, ImpulseSolver, assemble};
    use glam::{DMat3, DVec3};

    const EPS: f64 = 1e-7;

    /// The contacts at `points` (m, from the centre of mass, on the ground z = points' z) of a
    /// body of 1.3 kg and inertia diag(0.02, 0.025, 0.03) kg m^2 moving at (v, w): N and r
    /// as a step assembles them.
    fn problem(points: &[DVec3], v: DVec3, w: DVec3, mu: f64) -> ImpulseProblem {
        let contacts: Vec<Contact> = points
            .iter()
            .enumerate()
            .map(|(i, p)| Contact {
                pair: 0,
                body_a: 1,
                body_b: 0,
                point: *p,
                normal: DVec3::Z,
                tangents: [DVec3::X, DVec3::Y],
                gap: 0.0,
                feature: i as u64,
                friction: mu,
                restitution: 0.0,
            })
            .collect();
        let inv_inertia = DMat3::from_diagonal(DVec3::new(1.0 / 0.02, 1.0 / 0.025, 1.0 / 0.03));
        let (mut rows, mut n_mat, mut r, mut un) = (vec![], vec![], vec![], vec![]);
        assemble::assemble(
            &contacts,
            &[DVec3::ZERO, DVec3::ZERO],
            &[0.0, 1.0 / 1.3],
            &[DMat3::ZERO, inv_inertia],
            &[DVec3::ZERO, v],
            &[DVec3::ZERO, w],
            1e-3,
            1e-3,
            &ContactParams::default(),
            &mut rows,
            &mut n_mat,
            &mut r,
            &mut un,
        );
        ImpulseProblem {
            delassus: n_mat,
            free_velocity: r,
            contacts,
        }
    }

    /// The factored iteration from `start`, allowed 100 steps (the dispatch allows
    /// 20 of `solve.rs`, a cost bound after which the lagged cone takes over):
    /// (converged, iterations, lambda).
    fn factored(problem: &ImpulseProblem, start: &[f64]) -> (bool, u32, Vec<f64>) {
        let r = &problem.free_velocity;
        let tolerance = 1e-6 * r.iter().fold(0.0f64, |a, b| a.max(b.abs())) + 1e-12;
        let mut lambda = start.to_vec();
        let res = solve(
            &problem.delassus,
            r,
            &problem.contacts,
            EPS,
            100,
            tolerance,
            &mut FactoredScratch::default(),
            &mut PrimalScratch::default(),
            &mut lambda,
        );
        (res.converged, res.iterations, lambda)
    }

    /// Newton on the impulses' iterate after `steps` steps from no impulse, scaled into the
    /// cones: the kind of start the dispatch gives the factored iteration when Newton stalls.
    fn newton_iterate(problem: &ImpulseProblem, steps: u32) -> Vec<f64> {
        let r = &problem.free_velocity;
        let mut lambda = vec![0.0; r.len()];
        crate::contact::newton::solve(
            &problem.delassus,
            r,
            &problem.contacts,
            EPS,
            steps,
            0.0,
            &mut crate::contact::newton::NewtonScratch::default(),
            &mut lambda,
        );
        for (l, c) in lambda.chunks_mut(3).zip(&problem.contacts) {
            l[0] = l[0].max(0.0);
            let lt = crate::math::planar_norm(l[1], l[2]);
            if lt > c.friction * l[0] {
                let f = c.friction * l[0] / lt;
                l[1] *= f;
                l[2] *= f;
            }
        }
        lambda
    }

    /// An edge (rank 5 of 6 rows), a triangular face (6 of 9) and a square one (6 of 12), in
    /// 40 motions each (pressing, sliding, spinning, tipping, lifting) at two frictions, from
    /// Newton's iterate after 3 steps: the iteration converges (measured: in 0-18 steps but
    /// one case of 60, a slow slide of a face at mu = 0.8), its answer's Alart-Curnier
    /// residual is within the tolerance (it is 0 only at Coulomb's answer), and on the edge
    /// and the triangle its contact velocities are those of clarabel's lagged-cone fixed
    /// point, an independent solver, to 1e-5 |r|.
    #[test]
    fn the_contacts_of_an_edge_or_a_face_meet_coulombs_law_in_the_range_of_n() {
        let shapes: [&[DVec3]; 3] = [
            &[DVec3::new(0.2, 0.1, -0.15), DVec3::new(-0.2, 0.1, -0.15)],
            &[
                DVec3::new(0.2, 0.0, -0.15),
                DVec3::new(-0.1, 0.17, -0.15),
                DVec3::new(-0.1, -0.17, -0.15),
            ],
            &[
                DVec3::new(0.1, 0.1, -0.1),
                DVec3::new(-0.1, 0.1, -0.1),
                DVec3::new(-0.1, -0.1, -0.1),
                DVec3::new(0.1, -0.1, -0.1),
            ],
        ];
        let clarabel_only = ContactParams {
            fast_path: false,
            newton: false,
            primal: false,
            ..ContactParams::default()
        };
        let mut audit = AuditScratch::default();
        for points in shapes {
            for mu in [0.3, 0.8] {
                for k in 0..40 {
                    let a = k as f64 * 0.61;
                    let v = DVec3::new(
                        1.2 * a.cos(),
                        0.8 * (1.7 * a).sin(),
                        -0.2 - 0.3 * (0.9 * a).cos().abs(),
                    );
                    let w = DVec3::new(
                        2.0 * (1.3 * a).sin(),
                        1.5 * (0.7 * a).cos(),
                        5.0 * (0.4 * a).sin(),
                    );
                    let p = problem(points, v, w, mu);
                    let dim = p.free_velocity.len();
                    let start = newton_iterate(&p, 3);
                    let (converged, iterations, lambda) = factored(&p, &start);
                    let case = format!("{} contacts, mu {mu}, case {k}", points.len());
                    assert!(converged, "{case}: not converged in {iterations} steps");
                    let residual = kkt::relative_residual(
                        &p.delassus,
                        &p.free_velocity,
                        &p.contacts,
                        EPS,
                        &lambda,
                        &mut audit,
                    );
                    assert!(residual <= 1e-6, "{case}: residual {residual:e}");
                    let mut solver = ImpulseSolver::new();
                    solver.solve(&p, &clarabel_only, &[]).expect("clarabel");
                    let lc = solver.impulses();
                    if points.len() > 3 {
                        // Four contacts on a face are statically indeterminate: exact Coulomb
                        // then has more than one answer within the tolerance (measured: both
                        // this one and clarabel's meet it to 1e-6 |r| while their velocities
                        // differ by 2e-4 |r|), so only the residual speaks for it.
                        continue;
                    }
                    let v_scale = p.free_velocity.iter().fold(0.0f64, |a, b| a.max(b.abs()));
                    for row in 0..dim {
                        let dw: f64 = (0..dim)
                            .map(|j| p.delassus[j * dim + row] * (lambda[j] - lc[j]))
                            .sum();
                        assert!(
                            dw.abs() <= 1e-5 * v_scale,
                            "{case}: row {row}'s velocity differs from clarabel's by {dw:e}"
                        );
                    }
                }
            }
        }
    }

    /// A square face level with the centre of mass, sliding into the ground at v = (vx, vy,
    /// -vz) faster than the friction can stop (|v_t| > mu vz): Coulomb's law in closed form.
    /// The four equal contacts stop the approach, lambda_n = m vz / (1 + eps) in all, and
    /// slide against v_t with mu lambda_n: no torque, since the face is symmetric about the
    /// centre of mass and level with it.
    #[test]
    fn a_sliding_face_takes_coulombs_closed_form_impulse() {
        let points = [
            DVec3::new(0.1, 0.1, 0.0),
            DVec3::new(-0.1, 0.1, 0.0),
            DVec3::new(-0.1, -0.1, 0.0),
            DVec3::new(0.1, -0.1, 0.0),
        ];
        let (m, mu) = (1.3, 0.4);
        for v in [DVec3::new(1.0, 0.5, -0.3), DVec3::new(-0.2, 2.0, -1.1)] {
            let p = problem(&points, v, DVec3::ZERO, mu);
            let (converged, _, lambda) = factored(&p, &[0.0; 12]);
            assert!(converged);
            let total = |axis: usize| (0..4).map(|i| lambda[3 * i + axis]).sum::<f64>();
            // The normal impulse of the regularised law: (N + R) lambda = -r on the normal
            // rows; here N_nn = 4 / m summed and R = eps diag N, so m vz / (1 + eps).
            let ln = m * -v.z / (1.0 + EPS);
            assert!((total(0) - ln).abs() <= 1e-7 * ln, "{} vs {ln}", total(0));
            let vt = DVec3::new(v.x, v.y, 0.0);
            let ft = -vt.normalize() * mu * total(0);
            for (axis, want) in [(1, ft.x), (2, ft.y)] {
                assert!(
                    (total(axis) - want).abs() <= 1e-6 * ln,
                    "axis {axis}: {} vs {want}",
                    total(axis)
                );
            }
        }
    }

    /// One contact's N (3 x 3) has full rank: the iteration leaves it to Newton on the
    /// impulses, doing nothing.
    #[test]
    fn a_problem_of_full_rank_is_left_to_newton_on_the_impulses() {
        let p = problem(
            &[DVec3::new(0.1, 0.0, -0.1)],
            DVec3::new(0.3, 0.0, -0.5),
            DVec3::ZERO,
            0.5,
        );
        let start = [0.1, 0.02, 0.0];
        let (converged, iterations, lambda) = factored(&p, &start);
        assert!(!converged);
        assert_eq!(iterations, 0);
        assert_eq!(lambda, start);
    }
}
