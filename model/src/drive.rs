//! The drive: the moving mass's rest point travels around the report's ellipse (Eq. 2-3)
//!     q(t) = [ r1 cos(w t + theta0) cos phi - r2 sin(w t + theta0) sin phi,
//!              r1 cos(w t + theta0) sin phi + r2 sin(w t + theta0) cos phi ]
//! in the x-z plane (the report's x-y), switched on at `start_time`, with theta0 the starting
//! angle (the C++ listing uses 3 pi / 2). Relative encodings (Eq. 5-6 and the C++ listing) are
//! resolved to absolute metres when a configuration is loaded.

use glam::DVec3;

/// An ellipse drive in absolute units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    /// Angular frequency w, in rad/s; > 0.
    pub omega: f64,
    /// First radius r1, in m (along the ellipse's major direction; may be negative).
    pub r1: f64,
    /// Second radius r2, in m (may be negative, as in the C++ encoding).
    pub r2: f64,
    /// Angle phi of the ellipse from the x axis, in rad.
    pub phi: f64,
    /// Starting angle theta0 around the ellipse, in rad.
    pub theta0: f64,
    /// Heading: the ellipse's horizontal part turned about z by this angle, in rad.
    pub heading: f64,
    /// Time at which the drive starts, in s (the rest point stays at the centre before).
    pub start_time: f64,
}

impl Ellipse {
    /// Displacement q(t) of the rest point from the ellipse centre (x, 0, z), in m.
    pub fn offset(&self, t: f64) -> DVec3 {
        self.offset_and_velocity(t).0
    }

    /// q(t) and dq/dt (m, m/s), zero before `start_time`.
    pub fn offset_and_velocity(&self, t: f64) -> (DVec3, DVec3) {
        let (q, v, _) = self.offset_velocity_and_phase(t);
        (q, v)
    }

    /// (cos alpha, sin alpha) of the phase alpha = w t + theta0 at time `t` (s); `None` before
    /// `start_time`.
    pub fn phase(&self, t: f64) -> Option<(f64, f64)> {
        if t < self.start_time {
            return None;
        }
        let a = self.omega * t + self.theta0;
        Some((a.cos(), a.sin()))
    }

    /// q(t), dq/dt (m, m/s) and the phase's (cos alpha, sin alpha) ([`Ellipse::phase`]).
    pub fn offset_velocity_and_phase(&self, t: f64) -> (DVec3, DVec3, Option<(f64, f64)>) {
        let Some((c, s)) = self.phase(t) else {
            return (DVec3::ZERO, DVec3::ZERO, None);
        };
        let (cp, sp) = (self.phi.cos(), self.phi.sin());
        let x = self.r1 * c * cp - self.r2 * s * sp;
        let z = self.r1 * c * sp + self.r2 * s * cp;
        let vx = self.omega * (-self.r1 * s * cp - self.r2 * c * sp);
        let vz = self.omega * (-self.r1 * s * sp + self.r2 * c * cp);
        // No heading (most drives): cos 0 = 1 and sin 0 = 0 exactly, without the libm call.
        let (ch, sh) = if self.heading == 0.0 {
            (1.0, 0.0)
        } else {
            (self.heading.cos(), self.heading.sin())
        };
        (
            DVec3::new(x * ch, x * sh, z),
            DVec3::new(vx * ch, vx * sh, vz),
            Some((c, s)),
        )
    }

    /// Acceleration d2q/dt2 = -w^2 q (Eq. 3), in m/s^2.
    pub fn acceleration(&self, t: f64) -> DVec3 {
        -self.omega * self.omega * self.offset(t)
    }

    /// Largest distance of q from the centre, max(|r1|, |r2|), in m.
    pub fn reach(&self) -> f64 {
        self.r1.abs().max(self.r2.abs())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn velocity_is_the_derivative_and_acceleration_is_minus_w2_q() {
        let e = Ellipse {
            omega: 12.0,
            r1: 0.04,
            r2: -0.02,
            phi: 0.3,
            theta0: 1.5 * std::f64::consts::PI,
            heading: 0.4,
            start_time: 0.0,
        };
        let (t, dt) = (0.37, 1e-6);
        let (q, v) = e.offset_and_velocity(t);
        let fd = (e.offset(t + dt) - e.offset(t - dt)) / (2.0 * dt);
        assert!((fd - v).length() < 1e-8);
        let acc = (e.offset(t + dt) - 2.0 * q + e.offset(t - dt)) / (dt * dt);
        assert!((acc - e.acceleration(t)).length() < 1e-4);
    }
}
