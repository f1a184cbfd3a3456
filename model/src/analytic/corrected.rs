//! The report's quasi-static analysis with the physics corrected (`docs/physics.md`).
//!
//! The frame rests on a face and does not move; the moving mass runs the ellipse of Eq. 2 about
//! its mean position. Over one period this evaluates, on a uniform grid
//! `t_i = i T / N, i = 0..N` (`T = 2 pi / omega`, `N` = samples per period, default 720):
//!
//! ```text
//! q(t)  = [r1 cos wt cos phi - r2 sin wt sin phi,  r1 cos wt sin phi + r2 sin wt cos phi]   (Eq. 2)
//! a(t)  = -w^2 q(t)                                                                       (Eq. 3)
//! p(t)  = c + q(t),   c = d - (0, g/w^2) with the sag (k = m_m w^2, Eq. 4), c = d without
//! F_f   = m_f g_vec,  F_m = m_m (g_vec - a)        (frame weight; the mass's force on the frame)
//! M_E   = (-e) x F_f + (p - e) x F_m                             (Eq. 1c corrected, z component)
//! M_B   = (-b) x F_f + (p - b) x F_m                                      (the back edge, b)
//! N     = -(F_f + F_m)_y = M g + m_m a_y,   F_t = -(F_f + F_m)_x = m_m a_x     (ground on frame)
//! mu_needed = m_m |a_x| / (M g + m_m a_y)                               (Eq. 7b corrected)
//! ```
//!
//! with `g_vec = (0, -g)`, `e = (e_x, -r_i)`, `b = (b_x, -r_i)`, `M = m_f + m_m`, x forward,
//! y up, moments counter-clockwise positive. The frame tips forward when `M_E < 0` and backward
//! when `M_B > 0`. The checks then follow the report: Eq. 9 on the forward tipping moment
//! `-M_E` and on `M_B`, Eq. 10b with the needed friction, `work` as in the listing, Eq. 8 and
//! the fitness if the design parameters are given.
//!
//! # What differs from the listings, and why
//! - Units: everything is SI with the frame's real size ([`TipGeometry`]); the listings use a
//!   unit edge for the geometry and `l = 0.25` for `ro` only.
//! - Lift-off: when `N <= 0` no friction holds the frame, so `mu_needed = +Inf` (the raw
//!   ratio would turn negative and pass the friction check). Eq. 10a, the report's smooth
//!   clip of the vertical force, is kept as [`NormalForceModel::Eq10a`], written so that it is
//!   continuous at `F_up = F_max` (the listing's masks make that value `-0`).
//! - Energy check: the barrier is `M g (R - r_i)`, `R` the distance from the centroid to the
//!   rolling edge ([`TipGeometry::edge_distance`]). Derivation: pivoting about `E`, the
//!   centroid moves on a circle of radius `R` about `E`; it starts at height `r_i` and passes
//!   its highest point `R` when it is above `E`, so it rises by `R - r_i`. The springs carry the
//!   moving mass with the frame: its rest point is the centroid plus an offset, and the mass
//!   follows it quasi-statically, so it rises by the same amount. The frame must therefore lift
//!   the total mass `M = m_f + m_m`, not `m_f` alone as the listing does (`deltaEf =
//!   mf*9.81*(ro-ri)`, with `ro` from `l = 0.25` and `ri` from `l = 1`). (For a mass off the
//!   centroid the exact barrier is `M g (|c_M - e| - (r_i + c_My))`, `c_M` the combined centre
//!   of mass; the report's check uses the centred form, as here.) The energy the report
//!   compares with it is kept: `2 (E_k(onset) - min E_k)`, a heuristic of the listing, here
//!   taken at the physical tip onset (the sample where `M_E` turns negative) instead of the
//!   listing's `pt_tipping` construction. The oscillator's total energy
//!   `m_m w^2 (r1^2 + r2^2) / 2` is reported beside it as an upper bound of what the mass holds;
//!   because of its factor 2 the report's measure can exceed that bound up to twofold (the
//!   report's single-value example: 11.5 J against 5.97 J), so read `energy_check_works` as the
//!   report's criterion with the right barrier, not as a derived condition.

use std::f64::consts::PI;

use super::closed_form;
use super::idealness::{self, IdealnessParams};
use crate::error::{ModelError, check_positive, check_range};

