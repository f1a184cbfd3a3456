//! The model: constant parameters of a scene (bodies, springs, callbacks, collision pairs,
//! gravity, contact tuning), built and validated once by a [`ModelBuilder`].

use crate::body::{Body, BodyId, BodyKind};
use crate::contact::{CollisionPair, ContactParams, PairKind};
use crate::error::{BuildError, check};
use crate::force::{ForceCallback, Spring};
use crate::scheme::Stepping;
use crate::shape::Shape;
use crate::state::{BodyState, State};
use glam::DVec3;
use std::sync::Arc;

/// Standard gravity g, in m/s^2 (the report uses 9.81).
pub const STANDARD_GRAVITY: f64 = 9.81;

/// Constant parameters of a scene.
#[derive(Clone)]
pub struct Model {
    pub(crate) bodies: Vec<Body>,
    pub(crate) springs: Vec<Spring>,
    pub(crate) callbacks: Vec<Arc<dyn ForceCallback>>,
    pub(crate) pairs: Vec<CollisionPair>,
    pub(crate) gravity: DVec3,
    pub(crate) contact: ContactParams,
    pub(crate) stepping: Stepping,
}

impl std::fmt::Debug for Model {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Model")
            .field("bodies", &self.bodies)
            .field("springs", &self.springs.len())
            .field("callbacks", &self.callbacks.len())
            .field("pairs", &self.pairs)
            .field("gravity", &self.gravity)
            .field("contact", &self.contact)
            .field("stepping", &self.stepping)
            .finish()
    }
}

impl Model {
    /// The bodies, in index order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }
    /// The springs.
    pub fn springs(&self) -> &[Spring] {
        &self.springs
    }
    /// The collision pairs.
    pub fn pairs(&self) -> &[CollisionPair] {
        &self.pairs
    }
    /// Gravitational acceleration, world frame, m/s^2.
    pub fn gravity(&self) -> DVec3 {
        self.gravity
    }
    /// Contact tuning.
    pub fn contact_params(&self) -> &ContactParams {
        &self.contact
    }

    /// The same model with other contact tuning (validated by [`ContactParams::validate`] when
    /// built through [`ModelBuilder::contact_params`]; here the caller vouches for it).
    pub fn with_contact_params(mut self, params: ContactParams) -> Self {
        debug_assert!(params.validate().is_ok());
        self.contact = params;
        self
    }

    /// The time-stepping scheme and its parameters.
    pub fn stepping(&self) -> &Stepping {
        &self.stepping
    }

    /// The same model with another time-stepping scheme (validated by
    /// [`Stepping::validate`] when built through [`ModelBuilder::stepping`]).
    pub fn with_stepping(mut self, stepping: Stepping) -> Self {
        debug_assert!(stepping.validate().is_ok());
        self.stepping = stepping;
        self
    }

    /// The same model with one more force callback.
    pub fn with_callback(mut self, callback: Arc<dyn ForceCallback>) -> Self {
        self.callbacks.push(callback);
        self
    }

    /// Kinetic energy of every movable body, in J: 1/2 m v^2 + 1/2 w . I_world w.
    pub fn kinetic_energy(&self, state: &State) -> f64 {
        self.bodies
            .iter()
            .zip(&state.bodies)
            .filter(|(b, _)| b.is_movable())
            .map(|(b, s)| {
                let r = glam::DMat3::from_quat(s.orientation);
                let iw = r * b.inertia * r.transpose();
                0.5 * b.mass * s.velocity.length_squared()
                    + 0.5 * s.angular_velocity.dot(iw * s.angular_velocity)
            })
            .sum()
    }

    /// Potential energy of gravity and of the model's springs, in J.
    pub fn potential_energy(&self, state: &State) -> f64 {
        self.gravitational_energy(state) + self.spring_energy(state)
    }

    /// Gravitational potential energy -m g . x of every movable body, in J.
    pub fn gravitational_energy(&self, state: &State) -> f64 {
        self.bodies
            .iter()
            .zip(&state.bodies)
            .filter(|(b, _)| b.is_movable())
            .map(|(b, s)| -b.mass * self.gravity.dot(s.position))
            .sum::<f64>()
    }

    /// Elastic energy of the model's springs (not of force callbacks), in J.
    pub fn spring_energy(&self, state: &State) -> f64 {
        self.springs
            .iter()
            .map(|sp| sp.potential_energy(state.time, state))
            .sum::<f64>()
    }

