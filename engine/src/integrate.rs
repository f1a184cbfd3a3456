//! Time integration pieces: the free velocity and rotation updates of both schemes
//! ([`crate::scheme`]). The first part below describes the Euler scheme's rotation.
//!
//! Translation: semi-implicit (symplectic) Euler, v* = v + h F / m, x+ = x + h v+.
//!
//! Rotation, world frame: the angular momentum L = I_w w is advanced exactly,
//! L* = L + h tau, and the free angular velocity w* is the one that, held over the step,
//! rotates the body to carry L* with it:
//!     I_w(q) w* = exp(-h [w*]x) L*,        q+ = exp(h w+ / 2) q (unit quaternion, renormalised).
//! Because exp(h [w]x) rotates about w itself, I_w(q+) w* = L* exactly: with no torque and no
//! contact the world angular momentum is conserved to round-off. In the body frame this is
//! backward Lie-Euler, Pi+ = exp(-h [Omega+]x) Pi with Omega+ = I^-1 Pi+, and the kinetic energy
//! 1/2 Pi.Omega cannot grow: Omega+ . (Pi - Pi+) = 0 since the rotation keeps the component of Pi
//! along Omega+, so E - E+ = 1/2 (Pi - Pi+)^T I^-1 (Pi - Pi+) >= 0. The gyroscopic torque
//! -w x I w is thereby implicit; no Euler angles anywhere. w* is found by fixed-point iteration
//! (contraction factor about h |w| I_max / I_min).

use glam::{DMat3, DQuat, DVec3};

/// Largest fixed-point iterations of the implicit gyroscopic solve.
const GYRO_MAX_ITERATIONS: usize = 60;

/// Solves I_w w = exp(-h [w]x) L for w, starting from `w0`. `inv_inertia_world` = I_w^-1.
#[inline]
pub(crate) fn implicit_gyroscopic(inv_inertia_world: DMat3, l: DVec3, w0: DVec3, h: f64) -> DVec3 {
    let mut w = w0;
    for _ in 0..GYRO_MAX_ITERATIONS {
        let next = inv_inertia_world * (DQuat::from_scaled_axis(-h * w) * l);
        let delta = (next - w).length();
        w = next;
        if delta <= 1e-15 * w.length() {
            break;
        }
    }
    w
}

/// q+ = exp(h w / 2) q, renormalised: the quaternion exponential map with world-frame w.
#[inline]
pub(crate) fn advance_orientation(q: DQuat, w: DVec3, h: f64) -> DQuat {
    (DQuat::from_scaled_axis(h * w) * q).normalize()
}

/// World inverse inertia R I^-1 R^T.
#[inline]
pub(crate) fn world_inverse_inertia(q: DQuat, inv_inertia_body: DMat3) -> DMat3 {
    let r = DMat3::from_quat(q);
    r * inv_inertia_body * r.transpose()
}

/// Most fixed-point iterations of the implicit midpoint rule on Euler's equations.
const MIDPOINT_MAX_ITERATIONS: usize = 60;

/// Torque-free rotation over `s` seconds by the implicit midpoint rule on Euler's equations in
/// the body frame, dPi/dt = Pi x Omega, Omega = I^-1 Pi:
///     Pi_m = Pi + (s/2) Pi_m x Omega_m,   Pi' = 2 Pi_m - Pi = cay(-s Omega_m) Pi,
///     q' = q cay(s Omega_m),   cay(s Omega) = normalise(1, s Omega / 2) as a quaternion.
/// The midpoint rule keeps every quadratic invariant: the kinetic energy 1/2 Pi . I^-1 Pi and
/// |Pi|; and R' Pi' = R Pi, so the world angular momentum is kept to the fixed point's
/// tolerance (contraction factor about s |Omega| I_max / I_min / 2).
/// (q, w world) => (q', w' world).
#[inline]
pub(crate) fn free_rotation(
    q: DQuat,
    w: DVec3,
    inertia_body: DMat3,
    inv_inertia_body: DMat3,
    s: f64,
) -> (DQuat, DVec3) {
    let pi = inertia_body * (q.conjugate() * w);
    let scale = pi.length();
    if scale == 0.0 {
        return (q, w);
    }
    let mut pm = pi;
    for _ in 0..MIDPOINT_MAX_ITERATIONS {
        let next = pi + 0.5 * s * pm.cross(inv_inertia_body * pm);
        let delta = (next - pm).length();
        pm = next;
        if delta <= 1e-15 * scale {
            break;
        }
    }
    let om = inv_inertia_body * pm;
    let half = 0.5 * s * om;
    let q1 = (q * DQuat::from_xyzw(half.x, half.y, half.z, 1.0).normalize()).normalize();
    let pi1 = 2.0 * pm - pi;
    (q1, q1 * (inv_inertia_body * pi1))
}

/// Rigid motion about the world point `p` for `s` seconds with the twist held: the velocity
/// of the body's material point at p, v_p = v + w x (p - x) (zero for a sticking pivot, a
/// small normal speed while a gap term closes), carries it along, and the body turns about it
/// with R = exp(s [w]x):
///     x' = p + R (x - p) + s v_p,   q' = R q,   v' = R (v - v_p) + v_p.
/// A point of the body at rest at p stays there, and the velocity field turns with the body.
#[inline]
pub(crate) fn turn_about(
    p: DVec3,
    x: DVec3,
    q: DQuat,
    v: DVec3,
    w: DVec3,
    s: f64,
) -> (DVec3, DQuat, DVec3) {
    let v_p = v + w.cross(p - x);
    let r = DQuat::from_scaled_axis(s * w);
    (
        p + r * (x - p) + s * v_p,
        (r * q).normalize(),
        r * (v - v_p) + v_p,
    )
}
