//! The closed forms of `docs/physics.md` that the validation compares the engine with. Each
//! is evaluated once per case, for the "analytic" column; the "simulated" column always comes
//! from rollouts in the engine. The tip limits (static limit, A_f, mu*, the energy barrier) are
//! those of [`crate::analytic::closed_form`], which the analytical model is tested against; this
//! file adds the incline, the rimless wheel and the spring frequencies.
//!
//! 2D about one edge, x forward (toward the front edge E), up the report's y (our z); SI units;
//! g = [`G`] a magnitude. Symbols: e = (e_x, -r_i) the front edge relative to the centroid, x_e
//! the x of any bottom edge (e_x in front, the negative back x behind), m_f, m_m, M = m_f + m_m,
//! d = (d_x, d_y) the springs' rest point in the frame, w the oscillation frequency.

use crate::analytic::closed_form::critical_amplitude_horizontal;
use crate::analytic::{CorrectedInputs, TipGeometry};
use crate::error::ModelError;
use crate::frame::FrameGeometry;
use polyroll_engine::STANDARD_GRAVITY;
use std::f64::consts::PI;

/// Gravitational acceleration g, in m/s^2 (the engine's gravity is (0, 0, -G)).
pub const G: f64 = STANDARD_GRAVITY;

/// The frame's [`TipGeometry`] (front and back x, inradius, edge distance), from its
/// vertex-derived geometry, for the closed forms of [`crate::analytic::closed_form`].
pub fn tip_geometry(geometry: &FrameGeometry) -> Result<TipGeometry, ModelError> {
    TipGeometry::new(
        geometry.front_edge().0,
        geometry.back_edge().0,
        geometry.inradius(),
        geometry.rolling_radius(),
    )
}

/// The onset amplitude of the resonant horizontal oscillation q_x = A cos(w t) about the rest
/// point `rest_point` (d, m; the springs tuned k = m_m w^2 so the mass hangs g / w^2 below d),
/// in m: the oscillation swings both ways, so the smaller of the forward limit
/// A_f = g (M e_x - m_m d_x) / (m_m w^2 (r_i + d_y))
/// ([`critical_amplitude_horizontal`]) and the backward one, the same formula for the frame
/// mirrored front to back (e_x -> -b_x, d_x -> -d_x; physics.md's "substitute e_x -> -e_x").
///
/// (A mass that instead tracks a moving rest point rigidly, without the sag, adds its own gravity
/// moment: the denominator becomes m_m (g + w^2 (r_i + d_y)).)
pub fn resonant_onset_amplitude(
    geometry: &TipGeometry,
    frame_mass: f64,
    moving_mass: f64,
    omega: f64,
    rest_point: [f64; 2],
) -> Result<f64, ModelError> {
    let inputs = CorrectedInputs::new(frame_mass, moving_mass, rest_point, omega, 0.0);
    let front = critical_amplitude_horizontal(geometry, &inputs);
    let mirrored = TipGeometry::new(
        -geometry.back_x,
        -geometry.front_x,
        geometry.inradius,
        geometry.back_x.hypot(geometry.inradius),
    )?;
    let mirrored_inputs = CorrectedInputs::new(
        frame_mass,
        moving_mass,
        [-rest_point[0], rest_point[1]],
        omega,
        0.0,
    );
    let back = critical_amplitude_horizontal(&mirrored, &mirrored_inputs);
    Ok(front.min(back))
}

/// Friction needed to keep a frame at rest on a face while the moving mass accelerates
/// horizontally at w^2 A: m_m w^2 A / (M g) (the normal force is M g while q_y = 0). At the tip
/// onset of a centred rest point (A = A_f) this is mu* = e_x / r_i
/// ([`onset_friction`](crate::analytic::closed_form::onset_friction)).
pub fn friction_needed_horizontal(
    frame_mass: f64,
    moving_mass: f64,
    omega: f64,
    amplitude: f64,
) -> f64 {
    moving_mass * omega * omega * amplitude / ((frame_mass + moving_mass) * G)
}

/// What a frame at rest on a face of an incline does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InclineOutcome {
    /// Stays where it is.
    Stick,
    /// Slides down without tipping.
    Slide,
    /// Tips over its downhill edge (sticking or while sliding).
    Tip,
}

impl InclineOutcome {
    /// `"stick"`, `"slide"` or `"tip"`.
    pub fn name(&self) -> &'static str {
        match self {
            InclineOutcome::Stick => "stick",
            InclineOutcome::Slide => "slide",
            InclineOutcome::Tip => "tip",
        }
    }
}

/// The outcome on an incline of `slope` rad with mu_s = mu_k = `mu`, for a frame whose tip
/// angle is `tip_angle` = atan(e_x / r_i) rad (pi/n for a prism), physics.md:
/// - tan(slope) <= mu: sticks below the tip angle, tips above it;
/// - tan(slope) > mu: slides; a sliding frame tips only if mu > tan(tip angle) (the centre of
///   pressure of a sliding frame sits mu r_i downhill of the centroid), so it slides without
///   tipping even above the tip angle otherwise.
pub fn incline_outcome(slope: f64, mu: f64, tip_angle: f64) -> InclineOutcome {
    if slope.tan() <= mu {
        if slope < tip_angle {
            InclineOutcome::Stick
        } else {
            InclineOutcome::Tip
        }
    } else if mu > tip_angle.tan() {
        InclineOutcome::Tip
    } else {
        InclineOutcome::Slide
    }
}

