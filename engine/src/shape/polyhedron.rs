//! Convex polyhedron: the hull of a point set with its faces (outward unit normals, plane
//! offsets, vertices in counter-clockwise order seen from outside) and edges, and the mass
//! properties of a uniform solid.
//!
//! The hull is found by brute force over point triples (O(n^4)); the frames of this project have
//! at most a few dozen vertices, for which this is fast, exact in its tolerance and simple to
//! trust. Input with more than [`ConvexPolyhedron::MAX_POINTS`] points is rejected.

use crate::error::BuildError;
use crate::mass::MassProperties;
use glam::{DMat3, DVec3};
use serde::{Deserialize, Serialize};

/// A face of a convex polyhedron.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Face {
    /// Outward unit normal, in the shape's frame.
    pub normal: DVec3,
    /// Plane offset d, in m: the face lies in {x : normal . x = d}.
    pub offset: f64,
    /// Indices into [`ConvexPolyhedron::vertices`], counter-clockwise seen from outside.
    pub vertices: Vec<usize>,
}

/// A convex polyhedron in its own frame (the frame its points were given in).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConvexPolyhedron {
    vertices: Vec<DVec3>,
    faces: Vec<Face>,
    edges: Vec<[usize; 2]>,
}

impl ConvexPolyhedron {
    /// Largest point count accepted by [`ConvexPolyhedron::from_points`].
    pub const MAX_POINTS: usize = 256;

    /// The convex hull of `points` (in m). Points closer than `1e-9 * size` are merged; points
    /// inside the hull or inside a face are dropped. Rejects fewer than 4 distinct points, a
    /// non-finite point, and coplanar (zero-volume) input.
    pub fn from_points(points: &[DVec3]) -> Result<Self, BuildError> {
        if points.len() > Self::MAX_POINTS {
            return Err(BuildError::OutOfRange {
                field: "points.len()".into(),
                value: points.len() as f64,
                allowed: format!("[4, {}]", Self::MAX_POINTS),
            });
        }
        for (i, p) in points.iter().enumerate() {
            if !p.is_finite() {
                return Err(BuildError::NotFinite {
                    field: format!("points[{i}]"),
                    value: format!("{p:?}"),
                });
            }
        }
        let size = points
            .iter()
            .flat_map(|a| points.iter().map(move |b| (*a - *b).length()))
            .fold(0.0, f64::max);
        if size == 0.0 {
            return Err(BuildError::DegenerateShape(
                "all points coincide (need 4 non-coplanar points)".into(),
            ));
        }
        let tol = 1e-9 * size;
        // Merge duplicates.
        let mut pts: Vec<DVec3> = Vec::with_capacity(points.len());
        for p in points {
            if !pts.iter().any(|q| (*q - *p).length() <= tol) {
                pts.push(*p);
            }
        }
        if pts.len() < 4 {
            return Err(BuildError::DegenerateShape(format!(
                "only {} distinct points (need 4 non-coplanar points)",
                pts.len()
            )));
        }
        // Supporting planes: every triple whose plane has all points on one side.
        let mut planes: Vec<(DVec3, f64)> = Vec::new();
        let n = pts.len();
        for i in 0..n {
            for j in (i + 1)..n {
                for k in (j + 1)..n {
                    let c = (pts[j] - pts[i]).cross(pts[k] - pts[i]);
                    let len = c.length();
                    if len <= tol * size {
                        continue; // collinear triple
                    }
                    let mut normal = c / len;
                    let mut d = normal.dot(pts[i]);
                    let (mut above, mut below) = (false, false);
                    for p in &pts {
                        let s = normal.dot(*p) - d;
                        above |= s > tol;
                        below |= s < -tol;
                        if above && below {
                            break;
                        }
                    }
                    if above && below {
                        continue;
                    }
                    if !above && !below {
                        return Err(BuildError::DegenerateShape(
                            "all points are coplanar (zero volume)".into(),
                        ));
                    }
                    if above {
                        normal = -normal;
                        d = -d;
                    }
                    if !planes
                        .iter()
                        .any(|(m, e)| (*m - normal).length() < 1e-9 && (e - d).abs() <= tol)
                    {
                        planes.push((normal, d));
                    }
                }
            }
        }
        // Faces: the points on each plane, ordered counter-clockwise about the outward normal.
        let on_hull: Vec<bool> = pts
            .iter()
            .map(|p| planes.iter().any(|(m, d)| (m.dot(*p) - d).abs() <= tol))
            .collect();
        // Keep only extreme points: a point is a vertex if it lies on >= 3 planes.
        let is_vertex: Vec<bool> = pts
            .iter()
            .zip(&on_hull)
            .map(|(p, &h)| {
                h && planes
                    .iter()
                    .filter(|(m, d)| (m.dot(*p) - d).abs() <= tol)
                    .count()
                    >= 3
            })
            .collect();
        let mut remap = vec![usize::MAX; n];
        let mut vertices = Vec::new();
        for (i, p) in pts.iter().enumerate() {
            if is_vertex[i] {
                remap[i] = vertices.len();
                vertices.push(*p);
            }
        }
        let mut faces = Vec::with_capacity(planes.len());
        for (normal, offset) in planes {
            let mut idx: Vec<usize> = (0..vertices.len())
                .filter(|&v| (normal.dot(vertices[v]) - offset).abs() <= tol)
                .collect();
            let centre = idx.iter().map(|&v| vertices[v]).sum::<DVec3>() / idx.len() as f64;
            let (u, w) = crate::math::tangent_basis(normal);
            idx.sort_by(|&a, &b| {
                let pa = vertices[a] - centre;
                let pb = vertices[b] - centre;
                let aa = pa.dot(w).atan2(pa.dot(u));
                let ab = pb.dot(w).atan2(pb.dot(u));
                aa.total_cmp(&ab)
            });
            faces.push(Face {
                normal,
                offset,
                vertices: idx,
            });
        }
        let mut edges: Vec<[usize; 2]> = Vec::new();
        for f in &faces {
            for (a, b) in f
                .vertices
                .iter()
                .zip(f.vertices.iter().cycle().skip(1))
                .map(|(a, b)| (*a, *b))
            {
                let e = [a.min(b), a.max(b)];
                if !edges.contains(&e) {
                    edges.push(e);
                }
            }
        }
        edges.sort_unstable();
        let _ = remap;
        let (v, e, f) = (vertices.len(), edges.len(), faces.len());
        if v + f != e + 2 {
            return Err(BuildError::DegenerateShape(format!(
                "hull fails Euler's formula V - E + F = 2 (V = {v}, E = {e}, F = {f})"
            )));
        }
        Ok(Self {
            vertices,
            faces,
            edges,
        })
    }

