//! polyroll-model: the resonant rolling polyhedron built on `polyroll-engine`.
//!
//! Frames, the sprung moving mass, the drive, the report's analytical model and rollouts land
//! here with the model issue; for now the crate only re-exports the engine it builds on.

pub use polyroll_engine as engine;
