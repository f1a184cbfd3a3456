//! Contact: detection of contact points, assembly of the Delassus operator, and the impulse
//! solve. The cone complementarity problem is solved by a fast path that guesses the active set
//! and solves a small linear system ([`fast_path`]), else a semismooth Newton iteration
//! ([`newton`]), else the same in the bodies' velocities ([`factored`]), else the lagged-cone fixed point of convex QPs ([`lagged`]) solved by Newton in
//! the primal velocities ([`primal`]), with clarabel ([`conic`]) as the reference and the last
//! fallback. [`kkt`] audits any answer. `clarabel` appears only here.
//!
//! Symbols (per contact i, 3 rows: normal n, tangents t1, t2):
//! - J: contact Jacobian, u = J v (contact-frame relative velocity, m/s);
//! - N = J M^-1 J^T: Delassus operator (1/kg), R = eps_R diag(N): regularisation;
//! - r = J v* + c: free contact velocity plus the gap term c_n = phi / h (m/s);
//! - lambda: impulses (N s), with lambda_n >= 0 and ||lambda_t|| <= mu lambda_n.

pub(crate) mod assemble;
pub(crate) mod conic;
pub(crate) mod dense;
pub(crate) mod detect;
pub(crate) mod factored;
pub(crate) mod fast_path;
pub(crate) mod kkt;
pub(crate) mod lagged;
pub(crate) mod newton;
pub(crate) mod primal;
pub(crate) mod solve;

use crate::error::{BuildError, check};
use glam::DVec3;
use std::borrow::Cow;

/// A solver's failure: its status (static for the engine's own solvers, so that a failure on
/// the way to the fallback allocates nothing inside `step`) and its iterations.
pub(crate) type Failure = (Cow<'static, str>, u32);

/// Entry (k, j) of the regularised Delassus operator W = N + R, R = eps diag N, with N dense
/// column-major of size dim x dim.
#[inline]
pub(crate) fn regularised(n_mat: &[f64], dim: usize, eps: f64, k: usize, j: usize) -> f64 {
    n_mat[j * dim + k]
        + if j == k {
            eps * n_mat[k * dim + k]
        } else {
            0.0
        }
}

/// Which pair of shapes a collision pair is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PairKind {
    /// Vertices of a polyhedron (body a) against a half-space (body b).
    PolyhedronHalfSpace,
    /// A sphere (body a) against a half-space (body b).
    SphereHalfSpace,
    /// A sphere (body a) kept inside a convex polyhedron (body b), touching its inner faces.
    SphereInPolyhedron,
}

/// A pair of bodies whose shapes can touch, with the contact's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CollisionPair {
    /// The body whose features generate contact points.
    pub a: usize,
    /// The other body.
    pub b: usize,
    /// Shape pair.
    pub kind: PairKind,
    /// Coulomb friction coefficient mu; >= 0.
    pub friction: f64,
    /// Newton restitution coefficient e in [0, 1]; 0 = plastic impact.
    pub restitution: f64,
    /// The largest distance from body a's origin to a feature point it has in this pair, m
    /// (a polyhedron's farthest vertex, a sphere's radius): bounds the speed of those points
    /// for the detection's screening.
    pub reach: f64,
}

/// Tuning of contact detection and the impulse solve. Defaults suit metre-and-kilogram scenes.
#[derive(Debug, Clone, PartialEq)]
pub struct ContactParams {
    /// A feature is a contact when its gap is below this margin (m) plus twice the distance it
    /// approaches in one step; > 0.
    pub margin: f64,
    /// Regularisation R = `regularization` * diag(N), dimensionless; > 0. Makes the QP strictly
    /// convex; a sticking contact creeps at |u_t| = R |lambda_t| (about 1e-10 m/s for a 1 kg box).
    pub regularization: f64,
    /// Fraction of a penetration removed per step, in (0, 1].
    pub push_out: f64,
    /// Approach speeds below this (m/s) never bounce, whatever the restitution; >= 0.
    pub restitution_threshold: f64,
    /// Relative change of the normal impulses at which the lagged-cone iteration stops; > 0.
    pub fixed_point_tolerance: f64,
    /// Most lagged-cone iterations per step; >= 1.
    pub max_fixed_point_iterations: u32,
    /// Try the sticking active-set fast path before clarabel.
    pub fast_path: bool,
    /// Try the semismooth Newton iteration when the fast path's guess is refused.
    pub newton: bool,
    /// Try the lagged-cone fixed point with primal Newton QPs before clarabel.
    pub primal: bool,
    /// Clarabel's gap and feasibility tolerances (relative, on the scaled problem); > 0.
    pub solver_tolerance: f64,
    /// Clarabel's iteration limit; >= 1.
    pub solver_max_iterations: u32,
}