    /// World angular momentum of body `i` about its centre of mass, N m s.
    pub fn angular_momentum(&self, state: &State, i: BodyId) -> DVec3 {
        let (b, s) = (&self.bodies[i.0], &state.bodies[i.0]);
        let r = glam::DMat3::from_quat(s.orientation);
        r * b.inertia * r.transpose() * s.angular_velocity
    }
}

/// Builds a [`Model`] and its initial [`State`], validating every input once.
pub struct ModelBuilder {
    model: Model,
    initial: Vec<BodyState>,
}

impl Default for ModelBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl ModelBuilder {
    /// An empty scene with gravity (0, 0, -9.81) m/s^2 and default contact tuning.
    pub fn new() -> Self {
        Self {
            model: Model {
                bodies: Vec::new(),
                springs: Vec::new(),
                callbacks: Vec::new(),
                pairs: Vec::new(),
                gravity: DVec3::new(0.0, 0.0, -STANDARD_GRAVITY),
                contact: ContactParams::default(),
                stepping: Stepping::default(),
            },
            initial: Vec::new(),
        }
    }

    /// Sets gravity, m/s^2, world frame.
    pub fn gravity(mut self, g: DVec3) -> Result<Self, BuildError> {
        self.model.gravity = check::finite_vec("gravity", g)?;
        Ok(self)
    }

    /// Sets the time-stepping scheme and its parameters.
    pub fn stepping(mut self, s: Stepping) -> Result<Self, BuildError> {
        s.validate()?;
        self.model.stepping = s;
        Ok(self)
    }

    /// Sets the contact tuning.
    pub fn contact_params(mut self, p: ContactParams) -> Result<Self, BuildError> {
        p.validate()?;
        self.model.contact = p;
        Ok(self)
    }

    /// Adds a body with its initial state; returns its id.
    pub fn add_body(&mut self, body: Body, initial: BodyState) -> Result<BodyId, BuildError> {
        let i = self.model.bodies.len();
        let name = body.name.clone();
        check::finite_vec(format!("body[{i}] '{name}'.position"), initial.position)?;
        check::finite_vec(format!("body[{i}] '{name}'.velocity"), initial.velocity)?;
        check::finite_vec(
            format!("body[{i}] '{name}'.angular_velocity"),
            initial.angular_velocity,
        )?;
        let q = initial.orientation;
        let qn = q.length();
        if !q.is_finite() || qn < 1e-12 {
            return Err(BuildError::NotFinite {
                field: format!("body[{i}] '{name}'.orientation"),
                value: format!("{q:?}"),
            });
        }
        if matches!(body.shape, Some(Shape::HalfSpace { .. }))
            && !matches!(body.kind, BodyKind::Static | BodyKind::Kinematic)
        {
            return Err(BuildError::BadReference {
                field: format!("body[{i}] '{name}'.shape"),
                reason: "a half-space must belong to a static or kinematic body".into(),
            });
        }
        let mut initial = initial;
        initial.orientation = q / qn;
        if body.kind == BodyKind::PointMass {
            initial.orientation = glam::DQuat::IDENTITY;
            initial.angular_velocity = DVec3::ZERO;
        }
        self.model.bodies.push(body);
        self.initial.push(initial);
        Ok(BodyId(i))
    }

    fn body_ref(&self, field: &str, id: BodyId) -> Result<&Body, BuildError> {
        self.model
            .bodies
            .get(id.0)
            .ok_or_else(|| BuildError::BadReference {
                field: field.into(),
                reason: format!(
                    "body {} does not exist ({} bodies)",
                    id.0,
                    self.model.bodies.len()
                ),
            })
    }

    /// Adds a spring-damper.
    pub fn add_spring(&mut self, spring: Spring) -> Result<(), BuildError> {
        for (end, at) in [("a", &spring.a), ("b", &spring.b)] {
            if let Some(id) = at.body {
                self.body_ref(&format!("spring[{}].{end}", self.model.springs.len()), id)?;
            }
        }
        self.model.springs.push(spring);
        Ok(())
    }

    /// Adds a force callback, run once per step.
    pub fn add_callback(&mut self, callback: Arc<dyn ForceCallback>) {
        self.model.callbacks.push(callback);
    }

