//! The time-stepping scheme: how a step of h seconds splits into drifts, kicks and impacts.
//!
//! [`Scheme::Midpoint`] (the default) is a Moreau-type event-capturing scheme made
//! second order in its smooth phase and localised at impacts:
//!
//! ```text
//! drift h/2  (x, q, v, w)_k            => (x, q, v, w)_m          (no force, no impulse)
//! kick       forces F(x_m, t + h/2), contact impulse lambda at the midpoint configuration
//!            v+ = v_m + h M^-1 F + M^-1 J_m^T lambda,   u+ = J_m v+ in the friction cone law
//! drift h/2  (x, q, v+, w+)_m          => (x, q, v, w)_{k+1}
//! ```
//!
//! A drift is exact for the motion it assumes:
//! - a body with sticking contacts on a fixed body (a pivoting edge, a resting face) turns
//!   about their impulse-weighted centre p with its angular velocity held:
//!   x' = p + exp(s [w]x)(x - p), q' = exp(s w / 2) q, v' = exp(s [w]x) v. The pivot stays
//!   exactly where it was and the velocity turns with the body, so the contact needs no
//!   impulse to turn it: a velocity-level Euler step instead removes the velocity's normal part
//!   at every step (a plastic micro-collision, energy lost at first order in h).
//! - any other body translates with v and turns freely: Euler's equations in the body frame by
//!   the implicit midpoint rule, Pi' = cay(-s Omega_m) Pi, q' = q cay(s Omega_m), which keeps
//!   the kinetic energy 1/2 Pi . I^-1 Pi and the world angular momentum R Pi exactly.
//!
//! Drift-kick-drift is position Verlet: symplectic and second order for the smooth motion,
//! so a pivot phase keeps its energy to O(h^2) with no drift.
//!
//! Impacts are localised (Studer, Leine & Glocker 2008): when a feature that was open at the
//! start of a step closes within it, the step is redone up to the instant t* at which its gap
//! closes (Newton on the gap from a quadratic guess, inside a regula-falsi bracket, with the
//! closing features left out of the redone sub-steps), the impact is solved there as a
//! velocity jump with the plastic (or Newton) law, and the step continues from t*. The impact
//! thereby happens at the configuration where the features meet, as in the rimless wheel's
//! closed form.
//!
//! [`Scheme::Euler`] is the first-order velocity-level scheme (Moreau-Jean, theta = 1):
//! forces at the start, the impulse at the start configuration, x+ = x + h v+, the rotation by
//! backward Lie-Euler. Kept for comparison and for the report's own style of simulator.

use crate::error::BuildError;

/// Which time-stepping scheme [`crate::World::step`] uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Scheme {
    /// Drift-kick-drift with pivot-exact drifts and localised impacts (second order).
    #[default]
    Midpoint,
    /// Velocity-level semi-implicit Euler (first order).
    Euler,
}

impl Scheme {
    /// The names accepted by [`Scheme::from_name`].
    pub const NAMES: [&'static str; 2] = ["midpoint", "euler"];

    /// The scheme called `name` (`midpoint` or `euler`).
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "midpoint" => Some(Self::Midpoint),
            "euler" => Some(Self::Euler),
            _ => None,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Midpoint => "midpoint",
            Self::Euler => "euler",
        }
    }
}

/// The allowed `Stepping::gap_tolerance`, m.
pub const GAP_TOLERANCE_RANGE_M: (f64, f64) = (1e-12, 1e-3);

/// The allowed `Stepping::impact_speed`, m/s.
pub const IMPACT_SPEED_RANGE_M_S: (f64, f64) = (0.0, 100.0);

/// Parameters of the time stepping.
#[derive(Debug, Clone, PartialEq)]
pub struct Stepping {
    /// The scheme.
    pub scheme: Scheme,
    /// Localise impacts inside the step (midpoint scheme only).
    pub localize_impacts: bool,
    /// Most impacts localised in one step; later ones in the same step are caught by the
    /// speculative contact instead; >= 1.
    pub max_impacts_per_step: u32,
    /// A feature is touching when its gap is below this, in m; > 0. The localisation
    /// stops once the gap at t* is within it.
    pub gap_tolerance: f64,
    /// Features closing slower than this (m/s) are not localised: the speculative contact
    /// lands them within a step, at a cost in energy below 1/2 m v^2 of this speed; >= 0.
    pub impact_speed: f64,
}

impl Default for Stepping {
    fn default() -> Self {
        Self {
            scheme: Scheme::Midpoint,
            localize_impacts: true,
            max_impacts_per_step: 3,
            gap_tolerance: 1e-6,
            impact_speed: 0.05,
        }
    }
}

impl Stepping {
    /// Checks every field.
    pub fn validate(&self) -> Result<(), BuildError> {
        let (lo, hi) = GAP_TOLERANCE_RANGE_M;
        crate::error::check::within("stepping.gap_tolerance", self.gap_tolerance, lo, hi, "m")?;
        let (lo, hi) = IMPACT_SPEED_RANGE_M_S;
        crate::error::check::within("stepping.impact_speed", self.impact_speed, lo, hi, "m/s")?;
        if self.max_impacts_per_step == 0 {
            return Err(BuildError::OutOfRange {
                field: "stepping.max_impacts_per_step".into(),
                value: 0.0,
                allowed: "[1, inf)".into(),
            });
        }
        Ok(())
    }
}
