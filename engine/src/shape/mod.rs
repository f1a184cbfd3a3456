//! Collision shapes. Each is validated once at construction; queries then trust their input.

mod polyhedron;

pub use polyhedron::{ConvexPolyhedron, Face};

use crate::error::{BuildError, check};
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A collision shape, in the frame of the body that carries it (origin at the body's reference
/// point; for dynamic bodies the centre of mass).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A convex polyhedron: contacts at its vertices.
    Polyhedron(ConvexPolyhedron),
    /// A sphere of radius r (m) centred at the body's origin.
    Sphere {
        /// Radius, in m; > 0.
        radius: f64,
    },
    /// The half-space {x : normal . x <= offset} (the ground): a plane with any unit normal, so
    /// an incline is a rotated ground. Only on static or kinematic bodies.
    HalfSpace {
        /// Outward unit normal (pointing out of the ground, into the free space).
        normal: DVec3,
        /// Plane offset, in m.
        offset: f64,
    },
}

impl Shape {
    /// A sphere of radius `radius` (m).
    pub fn sphere(radius: f64) -> Result<Self, BuildError> {
        Ok(Self::Sphere {
            radius: check::positive("sphere.radius", radius, "m")?,
        })
    }

    /// The ground {x : n . x <= offset}, `normal` any non-zero vector (normalised here).
    pub fn half_space(normal: DVec3, offset: f64) -> Result<Self, BuildError> {
        check::finite_vec("half_space.normal", normal)?;
        if !offset.is_finite() {
            return Err(BuildError::OutOfRange {
                field: "half_space.offset".into(),
                value: offset,
                allowed: "finite m".into(),
            });
        }
        let len = normal.length();
        if len < 1e-12 {
            return Err(BuildError::OutOfRange {
                field: "half_space.normal.length()".into(),
                value: len,
                allowed: "(0, inf)".into(),
            });
        }
        Ok(Self::HalfSpace {
            normal: normal / len,
            offset,
        })
    }

    /// Flat ground through the origin with normal +z, tilted by `slope_rad` about the y axis so
    /// that "downhill" points toward +x.
    pub fn incline(slope_rad: f64) -> Result<Self, BuildError> {
        check::within(
            "slope",
            slope_rad,
            -std::f64::consts::FRAC_PI_2,
            std::f64::consts::FRAC_PI_2,
            "rad",
        )?;
        // Normal tilted toward +x: n = (sin, 0, cos); the surface descends toward +x.
        Self::half_space(DVec3::new(slope_rad.sin(), 0.0, slope_rad.cos()), 0.0)
    }
}
