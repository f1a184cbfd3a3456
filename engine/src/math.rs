//! Small 3D helpers on top of glam: skew matrices, tangent bases, the exponential map of
//! rotations, and the bit-exact hash used by determinism tests.

use glam::{DMat3, DQuat, DVec3};

/// Skew-symmetric matrix [a]x such that [a]x b = a x b.
#[inline]
pub fn skew(a: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, a.z, -a.y),
        DVec3::new(-a.z, 0.0, a.x),
        DVec3::new(a.y, -a.x, 0.0),
    )
}

/// Two unit tangents (t1, t2) such that (n, t1, t2) is right-handed and orthonormal. `n` must
/// be unit. Deterministic in `n` (branch on the smallest component), so a flat contact keeps the
/// same tangents from step to step.
#[inline]
pub fn tangent_basis(n: DVec3) -> (DVec3, DVec3) {
    let a = if n.x.abs() <= n.y.abs() && n.x.abs() <= n.z.abs() {
        DVec3::X
    } else if n.y.abs() <= n.z.abs() {
        DVec3::Y
    } else {
        DVec3::Z
    };
    let t1 = n.cross(a).normalize();
    let t2 = n.cross(t1);
    (t1, t2)
}

/// The length of a tangent impulse or velocity (t1, t2): sqrt(a^2 + b^2) without libm's
/// `hypot`, whose care against overflow costs 5 % of a contact-heavy step. The values are
/// impulses and velocities far inside (1e-150, 1e150), where the plain form is exact to an ulp.
#[inline]
pub fn planar_norm(a: f64, b: f64) -> f64 {
    (a * a + b * b).sqrt()
}

/// The rotation exp([theta]x) as a unit quaternion, theta the rotation vector in rad
/// (axis * angle). q = (cos |theta|/2, sin |theta|/2 * theta/|theta|).
#[inline]
pub fn quat_exp(theta: DVec3) -> DQuat {
    DQuat::from_scaled_axis(theta)
}

/// The rotation vector (axis * angle, angle in [0, pi]) of a unit quaternion: log(q). The
/// inverse of [`quat_exp`]; used to accumulate rotation angles without Euler angles.
#[inline]
pub fn quat_log(q: DQuat) -> DVec3 {
    // Take the shortest rotation: q and -q are the same rotation.
    let q = if q.w < 0.0 { -q } else { q };
    let v = DVec3::new(q.x, q.y, q.z);
    let s = v.length();
    if s < 1e-300 {
        return DVec3::ZERO;
    }
    // angle = 2 atan2(|v|, w) is accurate for small and large angles alike.
    let angle = 2.0 * s.atan2(q.w);
    v * (angle / s)
}

/// FNV-1a 64-bit hash, fed with the bit patterns of f64s: a golden value for determinism tests.
#[derive(Debug, Clone, Copy)]
pub struct BitHasher(u64);

impl Default for BitHasher {
    fn default() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
}

impl BitHasher {
    /// Feed 8 bytes.
    #[inline]
    pub fn u64(&mut self, x: u64) {
        for b in x.to_le_bytes() {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    /// Feed the exact bit pattern of an f64.
    #[inline]
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    /// Feed a vector.
    #[inline]
    pub fn vec3(&mut self, v: DVec3) {
        self.f64(v.x);
        self.f64(v.y);
        self.f64(v.z);
    }
    /// Feed a quaternion.
    #[inline]
    pub fn quat(&mut self, q: DQuat) {
        self.f64(q.x);
        self.f64(q.y);
        self.f64(q.z);
        self.f64(q.w);
    }
    /// The hash so far.
    pub fn finish(&self) -> u64 {
        self.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn skew_is_cross() {
        let a = DVec3::new(0.3, -1.2, 2.0);
        let b = DVec3::new(-0.7, 0.4, 0.9);
        assert!((skew(a) * b - a.cross(b)).length() < 1e-15);
    }

    #[test]
    fn tangent_basis_is_orthonormal_right_handed() {
        for n in [DVec3::Z, DVec3::X, DVec3::new(0.3, -0.4, 0.866).normalize()] {
            let (t1, t2) = tangent_basis(n);
            assert!(t1.dot(n).abs() < 1e-15 && t2.dot(n).abs() < 1e-15);
            assert!((t1.length() - 1.0).abs() < 1e-15);
            assert!((n.cross(t1) - t2).length() < 1e-15);
        }
    }

    #[test]
    fn log_inverts_exp() {
        for theta in [
            DVec3::new(0.1, 0.2, -0.3),
            DVec3::new(0.0, 3.0, 0.0),
            DVec3::new(1e-9, 0.0, 0.0),
        ] {
            assert!((quat_log(quat_exp(theta)) - theta).length() < 1e-12);
        }
    }
}
