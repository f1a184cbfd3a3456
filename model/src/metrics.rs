//! Rollout metrics, Euler-free: everything is accumulated from the angular velocity, quaternion
//! increments, contacts and positions, step by step.
//!
//! - `roll_angle_rad` = sum h w . a, a the prism axis (body y) in the world: exact through any
//!   number of turns (Euler angles wrap and, about a tilting axis, mix; the report's "twice the
//!   actual angle").
//! - `rotation_angle_rad` = sum |log(q_{k+1} q_k^-1)|: the 3D angle turned, any axis.
//! - `face`: the face whose outward normal is closest to the ground's inward normal; a change is
//!   forward (+1) when the new face's centroid lies further downhill (+x on flat ground).
//! - the frame touches the ground while its lowest vertex is within TOUCH_GAP of it; a hop is a
//!   contact-free interval longer than 2 steps; `max_clearance_m` the largest lowest-vertex gap.
//! - `slip_ratio` = |d - d_roll| / max(|d|, l), with d the centroid's displacement downhill and
//!   d_roll = roll angle * 2 e_x / (pi - dihedral) the distance rolling alone would give
//!   (l n / 2 pi per radian for a prism): 0 for pure rolling, about 1 for pure sliding. A
//!   platonic solid rolls about a new edge each time: d is its centroid's horizontal path length
//!   and d_roll = 2 e_x per face change.

use crate::robot::Robot;
use glam::DVec3;
use polyroll_engine::State;
use polyroll_engine::math::quat_log;
use serde::Serialize;

/// A vertex within this distance of the ground counts as touching, in m.
pub const TOUCH_GAP: f64 = 1e-4;

/// Hops higher than this count against the project's fitness, in m.
pub const HOP_PENALTY_CLEARANCE: f64 = 0.01;

/// The summary of a rollout (`summary.json`).
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct Summary {
    /// Time step, s.
    pub dt: f64,
    /// Simulated time, s.
    pub duration_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the rollout, s.
    pub wall_time_s: f64,
    /// Displacement of the frame centroid [x, y, z], m.
    pub displacement_m: [f64; 3],
    /// Roll angle about the frame's axis, integrated from w, rad (positive = rolling +x).
    pub roll_angle_rad: f64,
    /// Angle turned in 3D, accumulated from quaternion increments, rad.
    pub rotation_angle_rad: f64,
    /// Face changes toward +x (downhill) minus those toward -x.
    pub faces_net: i64,
    /// All face changes.
    pub face_changes: u64,
    /// The faces rested on, in order (first 200).
    pub face_sequence: Vec<usize>,
    /// |d - d_roll| / max(|d|, l): 0 pure rolling, about 1 pure sliding.
    pub slip_ratio: f64,
    /// Time without any vertex within TOUCH_GAP of the ground, s.
    pub airborne_time_s: f64,
    /// Contact-free intervals longer than 2 steps.
    pub hops: u64,
    /// Hops whose clearance exceeded HOP_PENALTY_CLEARANCE (1 cm).
    pub hops_above_1cm: u64,
    /// Largest gap between the frame's lowest vertex and the ground, m.
    pub max_clearance_m: f64,
    /// Largest distance of the moving mass from the frame centroid, m.
    pub max_mass_excursion_m: f64,
    /// False if the moving mass ever left the space inside the frame.
    pub mass_contained: bool,
    /// Largest spring (or string) force the steps applied, N (at each sub-step's force
    /// evaluation: the midpoint, or the start under the Euler scheme).
    pub max_spring_force_n: f64,
    /// The report's Eq. 12 as its C++ listing computes it (1 for l), with the exact roll angle
    /// for its theta_y.
    pub fitness_seed_eq12: f64,
    /// Eq. 12 with a consistent angle: fit1 = x / (2 pi l n) and
    /// fit3 = -|2 pi x / (l n) - theta| / (2 pi) (revolutions).
    pub fitness_seed_eq12_exact_angle: f64,
    /// The project's rolling fitness: faces per minute forward, times (1 - min(slip, 1)),
    /// minus 5 per big hop per minute; -20 if the mass left the frame (disqualified).
    pub fitness: f64,
    /// Fraction of steps whose contacts the fast path solved.
    pub fast_path_fraction: f64,
    /// Fraction of steps solved by clarabel.
    pub clarabel_fraction: f64,
    /// Fraction of steps whose costliest solve was the semismooth Newton iteration.
    pub newton_fraction: f64,
    /// Fraction of steps whose costliest solve was the primal lagged-cone solver.
    pub primal_fraction: f64,
    /// Contact solves in the rollout (a step solves once per sub-step, more at impacts).
    pub solves: u64,
    /// Of those, solves that the primal lagged-cone solver finished.
    pub primal_solves: u64,
    /// Of those, solves that needed clarabel.
    pub clarabel_solves: u64,
    /// Steps with a contact solve that did not converge (a lagged-cone fixed point stopped
    /// early, or clarabel failed and the Newton iterate was kept).
    pub solver_not_converged_steps: u64,
    /// Largest friction-cone violation of any accepted impulse, N s.
    pub max_cone_violation: f64,
    /// Largest complementarity |lambda_n w_n| of any accepted impulse, N s m/s.
    pub max_complementarity: f64,
    /// Impacts localised inside steps.
    pub impacts: u64,
    /// Why the fast path's guess was refused, by condition (counts of solves).
    pub fast_path_refusals: std::collections::BTreeMap<String, u64>,
}

