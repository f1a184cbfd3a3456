//! The robot: a validated configuration resolved to absolute units and built into an engine
//! scene (ground, frame, moving mass, suspension).

use crate::config::{Config, DriveConfig, InertiaValue, MassValue};
use crate::drive::Ellipse;
use crate::error::ModelError;
use crate::face_sequence::FaceSequence;
use crate::frame::{FrameGeometry, FrameInertia, FrameShape, report_frame_mass};
use crate::suspension::{Drive, FaceReference, Suspension, Trim};
use glam::{DQuat, DVec3};
use polyroll_engine::{
    Body, BodyId, BodyState, Model, ModelBuilder, STANDARD_GRAVITY, Shape, State,
};
use std::sync::Arc;

/// A robot ready to simulate.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The configuration it was built from.
    pub config: Config,
    /// The frame's geometry (rest pose: centroid at the origin, bottom face down).
    pub geometry: FrameGeometry,
    /// Frame mass m_f, kg.
    pub frame_mass: f64,
    /// The drive and suspension, if there is a moving mass.
    pub drive: Option<Drive>,
    /// Moving mass m_m (kg) and radius r_m (m).
    pub moving_mass: Option<(f64, f64)>,
    /// The engine model.
    pub model: Arc<Model>,
    /// The initial state.
    pub state: State,
    /// Body ids.
    pub ground: BodyId,
    /// The frame.
    pub frame: BodyId,
    /// The moving mass.
    pub mass: Option<BodyId>,
    /// The ground's outward unit normal (world).
    pub ground_normal: DVec3,
}

/// Absolute drive: (ellipse centre p0 [m], ellipse) from the configuration's encoding.
/// `r_i` inradius, `r_m` mass radius, `sag` = m_m g / k (m).
pub fn resolve_drive(
    d: &DriveConfig,
    r_i: f64,
    r_m: f64,
    sag: f64,
    quirks: &crate::config::SeedQuirks,
) -> (DVec3, Ellipse) {
    let (centre, scale) = match d.encoding.as_str() {
        // Eq. 5-6: p0 = p0_rel (r_i - r_m - g/w^2), r = r_rel (r_i - r_m - |p0|).
        "relative" => {
            let s0 = r_i - r_m - STANDARD_GRAVITY / (d.omega * d.omega);
            let p0 = DVec3::new(d.offset[0] * s0, d.offset_axial * s0, d.offset[1] * s0);
            (p0, (r_i - r_m - p0.length()).max(0.0))
        }
        // The C++ listing: offset = rel * r_i (second gene along the axis, a quirk),
        // reduced = r_i - r_m - |offset| - m g[2]/k with g[2] < 0 (sag added, a quirk).
        "report_cpp" => {
            let (x, second) = (d.offset[0] * r_i, d.offset[1] * r_i);
            let p0 = if quirks.offset_gene_along_axis {
                DVec3::new(x, second, 0.0)
            } else {
                DVec3::new(x, 0.0, second)
            };
            let sag_term = if quirks.sag_added { sag } else { -sag };
            (p0, (r_i - r_m - p0.length() + sag_term).max(0.0))
        }
        _ => (DVec3::new(d.offset[0], d.offset_axial, d.offset[1]), 1.0),
    };
    let ellipse = Ellipse {
        omega: d.omega,
        r1: d.r1 * scale,
        r2: d.r2 * scale,
        phi: d.phi,
        theta0: d.theta0,
        heading: d.heading,
        start_time: d.start_time,
    };
    (centre, ellipse)
}

/// Smallest moving-mass to frame-mass ratio a robot may have.
pub const MIN_MASS_RATIO: f64 = 1e-3;
/// Largest moving-mass to frame-mass ratio a robot may have.
pub const MAX_MASS_RATIO: f64 = 1e3;

