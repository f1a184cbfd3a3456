//! The report's analytical model: the frame at rest on a face, the moving mass on its ellipse,
//! and the checks of whether it tips (Eq. 1, 9), holds (Eq. 7, 10) and is easy to build (Eq. 8).
//!
//! Two versions:
//! - [`faithful`]: the MATLAB listings ported operation by operation, quirks included; it
//!   reproduces GNU Octave 7.3 running them to the last bit (`tests/regress_octave_fixtures.rs`).
//! - [`corrected`]: the same analysis with the physics of `docs/physics.md`, in SI, for any
//!   frame given by its [`TipGeometry`]; [`closed_form`] has the closed forms it is tested
//!   against (`tests/analytic_model.rs`).
//!
//! Shared: [`mod@idealness`] (Eq. 8, the table of `find_vars`) and [`mod@series_csv`].
//!
//! # Frame and symbols
//! 2D, in the plane perpendicular to the rolling edge through the centroid (the origin): x
//! forward toward the front edge E, y up, moments are z components, counter-clockwise positive.
//!
//! | symbol | code | meaning | unit |
//! |---|---|---|---|
//! | m_f, m_m, M | `frame_mass`, `moving_mass`, `total_mass()` | frame, moving mass, their sum | kg |
//! | e = (e_x, -r_i) | `front_x`, `inradius` | front (rolling) edge; e_x = l/2 for a prism, the face inradius for a solid | m |
//! | b = (b_x, -r_i) | `back_x` | back edge, b_x < 0 | m |
//! | R | `edge_distance` | centroid to the rolling edge, hypot(e_x, r_i) | m |
//! | d | `rest_point` | the springs' rest point | m |
//! | g/w^2 | `sag()` | the sag of the mass below d (k = m_m w^2, Eq. 4) | m |
//! | q, p, a | `Instant::{q, p, a}` | oscillation (Eq. 2), mass position d - sag + q, acceleration -w^2 q (Eq. 3) | m, m, m/s^2 |
//! | r1, r2, phi, w | `r1`, `r2`, `phi`, `omega` | ellipse radii, angle, angular frequency | m, m, rad, rad/s |
//! | g | `gravity` | gravitational acceleration, a magnitude (g_vec = (0, -g)) | m/s^2 |
//! | M_E, M_B | `moment_front`, `moment_back` | moments of the forces on the frame about E and B | N m |
//! | N, F_t | `normal_force`, `friction_force` | ground reaction on the frame | N |
//! | mu | `mu` | ground friction coefficient | - |
//!
//! The listings' own conventions differ: `g = [0, 9.81, 0]` points up with both forces negated,
//! `mef = -M_E` (> 0 tips forward), `meb = M_B`, and the geometry has a unit edge (see
//! [`faithful`]).
//!
//! # What is corrected, and why
//! - **Eq. 1c** (moment about E) prints the frame's weight with m_m and the mass's force as
//!   m_m (a + g). The force the mass exerts on the frame is m_m (g_vec - a) at p and the frame's
//!   weight m_f g_vec at the centroid: `M_E = (-e) x (m_f g_vec) + (p - e) x [m_m (g_vec - a)]`.
//!   The listings compute exactly this (with their signs), so the faithful and corrected moments
//!   agree in consistent units.
//! - **Eq. 7b** (no slip) prints `m_m |a_x| < -mu [m_m (a + g) + m_m g]_y`, i.e.
//!   `mu (2 m_m g - m_m a_y)`: m_m for m_f and the wrong sign of a_y. Correct:
//!   `m_m |a_x| <= mu [M g + m_m a_y]` ([`closed_form::no_slip_normal_force`]). The listings
//!   (g up, forces negated) again compute the correct form.
//! - **Energy check**: the listing compares with `m_f g (ro - ri)`, `ro` from l = 0.25 and `ri`
//!   from l = 1. The barrier is `M g (R - r_i)` (the frame lifts the moving mass too; see
//!   [`corrected`] for the derivation).
//! - **Lift-off**: with `N <= 0` the needed friction is infinite (the raw ratio turns negative);
//!   Eq. 10a, the report's workaround, is an option ([`NormalForceModel`]).
//! - Units: SI with the real frame size throughout.
//!
//! Table 1 (edge coordinates) and the polyhedron branch of the single-value listing are wrong in
//! places; [`faithful::polyhedron_branch`] lists the listing's errors. The frame geometry itself
//! is the `frame` module's business; this module only takes its [`TipGeometry`].
//!
//! # Example
//! ```
//! use polyroll_model::analytic::{
//!     single_value, CorrectedInputs, SingleValueInputs, TipGeometry, evaluate_corrected,
//! };
//! // The report's single-value example, as its listing computes it.
//! let faithful = single_value(&SingleValueInputs::report()).unwrap();
//! assert!((faithful.tip_check - 0.1686).abs() < 1e-4);
//!
//! // An octagon of edge 0.25 m driven horizontally, corrected physics.
//! let (l, a) = (0.25_f64, std::f64::consts::PI / 8.0);
//! let octagon = TipGeometry::new(l / 2.0, -l / 2.0, l / (2.0 * a.tan()), l / (2.0 * a.sin())).unwrap();
//! let inputs = CorrectedInputs { r1: 0.06, ..CorrectedInputs::new(0.69, 1.0, [0.0, 0.0], 11.5, 0.7) };
//! let report = evaluate_corrected(octagon, inputs).unwrap();
//! assert!(report.tips_forward && !report.slips);
//! ```

pub mod closed_form;
pub mod corrected;
pub mod faithful;
pub mod from_config;
pub mod idealness;
mod octave;
pub mod series_csv;
pub mod summary;

pub use corrected::{
    CorrectedInputs, CorrectedModel, CorrectedReport, CorrectedSeries, Instant, NormalForceModel,
    TipGeometry, evaluate_corrected,
};
pub use faithful::{
    FindVars, GeneralReport, ListingGeometry, ListingSeries, PolyhedronBranch, SingleValueInputs,
    SingleValueReport, SolidKind, find_vars, general_fitness, polyhedron_branch,
    rolling_check_general, single_value, single_value_with_geometry,
};
pub use idealness::{IDEALNESS_TABLE, IdealnessParams, IdealnessTerm, fitness, idealness};
pub use series_csv::{AnalyticSeries, SERIES_CSV_HEADER, series_csv};
