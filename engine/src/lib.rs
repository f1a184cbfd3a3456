//! polyroll-engine: 3D rigid bodies with exact Coulomb contact, the contact impulses solved as a
//! cone complementarity problem with clarabel.
//!
//! The engine knows nothing of robots: bodies (dynamic, point mass, static, kinematic), shapes
//! (convex polyhedron, sphere, half-space ground), springs and force callbacks, contacts, and a
//! time step that keeps edge pivots exact and localises impacts ([`scheme`]: drift-kick-drift,
//! second order; the first-order velocity-level step is kept as [`Scheme::Euler`]). The robot
//! lives in `polyroll-model`.
//!
//! # Symbols and units (SI throughout, world frame Z up, gravity (0, 0, -9.81) m/s^2)
//! | symbol | meaning | unit |
//! |---|---|---|
//! | h | time step | s |
//! | x, q | centre-of-mass position, orientation (unit quaternion, body to world) | m, - |
//! | v, w | linear velocity, angular velocity (world frame) | m/s, rad/s |
//! | m, I | mass, inertia about the centre of mass (body frame) | kg, kg m^2 |
//! | L = I_w w | world angular momentum | N m s |
//! | phi | signed gap of a contact (negative = penetration) | m |
//! | J, N = J M^-1 J^T | contact Jacobian, Delassus operator | -, 1/kg |
//! | r = J v* + c | free contact velocity with gap term | m/s |
//! | lambda = (lambda_n, lambda_t) | contact impulse | N s |
//! | mu | Coulomb friction coefficient | - |
//!
//! # Example
//! ```
//! use polyroll_engine::{scenes, World};
//! let scene = scenes::box_on_ground(1.0, glam::DVec3::splat(0.2), 0.5).unwrap();
//! let mut world = World::new(scene.model, scene.state).unwrap();
//! for _ in 0..100 {
//!     world.step(1e-3).unwrap();
//! }
//! assert!((world.state().bodies[1].position.z - 0.1).abs() < 1e-6);
//! ```

pub mod body;
pub mod contact;
pub mod error;
pub mod force;
mod inertia;
mod integrate;
pub mod mass;
pub mod math;
pub mod model;
pub mod scenes;
pub mod scheme;
pub mod shape;
pub mod state;
pub mod world;

pub use body::{Body, BodyId, BodyKind, PrescribedMotion};
pub use contact::{
    Contact, ContactParams, ImpulseProblem, ImpulseSolver, PairKind, QpStatus, RecordedSolve,
    Refusal, SolvePath, SolveStats,
};
pub use error::{BuildError, StepError};
pub use force::{AnchorPoint, Attachment, ForceCallback, MovingPoint, Spring, Wrench};
pub use inertia::principal_axes;
pub use mass::MassProperties;
pub use model::{Model, ModelBuilder, STANDARD_GRAVITY};
pub use scheme::{GAP_TOLERANCE_RANGE_M, IMPACT_SPEED_RANGE_M_S, Scheme, Stepping};
pub use shape::{ConvexPolyhedron, Face, Shape};
pub use state::{BodyState, ContactMemory, State};
pub use world::{Energy, StageTimes, StepStats, Workspace, World};
