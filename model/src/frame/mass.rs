//! Frame mass properties: a uniform solid, a thin shell (mass on the faces), a rod frame (mass
//! on the edges, like the prototype) or explicit principal moments; and the report's empirical
//! frame-mass law.
//!
//! All inertia tensors are about the centroid, in the rest-pose frame of
//! [`crate::frame::FrameGeometry`], in kg m^2.
//!
//! # Second moments (C = integral of x x^T over the mass, I = tr(C) 1 - C)
//! **Triangle** a, b, c of area A (shell): with barycentric coordinates x = l1 a + l2 b + l3 c,
//! (l1, l2, l3) uniform on the simplex, a Dirichlet(1,1,1) law: `E(l_i) = 1/3`,
//! `E(l_i^2) = 1/6`, `E(l_i l_j) = 1/12` (i != j). Hence
//!
//! ```text
//!   int x dA     = A (a + b + c) / 3
//!   int x x^T dA = A [ (a a^T + b b^T + c c^T) / 6 + (a b^T + b a^T + a c^T + c a^T
//!                                                      + b c^T + c b^T) / 12 ]
//!                = A/12 [ a a^T + b b^T + c c^T + s s^T ],   s = a + b + c
//! ```
//!
//! (expand s s^T: it supplies the second copy of each square and every cross term once).
//! **Rod** from a to b of length L (rods): x = a + t (b - a), t uniform on [0, 1]:
//! `E(x) = (a + b)/2`, `E(x x^T) = a a^T + (a d^T + d a^T)/2 + d d^T/3` with d = b - a,
//! which collects to
//!
//! ```text
//!   int x x^T dl = L [ a a^T + b b^T + (a b^T + b a^T)/2 ] / 3
//! ```
//!
//! A thin rod has no moment about its own axis (it is a line), and none is added. Each
//! integral is scaled by the density (m / total area or m / total length), shifted to the
//! centre of mass with C_com = C - m c c^T, and I = tr(C_com) 1 - C_com.

use crate::error::{ModelError, check_positive};
use crate::frame::FrameGeometry;
use glam::{DMat3, DVec3};
use polyroll_engine::MassProperties;
use serde::{Deserialize, Serialize};

/// How the frame's mass is distributed.
///
/// Serialised as `"solid"`, `"shell"`, `"rods"` or `[Ixx, Iyy, Izz]` (kg m^2).
///
/// ```
/// use polyroll_model::frame::FrameInertia;
/// let rods: FrameInertia = serde_json::from_str("\"rods\"").unwrap();
/// assert_eq!(rods, FrameInertia::Rods);
/// let p: FrameInertia = serde_json::from_str("[0.01, 0.02, 0.02]").unwrap();
/// assert_eq!(p, FrameInertia::Principal([0.01, 0.02, 0.02]));
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "InertiaRepr", into = "InertiaRepr")]
pub enum FrameInertia {
    /// Uniform solid (constant density over the volume).
    Solid,
    /// Thin shell: the mass spread uniformly over the faces' area.
    Shell,
    /// Rod frame: the mass spread uniformly over the edges' length (the prototype).
    Rods,
    /// Explicit principal moments [Ixx, Iyy, Izz] about the centroid along the rest-pose axes
    /// x, y, z, in kg m^2; each > 0, obeying the triangle inequality.
    Principal([f64; 3]),
}

impl FrameInertia {
    /// `"solid"`, `"shell"` or `"rods"` to a model; `frame.inertia` error otherwise.
    pub fn from_name(name: &str) -> Result<Self, ModelError> {
        match name {
            "solid" => Ok(Self::Solid),
            "shell" => Ok(Self::Shell),
            "rods" => Ok(Self::Rods),
            other => Err(ModelError::range(
                "frame.inertia",
                other,
                "\"solid\" | \"shell\" | \"rods\" | [Ixx, Iyy, Izz]",
            )),
        }
    }

    /// `"solid"`, `"shell"`, `"rods"` or `"principal"`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Solid => "solid",
            Self::Shell => "shell",
            Self::Rods => "rods",
            Self::Principal(_) => "principal",
        }
    }
}

/// The serde form of [`FrameInertia`]: a name or three numbers.
#[derive(Debug, Clone, Serialize, Deserialize)]
#[serde(untagged)]
enum InertiaRepr {
    Name(String),
    Moments([f64; 3]),
}

impl TryFrom<InertiaRepr> for FrameInertia {
    type Error = ModelError;
    fn try_from(r: InertiaRepr) -> Result<Self, ModelError> {
        match r {
            InertiaRepr::Name(s) => Self::from_name(&s),
            InertiaRepr::Moments(m) => Ok(Self::Principal(m)),
        }
    }
}