    /// Lets bodies `a` and `b` touch with Coulomb friction `friction` (>= 0) and restitution
    /// `restitution` (in [0, 1]). The shape pair must be polyhedron/half-space or
    /// sphere/half-space (in either order).
    pub fn add_contact(
        &mut self,
        a: BodyId,
        b: BodyId,
        friction: f64,
        restitution: f64,
    ) -> Result<(), BuildError> {
        let field = format!("contact[{}]", self.model.pairs.len());
        check::non_negative(format!("{field}.friction"), friction, "")?;
        check::within(format!("{field}.restitution"), restitution, 0.0, 1.0, "")?;
        let sa = self.body_ref(&field, a)?.shape.clone();
        let sb = self.body_ref(&field, b)?.shape.clone();
        let (a, b, kind) = match (&sa, &sb) {
            (Some(Shape::Polyhedron(_)), Some(Shape::HalfSpace { .. })) => {
                (a, b, PairKind::PolyhedronHalfSpace)
            }
            (Some(Shape::HalfSpace { .. }), Some(Shape::Polyhedron(_))) => {
                (b, a, PairKind::PolyhedronHalfSpace)
            }
            (Some(Shape::Sphere { .. }), Some(Shape::HalfSpace { .. })) => {
                (a, b, PairKind::SphereHalfSpace)
            }
            (Some(Shape::HalfSpace { .. }), Some(Shape::Sphere { .. })) => {
                (b, a, PairKind::SphereHalfSpace)
            }
            _ => {
                return Err(BuildError::BadReference {
                    field,
                    reason: format!(
                        "no contact between shapes {} and {}; supported: polyhedron or sphere \
                         against a half-space (use add_containment for a sphere inside a frame)",
                        shape_name(&sa),
                        shape_name(&sb)
                    ),
                });
            }
        };
        self.push_pair(a, b, kind, friction, restitution)
    }

    /// Keeps the sphere of body `sphere` inside the convex polyhedron of body `frame` (contact
    /// with its inner faces), with friction `friction` (>= 0).
    pub fn add_containment(
        &mut self,
        sphere: BodyId,
        frame: BodyId,
        friction: f64,
    ) -> Result<(), BuildError> {
        let field = format!("contact[{}]", self.model.pairs.len());
        check::non_negative(format!("{field}.friction"), friction, "")?;
        let ss = self.body_ref(&field, sphere)?.shape.clone();
        let sf = self.body_ref(&field, frame)?.shape.clone();
        if !matches!(ss, Some(Shape::Sphere { .. })) || !matches!(sf, Some(Shape::Polyhedron(_))) {
            return Err(BuildError::BadReference {
                field,
                reason: format!(
                    "containment needs a sphere inside a polyhedron, got {} in {}",
                    shape_name(&ss),
                    shape_name(&sf)
                ),
            });
        }
        self.push_pair(sphere, frame, PairKind::SphereInPolyhedron, friction, 0.0)
    }

    fn push_pair(
        &mut self,
        a: BodyId,
        b: BodyId,
        kind: PairKind,
        friction: f64,
        restitution: f64,
    ) -> Result<(), BuildError> {
        if a == b {
            return Err(BuildError::BadReference {
                field: format!("contact[{}]", self.model.pairs.len()),
                reason: "a body cannot touch itself".into(),
            });
        }
        let reach = match &self.model.bodies[a.0].shape {
            Some(crate::shape::Shape::Polyhedron(poly)) => poly
                .vertices()
                .iter()
                .map(|v| v.length())
                .fold(0.0, f64::max),
            Some(crate::shape::Shape::Sphere { radius }) => *radius,
            _ => 0.0,
        };
        self.model.pairs.push(CollisionPair {
            a: a.0,
            b: b.0,
            kind,
            friction,
            restitution,
            reach,
        });
        Ok(())
    }

    /// The model and its initial state.
    pub fn build(self) -> (Model, State) {
        let state = State {
            time: 0.0,
            step: 0,
            bodies: self.initial,
            contacts: Vec::new(),
        };
        (self.model, state)
    }
}

fn shape_name(s: &Option<Shape>) -> &'static str {
    match s {
        None => "none",
        Some(Shape::Polyhedron(_)) => "polyhedron",
        Some(Shape::Sphere { .. }) => "sphere",
        Some(Shape::HalfSpace { .. }) => "half-space",
    }
}