/// Where the frame touches the ground, seen in the plane perpendicular to the rolling edge
/// through the centroid (the origin). Provided by the frame geometry.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipGeometry {
    /// e_x: horizontal distance from the centroid to the front (rolling) edge, in m; > 0.
    /// For a prism l/2, for a platonic solid the face inradius.
    pub front_x: f64,
    /// b_x: horizontal position of the back edge (or vertex), in m; < 0. For a prism -l/2.
    pub back_x: f64,
    /// r_i: inradius, the height of the centroid above the face it rests on, in m; > 0.
    pub inradius: f64,
    /// R: distance from the centroid to the rolling edge, in m; equals `hypot(e_x, r_i)`
    /// (the edge lies in the face plane at e_x from the face centre).
    pub edge_distance: f64,
}

impl TipGeometry {
    /// Relative tolerance of the check `edge_distance == hypot(front_x, inradius)`.
    pub const EDGE_DISTANCE_TOLERANCE: f64 = 1e-6;

    /// A validated geometry (see [`TipGeometry::validate`]).
    pub fn new(
        front_x: f64,
        back_x: f64,
        inradius: f64,
        edge_distance: f64,
    ) -> Result<Self, ModelError> {
        let g = Self {
            front_x,
            back_x,
            inradius,
            edge_distance,
        };
        g.validate()?;
        Ok(g)
    }

    /// Checks the signs and that `edge_distance` is `hypot(front_x, inradius)` to
    /// [`TipGeometry::EDGE_DISTANCE_TOLERANCE`].
    pub fn validate(&self) -> Result<(), ModelError> {
        check_positive("geometry.front_x", self.front_x, "m")?;
        check_range("geometry.back_x", self.back_x, f64::NEG_INFINITY, 0.0, "m")?;
        if self.back_x == 0.0 {
            return Err(ModelError::range(
                "geometry.back_x",
                self.back_x,
                "(-inf, 0) m",
            ));
        }
        check_positive("geometry.inradius", self.inradius, "m")?;
        check_positive("geometry.edge_distance", self.edge_distance, "m")?;
        let expected = self.front_x.hypot(self.inradius);
        if (self.edge_distance - expected).abs() > Self::EDGE_DISTANCE_TOLERANCE * expected {
            return Err(ModelError::Inconsistent(format!(
                "geometry.edge_distance = {} m but hypot(front_x, inradius) = {expected} m",
                self.edge_distance
            )));
        }
        Ok(())
    }

    /// The front edge e = (e_x, -r_i), in m.
    pub fn front_edge(&self) -> [f64; 2] {
        [self.front_x, -self.inradius]
    }

    /// The back edge b = (b_x, -r_i), in m.
    pub fn back_edge(&self) -> [f64; 2] {
        [self.back_x, -self.inradius]
    }
}

/// How the vertical force enters the needed friction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum NormalForceModel {
    /// `mu_needed = |F_x| / N` while `N > 0`, `+Inf` once the frame would lift off.
    Exact,
    /// The report's Eq. 10a: with `F_up = -N` and `F_max = -fraction M g`,
    /// `F_up' = F_up` if `F_up <= F_max`, else `F_max exp((F_max - F_up) / 10 N)`;
    /// `mu_needed = |F_x| / -F_up'`. `rolling_check_general` uses `fraction = 0.01`, the single
    /// value listing 1 (computed, unused). The `/10` is in newtons, as in the listing.
    Eq10a {
        /// `F_max` as a fraction of the total weight `M g`; > 0.
        fraction_of_weight: f64,
    },
}

impl NormalForceModel {
    /// Eq. 10a with `rolling_check_general`'s 1 % of the weight.
    pub const LISTING_EQ10A: Self = Self::Eq10a {
        fraction_of_weight: 0.01,
    };
}

