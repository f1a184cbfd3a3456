//! The kind of frame: a regular n-gon prism or one of the five platonic solids, with its
//! validation. The edge length l is not part of the shape; it is given when the geometry is
//! built ([`crate::frame::FrameGeometry::new`]).

use crate::error::{ModelError, check_positive};
use serde::{Deserialize, Serialize};

/// The shape of a frame.
///
/// Serialised with a `shape` tag in lowercase, e.g. in TOML
/// `shape = "prism"`, `sides = 8`, `length = 0.3` or just `shape = "icosahedron"`.
///
/// ```
/// use polyroll_model::frame::FrameShape;
/// let octagon = FrameShape::Prism { sides: 8, length: 0.3 };
/// octagon.validate().unwrap();
/// assert_eq!(octagon.name(), "prism");
/// assert!(FrameShape::Prism { sides: 2, length: 0.3 }.validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "lowercase")]
pub enum FrameShape {
    /// A right prism over a regular polygon, its axis along y.
    Prism {
        /// Number of sides n of the polygon, 3..=64 (the prism has n + 2 faces).
        sides: usize,
        /// Extrusion length along the axis (y), in m; > 0.
        length: f64,
    },
    /// Regular tetrahedron: 4 triangular faces.
    Tetrahedron,
    /// Cube: 6 square faces.
    Cube,
    /// Regular octahedron: 8 triangular faces.
    Octahedron,
    /// Regular dodecahedron: 12 pentagonal faces.
    Dodecahedron,
    /// Regular icosahedron: 20 triangular faces.
    Icosahedron,
}

impl FrameShape {
    /// Every shape name, as accepted by [`FrameShape::from_name`] and used by serde.
    pub const NAMES: [&'static str; 6] = [
        "prism",
        "tetrahedron",
        "cube",
        "octahedron",
        "dodecahedron",
        "icosahedron",
    ];

    /// Allowed number of prism sides n.
    pub const SIDES: std::ops::RangeInclusive<usize> = 3..=64;

    /// The five platonic solids in the report's MATLAB order (index nn = 1..5 there).
    pub const PLATONIC: [FrameShape; 5] = [
        FrameShape::Tetrahedron,
        FrameShape::Cube,
        FrameShape::Octahedron,
        FrameShape::Dodecahedron,
        FrameShape::Icosahedron,
    ];