/// Acceleration of a frame sliding down an incline of `slope` rad, g (sin - mu cos), m/s^2.
pub fn sliding_acceleration(slope: f64, mu: f64) -> f64 {
    G * (slope.sin() - mu * slope.cos())
}

/// The rimless wheel: a uniform solid regular n-gon prism rolling down a slope on its edges
/// (physics.md). Per unit mass: alpha = pi/n, R = l / (2 sin alpha),
/// I_c = R^2 (1 + 2 cos^2 alpha) / 6, I_E = I_c + R^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RimlessWheel {
    /// Number of sides n (>= 3).
    pub sides: usize,
    /// Side length l, in m (> 0).
    pub edge_length: f64,
}

/// The steady rolling cycle of a [`RimlessWheel`] on a slope.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyCycle {
    /// Angular velocity just after an impact, w0 = eta w1, rad/s.
    pub w_after: f64,
    /// Angular velocity just before an impact, w1 = sqrt(K / (1 - eta^2)), rad/s.
    pub w_before: f64,
    /// Step period T = integral of d th / w(th) over the stance, s.
    pub period: f64,
    /// Mean speed along the slope v = l / T, m/s.
    pub speed: f64,
}

impl RimlessWheel {
    /// Half the angle between spokes, alpha = pi / n, rad.
    pub fn alpha(&self) -> f64 {
        PI / self.sides as f64
    }

    /// Spoke length R = l / (2 sin alpha) (the polygon's circumradius), m.
    pub fn spoke(&self) -> f64 {
        self.edge_length / (2.0 * self.alpha().sin())
    }

    /// Inradius r_i = R cos alpha, m.
    pub fn inradius(&self) -> f64 {
        self.spoke() * self.alpha().cos()
    }

    /// Moment of inertia about the axis through the centroid per unit mass, I_c / m, m^2.
    pub fn centroid_inertia_per_mass(&self) -> f64 {
        let r = self.spoke();
        r * r * (1.0 + 2.0 * self.alpha().cos().powi(2)) / 6.0
    }

    /// Moment of inertia about an edge per unit mass, I_E / m = I_c / m + R^2, m^2.
    pub fn edge_inertia_per_mass(&self) -> f64 {
        self.centroid_inertia_per_mass() + self.spoke().powi(2)
    }

    /// Plastic impact about the new edge: eta = w+ / w- = (I_c + m R^2 cos 2 alpha) / I_E.
    pub fn impact_ratio(&self) -> f64 {
        (self.centroid_inertia_per_mass() + self.spoke().powi(2) * (2.0 * self.alpha()).cos())
            / self.edge_inertia_per_mass()
    }

    /// Whether a steady cycle exists on slope `gamma` (rad):
    /// 2 eta^2 sin(alpha) sin(gamma) >= (1 - eta^2)(1 - cos(alpha - gamma)).
    pub fn cycle_exists(&self, gamma: f64) -> bool {
        let (a, e2) = (self.alpha(), self.impact_ratio().powi(2));
        2.0 * e2 * a.sin() * gamma.sin() >= (1.0 - e2) * (1.0 - (a - gamma).cos())
    }

    /// The smallest slope with a steady cycle, rad: the root of the existence condition. With
    /// A = 2 eta^2 sin(alpha), B = 1 - eta^2 it reads C sin(gamma) + D cos(gamma) = B,
    /// C = A + B sin(alpha), D = B cos(alpha), so gamma = asin(B / hypot(C, D)) - atan2(D, C).
    pub fn min_slope(&self) -> f64 {
        let (a, e2) = (self.alpha(), self.impact_ratio().powi(2));
        let (big_a, b) = (2.0 * e2 * a.sin(), 1.0 - e2);
        let (c, d) = (big_a + b * a.sin(), b * a.cos());
        (b / c.hypot(d)).asin() - d.atan2(c)
    }

