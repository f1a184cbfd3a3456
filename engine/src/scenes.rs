//! Shared scene builders, used by tests, benchmarks and examples: a box on the ground or an
//! incline, a regular prism, and the robot's scene (a prism with a spring-driven point mass).

use crate::body::{Body, BodyId};
use crate::error::{BuildError, check};
use crate::force::{AnchorPoint, Attachment, Spring};
use crate::mass::MassProperties;
use crate::model::{Model, ModelBuilder};
use crate::shape::{ConvexPolyhedron, Shape};
use crate::state::{BodyState, State};
use glam::{DQuat, DVec3};
use std::f64::consts::PI;
use std::sync::Arc;

/// A built scene: model, initial state and the ids that matter.
#[derive(Debug, Clone)]
pub struct Scene {
    /// The model.
    pub model: Arc<Model>,
    /// The initial state.
    pub state: State,
    /// The ground (static, half-space).
    pub ground: BodyId,
    /// The frame or box.
    pub frame: BodyId,
    /// The moving mass, if any.
    pub mass: Option<BodyId>,
}

/// Vertices of a regular n-gon prism with side `side` (m) and extrusion `length` (m) along y,
/// centred at the origin, resting on a face: vertex i of each end sits at the angle
/// -pi/2 + 2 pi (i + 1/2) / n about y (as in the report's C++ listing), so face 0 is the bottom.
pub fn prism_vertices(n: usize, side: f64, length: f64) -> Result<Vec<DVec3>, BuildError> {
    if n < 3 {
        return Err(BuildError::OutOfRange {
            field: "prism.sides".into(),
            value: n as f64,
            allowed: "[3, 64]".into(),
        });
    }
    check::positive("prism.edge_length", side, "m")?;
    check::positive("prism.length", length, "m")?;
    let circumradius = side / (2.0 * (PI / n as f64).sin());
    let mut v = Vec::with_capacity(2 * n);
    for y in [-0.5 * length, 0.5 * length] {
        for i in 0..n {
            let a = -PI / 2.0 + 2.0 * PI * (i as f64 + 0.5) / n as f64;
            v.push(DVec3::new(
                circumradius * a.cos(),
                y,
                circumradius * a.sin(),
            ));
        }
    }
    Ok(v)
}

/// A uniform solid regular prism as a dynamic body (see [`prism_vertices`]).
pub fn solid_prism(
    name: &str,
    n: usize,
    side: f64,
    length: f64,
    mass: f64,
) -> Result<Body, BuildError> {
    let poly = ConvexPolyhedron::from_points(&prism_vertices(n, side, length)?)?;
    let mp = poly.solid_mass_properties(mass)?;
    Body::dynamic(name, mp, Some(Shape::Polyhedron(poly)))
}

fn ground_builder(slope: f64) -> Result<(ModelBuilder, BodyId), BuildError> {
    let mut b = ModelBuilder::new();
    let ground = b.add_body(
        Body::fixed("ground", Some(Shape::incline(slope)?)),
        BodyState::at(DVec3::ZERO),
    )?;
    Ok((b, ground))
}

/// A uniform box of `mass` kg and side lengths `size` (m) resting flat on horizontal ground
/// with friction `mu`.
pub fn box_on_ground(mass: f64, size: DVec3, mu: f64) -> Result<Scene, BuildError> {
    box_on_incline(mass, size, 0.0, mu)
}

/// The same box at rest on an incline of `slope` rad (downhill toward +x), its bottom face on the
/// slope.
pub fn box_on_incline(mass: f64, size: DVec3, slope: f64, mu: f64) -> Result<Scene, BuildError> {
    let (mut b, ground) = ground_builder(slope)?;
    let h = size * 0.5;
    let mut pts = Vec::with_capacity(8);
    for x in [-h.x, h.x] {
        for y in [-h.y, h.y] {
            for z in [-h.z, h.z] {
                pts.push(DVec3::new(x, y, z));
            }
        }
    }
    let poly = ConvexPolyhedron::from_points(&pts)?;
    let body = Body::dynamic(
        "box",
        MassProperties::solid_box(mass, size)?,
        Some(Shape::Polyhedron(poly)),
    )?;
    let q = DQuat::from_rotation_y(slope);
    let normal = q * DVec3::Z;
    let frame = b.add_body(
        body,
        BodyState {
            orientation: q,
            ..BodyState::at(normal * h.z)
        },
    )?;
    finish(b, ground, frame, None, mu)
}