/// Physical inputs of the corrected model, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectedInputs {
    /// Frame mass m_f, in kg; > 0.
    pub frame_mass: f64,
    /// Moving mass m_m, in kg; > 0.
    pub moving_mass: f64,
    /// The springs' rest point d relative to the centroid (x forward, y up), in m: where the
    /// mass would rest without gravity. With `include_sag` the ellipse centre is `g/w^2` below.
    pub rest_point: [f64; 2],
    /// Ellipse radius r1, in m; >= 0.
    pub r1: f64,
    /// Ellipse radius r2, in m; >= 0.
    pub r2: f64,
    /// Ellipse angle phi from the x axis, in rad.
    pub phi: f64,
    /// Drive angular frequency w, in rad/s; > 0. The springs are tuned to it (k = m_m w^2).
    pub omega: f64,
    /// Ground friction coefficient mu; >= 0.
    pub mu: f64,
    /// Gravitational acceleration g (a magnitude, pointing down), in m/s^2; > 0.
    pub gravity: f64,
    /// Whether the mass hangs `g/w^2` below `rest_point` (true: physics; false: `rest_point`
    /// is already the ellipse centre, e.g. the listings' `po`).
    pub include_sag: bool,
    /// Samples per period N; >= 3.
    pub samples_per_period: usize,
    /// How the vertical force enters the needed friction.
    pub normal_force: NormalForceModel,
    /// The Eq. 8 parameters of the design, if the idealness and fitness are wanted.
    pub design: Option<IdealnessParams>,
}

impl CorrectedInputs {
    /// Default samples per period.
    pub const DEFAULT_SAMPLES_PER_PERIOD: usize = 720;
    /// Standard gravity used by the report, in m/s^2.
    pub const GRAVITY: f64 = 9.81;
    /// Largest accepted samples per period.
    pub const MAX_SAMPLES_PER_PERIOD: usize = 10_000_000;

    /// Inputs with no oscillation (r1 = r2 = phi = 0), g = 9.81, the sag included, 720 samples,
    /// the exact normal force and no design; set the rest with struct update syntax.
    pub fn new(
        frame_mass: f64,
        moving_mass: f64,
        rest_point: [f64; 2],
        omega: f64,
        mu: f64,
    ) -> Self {
        Self {
            frame_mass,
            moving_mass,
            rest_point,
            r1: 0.0,
            r2: 0.0,
            phi: 0.0,
            omega,
            mu,
            gravity: Self::GRAVITY,
            include_sag: true,
            samples_per_period: Self::DEFAULT_SAMPLES_PER_PERIOD,
            normal_force: NormalForceModel::Exact,
            design: None,
        }
    }

    /// Validates every field (the message names the field, its value and the allowed range).
    pub fn validate(&self) -> Result<(), ModelError> {
        let inf = f64::INFINITY;
        check_positive("frame_mass", self.frame_mass, "kg")?;
        check_positive("moving_mass", self.moving_mass, "kg")?;
        check_range("rest_point.x", self.rest_point[0], -inf, inf, "m")?;
        check_range("rest_point.y", self.rest_point[1], -inf, inf, "m")?;
        check_range("r1", self.r1, 0.0, inf, "m")?;
        check_range("r2", self.r2, 0.0, inf, "m")?;
        check_range("phi", self.phi, -inf, inf, "rad")?;
        check_positive("omega", self.omega, "rad/s")?;
        check_range("mu", self.mu, 0.0, inf, "")?;
        check_positive("gravity", self.gravity, "m/s^2")?;
        if !(3..=Self::MAX_SAMPLES_PER_PERIOD).contains(&self.samples_per_period) {
            return Err(ModelError::range(
                "samples_per_period",
                self.samples_per_period,
                format!("[3, {}]", Self::MAX_SAMPLES_PER_PERIOD),
            ));
        }
        if let NormalForceModel::Eq10a { fraction_of_weight } = self.normal_force {
            check_positive("normal_force.fraction_of_weight", fraction_of_weight, "")?;
        }
        Ok(())
    }

    /// M = m_f + m_m, in kg.
    pub fn total_mass(&self) -> f64 {
        self.frame_mass + self.moving_mass
    }

    /// The sag g/w^2 if included, else 0, in m.
    pub fn sag(&self) -> f64 {
        if self.include_sag {
            self.gravity / (self.omega * self.omega)
        } else {
            0.0
        }
    }

    /// The ellipse centre c (the mass's mean position), in m.
    pub fn ellipse_centre(&self) -> [f64; 2] {
        [self.rest_point[0], self.rest_point[1] - self.sag()]
    }

