//! Mass properties of a rigid body: mass, centre of mass and inertia tensor, validated.

use crate::error::{BuildError, check};
use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

/// Mass m (kg), centre of mass c (m, in the body's reference frame) and inertia tensor I about
/// c (kg m^2, in the same frame). Valid by construction: m > 0, I symmetric positive definite
/// with principal moments obeying the triangle inequality I1 + I2 >= I3.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MassProperties {
    mass: f64,
    com: DVec3,
    inertia: DMat3,
}

impl MassProperties {
    /// Validates and builds. `com` in m, `inertia` in kg m^2 about `com`.
    pub fn new(mass: f64, com: DVec3, inertia: DMat3) -> Result<Self, BuildError> {
        check::positive("mass", mass, "kg")?;
        check::finite_vec("center_of_mass", com)?;
        check::finite_mat("inertia", inertia)?;
        let asym = (inertia - inertia.transpose()).abs().to_cols_array();
        let scale = inertia
            .abs()
            .to_cols_array()
            .iter()
            .fold(0.0f64, |a, b| a.max(*b));
        if asym.iter().any(|a| *a > 1e-9 * scale) {
            return Err(BuildError::BadInertia {
                field: "inertia".into(),
                reason: format!("not symmetric: {inertia:?}"),
            });
        }
        let (moments, _) = crate::inertia::principal_axes(inertia);
        let [a, b, c] = moments;
        if a <= 0.0 {
            return Err(BuildError::BadInertia {
                field: "inertia".into(),
                reason: format!("not positive definite: principal moments {moments:?} kg m^2"),
            });
        }
        if a + b < c * (1.0 - 1e-9) {
            return Err(BuildError::BadInertia {
                field: "inertia".into(),
                reason: format!(
                    "principal moments {moments:?} kg m^2 violate the triangle inequality \
                     I1 + I2 >= I3"
                ),
            });
        }
        Ok(Self { mass, com, inertia })
    }

    /// A uniform box of mass m (kg) and full side lengths `size` (m), centred at the origin.
    pub fn solid_box(mass: f64, size: DVec3) -> Result<Self, BuildError> {
        for (i, s) in size.to_array().iter().enumerate() {
            check::positive(format!("size[{i}]"), *s, "m")?;
        }
        let s2 = size * size;
        Self::new(
            mass,
            DVec3::ZERO,
            DMat3::from_diagonal(DVec3::new(s2.y + s2.z, s2.x + s2.z, s2.x + s2.y) * (mass / 12.0)),
        )
    }

    /// Mass m, in kg.
    pub fn mass(&self) -> f64 {
        self.mass
    }
    /// Centre of mass, in m, in the body's reference frame.
    pub fn center_of_mass(&self) -> DVec3 {
        self.com
    }
    /// Inertia about the centre of mass, in kg m^2.
    pub fn inertia(&self) -> DMat3 {
        self.inertia
    }

    /// The same body seen from a frame in which the body's reference frame is rotated by `q` and
    /// translated by `t`: c' = q c + t, I' = R I R^T.
    pub fn transformed(&self, q: glam::DQuat, t: DVec3) -> Self {
        let r = DMat3::from_quat(q);
        Self {
            mass: self.mass,
            com: q * self.com + t,
            inertia: r * self.inertia * r.transpose(),
        }
    }
}
