//! Configurations of the validation scenes, as ordinary [`Config`]s: every case can be rerun
//! with `polyroll simulate --config` (the JSON carries each case's TOML).
//!
//! - [`passive`]: a frame alone on an incline; [`set_pivoting`] starts it turning about its
//!   front bottom edge.
//! - [`with_mass`]: a frame with the moving mass on a zero-length `body` spring (the rest point
//!   in the frame's own coordinates) and a drive: [`sweep_drive`] moves the rest point slowly
//!   along x, [`step_drive`] moves it once, at a given time, by a given amount (the mass then
//!   oscillates freely about the new rest point).

use crate::config::{
    Config, DriveConfig, FrameConfig, GroundConfig, InertiaValue, MassConfig, MassValue,
    SeedQuirks, SimConfig,
};
use crate::error::ModelError;
use crate::frame::{FrameGeometry, FrameShape};
use glam::{DQuat, DVec3};
use serde::Serialize;
use std::f64::consts::PI;

/// A frame of a validation scene.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum Frame {
    /// A regular n-gon prism, its axis along y.
    Prism {
        /// Sides n.
        sides: usize,
        /// Side l, in m.
        edge_length: f64,
        /// Extrusion length, in m.
        length: f64,
    },
    /// A regular icosahedron of edge l (m).
    Icosahedron {
        /// Edge l, in m.
        edge_length: f64,
    },
}

impl Frame {
    /// A prism of `sides` sides of `edge_length` m, 0.3 m long.
    pub const fn prism(sides: usize, edge_length: f64) -> Self {
        Frame::Prism {
            sides,
            edge_length,
            length: 0.3,
        }
    }

    /// A short name: `square`, `pentagon`, `hexagon`, `octagon`, `decagon`, `prism7`,
    /// `icosahedron`.
    pub fn name(&self) -> String {
        match self {
            Frame::Prism { sides, .. } => match sides {
                4 => "square".into(),
                5 => "pentagon".into(),
                6 => "hexagon".into(),
                8 => "octagon".into(),
                10 => "decagon".into(),
                n => format!("prism{n}"),
            },
            Frame::Icosahedron { .. } => "icosahedron".into(),
        }
    }

    /// The frame's shape.
    pub fn shape(&self) -> FrameShape {
        match *self {
            Frame::Prism { sides, length, .. } => FrameShape::Prism { sides, length },
            Frame::Icosahedron { .. } => FrameShape::Icosahedron,
        }
    }

    /// Edge length l, in m.
    pub fn edge_length(&self) -> f64 {
        match *self {
            Frame::Prism { edge_length, .. } | Frame::Icosahedron { edge_length } => edge_length,
        }
    }

    /// Its geometry in the rest pose.
    pub fn geometry(&self) -> Result<FrameGeometry, ModelError> {
        FrameGeometry::new(&self.shape(), self.edge_length())
    }

    fn config(&self, mass: f64) -> FrameConfig {
        let (shape, sides, length) = match *self {
            Frame::Prism { sides, length, .. } => ("prism", Some(sides), Some(length)),
            Frame::Icosahedron { .. } => ("icosahedron", None, None),
        };
        FrameConfig {
            shape: shape.into(),
            sides,
            edge_length: self.edge_length(),
            length,
            mass: MassValue::Kg(mass),
            inertia: InertiaValue::Model("solid".into()),
        }
    }
}

/// A uniform solid `frame` of `mass` kg alone at rest on a face of an incline of `slope_deg`
/// degrees (downhill toward +x) with friction `mu`, simulated for `duration` s.
pub fn passive(frame: Frame, mass: f64, slope_deg: f64, mu: f64, duration: f64) -> Config {
    Config {
        robust: None,
        servos: None,
        frame: frame.config(mass),
        ground: GroundConfig {
            friction: mu,
            slope_deg,
        },
        mass: None,
        drive: None,
        sim: SimConfig {
            duration,
            ..SimConfig::default()
        },
    }
}

