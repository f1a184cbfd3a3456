//! String kinematics: where each string is anchored on the frame, where it leaves the moving
//! mass, and its length for a given position of the mass centre.
//!
//! This file owns the geometry of the report's Eq. 13 (report, "Control"): "finding the position
//! of each of the twelve locations where the string left contact with the moving mass, and
//! comparing it to the position of the vertices of the frame". In the frame's body coordinates
//! (origin at the frame centroid, the model's rest pose):
//!
//! ```text
//! A_i                      anchor of string i on the frame (an icosahedron vertex; for the
//!                          octagon the middle of every second longitudinal edge), m
//! u_i = A_i / |A_i|        unit direction from the mass centre to the exit point, fixed on the
//!                          mass (the mass does not turn relative to the frame in the model)
//! E_i(c) = c + r_e u_i     exit point for the mass centre at c, m
//! D_i(c) = |A_i - E_i(c)|  anchor-to-exit distance (string plus spring), m
//! ```
//!
//! For the icosahedron the exits are the face centres of the moving mass's dodecahedral shell
//! (a dodecahedron's 12 face normals point at an icosahedron's 12 vertices), at the shell's face
//! inradius `r_e`; for the octagon they are the face centres of its square moving mass, one
//! toward each of the 4 anchors. The directions come from the model
//! ([`polyroll_model::suspension::Suspension::Strings`]), so the schedule and the simulated
//! strings agree by construction.

use glam::DVec3;
use polyroll_model::Robot;
use polyroll_model::config::{Config, StringsConfig};
use polyroll_model::suspension::Suspension;

use crate::error::{HardwareError, check_finite, check_non_negative, check_range};

/// Tolerance on |u_i| = 1 for an exit direction, dimensionless.
const UNIT_TOLERANCE: f64 = 1e-9;

/// The anchors and exit points of the strings: one per servo, in servo order.
#[derive(Debug, Clone, PartialEq)]
pub struct StringGeometry {
    anchors_m: Vec<DVec3>,
    exit_dirs: Vec<DVec3>,
    exit_radius_m: f64,
}

impl StringGeometry {
    /// Validates and builds the geometry. `anchors_m`: the anchors A_i on the frame, body frame
    /// about the centroid, in m, finite; `exit_dirs`: the unit directions u_i (one per anchor,
    /// |u_i| = 1 within 1e-9); `exit_radius_m`: r_e, in m, finite and >= 0. At least one string.
    pub fn new(
        anchors_m: Vec<DVec3>,
        exit_dirs: Vec<DVec3>,
        exit_radius_m: f64,
    ) -> Result<Self, HardwareError> {
        if anchors_m.is_empty() || anchors_m.len() != exit_dirs.len() {
            return Err(HardwareError::InvalidSchedule {
                reason: format!(
                    "{} anchors and {} exit directions: need the same number, at least 1",
                    anchors_m.len(),
                    exit_dirs.len()
                ),
            });
        }
        for (i, (anchor, dir)) in anchors_m.iter().zip(&exit_dirs).enumerate() {
            for (axis, value) in ["x", "y", "z"].into_iter().zip(anchor.to_array()) {
                check_finite(&format!("anchor {i} {axis}"), value, "m")?;
            }
            check_range(
                &format!("exit direction {i} length"),
                dir.length(),
                1.0 - UNIT_TOLERANCE,
                1.0 + UNIT_TOLERANCE,
                "",
            )?;
        }
        check_non_negative("exit_radius_m", exit_radius_m, "m")?;
        Ok(Self {
            anchors_m,
            exit_dirs,
            exit_radius_m,
        })
    }

    /// The strings of a robot built with `mass.suspension = "strings"`: its anchors, exit
    /// directions and exit radius, in the model's order (servo `k` drives string `k`).
    pub fn from_robot(robot: &Robot) -> Result<Self, HardwareError> {
        let Some(drive) = &robot.drive else {
            return Err(HardwareError::InvalidSchedule {
                reason: "the configuration has no [mass] and [drive]: nothing to schedule".into(),
            });
        };
        match &drive.suspension {
            Suspension::Strings {
                anchors,
                exits,
                exit_radius,
                ..
            } => Self::new(anchors.clone(), exits.clone(), *exit_radius),
            Suspension::Spring { .. } => Err(HardwareError::InvalidSchedule {
                reason: format!(
                    "mass.suspension = {:?} has no strings; the schedule needs \"strings\" \
                     (with [mass.strings])",
                    robot
                        .config
                        .mass
                        .as_ref()
                        .map_or("none", |m| m.suspension.as_str())
                ),
            }),
        }
    }

    /// Number of strings (= servos).
    pub fn string_count(&self) -> usize {
        self.anchors_m.len()
    }

    /// Anchor A_i, body frame, in m.
    pub fn anchor_m(&self, i: usize) -> DVec3 {
        self.anchors_m[i]
    }

