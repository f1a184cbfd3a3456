//! The frame's geometry in its rest pose, and every radius, angle and edge position derived from
//! its vertices (never from closed-form formulas; those live in the tests).
//!
//! # The rest pose
//! Centroid at the origin; the frame rests on its *bottom face*, whose outward normal is exactly
//! -z; one edge of the bottom face, the *front edge* E, is parallel to y (perpendicular to x) at
//! the bottom face's largest x, so that rolling forward (+x) tips the frame over E. In the
//! report's 2D notation E = (e_x, -r_i), with x forward and the report's "y" our z.
//!
//! * Prism: the engine's vertex set already rests on face 0 with E at x = +l/2 (no rotation).
//! * Platonic solid: from the canonical vertex set ([`crate::frame::solids`]) the face whose
//!   outward normal is closest to d = (-0.001, -0.002, -1)/|.| (the most downward face; the tiny
//!   tilt breaks ties deterministically) is turned onto -z by the shortest-arc rotation q1; then
//!   a rotation q2 about z turns the bottom-face edge whose outward in-plane direction u (face
//!   centroid to edge midpoint) is closest to (1, 0.001, 0) onto +x: q2 = R_z(-atan2(u_y, u_x)).
//!   The rest pose is q = q2 q1 applied to the canonical set.
//!
//! Rounding of the rotation (about 1e-16 l) is then removed: the bottom face's vertices get the
//! same z (their mean), and the two vertices of the front edge (and of a back edge) the same x.
//! This makes the bottom face's normal exactly (0, 0, -1) and E exactly parallel to y.

use crate::error::{ModelError, check_positive};
use crate::frame::{FrameShape, solids};
use glam::{DQuat, DVec3};
use polyroll_engine::ConvexPolyhedron;

/// Which feature of the bottom face is its rearmost part (smallest x): the pivot when the frame
/// tips backward.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackFeature {
    /// An edge parallel to y (prisms, the cube): the face is symmetric front to back.
    Edge,
    /// A single vertex (triangles and pentagons: an odd polygon with an edge in front has a
    /// vertex at the back, at minus the face circumradius).
    Vertex,
}

impl BackFeature {
    /// `"edge"` or `"vertex"`.
    pub fn name(&self) -> &'static str {
        match self {
            BackFeature::Edge => "edge",
            BackFeature::Vertex => "vertex",
        }
    }
}

/// A frame's geometry in the rest pose (see the module docs) with the quantities derived from
/// its vertices. Lengths in m, areas in m^2, volumes in m^3, angles in rad.
///
/// ```
/// use polyroll_model::frame::{FrameGeometry, FrameShape};
/// let g = FrameGeometry::new(&FrameShape::Prism { sides: 8, length: 0.3 }, 0.25).unwrap();
/// let r_i = 0.25 / (2.0 * (std::f64::consts::PI / 8.0).tan());
/// assert!((g.inradius() - r_i).abs() < 1e-12);
/// let (e_x, e_z) = g.front_edge();
/// assert!((e_x - 0.125).abs() < 1e-12 && e_z == -g.inradius());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct FrameGeometry {
    shape: FrameShape,
    edge_length: f64,
    polyhedron: ConvexPolyhedron,
    rest_rotation: DQuat,
    bottom_face: usize,
    front_face: usize,
    inradius: f64,
    face_inradius: f64,
    face_circumradius: f64,
    midradius: f64,
    circumradius: f64,
    polygon_circumradius: Option<f64>,
    volume: f64,
    dihedral_angle_rad: f64,
    front_edge: (f64, f64),
    back_edge: (f64, f64),
    back_feature: BackFeature,
    /// The faces' outward unit normals, rest pose, in one array (the face search's loop).
    normals: Vec<DVec3>,
    /// Per face k: cos^2(theta_k / 2), theta_k the smallest angle between its normal and any
    /// other face's ([`FrameGeometry::face_index_near`]).
    sure_cos2: Vec<f64>,
}