impl From<FrameInertia> for InertiaRepr {
    fn from(f: FrameInertia) -> Self {
        match f {
            FrameInertia::Principal(m) => InertiaRepr::Moments(m),
            other => InertiaRepr::Name(other.name().to_string()),
        }
    }
}

impl FrameGeometry {
    /// Mass properties of the frame with total mass `mass` (kg, > 0; `frame.mass`) distributed
    /// by `model`: centre of mass (m, rest-pose frame; the centroid, 0 up to rounding) and
    /// inertia about it (kg m^2, rest-pose axes). Explicit moments are checked
    /// (`frame.inertia[i]` > 0, triangle inequality).
    pub fn mass_properties(
        &self,
        mass: f64,
        model: &FrameInertia,
    ) -> Result<MassProperties, ModelError> {
        let m = check_positive("frame.mass", mass, "kg")?;
        match model {
            FrameInertia::Solid => Ok(self.polyhedron().solid_mass_properties(m)?),
            FrameInertia::Shell => {
                let (area, first, second) = self.surface_integrals();
                from_moments(m, first / area, second * (m / area))
            }
            FrameInertia::Rods => {
                let (length, first, second) = self.edge_integrals();
                from_moments(m, first / length, second * (m / length))
            }
            FrameInertia::Principal(moments) => {
                for (i, x) in moments.iter().enumerate() {
                    check_positive(&format!("frame.inertia[{i}]"), *x, "kg m^2")?;
                }
                let [a, b, c] = *moments;
                if a + b < c || b + c < a || a + c < b {
                    return Err(ModelError::range(
                        "frame.inertia",
                        format!("[{a}, {b}, {c}]"),
                        "principal moments > 0 with each <= the sum of the other two (kg m^2)",
                    ));
                }
                Ok(MassProperties::new(
                    m,
                    DVec3::ZERO,
                    DMat3::from_diagonal(DVec3::new(a, b, c)),
                )?)
            }
        }
    }

    /// (total area A in m^2, int x dA in m^3, int x x^T dA in m^4) over every face, each face
    /// fanned into triangles from its first vertex (module docs for the triangle formula).
    fn surface_integrals(&self) -> (f64, DVec3, DMat3) {
        let v = self.vertices();
        let (mut area, mut first, mut second) = (0.0, DVec3::ZERO, DMat3::ZERO);
        for f in self.polyhedron().faces() {
            let a = v[f.vertices[0]];
            for w in f.vertices[1..].windows(2) {
                let (b, c) = (v[w[0]], v[w[1]]);
                let t = (b - a).cross(c - a).length() / 2.0;
                let s = a + b + c;
                area += t;
                first += s * (t / 3.0);
                second += (outer(a, a) + outer(b, b) + outer(c, c) + outer(s, s)) * (t / 12.0);
            }
        }
        (area, first, second)
    }

    /// (total edge length L in m, int x dl in m^2, int x x^T dl in m^3) over every edge
    /// (module docs for the rod formula).
    fn edge_integrals(&self) -> (f64, DVec3, DMat3) {
        let v = self.vertices();
        let (mut length, mut first, mut second) = (0.0, DVec3::ZERO, DMat3::ZERO);
        for [i, j] in self.polyhedron().edges() {
            let (a, b) = (v[*i], v[*j]);
            let len = (b - a).length();
            length += len;
            first += (a + b) * (len / 2.0);
            second += (outer(a, a) + outer(b, b) + (outer(a, b) + outer(b, a)) * 0.5) * (len / 3.0);
        }
        (length, first, second)
    }
}

/// Mass properties from the mass m (kg), centre of mass c (m) and the second moment about the
/// origin C (kg m^2): C_com = C - m c c^T, I = tr(C_com) 1 - C_com.
fn from_moments(mass: f64, com: DVec3, second: DMat3) -> Result<MassProperties, ModelError> {
    let c = second - outer(com, com) * mass;
    let trace = c.x_axis.x + c.y_axis.y + c.z_axis.z;
    let inertia = DMat3::from_diagonal(DVec3::splat(trace)) - c;
    Ok(MassProperties::new(mass, com, inertia)?)
}

/// a b^T.
fn outer(a: DVec3, b: DVec3) -> DMat3 {
    DMat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// The report's frame-mass law (its C++ listing: `double mf = n*(0.037+0.368*l);`), in kg:
/// m_f = n (0.037 + 0.368 l) for n sides of edge length l (m) — per side a fixed 0.037 kg plus
/// 0.368 kg per metre of side, fitted to the prototype's frames. Not validated: n >= 3 and
/// l > 0 are the caller's to check.
///
/// ```
/// let mf = polyroll_model::frame::report_frame_mass(8, 0.25);
/// assert!((mf - 1.032).abs() < 1e-12);
/// ```
pub fn report_frame_mass(n: usize, l: f64) -> f64 {
    n as f64 * (0.037 + 0.368 * l)
}
