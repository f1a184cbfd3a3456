//! The audit of a contact solve's answer, whichever path produced it: the Alart-Curnier natural
//! residual of exact Coulomb friction ([`super::newton`] has its definition), measured on the
//! regularised Delassus operator the step used. It is zero exactly when
//! 0 <= lambda_n _|_ w_n >= 0, ||lambda_t|| <= mu lambda_n and the friction opposes the slip at
//! the cone's edge (w_t = 0 inside it), with w = (N + R) lambda + r; it is a velocity (m/s),
//! reported relative to the largest free contact velocity |r|_inf.
//!
//! (N, r, mu, lambda) => max_i |F_i| / rho_i / |r|_inf

use super::Contact;
use super::newton;

/// Buffers of the audit, grown once.
#[derive(Default)]
pub(crate) struct AuditScratch {
    w: Vec<f64>,
    f: Vec<f64>,
    rho: Vec<f64>,
}

impl AuditScratch {
    /// Grows every buffer for up to `m` contacts.
    pub(crate) fn reserve(&mut self, m: usize) {
        self.w.reserve(3 * m);
        self.f.reserve(3 * m);
        self.rho.reserve(m);
    }
}

/// The natural residual of `lambda` relative to |r|_inf (0 without contacts).
pub(crate) fn relative_residual(
    n_mat: &[f64],
    r: &[f64],
    contacts: &[Contact],
    eps: f64,
    lambda: &[f64],
    s: &mut AuditScratch,
) -> f64 {
    if contacts.is_empty() {
        return 0.0;
    }
    let dim = r.len();
    let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs())).max(1e-12);
    newton::velocity(n_mat, r, eps, lambda, &mut s.w);
    s.rho.clear();
    s.rho.extend(
        (0..contacts.len())
            .map(|i| 1.0 / super::regularised(n_mat, dim, eps, 3 * i, 3 * i).max(1e-300)),
    );
    newton::residual(contacts, &s.rho, lambda, &s.w, &mut s.f) / v_scale
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    fn point_contact(mu: f64) -> Contact {
        Contact {
            pair: 0,
            body_a: 1,
            body_b: 0,
            point: DVec3::ZERO,
            normal: DVec3::Z,
            tangents: [DVec3::X, DVec3::Y],
            gap: 0.0,
            feature: 0,
            friction: mu,
            restitution: 0.0,
        }
    }

    /// A 1 kg point mass hitting the ground at (2, 0, -1) m/s with mu 0.5: Coulomb's answer
    /// (lambda_n = 1 / (1 + eps), friction -0.5 lambda_n along x) has a residual at round-off;
    /// a lambda that stops the slip (outside the cone), one that pushes too little, and one
    /// whose friction points the wrong way are each refused by far.
    #[test]
    fn the_residual_is_zero_only_at_coulombs_answer() {
        let eps = 1e-7;
        let n = vec![1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let r = vec![-1.0, 2.0, 0.0];
        let c = [point_contact(0.5)];
        let mut s = AuditScratch::default();
        let ln = 1.0 / (1.0 + eps);
        let exact = [ln, -0.5 * ln, 0.0];
        assert!(relative_residual(&n, &r, &c, eps, &exact, &mut s) < 1e-14);
        for wrong in [
            [ln, -2.0 / (1.0 + eps), 0.0],
            [0.5 * ln, -0.25 * ln, 0.0],
            [ln, 0.0, -0.5 * ln],
        ] {
            let res = relative_residual(&n, &r, &c, eps, &wrong, &mut s);
            assert!(res > 0.1, "{wrong:?}: residual {res}");
        }
    }
}