impl FrameGeometry {
    /// Builds the rest pose of `shape` with edge length `edge_length` (l, in m, finite and
    /// strictly positive; `frame.edge_length` in the error) and derives every quantity from
    /// its vertices.
    /// For a prism l is the polygon's side; the extrusion length is in the shape.
    pub fn new(shape: &FrameShape, edge_length: f64) -> Result<Self, ModelError> {
        shape.validate()?;
        let l = check_positive("frame.edge_length", edge_length, "m")?;
        let canonical = solids::vertices(shape, l)?;
        let rest_rotation = if shape.is_prism() {
            DQuat::IDENTITY
        } else {
            platonic_rest_rotation(&canonical)?
        };
        let tol = 1e-9 * l;
        let vertices = snap_rest_pose(&canonical, rest_rotation, tol);
        let polyhedron = ConvexPolyhedron::from_points(&vertices)?;
        let v = polyhedron.vertices();
        let faces = polyhedron.faces();

        // Bottom face: the outward normal closest to -z (exactly -z after snapping).
        let bottom_face = argmax(faces.iter().map(|f| -f.normal.z));
        let bottom = &faces[bottom_face];
        debug_assert_eq!(bottom.normal, DVec3::NEG_Z);
        let bottom_pts: Vec<DVec3> = bottom.vertices.iter().map(|&i| v[i]).collect();

        // r_i: distance from the centroid (origin) to the bottom face's plane n . x = d.
        let inradius = bottom.offset;

        // Front edge E: the bottom-face vertices at the largest x (two of them, parallel to y).
        let x_front = bottom_pts.iter().map(|p| p.x).fold(f64::MIN, f64::max);
        let front: Vec<usize> = bottom
            .vertices
            .iter()
            .copied()
            .filter(|&i| (v[i].x - x_front).abs() <= tol)
            .collect();
        if front.len() != 2 {
            return Err(ModelError::Inconsistent(format!(
                "{shape}: the bottom face has {} vertices at its largest x, expected an edge",
                front.len()
            )));
        }
        // The face across E: the other face holding both of E's vertices.
        let front_face = (0..faces.len())
            .find(|&k| k != bottom_face && front.iter().all(|i| faces[k].vertices.contains(i)))
            .ok_or_else(|| {
                ModelError::Inconsistent(format!("{shape}: no face across the front edge"))
            })?;

        // Rearmost feature: the bottom-face vertices at the smallest x (an edge if two).
        let x_back = bottom_pts.iter().map(|p| p.x).fold(f64::MAX, f64::min);
        let n_back = bottom_pts
            .iter()
            .filter(|p| (p.x - x_back).abs() <= tol)
            .count();
        let back_feature = if n_back >= 2 {
            BackFeature::Edge
        } else {
            BackFeature::Vertex
        };

        // Bottom face centroid c_f (vertex mean = area centroid for a regular polygon or a
        // rectangle). face inradius = distance from c_f to the line of E:
        // |(c_f - a) x (b - a)| / |b - a| with a, b the ends of E.
        let face_centroid = bottom_pts.iter().sum::<DVec3>() / bottom_pts.len() as f64;
        let (a, b) = (v[front[0]], v[front[1]]);
        let face_inradius = (face_centroid - a).cross(b - a).length() / (b - a).length();
        // face circumradius = max |v - c_f| over the bottom face's vertices.
        let face_circumradius = bottom_pts
            .iter()
            .map(|p| (*p - face_centroid).length())
            .fold(0.0, f64::max);

        // Midradius: centroid to the edge midpoints (all equal for a platonic solid). For a
        // prism: distance from the axis (y) to the midpoints of the polygon's sides (the edges
        // of the end caps, both ends at the same y), which is r_i.
        let edges = polyhedron.edges();
        let midradius = if shape.is_prism() {
            edges
                .iter()
                .filter(|[i, j]| (v[*i].y - v[*j].y).abs() <= tol)
                .map(|[i, j]| {
                    let m = (v[*i] + v[*j]) / 2.0;
                    m.x.hypot(m.z)
                })
                .fold(0.0, f64::max)
        } else {
            edges
                .iter()
                .map(|[i, j]| ((v[*i] + v[*j]) / 2.0).length())
                .fold(0.0, f64::max)
        };

        // Circumradius: centroid to the farthest vertex; for a prism also the polygon's,
        // axis to a vertex, sqrt(x^2 + z^2).
        let circumradius = v.iter().map(|p| p.length()).fold(0.0, f64::max);
        let polygon_circumradius = shape
            .is_prism()
            .then(|| v.iter().map(|p| p.x.hypot(p.z)).fold(0.0, f64::max));

        // Dihedral (interior) angle between the bottom face and the face across E:
        // delta = pi - acos(n_bottom . n_front). For a prism the polygon's interior angle.
        let cos_normals = bottom.normal.dot(faces[front_face].normal).clamp(-1.0, 1.0);
        let dihedral_angle_rad = std::f64::consts::PI - cos_normals.acos();

        let volume = polyhedron.volume();
        let normals: Vec<DVec3> = faces.iter().map(|f| f.normal).collect();
        let sure_cos2 = normals
            .iter()
            .enumerate()
            .map(|(k, nk)| {
                let closest = normals
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != k)
                    .map(|(_, nj)| nk.dot(*nj))
                    .fold(-1.0f64, f64::max);
                // cos^2(theta / 2) = (1 + cos theta) / 2.
                0.5 * (1.0 + closest.clamp(-1.0, 1.0))
            })
            .collect();
        Ok(Self {
            shape: *shape,
            edge_length: l,
            rest_rotation,
            bottom_face,
            front_face,
            inradius,
            face_inradius,
            face_circumradius,
            midradius,
            circumradius,
            polygon_circumradius,
            volume,
            dihedral_angle_rad,
            front_edge: (x_front, a.z),
            back_edge: (x_back, a.z),
            back_feature,
            polyhedron,
            normals,
            sure_cos2,
        })
    }

    /// The shape.
    pub fn shape(&self) -> &FrameShape {
        &self.shape
    }

    /// Edge length l, in m (a prism's polygon side).
    pub fn edge_length(&self) -> f64 {
        self.edge_length
    }

    /// The convex polyhedron in the rest pose (frame coordinates, origin at the centroid).
    pub fn polyhedron(&self) -> &ConvexPolyhedron {
        &self.polyhedron
    }

    /// Vertices in the rest pose, in m, relative to the centroid.
    pub fn vertices(&self) -> &[DVec3] {
        self.polyhedron.vertices()
    }

    /// The rotation taking the canonical vertex set of [`crate::frame::solids`] to the rest
    /// pose (identity for a prism).
    pub fn rest_rotation(&self) -> DQuat {
        self.rest_rotation
    }

    /// Inradius r_i, in m: distance from the centroid to the bottom face's plane (for a
    /// platonic solid the radius of the inscribed sphere; for a prism the polygon's
    /// inradius l / (2 tan(pi/n))). The centroid sits at height r_i above the ground.
    pub fn inradius(&self) -> f64 {
        self.inradius
    }

    /// Face inradius, in m: distance from the bottom face's centroid to the line of the front
    /// edge E. For the regular faces of a platonic solid this is the polygon's inradius (the
    /// same for every edge); for a prism's rectangular face (l by the length) it is l/2, the
    /// distance to the two rolling edges parallel to the axis. Equals e_x.
    pub fn face_inradius(&self) -> f64 {
        self.face_inradius
    }

    /// Face circumradius, in m: distance from the bottom face's centroid to its farthest
    /// vertex (regular polygon: its circumradius; prism: half the rectangle's diagonal,
    /// sqrt(l^2 + length^2) / 2).
    pub fn face_circumradius(&self) -> f64 {
        self.face_circumradius
    }

    /// Midradius, in m: for a platonic solid the distance from the centroid to the edge
    /// midpoints (radius of the sphere touching every edge). For a prism the distance from the
    /// axis to the midpoints of the polygon's sides, which equals r_i (the centroid-to-midpoint
    /// distance of an end-cap edge would be sqrt(r_i^2 + (length/2)^2), which is not
    /// reported).
    pub fn midradius(&self) -> f64 {
        self.midradius
    }

    /// Circumradius, in m: distance from the centroid to the farthest vertex (prism:
    /// sqrt(R^2 + (length/2)^2) with R the polygon's circumradius).
    pub fn circumradius(&self) -> f64 {
        self.circumradius
    }

    /// For a prism the polygon's circumradius R = l / (2 sin(pi/n)), in m (axis to a vertex,
    /// the spoke length of the rimless wheel); `None` for a platonic solid.
    pub fn polygon_circumradius(&self) -> Option<f64> {
        self.polygon_circumradius
    }

    /// Volume of the solid, in m^3.
    pub fn volume(&self) -> f64 {
        self.volume
    }

    /// Interior dihedral angle between adjacent faces (the bottom face and the face across
    /// E), in rad. For a prism the polygon's interior angle between side faces, (n - 2) pi / n.
    pub fn dihedral_angle_rad(&self) -> f64 {
        self.dihedral_angle_rad
    }

    /// Front edge E relative to the centroid in the x-z plane, (e_x, e_z) in m: e_x the face
    /// inradius (l/2 for a prism), e_z = -r_i. The report's vector e (Table 1).
    pub fn front_edge(&self) -> (f64, f64) {
        self.front_edge
    }

    /// The rearmost point of the bottom face relative to the centroid, (x, z) in m, z = -r_i:
    /// an edge at x = -e_x for prisms and the cube, a vertex at x = -face circumradius for the
    /// triangular and pentagonal faces (see [`FrameGeometry::back_feature`]). The pivot when
    /// the frame tips backward.
    pub fn back_edge(&self) -> (f64, f64) {
        self.back_edge
    }

    /// Whether [`FrameGeometry::back_edge`] is an edge or a vertex.
    pub fn back_feature(&self) -> BackFeature {
        self.back_feature
    }

    /// Number of faces (n + 2 for a prism).
    pub fn face_count(&self) -> usize {
        self.polyhedron.faces().len()
    }

    /// Outward unit normals of every face, in the rest pose, indexed like the polyhedron's
    /// faces.
    pub fn face_normals(&self) -> impl ExactSizeIterator<Item = DVec3> + '_ {
        self.polyhedron.faces().iter().map(|f| f.normal)
    }

    /// Index of the bottom face (outward normal (0, 0, -1) in the rest pose).
    pub fn bottom_face(&self) -> usize {
        self.bottom_face
    }

    /// Index of the face across the front edge E: the face the frame rests on after tipping
    /// forward once (a rotation by pi - dihedral angle about +y).
    pub fn front_face(&self) -> usize {
        self.front_face
    }

    /// The tip angle atan(e_x / r_i), in rad: how far the frame must turn about E before its
    /// centroid passes over E (pi/n for a prism); also the incline angle at which it tips.
    pub fn tip_angle_rad(&self) -> f64 {
        (self.front_edge.0 / self.inradius).atan()
    }

    /// Rolling radius sqrt(e_x^2 + r_i^2), in m: distance from the centroid to the front edge
    /// (for a prism the polygon's circumradius R).
    pub fn rolling_radius(&self) -> f64 {
        self.front_edge.0.hypot(self.front_edge.1)
    }

    /// The face the frame rests on: the face whose outward normal, rotated by `orientation`
    /// (frame to world, applied to rest-pose coordinates), is closest to -`ground_normal`
    /// (any non-zero vector pointing out of the ground, e.g. +z). Allocation-free.
    pub fn face_index(&self, orientation: DQuat, ground_normal: DVec3) -> usize {
        face_below(self.normals.iter().copied(), orientation, ground_normal)
    }

    /// [`FrameGeometry::face_index`], knowing that the frame rested on face `hint` a moment
    /// ago: the same index, without the search while the frame has not turned far. With `d`
    /// the down direction in the frame's axes, `hint` is the unique closest face when the angle
    /// alpha between d and its normal n_k is below theta_k / 2, theta_k the smallest angle
    /// between n_k and any other face normal n_j: then angle(d, n_j) >= theta_k - alpha >
    /// alpha. The test is (n_k . d)^2 > cos^2(theta_k / 2) |d|^2 with n_k . d > 0, kept 1e-9
    /// relative clear of the bound so that the search's rounding could not pick another face.
    pub fn face_index_near(&self, orientation: DQuat, ground_normal: DVec3, hint: usize) -> usize {
        if let (Some(n), Some(c2)) = (self.normals.get(hint), self.sure_cos2.get(hint)) {
            let down = orientation.conjugate() * -ground_normal;
            let d = n.dot(down);
            if d > 0.0 && d * d > c2 * (1.0 + 1e-9) * down.length_squared() {
                return hint;
            }
        }
        self.face_index(orientation, ground_normal)
    }
}

