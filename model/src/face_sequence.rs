//! The open-loop face sequence: the faces an ideal roll visits, and the drive's turn for each.
//!
//! A controller without sensors (the prototype's CM-5 playing a motion) cannot know which face
//! the frame rests on, so a fixed loop has to assume it: the frame tips once every `m` drive
//! cycles (`drive.cycles_per_face`), over the edge the drive points at, and lands flat on the
//! next face of a sequence fixed in advance. This file rolls the frame ideally (a pure rotation
//! about each pivot edge by pi - dihedral angle: no slip, no bounce) from its rest pose: the
//! first tip over the front edge E (+x), each later one over the edge most nearly opposite the
//! edge it came over, ties (triangles, pentagons) broken to the left and to the right in turn,
//! so that an icosahedron zig-zags along a straight strip of faces and a prism or a cube rolls
//! straight. After N tips the frame's orientation is the rest pose's again (N = 10 for the
//! icosahedron, n for an n-prism, 4 for the cube) and the sequence closes: N m drive cycles make
//! one fixed loop, which a motion player repeats.
//!
//! For cycle j the drive's axes are, in frame coordinates,
//!     Q_j = R_j^-1 Z(psi_j),
//! with R_j the frame's orientation after j tips (rest pose = identity) and Z(psi_j) the turn
//! about the ground normal that points the drive's +x at face j's exit edge (its outward
//! direction from the face centre): in the world, each face's drive is the rest pose's, aimed
//! at the edge it should tip over. Q_0 = identity, so the first face's drive is the plain
//! frame-referenced one. The target the strings set is c(t) = Q_j(t) (p0 + q(t)) in frame
//! coordinates, with
//!     j(t) = floor((w (t - t_s) + sigma) / (2 pi m)) mod N     (t >= t_s; 0 before)
//! where t_s is the drive's start time and sigma (`drive.switch_phase`, rad) shifts the switch
//! within the cycle.

use std::f64::consts::TAU;

use glam::{DQuat, DVec3};
use polyroll_engine::shape::ConvexPolyhedron;

use crate::error::ModelError;

/// Longest sequence searched for before giving up: no regular frame needs more (the
/// icosahedron's strip closes after 10 tips, a 64-sided prism's roll after 64).
const MAX_TIPS: usize = 240;

/// The open-loop face sequence and its timing.
#[derive(Debug, Clone, PartialEq)]
pub struct FaceSequence {
    /// Q_j for each face j of the loop, frame coordinates; Q_0 = identity.
    turns: Vec<DQuat>,
    /// Drive angular frequency w, rad/s.
    omega: f64,
    /// Drive start time t_s, s.
    start_time: f64,
    /// Switch phase sigma, rad.
    switch_phase: f64,
    /// Drive cycles per face m (>= 1).
    cycles_per_face: u32,
}

impl FaceSequence {
    /// The sequence of `poly` (frame coordinates, the rest pose) resting on face `bottom`,
    /// first tipped over the edge it shares with face `front`, timed by a drive of angular
    /// frequency `omega` (rad/s) started at `start_time` (s). Errors if the two faces share no
    /// edge or the roll does not return to the rest pose within `MAX_TIPS` tips.
    pub fn new(
        poly: &ConvexPolyhedron,
        bottom: usize,
        front: usize,
        omega: f64,
        start_time: f64,
        switch_phase: f64,
        cycles_per_face: u32,
    ) -> Result<Self, ModelError> {
        let turns = ideal_roll(poly, bottom, front)?;
        Ok(Self {
            turns,
            omega,
            start_time,
            switch_phase,
            cycles_per_face: cycles_per_face.max(1),
        })
    }

    /// Number of faces N in the loop.
    pub fn len(&self) -> usize {
        self.turns.len()
    }

    /// Whether the loop is empty (never: every closed roll has at least one tip).
    pub fn is_empty(&self) -> bool {
        self.turns.is_empty()
    }

    /// Q_j, frame coordinates, for every face of the loop.
    pub fn turns(&self) -> &[DQuat] {
        &self.turns
    }

    /// Drive cycles in one loop, N m.
    pub fn loop_cycles(&self) -> usize {
        self.turns.len() * self.cycles_per_face as usize
    }

    /// The face index j(t) of the loop at time `t`, s.
    pub fn index(&self, t: f64) -> usize {
        if t < self.start_time {
            return 0;
        }
        let cycles = (self.omega * (t - self.start_time) + self.switch_phase)
            / (TAU * f64::from(self.cycles_per_face));
        (cycles.floor() as usize) % self.turns.len()
    }