/// Accumulates the metrics step by step.
#[derive(Debug, Clone)]
pub struct Metrics {
    start: DVec3,
    downhill: DVec3,
    prev_q: glam::DQuat,
    roll: f64,
    rotation: f64,
    face: usize,
    faces_net: i64,
    face_changes: u64,
    face_sequence: Vec<usize>,
    airborne_steps: u64,
    run_airborne: u64,
    run_clearance: f64,
    hops: u64,
    hops_big: u64,
    max_clearance: f64,
    max_excursion: f64,
    contained: bool,
    max_force: f64,
    max_height: f64,
    fast: u64,
    clarabel: u64,
    newton: u64,
    primal: u64,
    primal_solves: u64,
    solves: u64,
    clarabel_solves: u64,
    not_converged: u64,
    max_cone: f64,
    max_complementarity: f64,
    impacts: u64,
    refusals: [u64; 7],
    steps: u64,
    path: f64,
    prev_position: DVec3,
}

impl Metrics {
    /// Starts from the robot's initial state.
    pub fn new(robot: &Robot, state: &State) -> Self {
        let f = &state.bodies[robot.frame.0];
        let face = robot
            .geometry
            .face_index(f.orientation, robot.ground_normal);
        let downhill = (robot.ground_normal.cross(DVec3::Y)).normalize_or_zero();
        Self {
            start: f.position,
            downhill: if downhill.x < 0.0 {
                -downhill
            } else {
                downhill
            },
            prev_q: f.orientation,
            roll: 0.0,
            rotation: 0.0,
            face,
            faces_net: 0,
            face_changes: 0,
            face_sequence: vec![face],
            airborne_steps: 0,
            run_airborne: 0,
            run_clearance: 0.0,
            hops: 0,
            hops_big: 0,
            max_clearance: 0.0,
            max_excursion: 0.0,
            contained: true,
            max_force: 0.0,
            max_height: f.position.dot(robot.ground_normal),
            fast: 0,
            clarabel: 0,
            newton: 0,
            primal: 0,
            primal_solves: 0,
            solves: 0,
            clarabel_solves: 0,
            not_converged: 0,
            max_cone: 0.0,
            max_complementarity: 0.0,
            impacts: 0,
            refusals: [0; 7],
            steps: 0,
            path: 0.0,
            prev_position: f.position,
        }
    }

