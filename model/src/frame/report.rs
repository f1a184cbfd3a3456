//! The report's own edge positions, as printed, for comparison with the geometry derived from
//! the vertices ([`crate::frame::FrameGeometry`]): its Table 1 ("Coordinates of the edge E
//! relative to the centroid of the frame") and the `ri`, `rfi`, `rfs` arrays of the MATLAB
//! single-value listing. Only the prism and cube rows of Table 1 are right; the errata are in
//! `docs/errata_table1.md`.
//!
//! The report's 2D "Y" is our z (vertical). phi = (1 + sqrt 5)/2 below.

use crate::frame::FrameShape;
use std::f64::consts::PI;

/// Table 1 of the report, as printed: (X, Y) of the front edge E relative to the centroid, in
/// m, for edge length `l` (m).
///
/// | case | X as printed | Y as printed |
/// |---|---|---|
/// | prism (n sides) | l/2 | -l / (2 tan(pi/n)) |
/// | tetrahedron | l / sqrt 24 | -l sqrt 3 / 6 |
/// | cube | l/2 | -l/2 |
/// | octahedron | l / sqrt 6 | -l sqrt 3 / 6 |
/// | dodecahedron | l (3 + sqrt 5)/4 sqrt(2/(5 - sqrt 5)) | -l sqrt(2/(5 - sqrt 5)) |
/// | icosahedron | l (3 + sqrt 5) / sqrt 48 | -l sqrt 3 / 6 |
pub fn table1_front_edge(shape: &FrameShape, l: f64) -> (f64, f64) {
    let s3 = 3f64.sqrt();
    let s5 = 5f64.sqrt();
    match *shape {
        FrameShape::Prism { sides, .. } => (l / 2.0, -l / (2.0 * (PI / sides as f64).tan())),
        FrameShape::Tetrahedron => (l / 24f64.sqrt(), -l * s3 / 6.0),
        FrameShape::Cube => (l / 2.0, -l / 2.0),
        FrameShape::Octahedron => (l / 6f64.sqrt(), -l * s3 / 6.0),
        FrameShape::Dodecahedron => {
            let k = (2.0 / (5.0 - s5)).sqrt();
            (l * (3.0 + s5) / 4.0 * k, -l * k)
        }
        FrameShape::Icosahedron => (l * (3.0 + s5) / 48f64.sqrt(), -l * s3 / 6.0),
    }
}

/// One platonic solid's entries in the MATLAB single-value listing (which fixes l = 1 m, so
/// the values are per metre of edge; multiply by l), index nn = 1..5 = tetrahedron, cube,
/// octahedron, dodecahedron, icosahedron.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MatlabEdgeArrays {
    /// `ri(nn)`, "radius of inscribed sphere", in m for l = 1 (used as -e_z).
    pub ri: f64,
    /// `rfi(nn)`, "radius of inscribed circle on faces", in m for l = 1 (used as the front
    /// edge's x: `ef = [rfi(nn), -ri(nn), 0]`).
    pub rfi: f64,
    /// `rfs(nn)` read element-wise, `1./(2*sin(pi./[3,4,3,5,3]))`, in m for l = 1: the face's
    /// circumradius, used as the back edge's x with a + sign (`eb = [rfs(nn), -ri(nn), 0]`).
    /// As printed, `1/(2*sin(pi/[3,4,3,5,3]))` is a matrix division of a scalar by a 1x5 row,
    /// which Octave (and MATLAB) reject as nonconformant, so the `ph` branch cannot run.
    pub rfs: f64,
}

/// The MATLAB listing's `ri`, `rfi`, `rfs` entries for a platonic solid (None for a prism),
/// evaluated as printed with `y = 2 cos(pi/5)`, `z = 2 sin(pi/5)`:
///
/// ```text
/// ri  = [1/sqrt(24), .5, 1/sqrt(6), y^2/(2*z), y^2/(2*sqrt(3))]
/// rfi = [sqrt(3)/6, .5, sqrt(3)/6, 1/z, sqrt(3)/6]
/// rfs = 1/(2*sin(pi/[3,4,3,5,3]))      (element-wise intent)
/// ```
pub fn matlab_edge_arrays(shape: &FrameShape) -> Option<MatlabEdgeArrays> {
    let y = 2.0 * (PI / 5.0).cos();
    let z = 2.0 * (PI / 5.0).sin();
    let s3 = 3f64.sqrt();
    let nn = match shape {
        FrameShape::Prism { .. } => return None,
        FrameShape::Tetrahedron => 0,
        FrameShape::Cube => 1,
        FrameShape::Octahedron => 2,
        FrameShape::Dodecahedron => 3,
        FrameShape::Icosahedron => 4,
    };
    let ri = [
        1.0 / 24f64.sqrt(),
        0.5,
        1.0 / 6f64.sqrt(),
        y * y / (2.0 * z),
        y * y / (2.0 * s3),
    ];
    let rfi = [s3 / 6.0, 0.5, s3 / 6.0, 1.0 / z, s3 / 6.0];
    let p = [3.0, 4.0, 3.0, 5.0, 3.0][nn];
    Some(MatlabEdgeArrays {
        ri: ri[nn],
        rfi: rfi[nn],
        rfs: 1.0 / (2.0 * (PI / p).sin()),
    })
}