/// Starts the frame of `config` turning at `w0` rad/s about its front bottom edge (the edge at
/// (e_x, -r_i) from the centroid, along y): angular velocity (0, w0, 0) and centroid velocity
/// w0 y x (centroid - edge) = w0 (r_i, 0, e_x) in the slope's frame.
pub fn set_pivoting(config: &mut Config, geometry: &FrameGeometry, w0: f64) {
    let (e_x, e_z) = geometry.front_edge();
    let q = DQuat::from_rotation_y(config.ground.slope_deg.to_radians());
    let v = q * DVec3::new(-w0 * e_z, 0.0, w0 * e_x);
    config.sim.initial_velocity = [v.x, 0.0, v.z];
    config.sim.initial_angular_velocity = [0.0, w0, 0.0];
}

/// The moving mass and its spring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SprungMass {
    /// Moving mass m_m, in kg.
    pub mass: f64,
    /// Radius r_m, in m (below the frame's inradius).
    pub radius: f64,
    /// Spring stiffness k, in N/m.
    pub stiffness: f64,
    /// Damping c, in N s/m.
    pub damping: f64,
}

/// `frame` (`frame_mass` kg, solid) on flat ground with friction `mu`, with `sprung` on a
/// `body` suspension driven by `drive`, simulated for `duration` s.
pub fn with_mass(
    frame: Frame,
    frame_mass: f64,
    mu: f64,
    sprung: SprungMass,
    drive: DriveConfig,
    duration: f64,
) -> Config {
    Config {
        robust: None,
        servos: None,
        frame: frame.config(frame_mass),
        ground: GroundConfig {
            friction: mu,
            slope_deg: 0.0,
        },
        mass: Some(MassConfig {
            mass: sprung.mass,
            radius: sprung.radius,
            stiffness: Some(sprung.stiffness),
            damping: sprung.damping,
            suspension: "body".into(),
            quirks: SeedQuirks::none(),
            strings: None,
        }),
        drive: Some(drive),
        sim: SimConfig {
            duration,
            ..SimConfig::default()
        },
    }
}

/// A rest point sweeping along x from `centre - half_range` (at t = 0, at rest) to
/// `centre + half_range` (at t = pi / omega), through `centre` at its fastest,
/// `half_range * omega` m/s: x(t) = centre - half_range cos(omega t) (m, rad/s).
pub fn sweep_drive(centre: [f64; 2], half_range: f64, omega: f64) -> DriveConfig {
    DriveConfig {
        reference: "frame".into(),
        switch_phase: 0.0,
        cycles_per_face: 1,
        omega,
        r1: half_range,
        r2: 0.0,
        phi: 0.0,
        offset: centre,
        offset_axial: 0.0,
        heading: 0.0,
        theta0: PI,
        start_time: 0.0,
        encoding: "absolute".into(),
    }
}

/// Angular frequency of a [`step_drive`]'s ellipse, rad/s: so slow that the rest point stays
/// put to 1e-11 of the step over any validation run.
pub const STEP_DRIVE_OMEGA: f64 = 1e-6;

/// A rest point at `from` (x, z in m) until `at` s, then at `from + (dx, 0)` for good: the
/// ellipse of radius r1 = dx starts at angle 0 at `at` and turns at [`STEP_DRIVE_OMEGA`].
/// The mass starts at rest at its equilibrium below `from` and, after the step, oscillates
/// freely about the new rest point, released `-dx` from it.
pub fn step_drive(from: [f64; 2], dx: f64, at: f64) -> DriveConfig {
    DriveConfig {
        reference: "frame".into(),
        switch_phase: 0.0,
        cycles_per_face: 1,
        omega: STEP_DRIVE_OMEGA,
        r1: dx,
        r2: 0.0,
        phi: 0.0,
        offset: from,
        offset_axial: 0.0,
        heading: 0.0,
        theta0: 0.0,
        start_time: at,
        encoding: "absolute".into(),
    }
}

/// The configuration at step `dt` as TOML text (`polyroll simulate --config`).
pub fn toml_at(config: &Config, dt: f64) -> String {
    let mut c = config.clone();
    c.sim.dt = dt;
    c.to_toml()
}