impl Robot {
    /// Builds the robot from a validated configuration.
    pub fn build(config: &Config) -> Result<Self, ModelError> {
        config.validate()?;
        let f0 = &config.frame;
        let shape = FrameShape::from_name(&f0.shape, f0.sides, f0.length)?;
        let f = &config.frame;
        let geometry = FrameGeometry::new(&shape, f.edge_length)?;
        let frame_mass = match &f.mass {
            MassValue::Kg(m) => *m,
            MassValue::Law(_) => {
                let n = match shape {
                    FrameShape::Prism { sides, .. } => sides,
                    _ => geometry.face_count(),
                };
                report_frame_mass(n, f.edge_length)
            }
        };
        if let Some(m) = &config.mass {
            // The moving mass and the frame meet in the contact solve through the springs: far
            // apart, its Delassus matrix is too ill-conditioned for the exact solvers and every
            // step falls to clarabel (about 0.1 s a step at 1e9), so such designs are refused.
            let ratio = m.mass / frame_mass;
            if !(MIN_MASS_RATIO..=MAX_MASS_RATIO).contains(&ratio) {
                return Err(ModelError::range(
                    "mass.mass / frame mass",
                    format!("{ratio:.3e} ({} kg / {frame_mass} kg)", m.mass),
                    format!(
                        "[{MIN_MASS_RATIO}, {MAX_MASS_RATIO}] (beyond it the contact solve is \
                         ill-conditioned and a rollout would take hours)"
                    ),
                ));
            }
        }
        let inertia = match &f.inertia {
            InertiaValue::Principal(p) => FrameInertia::Principal(*p),
            InertiaValue::Model(s) if s == "shell" => FrameInertia::Shell,
            InertiaValue::Model(s) if s == "rods" => FrameInertia::Rods,
            InertiaValue::Model(_) => FrameInertia::Solid,
        };
        let mp = geometry.mass_properties(frame_mass, &inertia)?;
        let r_i = geometry.inradius();
        let slope = config.ground.slope_deg.to_radians();
        let q0 = DQuat::from_rotation_y(slope);
        let ground_normal = q0 * DVec3::Z;
        let scheme = polyroll_engine::Scheme::from_name(&config.sim.scheme).ok_or_else(|| {
            ModelError::range("sim.scheme", &config.sim.scheme, "midpoint | euler")
        })?;
        let mut b = ModelBuilder::new().stepping(polyroll_engine::Stepping {
            scheme,
            localize_impacts: config.sim.localize_impacts,
            gap_tolerance: config.sim.gap_tolerance,
            impact_speed: config.sim.impact_speed,
            ..Default::default()
        })?;
        let ground = b.add_body(
            Body::fixed("ground", Some(Shape::incline(slope)?)),
            BodyState::at(DVec3::ZERO),
        )?;
        let sim = &config.sim;
        let frame = b.add_body(
            Body::dynamic(
                "frame",
                mp,
                Some(Shape::Polyhedron(geometry.polyhedron().clone())),
            )?,
            BodyState {
                position: q0 * DVec3::new(0.0, 0.0, r_i),
                orientation: q0,
                velocity: DVec3::from_array(sim.initial_velocity),
                angular_velocity: DVec3::from_array(sim.initial_angular_velocity),
            },
        )?;
        b.add_contact(frame, ground, config.ground.friction, 0.0)?;
        let (mut drive, mut moving_mass, mut mass_id) = (None, None, None);
        let mut sag_at_start = 0.0;
        if let (Some(m), Some(d)) = (&config.mass, &config.drive) {
            if m.radius >= r_i {
                return Err(ModelError::range(
                    "mass.radius",
                    m.radius,
                    format!("(0, {r_i}) m (below the frame's inradius r_i)"),
                ));
            }
            let k = m.stiffness.unwrap_or(m.mass * d.omega * d.omega);
            let sag = m.mass * STANDARD_GRAVITY / k;
            let (centre, ellipse) = resolve_drive(d, r_i, m.radius, sag, &m.quirks);
            // The rest-point path must stay inside the space left for the mass (r_i - r_m).
            let room = r_i - m.radius;
            let reach = (0..360)
                .map(|i| {
                    let t = ellipse.start_time
                        + i as f64 / 360.0 * std::f64::consts::TAU / ellipse.omega;
                    (centre + ellipse.offset(t)).length()
                })
                .fold(centre.length(), f64::max);
            if reach > room * (1.0 + 1e-9) {
                return Err(ModelError::Inconsistent(format!(
                    "the drive's rest point reaches {reach:.4} m from the centroid, beyond \
                     r_i - r_m = {room:.4} m (drive.offset, drive.r1, drive.r2)"
                )));
            }
            let frame_pos = q0 * DVec3::new(0.0, 0.0, r_i);
            // The mass starts where it hangs: g m / k below its rest point, with k the
            // suspension's vertical stiffness (for strings, sum k_s (u_i . z)^2 over the strings'
            // directions u_i, 4 k_s for an icosahedron's 12).
            let start_sag = match (m.suspension.as_str(), &m.strings) {
                ("strings", Some(st)) => {
                    let k_z: f64 = string_anchors(&geometry, &shape, &st.anchors)?
                        .iter()
                        .map(|a| st.spring_stiffness * a.normalize_or_zero().z.powi(2))
                        .sum();
                    m.mass * STANDARD_GRAVITY / k_z.max(1e-12)
                }
                _ => sag,
            };
            // Placed at its rest point once the drive exists (below): the rest point turns with
            // the frame (a slope) and with the drive's reference (a heading).
            let start = frame_pos + centre + ellipse.offset(0.0) - DVec3::new(0.0, 0.0, start_sag);
            sag_at_start = start_sag;
            let strings = m.suspension == "strings";
            let mass = b.add_body(
                Body::point_mass(
                    "moving mass",
                    m.mass,
                    if strings { Some(m.radius) } else { None },
                )?,
                BodyState::at(start),
            )?;
            let suspension = match m.suspension.as_str() {
                "seed" => Suspension::Spring {
                    stiffness: k,
                    damping: m.damping,
                    rotates_with_frame: !m.quirks.world_fixed_rest_point,
                    arm_includes_ellipse: !m.quirks.torque_arm_without_ellipse,
                },
                "body" => Suspension::Spring {
                    stiffness: k,
                    damping: m.damping,
                    rotates_with_frame: true,
                    arm_includes_ellipse: true,
                },
                _ => {
                    let s = m.strings.as_ref().ok_or_else(|| {
                        ModelError::Config("mass.strings is required for strings".into())
                    })?;
                    let anchors = string_anchors(&geometry, &shape, &s.anchors)?;
                    let exits = anchors.iter().map(|a| a.normalize_or_zero()).collect();
                    b.add_containment(mass, frame, 0.3)?;
                    if s.trims.len() > anchors.len() {
                        return Err(ModelError::Config(format!(
                            "mass.strings.trims has {} entries: at most one per string, {} \
                             for this design",
                            s.trims.len(),
                            anchors.len()
                        )));
                    }
                    let trims = s.trims.iter().map(|t| Trim::new(t[0], t[1])).collect();
                    Suspension::Strings {
                        anchors,
                        exits,
                        exit_radius: s.exit_radius,
                        stiffness: s.spring_stiffness,
                        rest_length: s.spring_rest_length,
                        pretension: s.pretension,
                        damping: m.damping,
                        schedule: None,
                        trims,
                    }
                }
            };
            let face_reference = match d.reference.as_str() {
                "frame" => None,
                reference => {
                    let poly = geometry.polyhedron();
                    let loops = poly
                        .faces()
                        .iter()
                        .map(|fc| fc.vertices.iter().map(|&i| poly.vertices()[i]).collect())
                        .collect();
                    let mut r = FaceReference::new(
                        geometry.face_normals().collect(),
                        loops,
                        geometry.bottom_face(),
                        ground_normal,
                        reference == "heading",
                    );
                    if reference == "sequence" {
                        r.sequence = Some(FaceSequence::new(
                            poly,
                            geometry.bottom_face(),
                            geometry.front_face(),
                            ellipse.omega,
                            ellipse.start_time,
                            d.switch_phase,
                            d.cycles_per_face,
                        )?);
                    }
                    Some(r)
                }
            };
            let dr = Drive {
                suspension,
                centre,
                ellipse,
                frame: frame.0,
                mass: mass.0,
                face_reference,
            };
            b.add_callback(Arc::new(dr.clone()));
            drive = Some(dr);
            moving_mass = Some((m.mass, m.radius));
            mass_id = Some(mass);
        }
        let (model, mut state) = b.build();
        if let (Some(d), Some(m)) = (&drive, mass_id) {
            state.bodies[m.0].position =
                d.rest_point(0.0, &state) - DVec3::new(0.0, 0.0, sag_at_start);
        }
        Ok(Self {
            config: config.clone(),
            geometry,
            frame_mass,
            drive,
            moving_mass,
            model: Arc::new(model),
            state,
            ground,
            frame,
            mass: mass_id,
            ground_normal,
        })
    }
}

/// Anchor points of the strings, body frame: every vertex, or the mid-length points of every
/// second longitudinal edge of a prism (the octagon's 4 springs).
fn string_anchors(
    geometry: &FrameGeometry,
    shape: &FrameShape,
    kind: &str,
) -> Result<Vec<DVec3>, ModelError> {
    match (kind, shape) {
        ("vertices", _) => Ok(geometry.polyhedron().vertices().to_vec()),
        ("alternate_sides", FrameShape::Prism { sides, .. }) => {
            let v = geometry.polyhedron().vertices();
            // The prism's vertices come in two rings of n; pair each with its twin.
            let mut ring: Vec<DVec3> = v.iter().filter(|p| p.y < 0.0).copied().collect();
            ring.sort_by(|a, b| a.z.atan2(a.x).total_cmp(&b.z.atan2(b.x)));
            Ok(ring
                .iter()
                .step_by(2)
                .take(sides.div_ceil(2))
                .map(|p| DVec3::new(p.x, 0.0, p.z))
                .collect())
        }
        _ => Err(ModelError::Config(
            "mass.strings.anchors = \"alternate_sides\" needs a prism frame".into(),
        )),
    }
}