/// The index of the face, among outward unit `normals` (frame coordinates, rest pose), that a
/// frame turned by `orientation` rests on: the normal closest to -`ground_normal` (the first
/// of equal ones). Down is taken into the frame's axes once, rather than every normal turned
/// to the world. Shared by the rollout's face count and the face-referenced drive.
pub fn face_below(
    normals: impl Iterator<Item = DVec3>,
    orientation: DQuat,
    ground_normal: DVec3,
) -> usize {
    let down = orientation.conjugate() * -ground_normal;
    argmax(normals.map(|n| n.dot(down)))
}

/// The index of the largest value (the first of equal ones); 0 for an empty iterator.
fn argmax(values: impl Iterator<Item = f64>) -> usize {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, x) in values.enumerate() {
        if x > best.1 {
            best = (i, x);
        }
    }
    best.0
}

/// The rotation q = q2 q1 of the module docs for a platonic solid's canonical vertex set.
fn platonic_rest_rotation(canonical: &[DVec3]) -> Result<DQuat, ModelError> {
    let hull = ConvexPolyhedron::from_points(canonical)?;
    let faces = hull.faces();
    let down = DVec3::new(-1e-3, -2e-3, -1.0).normalize();
    let bottom = &faces[argmax(faces.iter().map(|f| f.normal.dot(down)))];
    let q1 = DQuat::from_rotation_arc(bottom.normal, DVec3::NEG_Z);
    let pts: Vec<DVec3> = bottom
        .vertices
        .iter()
        .map(|&i| q1 * hull.vertices()[i])
        .collect();
    let centre = pts.iter().sum::<DVec3>() / pts.len() as f64;
    let forward = DVec3::new(1.0, 1e-3, 0.0).normalize();
    // u: from the face centroid to each edge's midpoint, in the (now horizontal) face plane.
    let u = (0..pts.len())
        .map(|k| (pts[k] + pts[(k + 1) % pts.len()]) / 2.0 - centre)
        .max_by(|a, b| {
            a.normalize()
                .dot(forward)
                .total_cmp(&b.normalize().dot(forward))
        })
        .ok_or_else(|| ModelError::Inconsistent("bottom face without edges".into()))?;
    let q2 = DQuat::from_rotation_z(-u.y.atan2(u.x));
    Ok((q2 * q1).normalize())
}

