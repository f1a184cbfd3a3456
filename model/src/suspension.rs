//! Suspension of the moving mass: the force between the moving mass and the frame.
//!
//! - `seed` (the report's C++ listing): a zero-length isotropic spring k pulls the mass toward
//!   the rest point p_f + O (p0 + q(t)); the frame feels the opposite force at its centre of
//!   mass plus a torque arm x F. With the listing's quirks O = identity (the offset does not turn
//!   with the frame) and arm = O p0 (without the moving part q).
//! - `body`: the same spring, physically consistent: O = R_frame and arm = O (p0 + q(t)), i.e. a
//!   zero-length spring to a point moving in the frame's own coordinates.
//! - `strings` (the prototype): one spring (stiffness k_s, rest length L_s0, pulling only) in
//!   series with a string from the mass's exit point E_i = p_m + R u_i r_e to the anchor A_i on
//!   the frame. The servo sets the string length L_i(t) so that, with the mass on the drive path
//!   c(t) = p0 + q(t) (frame coordinates), every spring is stretched by T0 / k_s (pretension T0):
//!   L_i(t) = |A_i - c(t) - u_i r_e| - L_s0 - T0 / k_s. The tension is
//!   T_i = k_s max(0, |A_i - E_i| - L_i(t) - L_s0) along the string.
//!   An optional [`StringSchedule`] supplies L_i(t) from outside instead (a servo schedule as
//!   the real servos would execute it: the hardware crate's closed-loop check); without one the
//!   drive-derived L_i(t) above is used, bit for bit as before.

use crate::drive::Ellipse;
use crate::face_sequence::FaceSequence;
use glam::{DMat3, DQuat, DVec3};
use polyroll_engine::{State, Wrench};
use std::sync::Arc;

/// String lengths L_i(t) supplied from outside the drive, e.g. by a servo schedule.
pub trait StringLengths: Send + Sync + std::fmt::Debug {
    /// Writes the servo-set string length L_i(t) of every string i at time `t` (s) into `out`,
    /// in m: the same quantity as the drive-derived L_i(t) of the module docs (string only, the
    /// spring excluded; a negative value acts as 0). `out.len()` is the number of anchors.
    fn lengths(&self, t: f64, out: &mut [f64]);

    /// The rates dL_i/dt at `t`, m/s, into `out` (for the strings' damper). The default is the
    /// central difference of [`StringLengths::lengths`] over +-RATE_STEP_S: exact for lengths
    /// linear in t, 0 for lengths held over a step (the co-simulation's horns).
    fn rates(&self, t: f64, out: &mut [f64]) {
        let (mut stack, mut heap) = ([0.0f64; STACK_STRINGS], Vec::new());
        let before = scratch(&mut stack, &mut heap, out.len());
        self.lengths(t - RATE_STEP_S, before);
        self.lengths(t + RATE_STEP_S, out);
        for (r, b) in out.iter_mut().zip(before.iter()) {
            *r = (*r - b) / (2.0 * RATE_STEP_S);
        }
    }
}

/// Half-width of the central difference of [`StringLengths::rates`], s.
pub const RATE_STEP_S: f64 = 1e-6;

/// A shared external string-length schedule. Two schedules are equal when they are the same
/// object (`Arc::ptr_eq`).
#[derive(Debug, Clone)]
pub struct StringSchedule(pub Arc<dyn StringLengths>);

impl PartialEq for StringSchedule {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}

/// Strings whose scheduled lengths fit in a stack buffer (more fall back to a heap buffer).
const STACK_STRINGS: usize = 64;

/// A buffer of `n` values: the front of `stack` (no allocation in a step) when they fit, else
/// `heap` resized.
fn scratch<'a>(
    stack: &'a mut [f64; STACK_STRINGS],
    heap: &'a mut Vec<f64>,
    n: usize,
) -> &'a mut [f64] {
    if n <= STACK_STRINGS {
        &mut stack[..n]
    } else {
        heap.resize(n, 0.0);
        heap
    }
}