impl Default for ContactParams {
    fn default() -> Self {
        Self {
            margin: 2e-3,
            regularization: 1e-7,
            push_out: 0.2,
            restitution_threshold: 0.05,
            fixed_point_tolerance: 1e-6,
            max_fixed_point_iterations: 25,
            fast_path: true,
            newton: true,
            primal: true,
            solver_tolerance: 1e-9,
            solver_max_iterations: 100,
        }
    }
}

impl ContactParams {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), BuildError> {
        check::positive("contact.margin", self.margin, "m")?;
        check::within(
            "contact.regularization",
            self.regularization,
            1e-14,
            1e-2,
            "",
        )?;
        check::within("contact.push_out", self.push_out, 1e-6, 1.0, "")?;
        check::non_negative(
            "contact.restitution_threshold",
            self.restitution_threshold,
            "m/s",
        )?;
        check::within(
            "contact.fixed_point_tolerance",
            self.fixed_point_tolerance,
            1e-14,
            1e-1,
            "",
        )?;
        check::within(
            "contact.solver_tolerance",
            self.solver_tolerance,
            1e-14,
            1e-2,
            "",
        )?;
        if self.max_fixed_point_iterations == 0 {
            return Err(BuildError::OutOfRange {
                field: "contact.max_fixed_point_iterations".into(),
                value: 0.0,
                allowed: "[1, inf)".into(),
            });
        }
        if self.solver_max_iterations == 0 {
            return Err(BuildError::OutOfRange {
                field: "contact.solver_max_iterations".into(),
                value: 0.0,
                allowed: "[1, inf)".into(),
            });
        }
        Ok(())
    }
}

/// One contact point found this step.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Contact {
    /// Index of the collision pair it came from.
    pub pair: usize,
    /// Body a (its feature generated the point) and body b.
    pub body_a: usize,
    /// Body b.
    pub body_b: usize,
    /// Contact point, world frame, m: on body a's sphere, or a polyhedron vertex's foot on the
    /// plane it meets (where it lands; `vertex_on_plane` in `contact/detect.rs` says why).
    pub point: DVec3,
    /// Unit normal, world frame, pointing from b toward a (u_n > 0 separates).
    pub normal: DVec3,
    /// Unit tangents completing a right-handed frame (n, t1, t2).
    pub tangents: [DVec3; 2],
    /// Signed gap phi, in m (negative = penetration).
    pub gap: f64,
    /// Stable id of the feature: pair index << 32 | vertex or face index.
    pub feature: u64,
    /// Coulomb friction coefficient mu.
    pub friction: f64,
    /// Newton restitution coefficient e.
    pub restitution: f64,
}

/// Lever arms and inverse-mass-weighted Jacobian of one contact, per body side.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct ContactRows {
    /// r x d for d in (n, t1, t2), body a (world, m).
    pub ang_a: [DVec3; 3],
    /// I_a^-1 (r x d), body a (1/(kg m)).
    pub ang_w_a: [DVec3; 3],
    /// Same for body b, with the sign of b (its Jacobian is -d, -(r x d)).
    pub ang_b: [DVec3; 3],
    /// I_b^-1 (r x d), body b.
    pub ang_w_b: [DVec3; 3],
    /// Inverse masses, 1/kg.
    pub inv_mass_a: f64,
    /// Inverse mass of body b.
    pub inv_mass_b: f64,
}

/// Which method produced the contact impulses of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SolvePath {
    /// No contact this step.
    #[default]
    NoContact,
    /// The active-set guess satisfied the QP's optimality conditions.
    FastPath,
    /// The semismooth Newton iteration converged (from the fast path's last guess, or the
    /// warm start), in the impulses or, from their iterate, in the bodies' velocities.
    Newton,
    /// The lagged-cone fixed point with its QPs solved by Newton in the primal velocities.
    Primal,
    /// Clarabel solved the lagged-cone QPs.
    Clarabel,
}

/// Which optimality condition refused the fast path's last active-set guess.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Refusal {
    /// A contact guessed open would close (w_n < 0).
    OpenCloses,
    /// A contact guessed sticking pulls (lambda_n <= 0).
    StickPulls,
    /// A sticking contact's friction left its cone (it slides).
    StickSlides,
    /// A sliding contact pulls (lambda_n <= 0).
    SlidePulls,
    /// A sliding contact's slip stopped or reversed (it sticks).
    SlideSticks,
    /// A sliding contact's slip turned away from the guessed direction.
    SlideTurned,
    /// The guess's linear system was singular.
    Singular,
}

impl Refusal {
    /// Every refusal, in a fixed order (for counting).
    pub const ALL: [Refusal; 7] = [
        Refusal::OpenCloses,
        Refusal::StickPulls,
        Refusal::StickSlides,
        Refusal::SlidePulls,
        Refusal::SlideSticks,
        Refusal::SlideTurned,
        Refusal::Singular,
    ];

