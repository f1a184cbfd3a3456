//! Exact vertex sets of the frames, centred at the origin, in their *canonical* orientation
//! (the textbook coordinates below; [`crate::frame::FrameGeometry`] rotates them into the rest
//! pose). Every set is scaled to edge length l (m).
//!
//! | solid | canonical coordinates | edge of the canonical set | scale to edge l |
//! |---|---|---|---|
//! | tetrahedron | alternate cube corners (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1) | 2 sqrt 2 | l / (2 sqrt 2) |
//! | cube | (+-1, +-1, +-1) | 2 | l / 2 |
//! | octahedron | (+-1,0,0), (0,+-1,0), (0,0,+-1) | sqrt 2 | l / sqrt 2 |
//! | dodecahedron | (+-1,+-1,+-1), (0,+-1/phi,+-phi), (+-1/phi,+-phi,0), (+-phi,0,+-1/phi) | 2 / phi | l phi / 2 |
//! | icosahedron | (0,+-1,+-phi), (+-1,+-phi,0), (+-phi,0,+-1) | 2 | l / 2 |
//!
//! with phi = (1 + sqrt 5) / 2 the golden ratio. The prism comes from the engine's
//! [`polyroll_engine::scenes::prism_vertices`] (axis along y, already resting on a face).

use crate::error::{ModelError, check_positive};
use crate::frame::FrameShape;
use glam::DVec3;

/// The golden ratio phi = (1 + sqrt 5) / 2 (dimensionless).
pub const GOLDEN_RATIO: f64 = 1.618_033_988_749_895;

/// The vertices (m) of `shape` with edge length `edge_length` (m, > 0), centred at the origin,
/// in the canonical orientation of the table above (prisms: the engine's rest pose).
pub fn vertices(shape: &FrameShape, edge_length: f64) -> Result<Vec<DVec3>, ModelError> {
    shape.validate()?;
    let l = check_positive("frame.edge_length", edge_length, "m")?;
    Ok(match *shape {
        FrameShape::Prism { sides, length } => {
            polyroll_engine::scenes::prism_vertices(sides, l, length)?
        }
        FrameShape::Tetrahedron => tetrahedron(l),
        FrameShape::Cube => cube(l),
        FrameShape::Octahedron => octahedron(l),
        FrameShape::Dodecahedron => dodecahedron(l),
        FrameShape::Icosahedron => icosahedron(l),
    })
}

/// Regular tetrahedron of edge `l` (m): 4 alternate corners of the cube (+-a)^3, a = l/(2 sqrt 2)
/// (the cube's face diagonal 2 sqrt 2 a is the tetrahedron's edge).
pub fn tetrahedron(l: f64) -> Vec<DVec3> {
    let a = l / (2.0 * std::f64::consts::SQRT_2);
    [
        (1.0, 1.0, 1.0),
        (1.0, -1.0, -1.0),
        (-1.0, 1.0, -1.0),
        (-1.0, -1.0, 1.0),
    ]
    .into_iter()
    .map(|(x, y, z)| DVec3::new(x, y, z) * a)
    .collect()
}

/// Cube of edge `l` (m): (+-l/2, +-l/2, +-l/2).
pub fn cube(l: f64) -> Vec<DVec3> {
    let a = l / 2.0;
    let mut v = Vec::with_capacity(8);
    for x in [-a, a] {
        for y in [-a, a] {
            for z in [-a, a] {
                v.push(DVec3::new(x, y, z));
            }
        }
    }
    v
}

/// Regular octahedron of edge `l` (m): (+-a, 0, 0), (0, +-a, 0), (0, 0, +-a), a = l / sqrt 2
/// (neighbouring vertices a e_x, a e_y are a sqrt 2 = l apart).
pub fn octahedron(l: f64) -> Vec<DVec3> {
    let a = l / std::f64::consts::SQRT_2;
    let mut v = Vec::with_capacity(6);
    for axis in [DVec3::X, DVec3::Y, DVec3::Z] {
        v.push(axis * a);
        v.push(-axis * a);
    }
    v
}

/// Regular dodecahedron of edge `l` (m): the cube (+-1)^3 plus the three golden rectangles
/// (0, +-1/phi, +-phi) and cyclic permutations, scaled by l phi / 2 (the canonical edge, e.g.
/// from (0, 1/phi, phi) to (0, -1/phi, phi), is 2/phi).
pub fn dodecahedron(l: f64) -> Vec<DVec3> {
    let s = l * GOLDEN_RATIO / 2.0;
    let (p, q) = (GOLDEN_RATIO, 1.0 / GOLDEN_RATIO);
    let mut v = Vec::with_capacity(20);
    for x in [-1.0, 1.0] {
        for y in [-1.0, 1.0] {
            for z in [-1.0, 1.0] {
                v.push(DVec3::new(x, y, z) * s);
            }
        }
    }
    for a in [-q, q] {
        for b in [-p, p] {
            v.push(DVec3::new(0.0, a, b) * s);
            v.push(DVec3::new(a, b, 0.0) * s);
            v.push(DVec3::new(b, 0.0, a) * s);
        }
    }
    v
}

/// Regular icosahedron of edge `l` (m): (0, +-1, +-phi) and cyclic permutations, scaled by l/2
/// (the canonical edge, e.g. from (0, 1, phi) to (0, -1, phi), is 2).
pub fn icosahedron(l: f64) -> Vec<DVec3> {
    let s = l / 2.0;
    let mut v = Vec::with_capacity(12);
    for a in [-1.0, 1.0] {
        for b in [-GOLDEN_RATIO, GOLDEN_RATIO] {
            v.push(DVec3::new(0.0, a, b) * s);
            v.push(DVec3::new(a, b, 0.0) * s);
            v.push(DVec3::new(b, 0.0, a) * s);
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every vertex has exactly `degree` neighbours at distance l and none closer.
    fn check_edges(v: &[DVec3], l: f64, degree: usize) {
        for (i, a) in v.iter().enumerate() {
            let mut at_l = 0;
            for (j, b) in v.iter().enumerate() {
                if i == j {
                    continue;
                }
                let d = (*a - *b).length();
                assert!(
                    d > l * (1.0 - 1e-12),
                    "vertices {i}, {j} closer than l: {d}"
                );
                if (d - l).abs() < 1e-12 * l {
                    at_l += 1;
                }
            }
            assert_eq!(at_l, degree, "vertex {i}");
        }
    }

    #[test]
    fn vertex_sets_have_edge_l_and_the_right_degree() {
        let l = 0.37;
        assert!((GOLDEN_RATIO - (1.0 + 5f64.sqrt()) / 2.0).abs() < 1e-15);
        check_edges(&tetrahedron(l), l, 3);
        check_edges(&cube(l), l, 3);
        check_edges(&octahedron(l), l, 4);
        check_edges(&dodecahedron(l), l, 3);
        check_edges(&icosahedron(l), l, 5);
        assert_eq!(dodecahedron(l).len(), 20);
        assert_eq!(icosahedron(l).len(), 12);
    }

    #[test]
    fn bad_edge_length_is_an_error() {
        let e = vertices(&FrameShape::Cube, -1.0).unwrap_err();
        assert!(e.to_string().starts_with("frame.edge_length = -1"), "{e}");
    }
}