    /// Records one step of length `h` ending in `state`, with its statistics.
    pub fn record(
        &mut self,
        robot: &Robot,
        state: &State,
        h: f64,
        stats: &polyroll_engine::StepStats,
    ) {
        self.steps += 1;
        match stats.solve.path {
            polyroll_engine::SolvePath::FastPath => self.fast += 1,
            polyroll_engine::SolvePath::Newton => self.newton += 1,
            polyroll_engine::SolvePath::Primal => self.primal += 1,
            polyroll_engine::SolvePath::Clarabel => self.clarabel += 1,
            polyroll_engine::SolvePath::NoContact => {}
        }
        self.solves += u64::from(stats.solves);
        self.clarabel_solves += u64::from(stats.clarabel_solves);
        self.primal_solves += u64::from(stats.primal_solves);
        self.not_converged += u64::from(stats.not_converged > 0);
        self.max_cone = self.max_cone.max(stats.max_cone_violation);
        self.max_complementarity = self.max_complementarity.max(stats.max_complementarity);
        self.impacts += u64::from(stats.impacts);
        for (total, n) in self.refusals.iter_mut().zip(stats.refusals) {
            *total += u64::from(n);
        }
        let f = &state.bodies[robot.frame.0];
        let axis = f.orientation * DVec3::Y;
        self.roll += h * f.angular_velocity.dot(axis);
        let dq = f.orientation * self.prev_q.conjugate();
        self.rotation += quat_log(dq).length();
        self.prev_q = f.orientation;
        let n = robot.ground_normal;
        let step = f.position - self.prev_position;
        self.path += (step - n * step.dot(n)).length();
        self.prev_position = f.position;
        self.max_height = self.max_height.max(f.position.dot(n));
        // Lowest vertex above the ground (the ground passes through the origin): x_f . n +
        // min_v v . (R^T n), the normal turned into the frame's axes once.
        let n_local = f.orientation.conjugate() * n;
        let gap = f.position.dot(n)
            + robot
                .geometry
                .polyhedron()
                .vertices()
                .iter()
                .map(|v| v.dot(n_local))
                .fold(f64::INFINITY, f64::min);
        if gap > TOUCH_GAP {
            self.airborne_steps += 1;
            self.run_airborne += 1;
            self.run_clearance = self.run_clearance.max(gap);
            self.max_clearance = self.max_clearance.max(gap);
        } else {
            self.close_hop();
        }
        let face = robot.geometry.face_index_near(f.orientation, n, self.face);
        if face != self.face {
            let centre = |i: usize| {
                let poly = robot.geometry.polyhedron();
                let fc = &poly.faces()[i];
                let c = fc
                    .vertices
                    .iter()
                    .map(|&k| poly.vertices()[k])
                    .sum::<DVec3>()
                    / fc.vertices.len() as f64;
                (f.position + f.orientation * c).dot(self.downhill)
            };
            self.faces_net += if centre(face) > centre(self.face) {
                1
            } else {
                -1
            };
            self.face_changes += 1;
            if self.face_sequence.len() < 200 {
                self.face_sequence.push(face);
            }
            self.face = face;
        }
        if let (Some(mass), Some((_, r_m))) = (robot.mass, robot.moving_mass) {
            let p = state.bodies[mass.0].position;
            let local = f.orientation.conjugate() * (p - f.position);
            self.max_excursion = self.max_excursion.max(local.length());
            // Ball models: the centre within r_i - r_m of the centroid; strings (a sphere kept
            // inside by contact): not through any face by more than 1 mm.
            let strings = robot.mass.is_some()
                && robot
                    .config
                    .mass
                    .as_ref()
                    .is_some_and(|m| m.suspension == "strings");
            let inside = if strings {
                robot
                    .geometry
                    .polyhedron()
                    .faces()
                    .iter()
                    .all(|fc| fc.offset - fc.normal.dot(local) - r_m >= -1e-3)
            } else {
                local.length() <= robot.geometry.inradius() - r_m
            };
            if !inside {
                self.contained = false;
            }
        }
        // The suspension's largest force as the step applied it (at its sub-steps' midpoints),
        // reported by its force callback: not evaluated a second time here.
        self.max_force = self.max_force.max(stats.applied_peak);
    }

    /// The roll angle accumulated so far, rad.
    pub fn roll_angle(&self) -> f64 {
        self.roll
    }

    fn close_hop(&mut self) {
        if self.run_airborne > 2 {
            self.hops += 1;
            if self.run_clearance > HOP_PENALTY_CLEARANCE {
                self.hops_big += 1;
            }
        }
        self.run_airborne = 0;
        self.run_clearance = 0.0;
    }

