//! Semismooth Newton on the Alart-Curnier function: exact Coulomb friction from a warm start,
//! on the same small dense system as the fast path, when the fast path's guess of the active
//! set was wrong (a slip direction that turned, a contact that opens or closes).
//!
//! With W = N + R and w = W lambda + r (the contact velocity after the impulse, gap term
//! included), per contact with rho = 1 / W_nn:
//!     a   = lambda_n - rho w_n,             F_n = lambda_n - max(0, a)
//!     z   = lambda_t - rho w_t,             F_t = lambda_t - P_B(mu max(0, a)) (z)
//! P_B(b) the projection on the disc of radius b (Alart & Curnier 1991). F(lambda) = 0 exactly
//! when 0 <= lambda_n _|_ w_n >= 0, ||lambda_t|| <= mu lambda_n, w_t = 0 while
//! ||lambda_t|| < mu lambda_n and w_t = -gamma lambda_t (gamma >= 0) at the cone's edge: the
//! lagged-cone QP's fixed point, exact Coulomb. F is piecewise smooth; its generalised
//! Jacobian G (the derivative of the active piece) gives the Newton step G dl = -F, damped by
//! an Armijo line search on 1/2 ||F||^2. Near the solution convergence is quadratic; the step
//! reports its residual and whether it met the tolerance, and the caller checks the result.
//!
//! One exception to "the active piece": a contact whose z lies inside its disc by less than
//! [`SLIDE_BAND`] of the radius takes the slide piece's derivative. Its answer is then usually
//! on the cone's edge (impending slip), and the stick piece, which asks for w_t = 0, throws
//! the iterate across the edge and back. F itself, the line search and the acceptance stay
//! exact, so the answers meet the same tolerance.
//!
//! (N, r, mu, lambda start) => (lambda, converged)

use super::Contact;
use super::dense::DenseLu;

/// Scratch of the Newton iteration, reused from step to step.
#[derive(Default)]
pub(crate) struct NewtonScratch {
    w: Vec<f64>,
    f: Vec<f64>,
    rho: Vec<f64>,
    trial: Vec<f64>,
    trial_w: Vec<f64>,
    trial_f: Vec<f64>,
    /// Row indices of the unknowns of the step (3 per contact kept).
    active: Vec<usize>,
    /// The step dl, on every row (0 on those not kept).
    step: Vec<f64>,
    /// W dl, the change of w along a Newton step.
    w_step: Vec<f64>,
    /// G, kept for the damped step (the LU overwrites its copy).
    g: Vec<f64>,
    lu: DenseLu,
}

impl NewtonScratch {
    /// Grows every buffer for up to `m` contacts.
    pub fn reserve(&mut self, m: usize) {
        let d = 3 * m;
        for v in [
            &mut self.w,
            &mut self.f,
            &mut self.trial,
            &mut self.trial_w,
            &mut self.trial_f,
            &mut self.w_step,
            &mut self.step,
        ] {
            v.reserve(d);
        }
        self.active.reserve(d);
        self.rho.reserve(m);
        self.g.reserve(d * d);
        self.lu.reserve(d);
    }
}

/// The band inside the friction disc, as a fraction of its radius mu max(0, a), in which a
/// contact's Jacobian is the slide piece's (module doc). Measured on the recorded solves, in
/// instructions a solve: 1e-3 cuts icosahedron-rolling's 1/60 s solves by 5.6 % and its 1 ms
/// ones by 6.5 %, seed-icosahedron-manual's and prototype-rolling's at 1/60 s by 2.4 and
/// 3.2 % (one of icosahedron-rolling's 3 369 then goes on to the primal lagged cone). 1e-4
/// cuts them by 3.5, 3.2 and 1.1 %; 1e-2 sends 0.1 % on to the primal lagged cone; 1e-1 costs
/// 22-57 % more. A band that grows with the residual costs more at every width tried. Since
/// the contact points moved to the vertices' feet (session 17) it still cuts the same sets,
/// re-recorded, by 4.2, 6.8 and 0.1 % at 1/60 s and 4.9 % at 1 ms.
const SLIDE_BAND: f64 = 1e-3;

