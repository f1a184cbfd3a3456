//! Frames: regular n-gon prisms and the five platonic solids, built from exact vertex sets,
//! with their geometry derived from the vertices and their mass models.
//!
//! | file | owns |
//! |---|---|
//! | `shape.rs` | [`FrameShape`]: which frame, validation, serde names |
//! | `solids.rs` | exact canonical vertex sets with edge length l |
//! | `geometry.rs` | [`FrameGeometry`]: the rest pose and r_i, face inradius, midradius, ... |
//! | `mass.rs` | [`FrameInertia`] and [`FrameGeometry::mass_properties`]; the report's mass law |
//! | `report.rs` | the report's Table 1 and MATLAB `ri/rfi/rfs` values, as printed |
//!
//! ```
//! use polyroll_model::frame::{FrameGeometry, FrameInertia, FrameShape};
//! let cube = FrameGeometry::new(&FrameShape::Cube, 0.2).unwrap();
//! assert!((cube.inradius() - 0.1).abs() < 1e-15);
//! let mp = cube.mass_properties(1.0, &FrameInertia::Solid).unwrap();
//! assert!((mp.inertia().x_axis.x - 0.04 / 6.0).abs() < 1e-12);
//! ```

pub mod geometry;
pub mod geometry_report;
pub mod mass;
pub mod report;
pub mod shape;
pub mod solids;

pub use geometry::{BackFeature, FrameGeometry};
pub use mass::{FrameInertia, report_frame_mass};
pub use shape::FrameShape;
