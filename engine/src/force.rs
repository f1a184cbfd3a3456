//! Force elements: springs and dampers between bodies or anchors, and user force callbacks.
//! Gravity is a model parameter ([`crate::Model::gravity`]).
//!
//! All forces are evaluated at the start of the step (explicit, as in semi-implicit Euler) and
//! accumulated as a [`Wrench`] per body: force at the centre of mass plus torque, world frame.

use crate::body::BodyId;
use crate::error::{BuildError, check};
use crate::state::State;
use glam::DVec3;
use std::sync::Arc;

/// Force (N) at the centre of mass and torque (N m) about it, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Wrench {
    /// Force, in N.
    pub force: DVec3,
    /// Torque about the centre of mass, in N m.
    pub torque: DVec3,
}

impl Wrench {
    /// Add force `f` (N) applied at `arm` (m, from the centre of mass, world frame).
    #[inline]
    pub fn add_at(&mut self, f: DVec3, arm: DVec3) {
        self.force += f;
        self.torque += arm.cross(f);
    }
}

/// A point that moves with time: position (m) and velocity (m/s) at time t (s), in the frame of
/// the body it is attached to (or the world).
pub trait MovingPoint: Send + Sync {
    /// (position m, velocity m/s) at time `t`.
    fn at(&self, t: f64) -> (DVec3, DVec3);
}

impl<F> MovingPoint for F
where
    F: Fn(f64) -> (DVec3, DVec3) + Send + Sync,
{
    fn at(&self, t: f64) -> (DVec3, DVec3) {
        self(t)
    }
}

/// Where a spring end sits.
#[derive(Clone)]
pub enum AnchorPoint {
    /// A point fixed in the body frame (or the world), in m.
    Fixed(DVec3),
    /// A point that moves in the body frame (or the world) along a prescribed path.
    Moving(Arc<dyn MovingPoint>),
}

/// One end of a spring: a body (None = the world) and a point on it.
#[derive(Clone)]
pub struct Attachment {
    /// The body, or `None` for the world.
    pub body: Option<BodyId>,
    /// The point, in the body's frame about its centre of mass (world frame if `body` is None).
    pub point: AnchorPoint,
}

impl Attachment {
    /// A fixed point on a body, in m, body frame about its centre of mass.
    pub fn body(body: BodyId, point: DVec3) -> Self {
        Self {
            body: Some(body),
            point: AnchorPoint::Fixed(point),
        }
    }
    /// A fixed point in the world, in m.
    pub fn world(point: DVec3) -> Self {
        Self {
            body: None,
            point: AnchorPoint::Fixed(point),
        }
    }
}

/// A linear spring-damper between two attachments. Force on end a:
/// F = -(k (L - L0) + c dL/dt) u, u = (x_a - x_b)/L, L = |x_a - x_b|; with L0 = 0 the spring is
/// isotropic, F = -k (x_a - x_b) - c (v_a - v_b). `tension_only` springs (strings) push never.
#[derive(Clone)]
pub struct Spring {
    /// First end.
    pub a: Attachment,
    /// Second end.
    pub b: Attachment,
    /// Rest length L0, in m; >= 0.
    pub rest_length: f64,
    /// Stiffness k, in N/m; >= 0.
    pub stiffness: f64,
    /// Damping c, in N s/m; >= 0.
    pub damping: f64,
    /// If true the spring only pulls (a string in series with a spring).
    pub tension_only: bool,
}

impl Spring {
    /// Validates the scalars and builds the spring.
    pub fn new(
        a: Attachment,
        b: Attachment,
        rest_length: f64,
        stiffness: f64,
        damping: f64,
    ) -> Result<Self, BuildError> {
        check::non_negative("spring.rest_length", rest_length, "m")?;
        check::non_negative("spring.stiffness", stiffness, "N/m")?;
        check::non_negative("spring.damping", damping, "N s/m")?;
        Ok(Self {
            a,
            b,
            rest_length,
            stiffness,
            damping,
            tension_only: false,
        })
    }

