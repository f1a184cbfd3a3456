//! The lagged-cone QP solved in its primal (velocity) form by Newton's method: globally
//! convergent, a handful of small dense solves, for the steps where the fast path's active-set
//! guess, the Alart-Curnier Newton iteration and its factored form ([`super::factored`], which
//! uses this formulation with each bound its own contact's) all fail.
//!
//! With N = A A^T (a pivoted Cholesky factor, A is 3m x k, k = rank N <= 3m) and R = eps diag N,
//! the dual QP of one lagged-cone iteration,
//!     min_lambda 1/2 lambda^T (N + R) lambda + r^T lambda,  lambda_i in C_i = {lambda_n >= 0,
//!     ||lambda_t|| <= b_i},
//! is the Lagrange dual of the unconstrained, strongly convex, C^1 problem in u (u = M^1/2
//! (v - v*) projected on the contacts' range, so 1/2 |u|^2 is the kinetic energy of the impulse):
//!     min_u f(u) = 1/2 |u|^2 + sum_i l_i(y_i),   y = A u + r,
//!     l_i(y) = max_{lambda in C_i} (-lambda^T y - 1/2 lambda^T R_i lambda),
//! whose maximiser lambda_i(y) = P_i(-R_i^-1 y) is the R_i-weighted projection on C_i
//! (analytic for the normal, a one-dimensional secular equation for the tangent disc). At the
//! minimiser u = A^T lambda(u), so w = (N + R) lambda + r = y + R lambda: every iterate is
//! complementary and inside its cones by construction, and only u = A^T lambda is left to
//! meet. grad f = u - A^T lambda, Hessian H = I + A^T G A with G = d lambda / d(-y) >= 0 (block
//! diagonal): H >= I, so the Newton step always descends, and an exact line search on the
//! convex f (a root of its monotone slope) makes the iteration globally convergent. (The
//! construction is that of Castro et al., "An unconstrained convex formulation of compliant
//! contact", 2022, applied here to the lagged cone's QP with a fixed friction bound.)
//!
//! (N, r, mu, bounds) => (lambda, iterations)

use super::dense::DenseLu;
use super::lagged::BoundedQp;

/// Pivots of N below this fraction of its largest diagonal end the factorisation: the rest of
/// N (round-off of a rank-deficient matrix) is below R = eps diag N by five orders.
const RANK_TOLERANCE: f64 = 1e-12;

/// Most Newton steps per QP.
const MAX_NEWTON: u32 = 50;

/// Newton stops when the velocity error |A grad f|_inf (m/s) is below this fraction of the
/// largest free contact velocity: two orders below the lagged-cone tolerance on impulses, one
/// above the round-off floor (y carries 1e-16 |r|, amplified by 1/eps_R = 1e7 in lambda).
const VELOCITY_TOLERANCE: f64 = 1e-8;

/// The line search stops where f's slope has fallen to this fraction of its start: a strong
/// Wolfe condition, enough for Newton's global convergence on a convex f without the cost of
/// an exact minimiser.
const LINE_SEARCH_SLOPE: f64 = 0.1;

/// Scratch of the primal solve, reused from step to step.
#[derive(Default)]
pub(crate) struct PrimalScratch {
    /// A, column-major, dim x k (N = A A^T up to RANK_TOLERANCE).
    a: Vec<f64>,
    k: usize,
    dim: usize,
    /// Working copy of N during the factorisation.
    work: Vec<f64>,
    taken: Vec<bool>,
    /// R = eps diag N, per row.
    pub(crate) reg: Vec<f64>,
    r: Vec<f64>,
    pub(crate) u: Vec<f64>,
    pub(crate) y: Vec<f64>,
    pub(crate) lam: Vec<f64>,
    pub(crate) grad: Vec<f64>,
    /// A grad (the stopping test), then A d (the line search).
    ad: Vec<f64>,
    /// y at the line search's start, and at its trial point.
    y0: Vec<f64>,
    y_trial: Vec<f64>,
    /// Per contact, the 3x3 block of G (row-major).
    g: Vec<[f64; 9]>,
    /// The dense Newton system (H, -grad).
    lu: DenseLu,
    /// Whether u holds the previous QP's minimiser (a warm start).
    warm: bool,
    /// Largest |r|, m/s.
    v_scale: f64,
}