    /// The largest slope, rad, at which the stance normal force stays positive in the steady
    /// cycle: at the end of the stance (spoke at gamma + alpha from the vertical, w = w1) the
    /// edge carries m (g cos(gamma + alpha) - w1^2 R); found by bisection on that closed form
    /// between [`RimlessWheel::min_slope`] and pi/2 - alpha.
    pub fn max_slope_without_hop(&self) -> f64 {
        let a = self.alpha();
        let lifts = |gamma: f64| {
            let w1sq = self.steady_w_before_sq(gamma);
            w1sq * self.spoke() > G * (gamma + a).cos()
        };
        let (mut lo, mut hi) = (self.min_slope(), 0.5 * PI - a);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if lifts(mid) {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        lo
    }

    /// w1^2 = K / (1 - eta^2), K = 4 m g R sin(alpha) sin(gamma) / I_E, rad^2/s^2.
    fn steady_w_before_sq(&self, gamma: f64) -> f64 {
        let k = 4.0 * G * self.spoke() * self.alpha().sin() * gamma.sin()
            / self.edge_inertia_per_mass();
        k / (1.0 - self.impact_ratio().powi(2))
    }

    /// The steady cycle on slope `gamma` (rad), if it exists. Stance:
    /// w(th)^2 = w0^2 + (2 m g R / I_E)(cos(gamma - alpha) - cos th), th from gamma - alpha to
    /// gamma + alpha; T by Simpson's rule on 20 000 intervals (the integrand stays finite when
    /// the cycle exists).
    pub fn steady_cycle(&self, gamma: f64) -> Option<SteadyCycle> {
        if !self.cycle_exists(gamma) || gamma <= 0.0 {
            return None;
        }
        let a = self.alpha();
        let w1 = self.steady_w_before_sq(gamma).sqrt();
        let w0 = self.impact_ratio() * w1;
        let c = 2.0 * G * self.spoke() / self.edge_inertia_per_mass();
        let (lo, hi, m) = (gamma - a, gamma + a, 20_000);
        let f = |th: f64| 1.0 / (w0 * w0 + c * ((gamma - a).cos() - th.cos())).sqrt();
        let h = (hi - lo) / m as f64;
        let mut s = f(lo) + f(hi);
        for i in 1..m {
            s += f(lo + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
        }
        let period = s * h / 3.0;
        if !period.is_finite() {
            return None;
        }
        Some(SteadyCycle {
            w_after: w0,
            w_before: w1,
            period,
            speed: self.edge_length / period,
        })
    }

    /// The smallest spin about an edge, rad/s, with which the prism (mass `mass` kg) at rest on
    /// a face rolls over that edge: 1/2 I_E w^2 = `barrier` (J; physics.md's
    /// (mass carried) g (R - r_i), [`energy_barrier`](crate::analytic::closed_form::energy_barrier)).
    pub fn roll_over_spin(&self, mass: f64, barrier: f64) -> f64 {
        (2.0 * barrier / (mass * self.edge_inertia_per_mass())).sqrt()
    }
}

/// Natural frequency of a mass `m` (kg) on a spring `k` (N/m) whose other end is held,
/// sqrt(k / m), rad/s.
pub fn held_frequency(stiffness: f64, mass: f64) -> f64 {
    (stiffness / mass).sqrt()
}

/// Natural frequency of two free bodies joined by a spring `k` (N/m),
/// sqrt(k (1/m1 + 1/m2)), rad/s.
pub fn free_frequency(stiffness: f64, m1: f64, m2: f64) -> f64 {
    (stiffness * (1.0 / m1 + 1.0 / m2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_slope_is_the_root_of_the_existence_condition() {
        for n in [5, 6, 8, 10, 16] {
            let w = RimlessWheel {
                sides: n,
                edge_length: 0.2,
            };
            let g = w.min_slope();
            assert!(g > 0.0 && g < w.alpha(), "n = {n}: {g}");
            assert!(
                !w.cycle_exists(g - 1e-6) && w.cycle_exists(g + 1e-6),
                "n = {n}"
            );
            assert!(w.max_slope_without_hop() > g);
        }
    }

    #[test]
    fn impact_ratio_matches_angular_momentum_about_the_new_edge() {
        // H about the new edge before impact: I_c w + m R^2 w cos(2 alpha) (the centroid's
        // velocity w R is perpendicular to the old spoke, at 2 alpha to the new one); after:
        // I_E w+.
        let w = RimlessWheel {
            sides: 7,
            edge_length: 0.3,
        };
        let (ic, r2, a) = (w.centroid_inertia_per_mass(), w.spoke().powi(2), w.alpha());
        let eta = (ic + r2 * (2.0 * a).cos()) / (ic + r2);
        assert!((w.impact_ratio() - eta).abs() < 1e-15);
        // A square's I_c = m l^2 / 6 = m R^2 / 3.
        let sq = RimlessWheel {
            sides: 4,
            edge_length: 1.0,
        };
        assert!((sq.centroid_inertia_per_mass() - 1.0 / 6.0).abs() < 1e-12);
    }

    #[test]
    fn incline_outcomes_follow_physics_md() {
        let tip = PI / 6.0;
        let deg = f64::to_radians;
        assert_eq!(incline_outcome(deg(20.0), 1.0, tip), InclineOutcome::Stick);
        assert_eq!(incline_outcome(deg(35.0), 1.0, tip), InclineOutcome::Tip);
        assert_eq!(incline_outcome(deg(25.0), 0.3, tip), InclineOutcome::Slide);
        assert_eq!(incline_outcome(deg(40.0), 0.3, tip), InclineOutcome::Slide);
        assert_eq!(incline_outcome(deg(45.0), 0.65, tip), InclineOutcome::Tip);
    }
}
