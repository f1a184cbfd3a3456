//! Bodies: dynamic rigid bodies (6 DOF), point masses (3 DOF), static and kinematic bodies.

use crate::error::{BuildError, check};
use crate::mass::MassProperties;
use crate::shape::Shape;
use glam::{DMat3, DQuat, DVec3};
use std::sync::Arc;

/// Index of a body in its [`crate::Model`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BodyId(pub usize);

/// How a body moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyKind {
    /// A rigid body with mass and a full inertia tensor: 6 degrees of freedom.
    Dynamic,
    /// A point mass: 3 translational degrees of freedom, no rotation.
    PointMass,
    /// Fixed in the world, infinite mass.
    Static,
    /// Infinite mass, moved along a prescribed trajectory ([`PrescribedMotion`]).
    Kinematic,
}

/// Pose and velocity of a kinematic body as a function of time.
pub trait PrescribedMotion: Send + Sync {
    /// At time `t` (s): (position m, orientation, velocity m/s, angular velocity rad/s), world
    /// frame.
    fn at(&self, t: f64) -> (DVec3, DQuat, DVec3, DVec3);
}

impl<F> PrescribedMotion for F
where
    F: Fn(f64) -> (DVec3, DQuat, DVec3, DVec3) + Send + Sync,
{
    fn at(&self, t: f64) -> (DVec3, DQuat, DVec3, DVec3) {
        self(t)
    }
}

/// A body's constant parameters. Its position is its centre of mass and its frame is the frame
/// in which the inertia tensor and the shape are given.
#[derive(Clone)]
pub struct Body {
    pub(crate) name: String,
    pub(crate) kind: BodyKind,
    /// Mass, in kg (infinite for static/kinematic bodies: `inv_mass` = 0).
    pub(crate) mass: f64,
    /// 1/m, in 1/kg; 0 for static and kinematic bodies.
    pub(crate) inv_mass: f64,
    /// Inertia about the centre of mass, body frame, kg m^2 (zero for point masses).
    pub(crate) inertia: DMat3,
    /// Inverse inertia, body frame, 1/(kg m^2); zero unless dynamic.
    pub(crate) inv_inertia: DMat3,
    pub(crate) shape: Option<Shape>,
    pub(crate) prescribed: Option<Arc<dyn PrescribedMotion>>,
}

impl std::fmt::Debug for Body {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Body")
            .field("name", &self.name)
            .field("kind", &self.kind)
            .field("mass", &self.mass)
            .field("inertia", &self.inertia)
            .field("shape", &self.shape)
            .finish_non_exhaustive()
    }
}

impl Body {
    /// A dynamic rigid body. `mass` gives m, the centre of mass and the inertia about it in the
    /// shape's frame; the shape is re-expressed about the centre of mass, so the body's position
    /// is its centre of mass.
    pub fn dynamic(
        name: impl Into<String>,
        mass: MassProperties,
        shape: Option<Shape>,
    ) -> Result<Self, BuildError> {
        let inertia = mass.inertia();
        let inv_inertia = inertia.inverse();
        if !inv_inertia.is_finite() {
            return Err(BuildError::BadInertia {
                field: "inertia".into(),
                reason: "singular".into(),
            });
        }
        let com = mass.center_of_mass();
        let shape = shape.map(|s| recentre(s, com));
        Ok(Self {
            name: name.into(),
            kind: BodyKind::Dynamic,
            mass: mass.mass(),
            inv_mass: 1.0 / mass.mass(),
            inertia,
            inv_inertia,
            shape,
            prescribed: None,
        })
    }

    /// A point mass of `mass` kg, optionally with a sphere shape of `radius` m for contacts
    /// (the sphere does not rotate).
    pub fn point_mass(
        name: impl Into<String>,
        mass: f64,
        radius: Option<f64>,
    ) -> Result<Self, BuildError> {
        let name = name.into();
        check::positive(format!("{name}.mass"), mass, "kg")?;
        let shape = radius.map(Shape::sphere).transpose()?;
        Ok(Self {
            name,
            kind: BodyKind::PointMass,
            mass,
            inv_mass: 1.0 / mass,
            inertia: DMat3::ZERO,
            inv_inertia: DMat3::ZERO,
            shape,
            prescribed: None,
        })
    }

    /// A static body (typically the ground).
    pub fn fixed(name: impl Into<String>, shape: Option<Shape>) -> Self {
        Self {
            name: name.into(),
            kind: BodyKind::Static,
            mass: f64::INFINITY,
            inv_mass: 0.0,
            inertia: DMat3::ZERO,
            inv_inertia: DMat3::ZERO,
            shape,
            prescribed: None,
        }
    }

    /// A kinematic body moved along `motion`.
    pub fn kinematic(
        name: impl Into<String>,
        shape: Option<Shape>,
        motion: Arc<dyn PrescribedMotion>,
    ) -> Self {
        Self {
            name: name.into(),
            kind: BodyKind::Kinematic,
            mass: f64::INFINITY,
            inv_mass: 0.0,
            inertia: DMat3::ZERO,
            inv_inertia: DMat3::ZERO,
            shape,
            prescribed: Some(motion),
        }
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// How it moves.
    pub fn kind(&self) -> BodyKind {
        self.kind
    }
    /// Mass, in kg (infinite for static and kinematic bodies).
    pub fn mass(&self) -> f64 {
        self.mass
    }
    /// Inertia about the centre of mass, body frame, kg m^2.
    pub fn inertia(&self) -> DMat3 {
        self.inertia
    }
    /// Its collision shape, expressed about the centre of mass.
    pub fn shape(&self) -> Option<&Shape> {
        self.shape.as_ref()
    }
    /// True for dynamic bodies and point masses.
    pub fn is_movable(&self) -> bool {
        matches!(self.kind, BodyKind::Dynamic | BodyKind::PointMass)
    }
}

fn recentre(shape: Shape, com: DVec3) -> Shape {
    match shape {
        Shape::Polyhedron(p) => Shape::Polyhedron(p.transformed(DQuat::IDENTITY, -com)),
        other => other,
    }
}