/// Which suspension model, with its parameters.
#[derive(Debug, Clone, PartialEq)]
pub enum Suspension {
    /// A zero-length spring to a rest point (`seed` or `body`).
    Spring {
        /// Stiffness k, N/m.
        stiffness: f64,
        /// Damping c on the mass's velocity relative to the frame, N s/m.
        damping: f64,
        /// The rest point's offset turns with the frame (false in the C++ listing).
        rotates_with_frame: bool,
        /// The torque arm on the frame includes the moving part q(t) (false in the listing).
        arm_includes_ellipse: bool,
    },
    /// Springs in series with servo-driven strings.
    Strings {
        /// Anchors A_i on the frame, body frame about the centroid, m.
        anchors: Vec<DVec3>,
        /// Unit directions u_i from the mass centre to each exit point (body frame).
        exits: Vec<DVec3>,
        /// Exit radius r_e, m.
        exit_radius: f64,
        /// Spring stiffness k_s, N/m.
        stiffness: f64,
        /// Spring rest length L_s0, m.
        rest_length: f64,
        /// Pretension T0, N.
        pretension: f64,
        /// Damping along each string, N s/m.
        damping: f64,
        /// Externally supplied string lengths L_i(t); `None` derives them from the drive.
        schedule: Option<StringSchedule>,
        /// Per-servo trims added to the drive-derived lengths, one per string or none.
        trims: Vec<Trim>,
    },
}

/// One servo's trim of its string's length: a periodic change of that servo's schedule alone,
/// L_i gains a cos(alpha + phi) with alpha = w t + theta0 the drive's phase (a in m, phi in
/// rad). The same formula for the model's strings and for the servo schedule
/// (`polyroll-hardware`).
/// (Its fields are private so that the cosine and sine of phi, kept beside it, stay its own.)
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trim {
    /// Amplitude a, m.
    amplitude: f64,
    /// Phase phi, rad.
    phase: f64,
    /// (cos phi, sin phi), computed once.
    phase_trig: (f64, f64),
}

impl Trim {
    /// The trim a cos(alpha + phi): amplitude a in m, phase phi in rad.
    pub fn new(amplitude: f64, phase: f64) -> Self {
        Self {
            amplitude,
            phase,
            phase_trig: (phase.cos(), phase.sin()),
        }
    }

    /// Amplitude a, m.
    pub fn amplitude(&self) -> f64 {
        self.amplitude
    }

    /// Phase phi, rad.
    pub fn phase(&self) -> f64 {
        self.phase
    }

    /// The trim and its rate, (a cos(alpha + phi), -a w sin(alpha + phi)) in m and m/s, from
    /// the drive phase's (cos alpha, sin alpha) ([`Ellipse::phase`]; `None` before the drive
    /// starts: zero). By the angle-addition formulas, so that a suspension of n strings
    /// evaluates one sine and cosine per force evaluation instead of n + 1.
    pub fn at(&self, drive_phase: Option<(f64, f64)>, omega: f64) -> (f64, f64) {
        let Some((ca, sa)) = drive_phase else {
            return (0.0, 0.0);
        };
        let (cp, sp) = self.phase_trig;
        let (cos, sin) = (ca * cp - sa * sp, sa * cp + ca * sp);
        (self.amplitude * cos, -self.amplitude * omega * sin)
    }
}

/// The suspension acting between `mass` and `frame` bodies, driven by `drive` about `centre`.
#[derive(Debug, Clone)]
pub struct Drive {
    /// The suspension model.
    pub suspension: Suspension,
    /// Ellipse centre p0 relative to the frame centroid, m (world axes if the rest point does
    /// not rotate, else frame axes).
    pub centre: DVec3,
    /// The ellipse q(t).
    pub ellipse: Ellipse,
    /// Index of the frame body.
    pub frame: usize,
    /// Index of the moving-mass body.
    pub mass: usize,
    /// If set, the drive is referenced to the face the frame rests on (see
    /// [`Drive::face_rotation`]).
    pub face_reference: Option<FaceReference>,
}