/// The piece of a contact's tangential residual F_t that holds at the iterate.
#[derive(Clone, Copy)]
enum Tangent {
    /// Inside the cone: F_t = rho w_t.
    Stick,
    /// At the cone's edge: F_t = lambda_t - b z / |z|, with u = z / |z| and q = b / |z|
    /// (for the Jacobian, also within [`SLIDE_BAND`] inside it, where q is slightly above 1).
    Slide { u1: f64, u2: f64, q: f64 },
    /// No friction bound (b = 0): F_t = lambda_t.
    Free,
}

/// Outcome of the Newton iteration.
pub(crate) struct NewtonResult {
    /// The residual met the tolerance.
    pub converged: bool,
    /// Newton steps taken.
    pub iterations: u32,
}

/// w = W lambda + r, W = N + R (R = eps diag N).
pub(crate) fn velocity(n_mat: &[f64], r: &[f64], eps: f64, lambda: &[f64], w: &mut Vec<f64>) {
    let dim = r.len();
    w.clear();
    w.extend_from_slice(r);
    for (j, l) in lambda.iter().enumerate() {
        if *l == 0.0 {
            continue;
        }
        let col = &n_mat[j * dim..(j + 1) * dim];
        for (wk, nk) in w.iter_mut().zip(col) {
            *wk += nk * l;
        }
        w[j] += eps * n_mat[j * dim + j] * l;
    }
}

/// One contact's Alart-Curnier F = (F_n, F_t) (N s) at its impulse `l` (N s) and velocity `w`
/// (m/s): a = l_n - rho w_n, z = l_t - rho w_t, F_n = l_n - max(0, a) and
/// F_t = l_t - P_B(mu max(0, a))(z), rho = 1 / W_nn (kg) and mu its friction (module doc).
/// Shared by [`residual`] and the line search's trials, so both evaluate the same F.
#[inline(always)]
fn contact_residual(mu: f64, rho: f64, l: [f64; 3], w: [f64; 3]) -> [f64; 3] {
    let a = l[0] - rho * w[0];
    let fn_ = l[0] - a.max(0.0);
    let (z1, z2) = (l[1] - rho * w[1], l[2] - rho * w[2]);
    let b = mu * a.max(0.0);
    let zn = crate::math::planar_norm(z1, z2);
    let (p1, p2) = if zn <= b {
        (z1, z2)
    } else if zn > 0.0 {
        (b * z1 / zn, b * z2 / zn)
    } else {
        (0.0, 0.0)
    };
    [fn_, l[1] - p1, l[2] - p2]
}

/// F(lambda) given w; returns max_i |F_i| / rho_i, the residual as a velocity (m/s): F_n =
/// rho w_n on an active contact.
pub(crate) fn residual(
    contacts: &[Contact],
    rho: &[f64],
    lambda: &[f64],
    w: &[f64],
    f: &mut Vec<f64>,
) -> f64 {
    f.clear();
    let mut norm = 0.0f64;
    for (i, c) in contacts.iter().enumerate() {
        let k = 3 * i;
        let l = [lambda[k], lambda[k + 1], lambda[k + 2]];
        let fi = contact_residual(c.friction, rho[i], l, [w[k], w[k + 1], w[k + 2]]);
        f.extend_from_slice(&fi);
        norm = norm.max(fi[0].abs().max(fi[1].abs()).max(fi[2].abs()) / rho[i]);
    }
    norm
}