    /// The spring rest point d of physics.md (the mass's mean position plus the sag g/w^2),
    /// whether or not `rest_point` was given with the sag, in m.
    pub fn spring_rest_point(&self) -> [f64; 2] {
        let c = self.ellipse_centre();
        [c[0], c[1] + self.gravity / (self.omega * self.omega)]
    }
}

/// The state of frame and mass at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Instant {
    /// Time t, in s.
    pub t: f64,
    /// Oscillation q (Eq. 2 without p0), in m.
    pub q: [f64; 2],
    /// Mass position p = c + q relative to the centroid, in m.
    pub p: [f64; 2],
    /// Mass velocity, in m/s.
    pub v: [f64; 2],
    /// Mass acceleration a = -w^2 q, in m/s^2.
    pub a: [f64; 2],
    /// M_E, moment about the front edge of the forces on the frame, in N m; < 0 tips forward.
    pub moment_front: f64,
    /// M_B, moment about the back edge, in N m; > 0 tips backward.
    pub moment_back: f64,
    /// N = M g + m_m a_y, the ground's normal force on the frame, in N (<= 0: lift-off).
    pub normal_force: f64,
    /// F_t = m_m a_x, the friction the ground must exert on the frame (+x forward), in N.
    pub friction_force: f64,
    /// |F_x| = |F_t|, in N.
    pub f_side: f64,
    /// The vertical force on the frame the needed friction divides by: `-N`, or Eq. 10a of it.
    pub f_up: f64,
    /// Friction needed to hold the edge, `f_side / -f_up` (`+Inf` on lift-off when exact).
    pub mu_needed: f64,
    /// Centre of pressure x_P = e_x - M_E / N, in m (NaN on lift-off); outside the face means
    /// tipping.
    pub centre_of_pressure_x: f64,
    /// Kinetic energy of the mass m_m |v|^2 / 2, in J.
    pub kinetic_energy: f64,
}

/// The time series of one period.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CorrectedSeries {
    /// t, in s.
    pub t: Vec<f64>,
    /// M_E, in N m.
    pub moment_front: Vec<f64>,
    /// M_B, in N m.
    pub moment_back: Vec<f64>,
    /// N, in N.
    pub normal_force: Vec<f64>,
    /// F_t, in N.
    pub friction_force: Vec<f64>,
    /// |F_x|, in N.
    pub f_side: Vec<f64>,
    /// The vertical force used for the friction, in N.
    pub f_up: Vec<f64>,
    /// Needed friction coefficient.
    pub mu_needed: Vec<f64>,
    /// Centre of pressure x_P, in m.
    pub centre_of_pressure_x: Vec<f64>,
    /// Kinetic energy of the mass, in J.
    pub kinetic_energy: Vec<f64>,
}

/// Every scalar of the corrected checks, and the series behind them.
#[derive(Debug, Clone, PartialEq)]
pub struct CorrectedReport {
    /// min M_E over the period, in N m (< 0: tips forward).
    pub min_moment_front: f64,
    /// max M_E, in N m.
    pub max_moment_front: f64,
    /// max M_B over the period, in N m (> 0: tips backward).
    pub max_moment_back: f64,
    /// Eq. 9's `M_max-forward-front` = max(-M_E), in N m (the listing's `maxf`).
    pub max_forward_tip_moment: f64,
    /// Eq. 9's amplitude (max(-M_E) - min(-M_E)) / 2, in N m (the listing's `ampf`).
    pub amplitude_front: f64,
    /// Eq. 9: `(max(-M_E) - max(M_B, 0)) / amplitude` (infinite if the amplitude is 0).
    pub tip_check: f64,
    /// max mu_needed.
    pub max_mu_needed: f64,
    /// Eq. 10b: mu - max mu_needed.
    pub friction_check: f64,
    /// `|tip_check * friction_check|`, negative unless both are > 0 (the listing's `work`).
    pub work: f64,
    /// min N over the period, in N.
    pub min_normal_force: f64,
    /// Whether N <= 0 somewhere (the frame would hop).
    pub lifts_off: bool,
    /// Whether M_E < 0 somewhere.
    pub tips_forward: bool,
    /// Whether M_B > 0 somewhere.
    pub tips_backward: bool,
    /// Whether mu_needed > mu somewhere (the edge slides).
    pub slips: bool,
    /// Largest distance of the mass centre from the centroid, in m (compare with r_i - r_m).
    pub max_excursion: f64,
    /// Sample index of the tip onset (M_E turns negative), if the frame tips forward.
    pub onset_index: Option<usize>,
    /// Energy barrier M g (R - r_i), in J.
    pub energy_barrier: f64,
    /// The report's energy measure 2 (E_k(onset) - min E_k), in J (0 without onset).
    pub delta_em: f64,
    /// Total oscillator energy m_m w^2 (r1^2 + r2^2) / 2, in J.
    pub oscillator_energy: f64,
    /// Whether there is an onset and `delta_em > energy_barrier`.
    pub energy_check_works: bool,
    /// Spring stiffness k = m_m w^2, in N/m (Eq. 4).
    pub spring_stiffness: f64,
    /// The sag used, in m (g/w^2 or 0).
    pub sag: f64,
    /// Static tip limit p_x* = e_x M / m_m, in m.
    pub static_tip_limit_x: f64,
    /// Critical horizontal amplitude A_f for this rest point and w, in m.
    pub critical_amplitude_horizontal: f64,
    /// Friction needed at the onset of a centred horizontal drive, e_x / r_i.
    pub onset_friction: f64,
    /// Eq. 8 idealness (>= 0), if the design was given.
    pub idealness: Option<f64>,
    /// `work - idealness / 160`, if the design was given.
    pub fitness: Option<f64>,
    /// The series (N samples, the endpoint T excluded).
    pub series: CorrectedSeries,
}