/// The faces of the frame for a face-referenced drive.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceReference {
    /// Outward unit normal of each face, frame coordinates.
    pub normals: Vec<DVec3>,
    /// Q_k taking the rest pose's bottom face normal to face k's, frame coordinates.
    pub rotations: Vec<DQuat>,
    /// The ground's outward unit normal, world (fixed at construction: the heading's
    /// directions are derived from it).
    ground_normal: DVec3,
    /// Heading reference instead of face reference.
    pub heading: bool,
    /// The open-loop face sequence instead of a sensed face (`drive.reference = "sequence"`).
    pub sequence: Option<FaceSequence>,
    /// For each face, the midpoint of each edge (i, i + 1) of its loop less the loop's
    /// centroid, frame coordinates, m: the heading reference's candidates, computed once.
    edge_midpoints: Vec<Vec<DVec3>>,
    /// The heading reference's forward direction (downhill, y x n normalised) and lateral
    /// direction n x forward, world, computed once from the ground normal n.
    forward: DVec3,
    lateral: DVec3,
}

impl FaceReference {
    /// From the outward face normals and the faces' vertex loops (frame coordinates), and the
    /// index of the rest pose's bottom face.
    pub fn new(
        normals: Vec<DVec3>,
        loops: Vec<Vec<DVec3>>,
        bottom: usize,
        ground_normal: DVec3,
        heading: bool,
    ) -> Self {
        let n0 = normals[bottom];
        let rotations = normals
            .iter()
            .map(|n| DQuat::from_rotation_arc(n0, *n))
            .collect();
        let edge_midpoints = loops
            .iter()
            .map(|pts| {
                let centre = pts.iter().sum::<DVec3>() / pts.len() as f64;
                (0..pts.len())
                    .map(|i| (pts[i] + pts[(i + 1) % pts.len()]) * 0.5 - centre)
                    .collect()
            })
            .collect();
        let forward = (DVec3::Y.cross(ground_normal)).normalize_or_zero();
        Self {
            normals,
            rotations,
            ground_normal,
            heading,
            sequence: None,
            edge_midpoints,
            forward,
            lateral: ground_normal.cross(forward),
        }
    }

    /// The ground's outward unit normal, world.
    pub fn ground_normal(&self) -> DVec3 {
        self.ground_normal
    }
}

/// A taut string of the strings suspension at one instant, in the frame's axes (the sums over
/// the strings are turned to the world once, not each string's vectors).
struct TautString {
    /// Its anchor A_i relative to the frame's centre of mass, frame axes, m: the torque's arm.
    anchor: DVec3,
    /// Unit direction from the mass's exit point to the anchor, frame axes.
    direction: DVec3,
    /// Stretch of its spring, m (> 0).
    stretch: f64,
    /// Spring stiffness k_s, N/m.
    stiffness: f64,
    /// Tension, N (>= 0).
    tension: f64,
}

impl Drive {
    /// The explicit step's stability limit 2 / w (s) of the suspension alone: w^2 =
    /// k (1/m_m + 1/m_f) for its stiffness k (N/m; the strings' springs summed, a bound of
    /// their stiffness matrix's largest eigenvalue) between the mass m_m and the frame m_f
    /// (kg). The frame's turning and the damping lower the true limit, so a step above this
    /// one is unstable for certain and a step near it may be too.
    pub fn stability_limit_s(&self, mass_kg: f64, frame_kg: f64) -> f64 {
        let k = match &self.suspension {
            Suspension::Spring { stiffness, .. } => *stiffness,
            Suspension::Strings {
                anchors, stiffness, ..
            } => *stiffness * anchors.len() as f64,
        };
        2.0 / (k * (1.0 / mass_kg + 1.0 / frame_kg)).sqrt()
    }