    /// A short snake_case name.
    pub fn name(self) -> &'static str {
        match self {
            Refusal::OpenCloses => "open_closes",
            Refusal::StickPulls => "stick_pulls",
            Refusal::StickSlides => "stick_slides",
            Refusal::SlidePulls => "slide_pulls",
            Refusal::SlideSticks => "slide_sticks",
            Refusal::SlideTurned => "slide_turned",
            Refusal::Singular => "singular",
        }
    }
}

/// Clarabel's final status, copied so that step statistics stay `Copy`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum QpStatus {
    /// Clarabel did not run this step.
    #[default]
    NotRun,
    /// Solved to tolerance.
    Solved,
    /// Solved to reduced tolerance.
    AlmostSolved,
    /// Any other status (the step returns an error).
    Failed,
}

/// Diagnostics of one contact solve.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SolveStats {
    /// Which path produced the impulses.
    pub path: SolvePath,
    /// Clarabel's last status.
    pub status: QpStatus,
    /// Active-set guesses tried by the fast path.
    pub fast_path_attempts: u32,
    /// Why the fast path's last guess was refused (when it was).
    pub fast_path_refusal: Option<Refusal>,
    /// Semismooth Newton steps taken (on the impulses, then in the bodies' velocities).
    pub newton_iterations: u32,
    /// Of which the factored iteration's, in the bodies' velocities ([`factored`]): run
    /// only when Newton on the impulses stalled.
    pub factored_iterations: u32,
    /// Lagged-cone iterations (QPs solved, by the primal Newton solver or clarabel).
    pub fixed_point_iterations: u32,
    /// Whether the answer is a fixed point of the lagged cone to its tolerance (always, for
    /// the fast path and Newton, whose answers are exact Coulomb).
    pub fixed_point_converged: bool,
    /// Inner iterations summed over those QPs (primal Newton steps, or interior-point
    /// iterations).
    pub qp_iterations: u32,
    /// Largest relative change of the normal impulses in the last lagged-cone iteration.
    pub fixed_point_residual: f64,
    /// Largest cone violation max(||lambda_t|| - mu lambda_n, -lambda_n), in N s.
    pub cone_violation: f64,
    /// Largest complementarity |lambda_n w_n|, in N s * m/s.
    pub complementarity: f64,
    /// Contacts with a positive normal impulse.
    pub active_contacts: usize,
    /// Clarabel solves that failed and were retried with equilibration and refinement.
    pub robust_retries: u32,
}

/// A standalone impulse problem (N, r and the contacts), as assembled by the last step of a
/// [`crate::World`]: for benchmarks and for studying the solver outside the step.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ImpulseProblem {
    /// Delassus operator N, dense, column-major, 3m x 3m, in 1/kg.
    pub delassus: Vec<f64>,
    /// Free contact velocity with gap term, r = J v* + c, 3m, in m/s.
    pub free_velocity: Vec<f64>,
    /// The contacts (their friction and feature ids are used).
    pub contacts: Vec<Contact>,
}

/// One contact solve of a step, as a [`crate::World`] that records its solves
/// ([`crate::World::record_solves`]) saw it: the problem and the warm start it was solved from.
/// [`ImpulseSolver::solve`] on it gives the step's impulses bit for bit, so that a rollout's
/// solves can be replayed against another build of the solver on the same problems (a
/// solver's cost measured without the chaos that moves the rollout itself).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RecordedSolve {
    /// The problem.
    pub problem: ImpulseProblem,
    /// The contact memory the solve was warm started from.
    pub warm_start: Vec<crate::state::ContactMemory>,
}

/// The step's impulse solve on its own: fast path, else the lagged-cone clarabel QPs.
#[derive(Default)]
pub struct ImpulseSolver {
    scratch: solve::SolveScratch,
    lambda: Vec<f64>,
}

impl ImpulseSolver {
    /// A solver with empty scratch (it grows on first use).
    pub fn new() -> Self {
        Self::default()
    }

    /// Solves `problem` with `params` (set `params.fast_path = false` to force clarabel), warm
    /// started from `memory`. Returns the statistics, or clarabel's failing status.
    pub fn solve(
        &mut self,
        problem: &ImpulseProblem,
        params: &ContactParams,
        memory: &[crate::state::ContactMemory],
    ) -> Result<SolveStats, String> {
        solve::solve(
            &problem.delassus,
            &problem.free_velocity,
            &problem.contacts,
            memory,
            params,
            &mut self.scratch,
            &mut self.lambda,
        )
        .map_err(|(status, iterations)| format!("{status} after {iterations} iterations"))
    }

    /// Impulses of the last solve, N s (normal, t1, t2 per contact).
    pub fn impulses(&self) -> &[f64] {
        &self.lambda
    }
}