/// Armijo line search along `s.step` on psi = 1/2 ||F||^2 (a descent direction): accepts
/// the first step length 2^-k with psi decreasing by 2e-4 of its slope, updating `lambda`,
/// `s.w`, `s.f` and `norm`. False if none of 12 halvings does. w is linear in lambda, so a
/// trial's w + alpha W dl costs one product W dl for all the trials of a step.
fn line_search(
    n_mat: &[f64],
    contacts: &[Contact],
    eps: f64,
    psi: f64,
    s: &mut NewtonScratch,
    lambda: &mut [f64],
    norm: &mut f64,
) -> bool {
    let dim = lambda.len();
    s.w_step.clear();
    s.w_step.resize(dim, 0.0);
    for (j, dl) in s.step.iter().enumerate() {
        if *dl == 0.0 {
            continue;
        }
        let col = &n_mat[j * dim..(j + 1) * dim];
        for (wk, nk) in s.w_step.iter_mut().zip(col) {
            *wk += nk * dl;
        }
        s.w_step[j] += eps * n_mat[j * dim + j] * dl;
    }
    let mut alpha = 1.0;
    s.trial.resize(dim, 0.0);
    s.trial_w.resize(dim, 0.0);
    s.trial_f.resize(dim, 0.0);
    for _ in 0..12 {
        // The trial point lambda + alpha dl, its w + alpha W dl, F there, its norm and psi,
        // contact by contact in one pass (psi summed in row order, as a sum over F would).
        let (mut trial_norm, mut trial_psi) = (0.0f64, 0.0f64);
        for (i, c) in contacts.iter().enumerate() {
            let k = 3 * i;
            let l = [0, 1, 2].map(|r| lambda[k + r] + alpha * s.step[k + r]);
            let w = [0, 1, 2].map(|r| s.w[k + r] + alpha * s.w_step[k + r]);
            let fi = contact_residual(c.friction, s.rho[i], l, w);
            s.trial[k..k + 3].copy_from_slice(&l);
            s.trial_w[k..k + 3].copy_from_slice(&w);
            s.trial_f[k..k + 3].copy_from_slice(&fi);
            trial_norm = trial_norm.max(fi[0].abs().max(fi[1].abs()).max(fi[2].abs()) / s.rho[i]);
            trial_psi = trial_psi + fi[0] * fi[0] + fi[1] * fi[1] + fi[2] * fi[2];
        }
        if trial_psi <= (1.0 - 2e-4 * alpha) * psi {
            lambda.copy_from_slice(&s.trial);
            std::mem::swap(&mut s.w, &mut s.trial_w);
            std::mem::swap(&mut s.f, &mut s.trial_f);
            *norm = trial_norm;
            return true;
        }
        alpha *= 0.5;
    }
    false
}

/// `step` on all `dim` rows: `x` on the rows of `active`, 0 elsewhere.
fn scatter(active: &[usize], x: &[f64], dim: usize, step: &mut Vec<f64>) {
    step.clear();
    step.resize(dim, 0.0);
    for (&k, v) in active.iter().zip(x) {
        step[k] = *v;
    }
}