    /// Vertices, in m, in the shape's frame.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// Faces, outward normals, counter-clockwise vertex loops.
    pub fn faces(&self) -> &[Face] {
        &self.faces
    }

    /// Edges as sorted vertex index pairs.
    pub fn edges(&self) -> &[[usize; 2]] {
        &self.edges
    }

    /// The same polyhedron with every vertex mapped by `x -> rotation * x + translation`.
    pub fn transformed(&self, rotation: glam::DQuat, translation: DVec3) -> Self {
        let vertices = self
            .vertices
            .iter()
            .map(|v| rotation * *v + translation)
            .collect();
        let faces = self
            .faces
            .iter()
            .map(|f| {
                let normal = rotation * f.normal;
                Face {
                    normal,
                    offset: f.offset + normal.dot(translation),
                    vertices: f.vertices.clone(),
                }
            })
            .collect();
        Self {
            vertices,
            faces,
            edges: self.edges.clone(),
        }
    }

    /// Volume, in m^3.
    pub fn volume(&self) -> f64 {
        self.solid_integrals().0
    }

    /// Mass properties of a uniform solid of total mass `mass` (kg): centre of mass and inertia
    /// about it, both in the shape's frame.
    ///
    /// The solid is split into tetrahedra (a fixed interior point, then a fan over each face);
    /// each contributes volume det/6 and covariance C = det (A C0 A^T) with
    /// C0 = [[2,1,1],[1,2,1],[1,1,2]]/120, A = [a b c] its edge vectors (Tonon 2004). The
    /// inertia about the centre of mass is I = tr(C) 1 - C after the parallel-axis shift.
    pub fn solid_mass_properties(&self, mass: f64) -> Result<MassProperties, BuildError> {
        crate::error::check::positive("mass", mass, "kg")?;
        let (volume, first, second) = self.solid_integrals();
        let density = mass / volume;
        let com = first / volume;
        // Second moment about the origin, scaled to mass, then shifted to the centre of mass.
        let c_origin = second * density;
        let c_com = c_origin - outer(com, com) * mass;
        let inertia = DMat3::from_diagonal(DVec3::splat(trace(c_com))) - c_com;
        MassProperties::new(mass, com, inertia)
    }