impl PrimalScratch {
    /// Grows every buffer for up to `m` contacts.
    pub(crate) fn reserve(&mut self, m: usize) {
        let d = 3 * m;
        self.a.reserve(d * d);
        self.work.reserve(d * d);
        for v in [
            &mut self.reg,
            &mut self.r,
            &mut self.u,
            &mut self.y,
            &mut self.lam,
            &mut self.grad,
            &mut self.ad,
            &mut self.y0,
            &mut self.y_trial,
        ] {
            v.reserve(d);
        }
        self.taken.reserve(d);
        self.g.reserve(m);
        self.lu.reserve(d);
    }

    /// Factors N = A A^T (pivoted outer-product Cholesky), sets R and r, and starts u from the
    /// impulses `lambda` (u = A^T lambda, the velocity change they cause).
    pub(crate) fn prepare(&mut self, n_mat: &[f64], r: &[f64], eps: f64, lambda: &[f64]) {
        let dim = r.len();
        self.dim = dim;
        self.work.clear();
        self.work.extend_from_slice(n_mat);
        self.taken.clear();
        self.taken.resize(dim, false);
        self.a.clear();
        self.k = 0;
        let max_diag = (0..dim).fold(0.0f64, |a, i| a.max(n_mat[i * dim + i]));
        for _ in 0..dim {
            let Some(p) = (0..dim)
                .filter(|&i| !self.taken[i])
                .max_by(|&i, &j| self.work[i * dim + i].total_cmp(&self.work[j * dim + j]))
            else {
                break;
            };
            let pivot = self.work[p * dim + p];
            if pivot.is_nan() || pivot <= RANK_TOLERANCE * max_diag {
                break;
            }
            self.taken[p] = true;
            let s = pivot.sqrt();
            let col = self.a.len();
            self.a.extend((0..dim).map(|i| self.work[p * dim + i] / s));
            for j in 0..dim {
                let lj = self.a[col + j];
                if lj == 0.0 {
                    continue;
                }
                for i in 0..dim {
                    self.work[j * dim + i] -= self.a[col + i] * lj;
                }
            }
            self.k += 1;
        }
        self.reg.clear();
        self.reg
            .extend((0..dim).map(|i| (eps * n_mat[i * dim + i]).max(1e-300)));
        self.r.clear();
        self.r.extend_from_slice(r);
        self.v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
        self.u.clear();
        self.u.extend((0..self.k).map(|c| {
            (0..dim)
                .map(|i| self.a[c * dim + i] * lambda[i])
                .sum::<f64>()
        }));
        self.warm = true;
    }

    /// lambda(u) and grad f = u - A^T lambda at the current u (y from `contact_velocity`);
    /// with `hessian`, also G's blocks. Returns the velocity error |A grad|_inf.
    pub(crate) fn evaluate(&mut self, bounds: &[f64], hessian: bool) -> f64 {
        let s = self;
        let dim = s.dim;
        s.contact_velocity();
        s.lam.clear();
        s.lam.resize(dim, 0.0);
        s.g.clear();
        for (i, &b) in bounds.iter().enumerate() {
            let rows = 3 * i..3 * i + 3;
            if hessian {
                let mut g = [0.0; 9];
                project(
                    &s.y[rows.clone()],
                    &s.reg[rows.clone()],
                    b,
                    &mut s.lam[rows],
                    Some(&mut g),
                );
                s.g.push(g);
            } else {
                project(
                    &s.y[rows.clone()],
                    &s.reg[rows.clone()],
                    b,
                    &mut s.lam[rows],
                    None,
                );
            }
        }
        s.grad.clear();
        for c in 0..s.k {
            let col = &s.a[c * dim..(c + 1) * dim];
            let atl: f64 = col.iter().zip(&s.lam).map(|(a, l)| a * l).sum();
            s.grad.push(s.u[c] - atl);
        }
        s.ad.clear();
        s.ad.resize(dim, 0.0);
        for (c, gc) in s.grad.iter().enumerate() {
            for (adi, ai) in s.ad.iter_mut().zip(&s.a[c * dim..(c + 1) * dim]) {
                *adi += ai * gc;
            }
        }
        s.ad.iter().fold(0.0f64, |a, b| a.max(b.abs()))
    }