    /// Forces: (on the mass at its centre, on the frame, torque on the frame about its centre of
    /// mass), world frame, N and N m. Also the largest single spring or string force, N, and
    /// the elastic energy of the springs, J (1/2 k |x_m - x_rest|^2, or 1/2 k s^2 summed over
    /// the taut strings' stretches s).
    pub fn forces(&self, t: f64, state: &State) -> (DVec3, DVec3, DVec3, f64, f64) {
        let f = &state.bodies[self.frame];
        let m = &state.bodies[self.mass];
        match &self.suspension {
            Suspension::Spring {
                stiffness,
                damping,
                rotates_with_frame,
                arm_includes_ellipse,
            } => {
                let (q, qd) = self.ellipse.offset_and_velocity(t);
                let (o, turns_with_frame) = self.drive_orientation(t, f, *rotates_with_frame);
                let local = self.centre + q;
                let rest = f.position + o * local;
                let arm_rest = o * local;
                // Velocity of the rest point: frame velocity + rotation + drive.
                let rest_vel = f.velocity
                    + if turns_with_frame {
                        f.angular_velocity.cross(arm_rest) + o * qd
                    } else {
                        // World-fixed (o = identity) or heading-turned coordinates: the drive's
                        // own velocity, turned like the rest point.
                        o * qd
                    };
                let on_mass =
                    -*stiffness * (m.position - rest) - *damping * (m.velocity - rest_vel);
                let arm = if *arm_includes_ellipse {
                    arm_rest
                } else {
                    o * self.centre
                };
                let energy = 0.5 * *stiffness * (m.position - rest).length_squared();
                (
                    on_mass,
                    -on_mass,
                    arm.cross(-on_mass),
                    on_mass.length(),
                    energy,
                )
            }
            Suspension::Strings { .. } => {
                // Summed in the frame's axes, F_l = sum T_i e_i and tau_l = sum A_i x (-T_i e_i),
                // then turned to the world once: F = R F_l, tau = R tau_l.
                let (mut on_mass, mut torque, mut max_t) = (DVec3::ZERO, DVec3::ZERO, 0.0f64);
                let mut energy = 0.0;
                self.each_taut_string(t, state, |_, taut| {
                    max_t = max_t.max(taut.tension);
                    energy += 0.5 * taut.stiffness * taut.stretch * taut.stretch;
                    on_mass += taut.tension * taut.direction;
                    torque += taut.anchor.cross(-taut.tension * taut.direction);
                });
                let turn = DMat3::from_quat(f.orientation);
                let on_mass = turn * on_mass;
                (on_mass, -on_mass, turn * torque, max_t, energy)
            }
        }
    }

    /// Each string's tension at time `t` in `state`, N, into `out` (one per anchor; 0 for a
    /// slack string). All zero for the spring suspensions.
    pub fn string_tensions(&self, t: f64, state: &State, out: &mut [f64]) {
        out.iter_mut().for_each(|x| *x = 0.0);
        self.each_taut_string(t, state, |i, taut| out[i] = taut.tension);
    }