/// Newton iteration from `lambda` (in: the start, out: the last iterate), at most
/// `max_iterations` steps, until max_i |F_i| / rho_i <= `tolerance` (m/s: the contact
/// velocities are then within it of the exact Coulomb solution's).
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    eps: f64,
    max_iterations: u32,
    tolerance: f64,
    s: &mut NewtonScratch,
    lambda: &mut [f64],
) -> NewtonResult {
    let dim = r.len();
    let m = contacts.len();
    let entry = |k: usize, j: usize| super::regularised(n_mat, dim, eps, k, j);
    s.rho.clear();
    s.rho
        .extend((0..m).map(|i| 1.0 / entry(3 * i, 3 * i).max(1e-300)));
    velocity(n_mat, r, eps, lambda, &mut s.w);
    let mut norm = residual(contacts, &s.rho, lambda, &s.w, &mut s.f);
    let mut result = NewtonResult {
        converged: norm <= tolerance,
        iterations: 0,
    };
    while !result.converged && result.iterations < max_iterations {
        result.iterations += 1;
        // The unknowns of this step: every contact but those open (a <= 0) without an
        // impulse, whose F is 0 and whose rows of G are the identity's, so that their step is
        // 0 and the rest of the system does not depend on them. (A contact within the margin
        // that stays open, beside an edge or a face that pushes, is the common case.)
        s.active.clear();
        for i in 0..m {
            let k = 3 * i;
            let open = lambda[k] - s.rho[i] * s.w[k] <= 0.0;
            if !(open && lambda[k..k + 3].iter().all(|l| *l == 0.0)) {
                s.active.extend([k, k + 1, k + 2]);
            }
        }
        let da = s.active.len();
        // Generalised Jacobian G (column-major, da x da) and the right-hand side -F. Each
        // contact's mode (its piece of F) is decided once; column u of its three rows then
        // needs W's entries (k.., j), contiguous in N's column j = active[u], with R's
        // diagonal eps N_kk added where j is the row itself (`super::regularised`'s sums).
        s.lu.reset(da);
        for ek in (0..da).step_by(3) {
            let k = s.active[ek];
            let (i, c) = (k / 3, &contacts[k / 3]);
            let rho = s.rho[i];
            let mu = c.friction;
            let a = lambda[k] - rho * s.w[k];
            let (z1, z2) = (
                lambda[k + 1] - rho * s.w[k + 1],
                lambda[k + 2] - rho * s.w[k + 2],
            );
            let b = mu * a.max(0.0);
            let zn = crate::math::planar_norm(z1, z2);
            let tangent = if zn <= (1.0 - SLIDE_BAND) * b && b > 0.0 {
                // Stick: F_t = rho w_t.
                Tangent::Stick
            } else if b > 0.0 {
                // Slide: F_t = lambda_t - b z/|z|.
                Tangent::Slide {
                    u1: z1 / zn,
                    u2: z2 / zn,
                    q: b / zn,
                }
            } else {
                // No friction bound: F_t = lambda_t.
                Tangent::Free
            };
            let reg = [0, 1, 2].map(|r| eps * n_mat[(k + r) * dim + k + r]);
            for (u, &j) in s.active.iter().enumerate() {
                let col = &n_mat[j * dim + k..j * dim + k + 3];
                let w = [0, 1, 2].map(|r| col[r] + if j == k + r { reg[r] } else { 0.0 });
                let e = [0, 1, 2].map(|r| if j == k + r { 1.0 } else { 0.0 });
                let out = &mut s.lu.a[u * da + ek..u * da + ek + 3];
                // Normal row: rho W_n. if a > 0, else the identity row.
                out[0] = if a > 0.0 { rho * w[0] } else { e[0] };
                (out[1], out[2]) = match tangent {
                    Tangent::Stick => (rho * w[1], rho * w[2]),
                    Tangent::Slide { u1, u2, q } => {
                        let dz1 = e[1] - rho * w[1];
                        let dz2 = e[2] - rho * w[2];
                        let db = mu * (e[0] - rho * w[0]);
                        let proj = u1 * dz1 + u2 * dz2;
                        (
                            e[1] - u1 * db - q * (dz1 - u1 * proj),
                            e[2] - u2 * db - q * (dz2 - u2 * proj),
                        )
                    }
                    Tangent::Free => (e[1], e[2]),
                };
            }
        }
        s.lu.rhs.extend(s.active.iter().map(|&k| -s.f[k]));
        s.g.clear();
        s.g.extend_from_slice(&s.lu.a);
        let psi = s.f.iter().map(|x| x * x).sum::<f64>();
        let mut accepted = s.lu.solve(da) && {
            scatter(&s.active, &s.lu.rhs, dim, &mut s.step);
            line_search(n_mat, contacts, eps, psi, s, lambda, &mut norm)
        };
        if !accepted {
            // Near a kink, or with G nearly singular (the contacts of one rigid edge), the
            // Newton direction may not descend: take the Levenberg-Marquardt step
            // (G^T G + tau I) d = -G^T F instead, which always does for small enough steps.
            let g = &s.g;
            let trace: f64 = (0..da)
                .map(|j| (0..da).map(|k| g[j * da + k].powi(2)).sum::<f64>())
                .sum();
            let tau = 1e-6 * trace / da as f64;
            s.lu.reset(da);
            for j in 0..da {
                for i in 0..da {
                    let gtg: f64 = (0..da).map(|k| g[i * da + k] * g[j * da + k]).sum();
                    s.lu.a[j * da + i] = gtg + if i == j { tau } else { 0.0 };
                }
            }
            for i in 0..da {
                let gtf: f64 = (0..da).map(|k| g[i * da + k] * s.f[s.active[k]]).sum();
                s.lu.rhs.push(-gtf);
            }
            accepted = s.lu.solve(da) && {
                scatter(&s.active, &s.lu.rhs, dim, &mut s.step);
                line_search(n_mat, contacts, eps, psi, s, lambda, &mut norm)
            };
        }
        if !accepted {
            break;
        }
        result.converged = norm <= tolerance;
    }
    result
}