/// The scene of builder `b`: its ground, frame (touching the ground with friction `mu`, no
/// restitution) and moving mass.
fn finish(
    mut b: ModelBuilder,
    ground: BodyId,
    frame: BodyId,
    mass: Option<BodyId>,
    mu: f64,
) -> Result<Scene, BuildError> {
    b.add_contact(frame, ground, mu, 0.0)?;
    let (model, state) = b.build();
    Ok(Scene {
        model: Arc::new(model),
        state,
        ground,
        frame,
        mass,
    })
}

/// A uniform solid regular prism (n sides of `side` m, `length` m along y, `mass` kg) resting on
/// its bottom face on an incline of `slope` rad with friction `mu`.
pub fn prism_on_incline(
    n: usize,
    side: f64,
    length: f64,
    mass: f64,
    slope: f64,
    mu: f64,
) -> Result<Scene, BuildError> {
    let (mut b, ground) = ground_builder(slope)?;
    let body = solid_prism("prism", n, side, length, mass)?;
    let inradius = side / (2.0 * (PI / n as f64).tan());
    let q = DQuat::from_rotation_y(slope);
    let frame = b.add_body(
        body,
        BodyState {
            orientation: q,
            ..BodyState::at(q * DVec3::new(0.0, 0.0, inradius))
        },
    )?;
    finish(b, ground, frame, None, mu)
}

/// A generic scene of the engine's moving-anchor spring, for its own tests (determinism, no
/// allocation): a solid prism with a point mass that a zero-length spring of stiffness
/// k = m w^2 pulls toward an anchor moving around an ellipse fixed in the prism. It is not the
/// robot: the robot's drive, suspension and spring laws live in the model crate
/// (`polyroll_model::Robot`), and its benchmarks go through the presets.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrivenMassScene {
    /// Number of sides n.
    pub sides: usize,
    /// Side length l, in m.
    pub side: f64,
    /// Extrusion length, in m.
    pub length: f64,
    /// Frame mass m_f, in kg.
    pub frame_mass: f64,
    /// Moving mass m_m, in kg.
    pub moving_mass: f64,
    /// Drive frequency w, in rad/s.
    pub omega: f64,
    /// Ellipse radii r1, r2 in m (in the x-z plane of the frame).
    pub radii: [f64; 2],
    /// Ellipse angle phi, in rad.
    pub phi: f64,
    /// Ellipse centre p0 in the frame (x, z), in m.
    pub centre: [f64; 2],
    /// Ground friction mu.
    pub friction: f64,
}

impl Default for DrivenMassScene {
    fn default() -> Self {
        Self {
            sides: 8,
            side: 0.25,
            length: 0.3,
            frame_mass: 1.0,
            moving_mass: 1.4,
            omega: 12.0,
            radii: [0.12, 0.03],
            phi: 0.3,
            centre: [0.0, 0.0],
            friction: 0.8,
        }
    }
}

impl DrivenMassScene {
    /// Builds the scene, the frame at rest on a face and the mass at its sagged rest point.
    pub fn build(&self) -> Result<Scene, BuildError> {
        let (mut b, ground) = ground_builder(0.0)?;
        let body = solid_prism("frame", self.sides, self.side, self.length, self.frame_mass)?;
        let inradius = self.side / (2.0 * (PI / self.sides as f64).tan());
        let frame = b.add_body(body, BodyState::at(DVec3::new(0.0, 0.0, inradius)))?;
        let k = self.moving_mass * self.omega * self.omega;
        let sag = crate::model::STANDARD_GRAVITY / (self.omega * self.omega);
        let p0 = DVec3::new(self.centre[0], 0.0, self.centre[1]);
        let mass = b.add_body(
            Body::point_mass("moving mass", self.moving_mass, None)?,
            BodyState::at(DVec3::new(0.0, 0.0, inradius) + p0 + DVec3::new(0.0, 0.0, -sag)),
        )?;
        let (w, [r1, r2], phi) = (self.omega, self.radii, self.phi);
        // Eq. 2 in the frame's x-z plane: p = p0 + R(phi) (r1 cos wt, r2 sin wt).
        let path = move |t: f64| {
            let (c, s) = ((w * t).cos(), (w * t).sin());
            let (cp, sp) = (phi.cos(), phi.sin());
            let x = r1 * c * cp - r2 * s * sp;
            let z = r1 * c * sp + r2 * s * cp;
            let vx = w * (-r1 * s * cp - r2 * c * sp);
            let vz = w * (-r1 * s * sp + r2 * c * cp);
            (p0 + DVec3::new(x, 0.0, z), DVec3::new(vx, 0.0, vz))
        };
        b.add_spring(Spring::new(
            Attachment::body(mass, DVec3::ZERO),
            Attachment {
                body: Some(frame),
                point: AnchorPoint::Moving(Arc::new(path)),
            },
            0.0,
            k,
            0.0,
        )?)?;
        finish(b, ground, frame, Some(mass), self.friction)
    }
}