    /// Calls `visit(i, string)` for every taut string i of a strings suspension (stretch > 0),
    /// with the servo-set length L_i(t) from the schedule if there is one, else from the drive
    /// path: the spring in series is stretched by s = |A_i - E_i| - L_i - L_s0 and pulls with
    /// T = max(0, k_s s + c ds/dt) along the string. The damper acts on the stretch rate
    /// ds/dt = e . (v_A - v_E) - dL_i/dt: the anchor A and the exit point E separating along
    /// the string's unit vector e (E turns with the frame's orientation about the mass centre,
    /// v_E = v_m + w x R u_i r_e), less the servo's reeling rate, so a mass that rides the
    /// drive path exactly is not dragged. The rates are computed only when c > 0.
    fn each_taut_string(&self, t: f64, state: &State, mut visit: impl FnMut(usize, TautString)) {
        let Suspension::Strings {
            anchors,
            exits,
            exit_radius,
            stiffness,
            rest_length,
            pretension,
            damping,
            schedule,
            trims,
        } = &self.suspension
        else {
            return;
        };
        let f = &state.bodies[self.frame];
        let m = &state.bodies[self.mass];
        let (q, dq, drive_phase) = self.ellipse.offset_velocity_and_phase(t);
        let damped = *damping > 0.0;
        // The target c(t) the servos set the strings for, frame coordinates: p0 + q(t) in the
        // drive's axes, which for a face or heading reference (a controller with a sensor)
        // are not the frame's: c = R_f^T O (p0 + q), O from `drive_orientation`. Its rate
        // R_f^T O dq/dt, less w_b x c where O does not turn with the frame (the heading's
        // world-fixed turn, w_b the frame's angular velocity in its own axes).
        // (The frame's own axes, without a face reference, exactly: no rotation round trip.)
        let (c, dc) = if self.face_reference.is_none() {
            (self.centre + q, dq)
        } else {
            let (o, turns) = self.drive_orientation(t, f, true);
            let to_frame = f.orientation.conjugate() * o;
            let c = to_frame * (self.centre + q);
            let dc = if turns {
                to_frame * dq
            } else {
                to_frame * dq - (f.orientation.conjugate() * f.angular_velocity).cross(c)
            };
            (c, dc)
        };
        // Scheduled lengths, if any: into a stack buffer (no allocation per step for up to
        // STACK_STRINGS strings).
        // (The buffers are filled only for a schedule: the drive-derived lengths need none.)
        let (mut stack, mut rate_stack);
        let (mut heap, mut rate_heap) = (Vec::new(), Vec::new());
        let scheduled: Option<&[f64]> = match schedule {
            Some(s) => {
                stack = [0.0f64; STACK_STRINGS];
                let buffer = scratch(&mut stack, &mut heap, anchors.len());
                s.0.lengths(t, buffer);
                Some(&*buffer)
            }
            None => None,
        };
        let scheduled_rates: Option<&[f64]> = match (schedule, damped) {
            (Some(s), true) => {
                rate_stack = [0.0f64; STACK_STRINGS];
                let buffer = scratch(&mut rate_stack, &mut rate_heap, anchors.len());
                s.0.rates(t, buffer);
                Some(&*buffer)
            }
            _ => None,
        };
        // In the frame's axes: the string runs from the exit point E = x_m + R u_i r_e to the
        // anchor x_f + R A_i, so d = R (A_i - u_i r_e) + (x_f - x_m) and, turned back,
        // R^T d = (A_i - u_i r_e) + R^T (x_f - x_m): the mass's offset and relative velocity
        // and the angular velocity are turned into the frame once, not each string's arms.
        let back = DMat3::from_quat(f.orientation.conjugate());
        let offset = back * (f.position - m.position);
        let (relative_velocity, w_b) = if damped {
            (back * (f.velocity - m.velocity), back * f.angular_velocity)
        } else {
            (DVec3::ZERO, DVec3::ZERO)
        };
        for (i, (a, u)) in anchors.iter().zip(exits).enumerate() {
            // Servo-set string length: scheduled, or for the drive path (frame coordinates).
            // (L_i, dL_i/dt): scheduled, or for the drive path (frame coordinates), where
            // L_i = |A_i - c - u_i r_e| - L_s0 - T0 / k_s and dL_i/dt = -e_i . dc/dt.
            let servo = *a - c - *u * *exit_radius;
            let (string, string_rate) = match (scheduled, scheduled_rates) {
                (Some(lengths), rates) => (lengths[i], rates.map_or(0.0, |r| r[i])),
                (None, _) => {
                    let l = servo.length();
                    let rate = if damped && l > 1e-12 {
                        -servo.dot(dc) / l
                    } else {
                        0.0
                    };
                    let (trim, trim_rate) = trims
                        .get(i)
                        .map_or((0.0, 0.0), |tr| tr.at(drive_phase, self.ellipse.omega));
                    (
                        l - rest_length - pretension / stiffness + trim,
                        if damped { rate + trim_rate } else { 0.0 },
                    )
                }
            };
            let arm = *a - *u * *exit_radius;
            let d = arm + offset;
            let len = d.length();
            if len < 1e-12 {
                continue;
            }
            let stretch = len - string.max(0.0) - rest_length;
            if stretch <= 0.0 {
                continue;
            }
            let dir = d / len;
            // A string reeled out to a negative length acts as 0: it no longer moves.
            let reeling = if string > 0.0 { string_rate } else { 0.0 };
            // ds/dt = e . (v_f - v_m + w x R (A_i - u_i r_e)) - dL_i/dt, in the frame's axes.
            let stretch_rate = if damped {
                dir.dot(relative_velocity + w_b.cross(arm)) - reeling
            } else {
                0.0
            };
            let tension = (stiffness * stretch + damping * stretch_rate).max(0.0);
            visit(
                i,
                TautString {
                    anchor: *a,
                    direction: dir,
                    stretch,
                    stiffness: *stiffness,
                    tension,
                },
            );
        }
    }

