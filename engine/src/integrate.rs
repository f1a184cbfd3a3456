//! Time integration: free velocities before contact, positions after.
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
