//! What the validation measures in a rollout, from the engine state alone (no closed forms):
//! how far the bottom face lifts or slides, the spin about the frame's axis, where the moving
//! mass sits in the frame, the frame's displacement along the slope.

use crate::robot::Robot;
use glam::{DQuat, DVec3};
use polyroll_engine::{State, World};

/// A bottom-face vertex higher than this above where it started has lifted, in m.
pub const LIFT_THRESHOLD: f64 = 1e-6;

/// Every bottom-face vertex displaced more than this along the ground means the frame slid,
/// in m.
pub const SLIDE_THRESHOLD: f64 = 1e-6;

/// Measurements on one robot's rollouts.
#[derive(Debug, Clone)]
pub struct Probe {
    frame: usize,
    mass: Option<usize>,
    /// The bottom face's vertices, frame coordinates about the centroid, m.
    bottom: Vec<DVec3>,
    /// Their initial world positions, m.
    bottom_start: Vec<DVec3>,
    normal: DVec3,
    downhill: DVec3,
    start_position: DVec3,
    start_orientation: DQuat,
}

impl Probe {
    /// A probe of `robot` from its initial state.
    pub fn new(robot: &Robot) -> Self {
        let poly = robot.geometry.polyhedron();
        let bottom: Vec<DVec3> = poly.faces()[robot.geometry.bottom_face()]
            .vertices
            .iter()
            .map(|&i| poly.vertices()[i])
            .collect();
        let f = &robot.state.bodies[robot.frame.0];
        let bottom_start = bottom.iter().map(|v| f.point_to_world(*v)).collect();
        let normal = robot.ground_normal;
        let downhill = normal.cross(DVec3::Y).normalize();
        let downhill = if downhill.x < 0.0 {
            -downhill
        } else {
            downhill
        };
        Self {
            frame: robot.frame.0,
            mass: robot.mass.map(|m| m.0),
            bottom,
            bottom_start,
            normal,
            downhill,
            start_position: f.position,
            start_orientation: f.orientation,
        }
    }

    /// A world at the robot's initial state.
    pub fn world(robot: &Robot) -> Result<World, crate::ModelError> {
        Ok(World::new(robot.model.clone(), robot.state.clone())?)
    }

    /// How far the highest bottom-face vertex has risen above its start, along the ground
    /// normal, m (> 0 once the frame tips about any edge of that face).
    pub fn lift(&self, state: &State) -> f64 {
        let f = &state.bodies[self.frame];
        self.bottom
            .iter()
            .zip(&self.bottom_start)
            .map(|(v, s)| (f.point_to_world(*v) - *s).dot(self.normal))
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The smallest displacement along the ground of any bottom-face vertex, m: zero while
    /// the frame rests or pivots about a vertex or edge of that face, > 0 once it slides.
    pub fn slide(&self, state: &State) -> f64 {
        let f = &state.bodies[self.frame];
        self.bottom
            .iter()
            .zip(&self.bottom_start)
            .map(|(v, s)| {
                let d = f.point_to_world(*v) - *s;
                (d - d.dot(self.normal) * self.normal).length()
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// The angle the frame has turned from its initial orientation, any axis, rad.
    pub fn tilt(&self, state: &State) -> f64 {
        state.bodies[self.frame]
            .orientation
            .angle_between(self.start_orientation)
    }

    /// Spin about the frame's own y axis (a prism's axis), rad/s; > 0 rolls toward +x.
    pub fn spin(&self, state: &State) -> f64 {
        let f = &state.bodies[self.frame];
        f.angular_velocity.dot(f.orientation * DVec3::Y)
    }

    /// The centroid's displacement from its start and its velocity, along the slope's downhill
    /// direction, (m, m/s).
    pub fn along_slope(&self, state: &State) -> (f64, f64) {
        let f = &state.bodies[self.frame];
        (
            (f.position - self.start_position).dot(self.downhill),
            f.velocity.dot(self.downhill),
        )
    }

    /// The moving mass relative to the frame's centroid in frame coordinates, m (zero without
    /// a moving mass).
    pub fn mass_in_frame(&self, state: &State) -> DVec3 {
        let f = &state.bodies[self.frame];
        self.mass
            .map(|m| f.orientation.conjugate() * (state.bodies[m].position - f.position))
            .unwrap_or(DVec3::ZERO)
    }

    /// The moving mass relative to the frame's centroid, world axes, m.
    pub fn mass_relative(&self, state: &State) -> DVec3 {
        let f = &state.bodies[self.frame];
        self.mass
            .map(|m| state.bodies[m].position - f.position)
            .unwrap_or(DVec3::ZERO)
    }
}

/// The angular frequency of an oscillating signal `x(t)` sampled at `t`, rad/s, from its
/// crossings of the level halfway between its extremes (linear interpolation between
/// samples): pi (crossings - 1) / (last - first crossing time), over an even number of
/// half periods so that the first and last crossings go the same way (an error in the level
/// then shifts both alike). `None` with fewer than 3 crossings.
pub fn crossing_frequency(t: &[f64], x: &[f64]) -> Option<f64> {
    let (lo, hi) = x
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    let mid = 0.5 * (lo + hi);
    let mut crossings = Vec::new();
    for k in 1..x.len() {
        let (a, b) = (x[k - 1] - mid, x[k] - mid);
        if (a < 0.0) != (b < 0.0) {
            let s = a / (a - b);
            crossings.push(t[k - 1] + s * (t[k] - t[k - 1]));
        }
    }
    if crossings.len() % 2 == 0 {
        crossings.pop();
    }
    if crossings.len() < 3 {
        return None;
    }
    let span = crossings[crossings.len() - 1] - crossings[0];
    Some(std::f64::consts::PI * (crossings.len() - 1) as f64 / span)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_frequency_of_a_sampled_sine() {
        let w = 12.0;
        let t: Vec<f64> = (0..3000).map(|k| k as f64 * 1e-3).collect();
        let x: Vec<f64> = t.iter().map(|t| 0.3 + 0.01 * (w * t + 0.4).cos()).collect();
        let f = crossing_frequency(&t, &x).unwrap();
        assert!((f - w).abs() < 1e-4 * w, "{f}");
    }
}