/// The corrected model of one design: constant after construction.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectedModel {
    geometry: TipGeometry,
    inputs: CorrectedInputs,
}

impl CorrectedModel {
    /// Validates the geometry and the inputs.
    pub fn new(geometry: TipGeometry, inputs: CorrectedInputs) -> Result<Self, ModelError> {
        geometry.validate()?;
        inputs.validate()?;
        Ok(Self { geometry, inputs })
    }

    /// The geometry.
    pub fn geometry(&self) -> &TipGeometry {
        &self.geometry
    }

    /// The inputs.
    pub fn inputs(&self) -> &CorrectedInputs {
        &self.inputs
    }

    /// The drive period T = 2 pi / w, in s.
    pub fn period(&self) -> f64 {
        2.0 * PI / self.inputs.omega
    }

    /// The state at time `t` (s).
    pub fn instant(&self, t: f64) -> Instant {
        let i = &self.inputs;
        let (w, g, mf, mm) = (i.omega, i.gravity, i.frame_mass, i.moving_mass);
        let (s, c) = (w * t).sin_cos();
        let (sphi, cphi) = i.phi.sin_cos();
        // Eq. 2 and its derivatives.
        let q = [
            i.r1 * c * cphi - i.r2 * s * sphi,
            i.r1 * c * sphi + i.r2 * s * cphi,
        ];
        let v = [
            w * (-i.r1 * s * cphi - i.r2 * c * sphi),
            w * (-i.r1 * s * sphi + i.r2 * c * cphi),
        ];
        let a = [-w * w * q[0], -w * w * q[1]];
        let centre = i.ellipse_centre();
        let p = [centre[0] + q[0], centre[1] + q[1]];
        // Forces on the frame: its weight at the centroid, the mass's m_m (g_vec - a) at p.
        let frame_weight = [0.0, -mf * g];
        let from_mass = [-mm * a[0], -mm * (g + a[1])];
        let moment_about = |edge: [f64; 2]| {
            cross(neg(edge), frame_weight) + cross([p[0] - edge[0], p[1] - edge[1]], from_mass)
        };
        let moment_front = moment_about(self.geometry.front_edge());
        let moment_back = moment_about(self.geometry.back_edge());
        let total = [
            frame_weight[0] + from_mass[0],
            frame_weight[1] + from_mass[1],
        ];
        let normal_force = -total[1];
        let friction_force = -total[0];
        let f_side = total[0].abs();
        let (f_up, mu_needed) = match i.normal_force {
            NormalForceModel::Exact => {
                let mu = if normal_force > 0.0 {
                    f_side / normal_force
                } else {
                    f64::INFINITY
                };
                (total[1], mu)
            }
            NormalForceModel::Eq10a { fraction_of_weight } => {
                let f_max = -fraction_of_weight * i.total_mass() * g;
                let f_up = if total[1] <= f_max {
                    total[1]
                } else {
                    f_max * ((f_max - total[1]) / 10.0).exp()
                };
                (f_up, f_side / -f_up)
            }
        };
        let centre_of_pressure_x = if normal_force > 0.0 {
            self.geometry.front_x - moment_front / normal_force
        } else {
            f64::NAN
        };
        Instant {
            t,
            q,
            p,
            v,
            a,
            moment_front,
            moment_back,
            normal_force,
            friction_force,
            f_side,
            f_up,
            mu_needed,
            centre_of_pressure_x,
            kinetic_energy: 0.5 * mm * (v[0] * v[0] + v[1] * v[1]),
        }
    }