    /// The same spring, pulling only.
    pub fn tension_only(mut self) -> Self {
        self.tension_only = true;
        self
    }
}

/// A user force callback, run once per step before the contact solve: it adds wrenches
/// (world frame, about each body's centre of mass) to `wrenches[body index]`.
pub trait ForceCallback: Send + Sync {
    /// Add forces at time `t` (s, the start of the step) for the state `state`.
    fn apply(&self, t: f64, state: &State, wrenches: &mut [Wrench]);

    /// [`ForceCallback::apply`], returning a non-negative figure of this evaluation that the
    /// world keeps the largest of ([`crate::StepStats::applied_peak`]): for a suspension, its
    /// largest single spring force, N, so that a rollout learns it from the forces it applied
    /// instead of evaluating them again. The world calls this one; 0 unless overridden.
    fn apply_and_report(&self, t: f64, state: &State, wrenches: &mut [Wrench]) -> f64 {
        self.apply(t, state, wrenches);
        0.0
    }
}

impl<F> ForceCallback for F
where
    F: Fn(f64, &State, &mut [Wrench]) + Send + Sync,
{
    fn apply(&self, t: f64, state: &State, wrenches: &mut [Wrench]) {
        self(t, state, wrenches)
    }
}

/// World position and velocity of an attachment, and the arm from its body's centre of mass.
#[inline]
pub(crate) fn attachment_kinematics(
    at: &Attachment,
    t: f64,
    state: &State,
) -> (DVec3, DVec3, DVec3) {
    let (local, local_vel) = match &at.point {
        AnchorPoint::Fixed(p) => (*p, DVec3::ZERO),
        AnchorPoint::Moving(m) => m.at(t),
    };
    match at.body {
        None => (local, local_vel, DVec3::ZERO),
        Some(BodyId(i)) => {
            let b = &state.bodies[i];
            let arm = b.orientation * local;
            let x = b.position + arm;
            let v = b.velocity + b.angular_velocity.cross(arm) + b.orientation * local_vel;
            (x, v, arm)
        }
    }
}

impl Spring {
    /// The force on end a (N, world frame); end b gets the opposite. Also returns both arms.
    #[inline]
    pub(crate) fn evaluate(&self, t: f64, state: &State) -> (DVec3, DVec3, DVec3) {
        let (xa, va, arm_a) = attachment_kinematics(&self.a, t, state);
        let (xb, vb, arm_b) = attachment_kinematics(&self.b, t, state);
        let d = xa - xb;
        let dv = va - vb;
        let f = if self.rest_length == 0.0 {
            if self.tension_only && d == DVec3::ZERO {
                DVec3::ZERO
            } else {
                -self.stiffness * d - self.damping * dv
            }
        } else {
            let len = d.length();
            if len <= 1e-300 {
                DVec3::ZERO
            } else {
                let u = d / len;
                let stretch = len - self.rest_length;
                if self.tension_only && stretch <= 0.0 {
                    DVec3::ZERO
                } else {
                    let mag = self.stiffness * stretch + self.damping * dv.dot(u);
                    // A string never pushes, even while the damper would.
                    let mag = if self.tension_only { mag.max(0.0) } else { mag };
                    -mag * u
                }
            }
        };
        (f, arm_a, arm_b)
    }

    /// Elastic potential energy 1/2 k (L - L0)^2, in J (0 for a slack string).
    pub fn potential_energy(&self, t: f64, state: &State) -> f64 {
        let (xa, _, _) = attachment_kinematics(&self.a, t, state);
        let (xb, _, _) = attachment_kinematics(&self.b, t, state);
        let stretch = (xa - xb).length() - self.rest_length;
        if self.tension_only && stretch <= 0.0 {
            0.0
        } else {
            0.5 * self.stiffness * stretch * stretch
        }
    }
}
