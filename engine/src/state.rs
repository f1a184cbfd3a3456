//! The simulation state: everything that changes from step to step, cheap to clone (the
//! optimizer clones states, never worlds), with a bit-exact hash for determinism tests.

use crate::math::BitHasher;
use glam::{DQuat, DVec3};

/// Pose and velocity of one body, world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyState {
    /// Position of the centre of mass, in m.
    pub position: DVec3,
    /// Orientation (body to world), unit quaternion.
    pub orientation: DQuat,
    /// Velocity of the centre of mass, in m/s.
    pub velocity: DVec3,
    /// Angular velocity, world frame, in rad/s.
    pub angular_velocity: DVec3,
}

impl BodyState {
    /// At rest at `position` with identity orientation.
    pub fn at(position: DVec3) -> Self {
        Self {
            position,
            orientation: DQuat::IDENTITY,
            velocity: DVec3::ZERO,
            angular_velocity: DVec3::ZERO,
        }
    }

    /// World position of a point given in the body frame.
    pub fn point_to_world(&self, local: DVec3) -> DVec3 {
        self.position + self.orientation * local
    }
}

/// Contact impulses of the previous step, by stable feature id: the warm start of the contact
/// solver. Part of the state so that a cloned state reproduces a run bit for bit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ContactMemory {
    /// Stable id of the contact feature (pair and vertex/face).
    pub feature: u64,
    /// Impulse (normal, tangent 1, tangent 2) of the last step, in N s.
    pub impulse: [f64; 3],
}

/// Everything that changes during a simulation.
#[derive(Debug, PartialEq, Default)]
pub struct State {
    /// Simulated time, in s.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// One entry per body of the model, in order.
    pub bodies: Vec<BodyState>,
    /// Warm start of the contact solver.
    pub contacts: Vec<ContactMemory>,
}

impl Clone for State {
    fn clone(&self) -> Self {
        Self {
            time: self.time,
            step: self.step,
            bodies: self.bodies.clone(),
            contacts: self.contacts.clone(),
        }
    }

    /// Reuses the buffers (the step restarts sub-steps from a saved state without allocating).
    fn clone_from(&mut self, source: &Self) {
        self.time = source.time;
        self.step = source.step;
        self.bodies.clone_from(&source.bodies);
        self.contacts.clone_from(&source.contacts);
    }
}

impl State {
    /// Bit-exact hash of every number in the state (FNV-1a over the f64 bit patterns).
    pub fn bit_hash(&self) -> u64 {
        let mut h = BitHasher::default();
        h.f64(self.time);
        h.u64(self.step);
        for b in &self.bodies {
            h.vec3(b.position);
            h.quat(b.orientation);
            h.vec3(b.velocity);
            h.vec3(b.angular_velocity);
        }
        for c in &self.contacts {
            h.u64(c.feature);
            for x in c.impulse {
                h.f64(x);
            }
        }
        h.finish()
    }
}