    /// k = rank N, the columns of A.
    pub(crate) fn rank(&self) -> usize {
        self.k
    }

    /// d . grad, the slope of f along the direction in `lu.rhs`.
    pub(crate) fn direction_slope(&self) -> f64 {
        self.lu.rhs.iter().zip(&self.grad).map(|(a, b)| a * b).sum()
    }

    /// u += alpha d, d the direction in `lu.rhs`.
    pub(crate) fn move_along(&mut self, alpha: f64) {
        for (uc, dc) in self.u.iter_mut().zip(&self.lu.rhs) {
            *uc += alpha * dc;
        }
    }

    /// The Newton direction of f at the last [`PrimalScratch::evaluate`] (with its blocks):
    /// H d = -grad with H = I + sum_i A_i^T G_i A_i, d into `lu.rhs`. `coupling`, per
    /// contact, adds (c_1, c_2) to G's column of the normal (the exact Coulomb bound's
    /// d lambda_t / d(-y_n), [`super::factored`]). False if H is singular.
    pub(crate) fn direction(&mut self, coupling: Option<&[[f64; 2]]>) -> bool {
        let (dim, k) = (self.dim, self.k);
        let s = self;
        s.lu.reset(k);
        for c in 0..k {
            s.lu.a[c * k + c] = 1.0;
        }
        for (i, g) in s.g.iter().enumerate() {
            let mut g = *g;
            if let Some(c) = coupling {
                g[3] += c[i][0];
                g[6] += c[i][1];
            }
            if g.iter().all(|x| *x == 0.0) {
                continue;
            }
            for p in 0..k {
                let ap = &s.a[p * dim + 3 * i..p * dim + 3 * i + 3];
                // G A_i column p.
                let ga = [
                    g[0] * ap[0] + g[1] * ap[1] + g[2] * ap[2],
                    g[3] * ap[0] + g[4] * ap[1] + g[5] * ap[2],
                    g[6] * ap[0] + g[7] * ap[1] + g[8] * ap[2],
                ];
                for q in 0..k {
                    let aq = &s.a[q * dim + 3 * i..q * dim + 3 * i + 3];
                    s.lu.a[p * k + q] += aq[0] * ga[0] + aq[1] * ga[1] + aq[2] * ga[2];
                }
            }
        }
        s.lu.rhs.extend(s.grad.iter().map(|g| -g));
        s.lu.solve(k)
    }