    /// The lowercase name: `"prism"`, `"tetrahedron"`, `"cube"`, `"octahedron"`,
    /// `"dodecahedron"` or `"icosahedron"`.
    pub fn name(&self) -> &'static str {
        match self {
            FrameShape::Prism { .. } => "prism",
            FrameShape::Tetrahedron => "tetrahedron",
            FrameShape::Cube => "cube",
            FrameShape::Octahedron => "octahedron",
            FrameShape::Dodecahedron => "dodecahedron",
            FrameShape::Icosahedron => "icosahedron",
        }
    }

    /// Builds and validates a shape from its name. `sides` (n) and `length` (m) are required
    /// for a prism and must be absent for a platonic solid; the error names `frame.shape`,
    /// `frame.sides` or `frame.length`.
    pub fn from_name(
        name: &str,
        sides: Option<usize>,
        length: Option<f64>,
    ) -> Result<Self, ModelError> {
        let shape = match name {
            "prism" => FrameShape::Prism {
                sides: sides.ok_or_else(|| {
                    ModelError::Config("frame.sides is required for a prism".into())
                })?,
                length: length.ok_or_else(|| {
                    ModelError::Config("frame.length is required for a prism".into())
                })?,
            },
            "tetrahedron" => FrameShape::Tetrahedron,
            "cube" => FrameShape::Cube,
            "octahedron" => FrameShape::Octahedron,
            "dodecahedron" => FrameShape::Dodecahedron,
            "icosahedron" => FrameShape::Icosahedron,
            other => {
                return Err(ModelError::range(
                    "frame.shape",
                    other,
                    Self::NAMES.join(" | "),
                ));
            }
        };
        if !shape.is_prism() {
            if let Some(n) = sides {
                return Err(ModelError::range(
                    "frame.sides",
                    n,
                    format!("only for shape = prism (a {name} has no free side count)"),
                ));
            }
            if let Some(len) = length {
                return Err(ModelError::range(
                    "frame.length",
                    len,
                    format!("only for shape = prism (a {name} has no extrusion length)"),
                ));
            }
        }
        shape.validate()?;
        Ok(shape)
    }

    /// Checks the prism's parameters: sides n in 3..=64 (`frame.sides`), length finite and
    /// strictly positive, in m (`frame.length`). Platonic solids are always valid.
    pub fn validate(&self) -> Result<(), ModelError> {
        if let FrameShape::Prism { sides, length } = *self {
            if !Self::SIDES.contains(&sides) {
                return Err(ModelError::range(
                    "frame.sides",
                    sides,
                    format!("[{}, {}]", Self::SIDES.start(), Self::SIDES.end()),
                ));
            }
            check_positive("frame.length", length, "m")?;
        }
        Ok(())
    }

    /// True for a prism.
    pub fn is_prism(&self) -> bool {
        matches!(self, FrameShape::Prism { .. })
    }

    /// Number of faces: n + 2 for a prism, 4, 6, 8, 12, 20 for the platonic solids.
    pub fn face_count(&self) -> usize {
        match self {
            FrameShape::Prism { sides, .. } => sides + 2,
            FrameShape::Tetrahedron => 4,
            FrameShape::Cube => 6,
            FrameShape::Octahedron => 8,
            FrameShape::Dodecahedron => 12,
            FrameShape::Icosahedron => 20,
        }
    }

    /// Number of vertices of the bottom face the frame rests on: 4 for a prism (a rectangle),
    /// 3, 4, 3, 5, 3 for the platonic solids.
    pub fn bottom_face_vertex_count(&self) -> usize {
        match self {
            FrameShape::Prism { .. } | FrameShape::Cube => 4,
            FrameShape::Dodecahedron => 5,
            FrameShape::Tetrahedron | FrameShape::Octahedron | FrameShape::Icosahedron => 3,
        }
    }
}

impl std::fmt::Display for FrameShape {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            FrameShape::Prism { sides, length } => {
                write!(f, "prism (n = {sides}, length = {length} m)")
            }
            other => f.write_str(other.name()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn serde_uses_a_lowercase_shape_tag() {
        let s = serde_json::to_string(&FrameShape::Prism {
            sides: 8,
            length: 0.3,
        })
        .unwrap();
        assert_eq!(s, r#"{"shape":"prism","sides":8,"length":0.3}"#);
        let c: FrameShape = serde_json::from_str(r#"{"shape":"icosahedron"}"#).unwrap();
        assert_eq!(c, FrameShape::Icosahedron);
        let t: FrameShape = toml::from_str("shape = \"cube\"").unwrap();
        assert_eq!(t, FrameShape::Cube);
    }

    #[test]
    fn validation_names_the_field() {
        let e = FrameShape::Prism {
            sides: 2,
            length: 0.3,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("frame.sides = 2"), "{e}");
        let e = FrameShape::Prism {
            sides: 65,
            length: 0.3,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().contains("[3, 64]"), "{e}");
        let e = FrameShape::Prism {
            sides: 6,
            length: 0.0,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("frame.length = 0"), "{e}");
        let e = FrameShape::Prism {
            sides: 6,
            length: f64::NAN,
        }
        .validate()
        .unwrap_err();
        assert!(e.to_string().starts_with("frame.length = NaN"), "{e}");
    }

    #[test]
    fn from_name_rejects_sides_for_platonic_solids() {
        assert_eq!(
            FrameShape::from_name("prism", Some(8), Some(0.3)).unwrap(),
            FrameShape::Prism {
                sides: 8,
                length: 0.3
            }
        );
        assert!(FrameShape::from_name("cube", Some(6), None).is_err());
        assert!(FrameShape::from_name("cube", None, Some(0.3)).is_err());
        assert!(FrameShape::from_name("sphere", None, None).is_err());
        assert_eq!(
            FrameShape::from_name("dodecahedron", None, None).unwrap(),
            FrameShape::Dodecahedron
        );
    }
}