    /// Evaluates one period and all checks.
    pub fn evaluate(&self) -> CorrectedReport {
        let i = &self.inputs;
        let n = i.samples_per_period;
        let period = self.period();
        let mut s = CorrectedSeries::default();
        let mut max_excursion: f64 = 0.0;
        for k in 0..n {
            let st = self.instant(k as f64 * period / n as f64);
            s.t.push(st.t);
            s.moment_front.push(st.moment_front);
            s.moment_back.push(st.moment_back);
            s.normal_force.push(st.normal_force);
            s.friction_force.push(st.friction_force);
            s.f_side.push(st.f_side);
            s.f_up.push(st.f_up);
            s.mu_needed.push(st.mu_needed);
            s.centre_of_pressure_x.push(st.centre_of_pressure_x);
            s.kinetic_energy.push(st.kinetic_energy);
            max_excursion = max_excursion.max(st.p[0].hypot(st.p[1]));
        }
        let min_moment_front = fold_min(&s.moment_front);
        let max_moment_front = fold_max(&s.moment_front);
        let max_moment_back = fold_max(&s.moment_back);
        // Eq. 9 on the forward tipping moment -M_E.
        let max_forward_tip_moment = -min_moment_front;
        let amplitude_front = (max_moment_front - min_moment_front) / 2.0;
        let tip_check = (max_forward_tip_moment - max_moment_back.max(0.0)) / amplitude_front;
        // Eq. 10b.
        let max_mu_needed = fold_max(&s.mu_needed);
        let friction_check = i.mu - max_mu_needed;
        let both = tip_check > 0.0 && friction_check > 0.0;
        let work = (tip_check * friction_check).abs() * if both { 1.0 } else { -1.0 };
        let min_normal_force = fold_min(&s.normal_force);
        // Energy check.
        let onset_index = tip_onset(&s.moment_front);
        let ek_min = fold_min(&s.kinetic_energy);
        let delta_em = onset_index.map_or(0.0, |k| 2.0 * (s.kinetic_energy[k] - ek_min));
        let energy_barrier = closed_form::energy_barrier(&self.geometry, i.total_mass(), i.gravity);
        let oscillator_energy =
            0.5 * i.moving_mass * i.omega * i.omega * (i.r1 * i.r1 + i.r2 * i.r2);
        let idealness = i.design.as_ref().map(idealness::idealness);
        CorrectedReport {
            min_moment_front,
            max_moment_front,
            max_moment_back,
            max_forward_tip_moment,
            amplitude_front,
            tip_check,
            max_mu_needed,
            friction_check,
            work,
            min_normal_force,
            lifts_off: min_normal_force <= 0.0,
            tips_forward: min_moment_front < 0.0,
            tips_backward: max_moment_back > 0.0,
            slips: max_mu_needed > i.mu,
            max_excursion,
            onset_index,
            energy_barrier,
            delta_em,
            oscillator_energy,
            energy_check_works: onset_index.is_some() && delta_em > energy_barrier,
            spring_stiffness: i.moving_mass * i.omega * i.omega,
            sag: i.sag(),
            static_tip_limit_x: closed_form::static_tip_limit_x(
                self.geometry.front_x,
                i.frame_mass,
                i.moving_mass,
            ),
            critical_amplitude_horizontal: closed_form::critical_amplitude_horizontal(
                &self.geometry,
                i,
            ),
            onset_friction: closed_form::onset_friction(&self.geometry),
            idealness,
            fitness: idealness.map(|id| idealness::fitness(work, id)),
            series: s,
        }
    }
}

