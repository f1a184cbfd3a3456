//! Suspension of the moving mass: the force between the moving mass and the frame.
//!
//! - `seed` (the report's C++ listing): a zero-length isotropic spring k pulls the mass toward
//!   the rest point p_f + O (p0 + q(t)); the frame feels the opposite force at its centre of
//!   mass plus a torque arm x F. With the listing's quirks O = identity (the offset does not turn
//!   with the frame) and arm = O p0 (without the moving part q).
//! - `body`: the same spring, physically consistent: O = R_frame and arm = O (p0 + q(t)), i.e. a
//!   zero-length spring to a point moving in the frame's own coordinates.
//! - `strings` (the prototype): one spring (stiffness k_s, rest length L_s0, pulling only) in
//!   series with a string from the mass's exit point E_i = p_m + R u_i r_e to the anchor A_i on
//!   the frame. The servo sets the string length L_i(t) so that, with the mass on the drive path
//!   c(t) = p0 + q(t) (frame coordinates), every spring is stretched by T0 / k_s (pretension T0):
//!   L_i(t) = |A_i - c(t) - u_i r_e| - L_s0 - T0 / k_s. The tension is
//!   T_i = k_s max(0, |A_i - E_i| - L_i(t) - L_s0) along the string.

use crate::drive::Ellipse;
use glam::{DQuat, DVec3};
use polyroll_engine::{State, Wrench};

/// Which suspension model, with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Suspension {
    /// A zero-length spring to a rest point (`seed` or `body`).
    Spring {
        /// Stiffness k, N/m.
        stiffness: f64,
        /// Damping c on the mass's velocity relative to the frame, N s/m.
        damping: f64,
        /// The rest point's offset turns with the frame (false in the C++ listing).
        rotates_with_frame: bool,
        /// The torque arm on the frame includes the moving part q(t) (false in the listing).
        arm_includes_ellipse: bool,
    },
    /// Springs in series with servo-driven strings.
    Strings {
        /// Anchors A_i on the frame, body frame about the centroid, m.
        anchors: Vec<DVec3>,
        /// Unit directions u_i from the mass centre to each exit point (body frame).
        exits: Vec<DVec3>,
        /// Exit radius r_e, m.
        exit_radius: f64,
        /// Spring stiffness k_s, N/m.
        stiffness: f64,
        /// Spring rest length L_s0, m.
        rest_length: f64,
        /// Pretension T0, N.
        pretension: f64,
        /// Damping along each string, N s/m.
        damping: f64,
    },
}

/// The suspension acting between `mass` and `frame` bodies, driven by `drive` about `centre`.
#[derive(Debug, Clone)]
pub struct Drive {
    /// The suspension model.
    pub suspension: Suspension,
    /// Ellipse centre p0 relative to the frame centroid, m (world axes if the rest point does
    /// not rotate, else frame axes).
    pub centre: DVec3,
    /// The ellipse q(t).
    pub ellipse: Ellipse,
    /// Index of the frame body.
    pub frame: usize,
    /// Index of the moving-mass body.
    pub mass: usize,
}

impl Drive {
    /// Forces: (on the mass at its centre, on the frame, torque on the frame about its centre of
    /// mass), world frame, N and N m. Also the largest single spring or string force, N.
    pub fn forces(&self, t: f64, state: &State) -> (DVec3, DVec3, DVec3, f64) {
        let f = &state.bodies[self.frame];
        let m = &state.bodies[self.mass];
        let (q, qd) = self.ellipse.offset_and_velocity(t);
        match &self.suspension {
            Suspension::Spring {
                stiffness,
                damping,
                rotates_with_frame,
                arm_includes_ellipse,
            } => {
                let o = if *rotates_with_frame {
                    f.orientation
                } else {
                    DQuat::IDENTITY
                };
                let local = self.centre + q;
                let rest = f.position + o * local;
                let arm_rest = o * local;
                // Velocity of the rest point: frame velocity + rotation + drive.
                let rest_vel = f.velocity
                    + if *rotates_with_frame {
                        f.angular_velocity.cross(arm_rest) + o * qd
                    } else {
                        qd
                    };
                let on_mass =
                    -*stiffness * (m.position - rest) - *damping * (m.velocity - rest_vel);
                let arm = if *arm_includes_ellipse {
                    arm_rest
                } else {
                    o * self.centre
                };
                (on_mass, -on_mass, arm.cross(-on_mass), on_mass.length())
            }
            Suspension::Strings {
                anchors,
                exits,
                exit_radius,
                stiffness,
                rest_length,
                pretension,
                damping,
            } => {
                let c = self.centre + q;
                let (mut on_mass, mut torque, mut max_t) = (DVec3::ZERO, DVec3::ZERO, 0.0f64);
                for (a, u) in anchors.iter().zip(exits) {
                    // Servo-set string length for the drive path (frame coordinates).
                    let string = (*a - c - *u * *exit_radius).length()
                        - rest_length
                        - pretension / stiffness;
                    let aw = f.position + f.orientation * *a;
                    let ew = m.position + f.orientation * (*u * *exit_radius);
                    let d = aw - ew;
                    let len = d.length();
                    if len < 1e-12 {
                        continue;
                    }
                    let dir = d / len;
                    let stretch = len - string.max(0.0) - rest_length;
                    let rel_speed = dir
                        .dot(f.velocity + f.angular_velocity.cross(aw - f.position) - m.velocity);
                    let tension = (stiffness * stretch + damping * rel_speed).max(0.0);
                    if stretch <= 0.0 {
                        continue;
                    }
                    max_t = max_t.max(tension);
                    on_mass += tension * dir;
                    torque += (aw - f.position).cross(-tension * dir);
                }
                (on_mass, -on_mass, torque, max_t)
            }
        }
    }

    /// Adds the suspension's wrenches for time `t` to `wrenches` (an engine force callback).
    pub fn apply(&self, t: f64, state: &State, wrenches: &mut [Wrench]) {
        let (on_mass, on_frame, torque, _) = self.forces(t, state);
        wrenches[self.mass].force += on_mass;
        wrenches[self.frame].force += on_frame;
        wrenches[self.frame].torque += torque;
    }

    /// Position of the drive's rest point (or string-drive target) at time t, world, m.
    pub fn rest_point(&self, t: f64, state: &State) -> DVec3 {
        let f = &state.bodies[self.frame];
        let rotates = match &self.suspension {
            Suspension::Spring {
                rotates_with_frame, ..
            } => *rotates_with_frame,
            Suspension::Strings { .. } => true,
        };
        let o = if rotates {
            f.orientation
        } else {
            DQuat::IDENTITY
        };
        f.position + o * (self.centre + self.ellipse.offset(t))
    }
}