    /// The exact line search along the direction in `lu.rhs` from the last evaluation, with
    /// the friction bounds `bounds`: f is convex and C^1, its slope along d is monotone; the
    /// step is the root of the slope in (0, 1], or 1 if f still falls there. Returns it (u is
    /// not moved).
    pub(crate) fn line_search(&mut self, bounds: &[f64]) -> f64 {
        let dim = self.dim;
        let s = self;
        let d = &s.lu.rhs;
        s.y0.clear();
        s.y0.extend_from_slice(&s.y);
        s.ad.clear();
        s.ad.resize(dim, 0.0);
        for (c, dc) in d.iter().enumerate() {
            for (adi, ai) in s.ad.iter_mut().zip(&s.a[c * dim..(c + 1) * dim]) {
                *adi += ai * dc;
            }
        }
        let du: f64 = d.iter().zip(&s.u).map(|(a, b)| a * b).sum();
        let dd: f64 = d.iter().map(|a| a * a).sum();
        let slope0: f64 = d.iter().zip(&s.grad).map(|(a, b)| a * b).sum();
        let (reg, y0, ad) = (&s.reg, &s.y0, &s.ad);
        let mut slope_at = |alpha: f64| {
            PrimalQp::slope(
                bounds,
                reg,
                y0,
                ad,
                du,
                dd,
                alpha,
                &mut s.y_trial,
                &mut s.lam,
            )
        };
        let mut alpha = 1.0;
        let mut hi_slope = slope_at(1.0);
        if slope0 < 0.0 && hi_slope > 0.0 {
            // Illinois regula falsi on [0, 1].
            let (mut lo, mut hi, mut lo_slope) = (0.0f64, 1.0f64, slope0);
            let mut side = 0i8;
            for _ in 0..40 {
                alpha = (lo * hi_slope - hi * lo_slope) / (hi_slope - lo_slope);
                if !(alpha > lo && alpha < hi) {
                    alpha = 0.5 * (lo + hi);
                }
                let sl = slope_at(alpha);
                if sl.abs() <= LINE_SEARCH_SLOPE * slope0.abs() || hi - lo <= 1e-14 {
                    break;
                }
                if sl < 0.0 {
                    lo = alpha;
                    lo_slope = sl;
                    if side == -1 {
                        hi_slope *= 0.5;
                    }
                    side = -1;
                } else {
                    hi = alpha;
                    hi_slope = sl;
                    if side == 1 {
                        lo_slope *= 0.5;
                    }
                    side = 1;
                }
            }
        }
        alpha
    }

    /// y = A u + r.
    pub(crate) fn contact_velocity(&mut self) {
        let dim = self.dim;
        self.y.clear();
        self.y.extend_from_slice(&self.r);
        for (c, uc) in self.u.iter().enumerate() {
            for (yi, ai) in self.y.iter_mut().zip(&self.a[c * dim..(c + 1) * dim]) {
                *yi += ai * uc;
            }
        }
    }
}

/// lambda_i(y) for one contact: the R-weighted projection of z = -R^-1 y on C_i, written to
/// `lam`; with `g`, also G = d lambda / d(-y) (3x3, row-major).
fn project(y: &[f64], reg: &[f64], bound: f64, lam: &mut [f64], g: Option<&mut [f64; 9]>) {
    let zn = -y[0] / reg[0];
    lam[0] = zn.max(0.0);
    let (z1, z2) = (-y[1] / reg[1], -y[2] / reg[2]);
    let mut block = [0.0; 9];
    if zn > 0.0 {
        block[0] = 1.0 / reg[0];
    }
    if bound <= 0.0 {
        lam[1] = 0.0;
        lam[2] = 0.0;
    } else if z1 * z1 + z2 * z2 <= bound * bound {
        lam[1] = z1;
        lam[2] = z2;
        block[4] = 1.0 / reg[1];
        block[8] = 1.0 / reg[2];
    } else {
        // x_j(nu) = R_j z_j / (R_j + nu), nu >= 0 with |x(nu)| = b: Newton on the nearly
        // linear psi(nu) = 1/|x(nu)| - 1/b (Hebden / More-Sorensen), increasing and concave,
        // so the iterates rise monotonically to the root; exact in one step when R_1 = R_2.
        let (r1, r2) = (reg[1], reg[2]);
        let mut nu = 0.0f64;
        let (mut x1, mut x2) = (z1, z2);
        for _ in 0..30 {
            x1 = r1 * z1 / (r1 + nu);
            x2 = r2 * z2 / (r2 + nu);
            let sq = x1 * x1 + x2 * x2;
            let norm = sq.sqrt();
            if (norm - bound).abs() <= 1e-14 * bound {
                break;
            }
            let psi = 1.0 / norm - 1.0 / bound;
            let slope = (x1 * x1 / (r1 + nu) + x2 * x2 / (r2 + nu)) / (sq * norm);
            nu = (nu - psi / slope).max(0.0);
        }
        // Rescale onto the circle: the remaining error is a rounding of nu.
        let f = bound / (x1 * x1 + x2 * x2).sqrt();
        x1 *= f;
        x2 *= f;
        lam[1] = x1;
        lam[2] = x2;
        // dx = diag(R D) dz - a (R a)^T dz / s, D_j = 1/(R_j + nu), a_j = x_j D_j,
        // s = sum x_j a_j; with dz = -R^-1 dy, d lambda / d(-y) = diag(D) - a a^T / s.
        let (d1, d2) = (1.0 / (r1 + nu), 1.0 / (r2 + nu));
        let (a1, a2) = (x1 * d1, x2 * d2);
        let s = x1 * a1 + x2 * a2;
        if s > 0.0 {
            block[4] = d1 - a1 * a1 / s;
            block[5] = -a1 * a2 / s;
            block[7] = block[5];
            block[8] = d2 - a2 * a2 / s;
        }
    }
    if let Some(g) = g {
        *g = block;
    }
}