/// Validates and evaluates in one call.
pub fn evaluate_corrected(
    geometry: TipGeometry,
    inputs: CorrectedInputs,
) -> Result<CorrectedReport, ModelError> {
    Ok(CorrectedModel::new(geometry, inputs)?.evaluate())
}

/// The sample where M_E turns negative (going round the period); the minimum if it is negative
/// throughout; `None` if it never is. M_E is affine in a sinusoid (physics.md), so there is at
/// most one such sample per period.
fn tip_onset(moment_front: &[f64]) -> Option<usize> {
    let n = moment_front.len();
    let crossing = (0..n).find(|&k| moment_front[k] < 0.0 && moment_front[(k + n - 1) % n] >= 0.0);
    crossing.or_else(|| {
        moment_front
            .iter()
            .enumerate()
            .filter(|(_, m)| **m < 0.0)
            .min_by(|a, b| a.1.total_cmp(b.1))
            .map(|(k, _)| k)
    })
}

fn cross(u: [f64; 2], w: [f64; 2]) -> f64 {
    u[0] * w[1] - u[1] * w[0]
}

fn neg(u: [f64; 2]) -> [f64; 2] {
    [-u[0], -u[1]]
}

fn fold_max(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::NEG_INFINITY, f64::max)
}

fn fold_min(x: &[f64]) -> f64 {
    x.iter().copied().fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn octagon(l: f64) -> TipGeometry {
        let a = PI / 8.0;
        TipGeometry::new(l / 2.0, -l / 2.0, l / (2.0 * a.tan()), l / (2.0 * a.sin())).unwrap()
    }

    #[test]
    fn geometry_is_validated() {
        assert!(TipGeometry::new(0.1, -0.1, 0.2, 0.3).is_err());
        assert!(TipGeometry::new(-0.1, -0.1, 0.2, 0.1_f64.hypot(0.2)).is_err());
        assert!(TipGeometry::new(0.1, 0.0, 0.2, 0.1_f64.hypot(0.2)).is_err());
        assert!(TipGeometry::new(0.1, -0.1, 0.2, 0.1_f64.hypot(0.2)).is_ok());
    }

    #[test]
    fn inputs_are_validated_with_field_names() {
        let mut i = CorrectedInputs::new(0.69, 1.0, [0.0, 0.0], 11.5, 0.7);
        i.samples_per_period = 2;
        let err = CorrectedModel::new(octagon(0.25), i).unwrap_err();
        assert!(err.to_string().contains("samples_per_period"), "{err}");
        i.samples_per_period = 720;
        i.omega = f64::NAN;
        let err = CorrectedModel::new(octagon(0.25), i).unwrap_err();
        assert!(err.to_string().contains("omega"), "{err}");
    }

    #[test]
    fn at_rest_the_frame_carries_its_weight() {
        let i = CorrectedInputs::new(0.69, 1.0, [0.0, 0.0], 11.5, 0.7);
        let r = evaluate_corrected(octagon(0.25), i).unwrap();
        assert!((r.min_normal_force - 1.69 * 9.81).abs() < 1e-12);
        assert_eq!(r.max_mu_needed, 0.0);
        assert!(!r.tips_forward && !r.tips_backward && !r.slips && !r.lifts_off);
        assert_eq!(r.onset_index, None);
    }

    #[test]
    fn lift_off_needs_infinite_friction() {
        // A vertical drive far beyond g: N = M g - m_m w^2 q_y turns negative.
        let i = CorrectedInputs {
            r1: 0.2,
            phi: PI / 2.0,
            ..CorrectedInputs::new(0.69, 1.0, [0.0, 0.0], 11.5, 0.7)
        };
        let r = evaluate_corrected(octagon(0.25), i).unwrap();
        assert!(r.lifts_off);
        assert_eq!(r.max_mu_needed, f64::INFINITY);
    }

    #[test]
    fn eq10a_is_continuous_at_f_max() {
        let i = CorrectedInputs {
            normal_force: NormalForceModel::LISTING_EQ10A,
            ..CorrectedInputs::new(0.69, 1.0, [0.0, 0.0], 11.5, 0.7)
        };
        let m = CorrectedModel::new(octagon(0.25), i).unwrap();
        let st = m.instant(0.0);
        assert_eq!(st.f_up, -1.69 * 9.81);
    }
}