    /// (volume, first moment int x dV, second moment int x x^T dV), about the shape's origin.
    fn solid_integrals(&self) -> (f64, DVec3, DMat3) {
        let origin = self.vertices.iter().sum::<DVec3>() / self.vertices.len() as f64;
        let c0 = DMat3::from_cols(
            DVec3::new(2.0, 1.0, 1.0),
            DVec3::new(1.0, 2.0, 1.0),
            DVec3::new(1.0, 1.0, 2.0),
        ) * (1.0 / 120.0);
        let mut volume = 0.0;
        let mut first = DVec3::ZERO; // about `origin`
        let mut second = DMat3::ZERO; // about `origin`
        for f in &self.faces {
            let v0 = self.vertices[f.vertices[0]] - origin;
            for w in f.vertices[1..].windows(2) {
                let v1 = self.vertices[w[0]] - origin;
                let v2 = self.vertices[w[1]] - origin;
                let a = DMat3::from_cols(v0, v1, v2);
                let det = a.determinant();
                volume += det / 6.0;
                first += (v0 + v1 + v2) * (det / 24.0);
                second += a * c0 * a.transpose() * det;
            }
        }
        // Shift the moments from `origin` to the shape's origin.
        let first_o = first + origin * volume;
        let second_o =
            second + outer(first, origin) + outer(origin, first) + outer(origin, origin) * volume;
        (volume, first_o, second_o)
    }
}

/// a b^T.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

fn trace(m: DMat3) -> f64 {
    m.x_axis.x + m.y_axis.y + m.z_axis.z
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(l: f64) -> ConvexPolyhedron {
        let h = l / 2.0;
        let mut p = Vec::new();
        for x in [-h, h] {
            for y in [-h, h] {
                for z in [-h, h] {
                    p.push(DVec3::new(x, y, z));
                }
            }
        }
        ConvexPolyhedron::from_points(&p).unwrap()
    }

    #[test]
    fn cube_topology() {
        let c = cube(2.0);
        assert_eq!(c.vertices().len(), 8);
        assert_eq!(c.faces().len(), 6);
        assert_eq!(c.edges().len(), 12);
        for f in c.faces() {
            assert_eq!(f.vertices.len(), 4);
            assert!((f.offset - 1.0).abs() < 1e-12);
            // counter-clockwise seen from outside: (v1 - v0) x (v2 - v0) along the normal
            let v: Vec<DVec3> = f.vertices.iter().map(|&i| c.vertices()[i]).collect();
            assert!((v[1] - v[0]).cross(v[2] - v[0]).dot(f.normal) > 0.0);
        }
        assert!((c.volume() - 8.0).abs() < 1e-12);
    }

    #[test]
    fn interior_and_face_points_are_dropped() {
        let mut p: Vec<DVec3> = cube(1.0).vertices().to_vec();
        p.push(DVec3::ZERO);
        p.push(DVec3::new(0.5, 0.0, 0.0)); // centre of a face
        p.push(DVec3::new(0.5, 0.5, 0.0)); // middle of an edge
        let c = ConvexPolyhedron::from_points(&p).unwrap();
        assert_eq!(c.vertices().len(), 8);
    }

    #[test]
    fn degenerate_input_is_rejected() {
        let flat = [DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::new(1.0, 1.0, 0.0)];
        assert!(matches!(
            ConvexPolyhedron::from_points(&flat),
            Err(BuildError::DegenerateShape(_))
        ));
        assert!(ConvexPolyhedron::from_points(&[DVec3::ZERO, DVec3::X, DVec3::Y]).is_err());
        let nan = [
            DVec3::ZERO,
            DVec3::X,
            DVec3::Y,
            DVec3::new(f64::NAN, 0.0, 1.0),
        ];
        assert!(matches!(
            ConvexPolyhedron::from_points(&nan),
            Err(BuildError::NotFinite { .. })
        ));
    }
}