/// Rotates the canonical vertices into the rest pose, moves their mean (the centroid of these
/// symmetric sets) to the origin, and removes the rotation's rounding (module docs).
fn snap_rest_pose(canonical: &[DVec3], rotation: DQuat, tol: f64) -> Vec<DVec3> {
    let mut v: Vec<DVec3> = canonical.iter().map(|p| rotation * *p).collect();
    let mean = v.iter().sum::<DVec3>() / v.len() as f64;
    for p in &mut v {
        *p -= mean;
    }
    let z_min = v.iter().map(|p| p.z).fold(f64::MAX, f64::min);
    let bottom: Vec<usize> = (0..v.len()).filter(|&i| v[i].z - z_min <= tol).collect();
    let z_bottom = bottom.iter().map(|&i| v[i].z).sum::<f64>() / bottom.len() as f64;
    for &i in &bottom {
        v[i].z = z_bottom;
    }
    // Equalise x of the bottom-face vertices at the largest and at the smallest x.
    for sign in [1.0, -1.0] {
        let x_ext = bottom
            .iter()
            .map(|&i| sign * v[i].x)
            .fold(f64::MIN, f64::max);
        let group: Vec<usize> = bottom
            .iter()
            .copied()
            .filter(|&i| x_ext - sign * v[i].x <= tol)
            .collect();
        let x_mean = group.iter().map(|&i| v[i].x).sum::<f64>() / group.len() as f64;
        for &i in &group {
            v[i].x = x_mean;
        }
    }
    v
}