    /// The summary, for a rollout of `dt` steps that took `wall` seconds.
    pub fn finish(mut self, robot: &Robot, state: &State, dt: f64, wall: f64) -> Summary {
        self.close_hop();
        let g = &robot.geometry;
        let f = &state.bodies[robot.frame.0];
        let d = f.position - self.start;
        let along = d.dot(self.downhill);
        let l = robot.config.frame.edge_length;
        let (e_x, _) = g.front_edge();
        let exterior = std::f64::consts::PI - g.dihedral_angle_rad();
        // Prisms roll about their axis; a platonic solid rolls about a different edge each time,
        // so its horizontal path length is compared with 2 e_x per face change.
        let prism = matches!(g.shape(), crate::frame::FrameShape::Prism { .. });
        let (dist, d_roll) = if prism {
            (along, self.roll * 2.0 * e_x / exterior)
        } else {
            // Each face change carries the centroid 2 e_x along its (zig-zag) path.
            (self.path, self.face_changes as f64 * 2.0 * e_x)
        };
        let slip_ratio = (dist - d_roll).abs() / dist.abs().max(l);
        let duration = state.time;
        let n = match g.shape() {
            crate::frame::FrameShape::Prism { sides, .. } => *sides,
            _ => g.face_count(),
        } as f64;
        let (r_out, r_in) = (g.rolling_radius(), g.inradius());
        let unit = if robot
            .config
            .mass
            .as_ref()
            .is_some_and(|m| m.quirks.unit_length_in_fitness)
        {
            1.0
        } else {
            l
        };
        let tau = std::f64::consts::TAU;
        let fit2 = -(self.max_height - r_out).abs() / (r_out - r_in);
        let eq12 = 0.2 * along / (tau * unit * n)
            + 0.2 * fit2
            + 0.6 * -(along / (unit * n) - self.roll).abs();
        let eq12_exact = 0.2 * along / (tau * l * n)
            + 0.2 * fit2
            + 0.6 * -(tau * along / (l * n) - self.roll).abs() / tau;
        let minutes = duration / 60.0;
        // A mass that leaves the frame disqualifies the design: it scores -20 whatever it rolled.
        let fitness = if !self.contained {
            -20.0
        } else if minutes > 0.0 {
            self.faces_net as f64 / minutes * (1.0 - slip_ratio.min(1.0))
                - 5.0 * self.hops_big as f64 / minutes
        } else {
            0.0
        };
        let steps = self.steps.max(1) as f64;
        Summary {
            dt,
            duration_s: duration,
            steps: self.steps,
            wall_time_s: wall,
            displacement_m: d.to_array(),
            roll_angle_rad: self.roll,
            rotation_angle_rad: self.rotation,
            faces_net: self.faces_net,
            face_changes: self.face_changes,
            face_sequence: self.face_sequence,
            slip_ratio,
            airborne_time_s: self.airborne_steps as f64 * dt,
            hops: self.hops,
            hops_above_1cm: self.hops_big,
            max_clearance_m: self.max_clearance,
            max_mass_excursion_m: self.max_excursion,
            mass_contained: self.contained,
            max_spring_force_n: self.max_force,
            fitness_seed_eq12: eq12,
            fitness_seed_eq12_exact_angle: eq12_exact,
            fitness,
            fast_path_fraction: self.fast as f64 / steps,
            clarabel_fraction: self.clarabel as f64 / steps,
            newton_fraction: self.newton as f64 / steps,
            primal_fraction: self.primal as f64 / steps,
            solves: self.solves,
            primal_solves: self.primal_solves,
            clarabel_solves: self.clarabel_solves,
            solver_not_converged_steps: self.not_converged,
            max_cone_violation: self.max_cone,
            max_complementarity: self.max_complementarity,
            impacts: self.impacts,
            fast_path_refusals: polyroll_engine::Refusal::ALL
                .iter()
                .zip(self.refusals)
                .map(|(r, n)| (r.name().to_string(), n))
                .collect(),
        }
    }
}