/// The primal Newton solver of one lagged-cone QP, on a prepared scratch.
pub(crate) struct PrimalQp<'a> {
    /// The factored problem.
    pub scratch: &'a mut PrimalScratch,
}

impl PrimalQp<'_> {
    /// Slope of f along d at u + alpha d: d.(u + alpha d) - (A d).lambda(y0 + alpha A d), with
    /// u, y0 the step's start and `ad` = A d. Writes lambda(alpha) to `lam`.
    #[allow(clippy::too_many_arguments)]
    fn slope(
        bounds: &[f64],
        reg: &[f64],
        y0: &[f64],
        ad: &[f64],
        du: f64,
        dd: f64,
        alpha: f64,
        y: &mut Vec<f64>,
        lam: &mut [f64],
    ) -> f64 {
        y.clear();
        y.extend(y0.iter().zip(ad).map(|(y, a)| y + alpha * a));
        for (i, &b) in bounds.iter().enumerate() {
            let rows = 3 * i..3 * i + 3;
            project(
                &y[rows.clone()],
                &reg[rows.clone()],
                b,
                &mut lam[rows],
                None,
            );
        }
        du + alpha * dd - ad.iter().zip(lam.iter()).map(|(a, l)| a * l).sum::<f64>()
    }
}

impl BoundedQp for PrimalQp<'_> {
    const INEXACT: bool = true;

    fn solve_bounded(
        &mut self,
        bounds: &[f64],
        accuracy: f64,
        lambda: &mut [f64],
    ) -> Result<u32, super::Failure> {
        let tolerance = VELOCITY_TOLERANCE.max(accuracy) * self.scratch.v_scale;
        if !tolerance.is_finite() {
            return Err(("non-finite free contact velocity".into(), 0));
        }
        debug_assert!(self.scratch.warm, "prepare before solving");
        let mut iterations = 0;
        loop {
            let error = self.scratch.evaluate(bounds, true);
            if !error.is_finite() {
                // NaN compares false: never accept it as converged.
                return Err(("primal Newton met a non-finite value".into(), iterations));
            }
            if error <= tolerance {
                lambda.copy_from_slice(&self.scratch.lam);
                return Ok(iterations);
            }
            if iterations >= MAX_NEWTON {
                return Err(("primal Newton did not converge".into(), iterations));
            }
            iterations += 1;
            let s = &mut *self.scratch;
            if !s.direction(None) {
                return Err(("primal Newton system singular".into(), iterations));
            }
            let alpha = s.line_search(bounds);
            s.move_along(alpha);
        }
    }
}