    /// Unit exit direction u_i, body frame.
    pub fn exit_dir(&self, i: usize) -> DVec3 {
        self.exit_dirs[i]
    }

    /// Exit radius r_e, in m.
    pub fn exit_radius_m(&self) -> f64 {
        self.exit_radius_m
    }

    /// Exit point E_i = c + r_e u_i of string `i` for the mass centre at `mass_centre_m`
    /// (body frame, m), in m.
    pub fn exit_point_m(&self, i: usize, mass_centre_m: DVec3) -> DVec3 {
        mass_centre_m + self.exit_dirs[i] * self.exit_radius_m
    }

    /// Anchor-to-exit distance D_i = |A_i - E_i(c)| of string `i` (the square root of Eq. 13),
    /// in m, for the mass centre at `mass_centre_m` (body frame, m).
    pub fn length_m(&self, i: usize, mass_centre_m: DVec3) -> f64 {
        (self.anchors_m[i] - self.exit_point_m(i, mass_centre_m)).length()
    }

    /// Every D_i for the mass centre at `mass_centre_m`, in m, into `out` (one per string).
    pub fn lengths_m(&self, mass_centre_m: DVec3, out: &mut [f64]) {
        debug_assert_eq!(out.len(), self.string_count());
        for (i, length) in out.iter_mut().enumerate() {
            *length = self.length_m(i, mass_centre_m);
        }
    }
}

/// A configuration whose robot has strings, for the kinematics of a design that has none.
///
/// A `strings` configuration comes back unchanged except for `exit_radius_m` (m) if given. Any
/// other suspension becomes `strings` with the anchors the prototype would use (every vertex;
/// every second side for a prism), exit radius `exit_radius_m` or else the mass radius, and a
/// spring stiffness equal to the configuration's `k` (only the geometry matters for a schedule:
/// the closed-loop check of such a converted design is not the original design's physics).
pub fn with_string_suspension(
    config: &Config,
    exit_radius_m: Option<f64>,
) -> Result<Config, HardwareError> {
    let mut config = config.clone();
    let (Some(mass), Some(drive)) = (config.mass.as_mut(), config.drive.as_ref()) else {
        return Err(HardwareError::InvalidSchedule {
            reason: "the configuration has no [mass] and [drive]: nothing to schedule".into(),
        });
    };
    if let Some(radius) = exit_radius_m {
        check_range("exit_radius_m", radius, 0.0, mass.radius, "m")?;
    }
    if mass.suspension == "strings" {
        if let (Some(strings), Some(radius)) = (mass.strings.as_mut(), exit_radius_m) {
            strings.exit_radius = radius;
        }
        return Ok(config);
    }
    // Eq. 4's default k = m_m w^2 unless given (the model checks its range when built).
    let stiffness = mass
        .stiffness
        .unwrap_or(mass.mass * drive.omega * drive.omega);
    mass.suspension = "strings".into();
    mass.strings = Some(StringsConfig {
        anchors: if config.frame.shape == "prism" {
            "alternate_sides".into()
        } else {
            "vertices".into()
        },
        spring_stiffness: stiffness,
        spring_rest_length: 0.0,
        exit_radius: exit_radius_m.unwrap_or(mass.radius),
        pretension: 5.0,
        trims: Vec::new(),
    });
    Ok(config)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn length_is_anchor_to_exit_distance() {
        let geometry = StringGeometry::new(
            vec![DVec3::new(0.3, 0.0, 0.0), DVec3::new(0.0, 0.0, -0.3)],
            vec![DVec3::X, -DVec3::Z],
            0.05,
        )
        .unwrap();
        // Centre at the origin: 0.3 - 0.05 for both.
        assert!((geometry.length_m(0, DVec3::ZERO) - 0.25).abs() < 1e-15);
        // Moving 0.02 m toward +x shortens string 0 by 0.02 and lengthens string 1 to the
        // hypotenuse sqrt(0.25^2 + 0.02^2).
        let c = DVec3::new(0.02, 0.0, 0.0);
        assert!((geometry.length_m(0, c) - 0.23).abs() < 1e-15);
        assert!(
            (geometry.length_m(1, c) - (0.25f64.powi(2) + 0.02f64.powi(2)).sqrt()).abs() < 1e-15
        );
    }

    #[test]
    fn rejects_inconsistent_input() {
        assert!(StringGeometry::new(vec![DVec3::X], vec![], 0.0).is_err());
        assert!(StringGeometry::new(vec![DVec3::X], vec![DVec3::X * 2.0], 0.0).is_err());
        assert!(StringGeometry::new(vec![DVec3::X], vec![DVec3::X], -0.1).is_err());
        assert!(StringGeometry::new(vec![DVec3::NAN], vec![DVec3::X], 0.1).is_err());
    }
}