    /// World orientation of the drive's coordinates at time `t` (s) for a frame in state `f`,
    /// and whether they turn with the frame (so that the rest point moves with its angular
    /// velocity):
    /// - world-fixed (`rotates` false): identity;
    /// - frame or face reference: R_frame Q_k;
    /// - sequence reference: R_frame Q_j(t), the face j that the open loop assumes at t
    ///   ([`FaceSequence`]);
    /// - heading reference: a turn about the ground normal that points the drive's +x at the
    ///   bottom face's edge most nearly along +x (downhill), favouring the side that brings
    ///   the centroid back toward y = 0: an icosahedron then rolls edge by edge in zig-zag along
    ///   its heading, as a controller with a face sensor and a compass would drive it.
    pub fn drive_orientation(
        &self,
        t: f64,
        f: &polyroll_engine::BodyState,
        rotates: bool,
    ) -> (DQuat, bool) {
        if !rotates {
            return (DQuat::IDENTITY, false);
        }
        match &self.face_reference {
            Some(FaceReference {
                sequence: Some(sequence),
                ..
            }) => (f.orientation * sequence.turn(t), true),
            Some(r) if r.heading => {
                let n = r.ground_normal;
                let k = self.bottom_face(f.orientation);
                let (forward, lateral) = (r.forward, r.lateral);
                let offside = f.position.dot(lateral);
                let mut best = (f64::NEG_INFINITY, forward);
                for local in &r.edge_midpoints[k] {
                    let mid = f.orientation * *local;
                    let d = (mid - n * mid.dot(n)).normalize_or_zero();
                    let score = d.dot(forward) - 2.0 * offside * d.dot(lateral);
                    if score > best.0 {
                        best = (score, d);
                    }
                }
                (DQuat::from_rotation_arc(forward, best.1), false)
            }
            _ => (f.orientation * self.face_rotation(f.orientation), true),
        }
    }

    /// Index of the face the frame rests on (face-referenced drives only; 0 otherwise).
    fn bottom_face(&self, frame_orientation: DQuat) -> usize {
        let Some(faces) = &self.face_reference else {
            return 0;
        };
        crate::frame::geometry::face_below(
            faces.normals.iter().copied(),
            frame_orientation,
            faces.ground_normal,
        )
    }

    /// Q_k: for a face-referenced drive, the rotation (frame coordinates) taking the rest pose's
    /// bottom face to the face k the frame now rests on (shortest arc between their outward
    /// normals; about the axis for a prism), so the drive keeps its orientation relative to the
    /// ground face by face, as a controller with a face sensor would do. Identity otherwise.
    pub fn face_rotation(&self, frame_orientation: DQuat) -> DQuat {
        let Some(faces) = &self.face_reference else {
            return DQuat::IDENTITY;
        };
        faces.rotations[self.bottom_face(frame_orientation)]
    }

    /// Adds the suspension's wrenches for time `t` to `wrenches` (an engine force callback)
    /// and returns its largest single spring or string force, N.
    pub fn apply(&self, t: f64, state: &State, wrenches: &mut [Wrench]) -> f64 {
        let (on_mass, on_frame, torque, largest, _) = self.forces(t, state);
        wrenches[self.mass].force += on_mass;
        wrenches[self.frame].force += on_frame;
        wrenches[self.frame].torque += torque;
        largest
    }

    /// Position of the drive's rest point (or string-drive target) at time t, world, m.
    pub fn rest_point(&self, t: f64, state: &State) -> DVec3 {
        let f = &state.bodies[self.frame];
        let rotates = match &self.suspension {
            Suspension::Spring {
                rotates_with_frame, ..
            } => *rotates_with_frame,
            Suspension::Strings { .. } => true,
        };
        let (o, _) = self.drive_orientation(t, f, rotates);
        // (x_f + O p0) + O q(t): with O the identity, exactly x_f + p0 + q(t) as summed before.
        (f.position + o * self.centre) + o * self.ellipse.offset(t)
    }
}

/// The suspension as the engine's force callback: it reports its largest spring or string
/// force, which the rollout's metrics keep ([`polyroll_engine::StepStats::applied_peak`]).
impl polyroll_engine::ForceCallback for Drive {
    fn apply(&self, t: f64, state: &State, wrenches: &mut [Wrench]) {
        Drive::apply(self, t, state, wrenches);
    }

    fn apply_and_report(&self, t: f64, state: &State, wrenches: &mut [Wrench]) -> f64 {
        Drive::apply(self, t, state, wrenches)
    }
}