    /// Q_j(t): the drive's axes at time `t` (s), frame coordinates.
    pub fn turn(&self, t: f64) -> DQuat {
        self.turns[self.index(t)]
    }
}

/// The ideal roll's Q_j (see the module's documentation).
fn ideal_roll(
    poly: &ConvexPolyhedron,
    bottom: usize,
    front: usize,
) -> Result<Vec<DQuat>, ModelError> {
    let faces = poly.faces();
    let verts = poly.vertices();
    let edges_of = |k: usize| {
        let v = &faces[k].vertices;
        (0..v.len()).map(move |i| [v[i], v[(i + 1) % v.len()]])
    };
    let same = |e: [usize; 2], f: [usize; 2]| {
        (e[0] == f[0] && e[1] == f[1]) || (e[0] == f[1] && e[1] == f[0])
    };
    let across = |k: usize, e: [usize; 2]| {
        (0..faces.len()).find(|&q| q != k && edges_of(q).any(|f| same(e, f)))
    };
    let centre = |k: usize| {
        let v = &faces[k].vertices;
        v.iter().map(|&i| verts[i]).sum::<DVec3>() / v.len() as f64
    };
    let midpoint = |e: [usize; 2]| 0.5 * (verts[e[0]] + verts[e[1]]);
    // Rest pose: the bottom face's outward normal is -g, g the ground's normal.
    let g = -faces[bottom].normal;
    let first = edges_of(bottom)
        .find(|&e| across(bottom, e) == Some(front))
        .ok_or_else(|| {
            ModelError::Config(format!(
                "face sequence: faces {bottom} and {front} share no edge"
            ))
        })?;
    let forward = {
        let d = midpoint(first) - centre(bottom);
        (d - g * d.dot(g)).normalize()
    };
    let mut r = DQuat::IDENTITY;
    let (mut face, mut entered): (usize, Option<[usize; 2]>) = (bottom, None);
    let mut left = true;
    let mut turns = Vec::new();
    for _ in 0..MAX_TIPS {
        let c = centre(face);
        let exit = match entered {
            None => first,
            Some(e_in) => {
                // The edge most nearly opposite the entering one: the smallest cosine between
                // the two midpoints' directions from the face centre. Ties (within rounding)
                // go left and right in turn, left meaning (d_in x d) . n > 0 about the face's
                // outward normal n.
                let d_in = (midpoint(e_in) - c).normalize();
                let n = faces[face].normal;
                let options: Vec<([usize; 2], f64, f64)> = edges_of(face)
                    .filter(|&e| !same(e, e_in))
                    .map(|e| {
                        let d = (midpoint(e) - c).normalize();
                        (e, d.dot(d_in), d_in.cross(d).dot(n))
                    })
                    .collect();
                let lowest = options.iter().map(|o| o.1).fold(f64::INFINITY, f64::min);
                let tied: Vec<_> = options.iter().filter(|o| o.1 < lowest + 1e-9).collect();
                // One edge (a square, a prism's side) or two tied (a triangle, a pentagon):
                // then the left one and the right one in turn.
                let side = if left { 1.0 } else { -1.0 };
                if tied.len() > 1 {
                    left = !left;
                }
                tied.iter()
                    .max_by(|a, b| (side * a.2).total_cmp(&(side * b.2)))
                    .map(|o| o.0)
                    .expect("a face has edges besides the one it was entered by")
            }
        };
        // Drive turn for this face: aim +x at the exit edge, in the world of pose r.
        let aim = {
            let d = r * (midpoint(exit) - c);
            (d - g * d.dot(g)).normalize()
        };
        let psi = forward.cross(aim).dot(g).atan2(forward.dot(aim));
        turns.push(r.conjugate() * DQuat::from_axis_angle(g, psi));
        // Tip about the exit edge until the next face's normal is -g.
        let next = across(face, exit).ok_or_else(|| {
            ModelError::Config(format!("face sequence: face {face} has an open edge"))
        })?;
        let (a, b) = (r * verts[exit[0]], r * verts[exit[1]]);
        let u = (b - a).normalize();
        let n = r * faces[next].normal;
        let angle = n.cross(-g).dot(u).atan2(n.dot(-g));
        r = (DQuat::from_axis_angle(u, angle) * r).normalize();
        face = next;
        entered = Some(exit);
        if face == bottom && r.dot(DQuat::IDENTITY).abs() > 1.0 - 1e-12 {
            return Ok(turns);
        }
    }
    Err(ModelError::Config(format!(
        "face sequence: the ideal roll does not return to the rest pose within {MAX_TIPS} tips"
    )))
}
