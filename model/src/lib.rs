//! polyroll-model: the resonant rolling polyhedron built on `polyroll-engine`.
//!
//! Frames (regular prisms and the five platonic solids, from exact vertex sets), the sprung
//! moving mass and its drive (the report's ellipse, Eq. 2-6), the report's analytical model
//! (the MATLAB listings, faithful and corrected), rollouts in the engine and their Euler-free
//! metrics, configuration files and presets.
//!
//! # Symbols (the report's, SI units)
//! | symbol | meaning | unit |
//! |---|---|---|
//! | l | edge length | m |
//! | n | number of sides of a prism's polygon (or faces of a solid) | - |
//! | m_f, m_m, M | frame mass, moving mass, their sum | kg |
//! | r_i | inradius (centroid to the face it rests on) | m |
//! | e = (e_x, -r_i) | front edge relative to the centroid; e_x the face inradius | m |
//! | r_m | radius of the moving mass | m |
//! | p, p0 | moving-mass position, ellipse centre | m |
//! | r1, r2, phi, w | ellipse radii, angle, angular frequency (Eq. 2) | m, m, rad, rad/s |
//! | k = m_m w^2 | suspension stiffness (Eq. 4) | N/m |
//! | mu | ground friction coefficient | - |

pub mod analytic;
pub mod config;
pub mod drive;
pub mod error;
pub mod face_sequence;
pub mod frame;
pub mod metrics;
pub mod presets;
pub mod robot;
pub mod rollout;
pub mod source;
pub mod suspension;
pub mod validate;

pub use config::Config;
pub use error::ModelError;
pub use metrics::Summary;
pub use polyroll_engine as engine;
pub use robot::Robot;
