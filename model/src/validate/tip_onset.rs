//! `tip_onset`: the moving mass in its resonant horizontal oscillation q_x = -A cos(w (t - t0))
//! about a rest point d (spring k = m_m w^2, Eq. 4, undamped, the mass hanging g / w^2 below d):
//! the amplitude at which a bottom-face vertex first lifts, found by bisection on the rollouts,
//! vs A_f = g (M x_e - m_m d_x) / (m_m w^2 (r_i + d_y)), the smaller of the front-edge and
//! back-edge limits (2 %); prisms and the icosahedron's first tip.
//!
//! The oscillation is started by a [`step_drive`](super::scenes::step_drive): the mass rests at
//! its equilibrium below d - (A, 0) until t0, when the rest point moves to d; it then swings
//! freely between d_x - A and d_x + A (the back extreme first). Each rollout lasts 1.1 periods
//! after t0, so both extremes are reached.
//!
//! Friction at onset (prisms, centred rest point): released at A = 1.02 A_f, the frame needs
//! mu_n = m_m w^2 A / (M g) = 1.02 mu* (mu* = e_x / r_i) to stay put while its edge lifts; with
//! mu = 0.95 mu_n it must slide first, with 1.05 mu_n tip first (the first of a bottom-face
//! vertex lifting 1 um or every one sliding 1 um).

use super::bisect::bisect;
use super::closed_form::{friction_needed_horizontal, resonant_onset_amplitude, tip_geometry};
use super::probe::{LIFT_THRESHOLD, Probe, SLIDE_THRESHOLD};
use super::scenes::{self, Frame, SprungMass};
use super::{Case, Check, Context, Family, Level, Tolerance};
use crate::analytic::closed_form::onset_friction;
use crate::config::Config;
use crate::error::ModelError;
use serde_json::json;
use std::f64::consts::TAU;

/// A frame, its masses and a rest point, run at several frequencies (one case each).
struct Series {
    frame: Frame,
    frame_mass: f64,
    moving_mass: f64,
    rest_point: [f64; 2],
    /// Frequencies w of the full set, rad/s.
    omegas: &'static [f64],
    /// Those also in the quick set.
    quick: &'static [f64],
}

/// One case: a series at one frequency.
#[derive(Clone, Copy)]
struct Spec {
    series: &'static Series,
    omega: f64,
}

impl std::ops::Deref for Spec {
    type Target = Series;
    fn deref(&self) -> &Series {
        self.series
    }
}

const OCTAGON: Frame = Frame::prism(8, 0.25);
const HEXAGON: Frame = Frame::prism(6, 0.3);
const ICOSAHEDRON: Frame = Frame::Icosahedron { edge_length: 0.3 };

// The amplitudes keep 2 x 1.15 A_f + |d| (the rest point's reach at the bracket's upper end)
// inside r_i - r_m.
static SERIES: [Series; 6] = [
    Series {
        frame: OCTAGON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [0.0, 0.0],
        omegas: &[8.0, 11.0, 14.0],
        quick: &[],
    },
    Series {
        frame: OCTAGON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [0.02, -0.03],
        omegas: &[10.0, 13.0],
        quick: &[10.0],
    },
    Series {
        frame: OCTAGON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [-0.02, 0.03],
        omegas: &[9.0, 12.0],
        quick: &[],
    },
    Series {
        frame: HEXAGON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [0.0, 0.0],
        omegas: &[10.0, 13.0],
        quick: &[],
    },
    Series {
        frame: ICOSAHEDRON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [0.0, 0.0],
        omegas: &[8.0, 10.0, 12.0],
        quick: &[10.0],
    },
    Series {
        frame: ICOSAHEDRON,
        frame_mass: 0.5,
        moving_mass: 1.5,
        rest_point: [0.02, 0.0],
        omegas: &[12.0],
        quick: &[],
    },
];

/// Friction cases (centred rest points): (series index, w, quick).
const FRICTION_SPECS: [(usize, f64, bool); 2] = [(0, 11.0, true), (3, 10.0, false)];

/// Time the mass rests before the rest point steps, s.
const REST: f64 = 0.02;
/// Rollout length after the step, in periods.
const PERIODS: f64 = 1.1;
/// Bisection bracket, in units of A_f.
const BRACKET: (f64, f64) = (0.85, 1.15);
/// Ground friction of the amplitude cases (more than the 1.15 mu* the bracket's end needs).
const MU: f64 = 2.0;
const MASS_RADIUS: f64 = 0.02;
/// Released at this multiple of A_f in the friction cases.
const FRICTION_AMPLITUDE: f64 = 1.02;
/// Friction below / above the friction needed in the friction cases.
const FRICTION_RATIOS: [(f64, &str); 2] = [(0.95, "slides"), (1.05, "tips")];

pub(super) const PANEL: &str = "tip_onset";

pub(super) fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    let mut out = Vec::new();
    for series in &SERIES {
        for &omega in series.omegas {
            if level == Level::Full || series.quick.contains(&omega) {
                out.push(amplitude_case(Spec { series, omega })?);
            }
        }
    }
    for (i, omega, quick) in FRICTION_SPECS {
        if quick || level == Level::Full {
            out.push(friction_case(Spec {
                series: &SERIES[i],
                omega,
            })?);
        }
    }
    Ok(out)
}

/// The curve label of `series` in the figure, and the start of its case names.
fn label(series: &Series) -> String {
    let [dx, dy] = series.rest_point;
    if dx == 0.0 && dy == 0.0 {
        format!("{}, d = 0", series.frame.name())
    } else {
        format!(
            "{}, d = ({:+.0}, {:+.0}) cm",
            series.frame.name(),
            100.0 * dx,
            100.0 * dy
        )
    }
}

/// The case name of `spec`: `octagon_d+2-3cm_w10`.
fn key(spec: &Spec) -> String {
    let [dx, dy] = spec.rest_point;
    let d = if dx == 0.0 && dy == 0.0 {
        "d0".to_string()
    } else {
        format!("d{:+.0}{:+.0}cm", 100.0 * dx, 100.0 * dy)
    };
    format!("{}_{d}_w{}", spec.frame.name(), spec.omega)
}

/// A_f of `series` at `omega`, m.
fn onset_amplitude(spec: &Series, omega: f64) -> Result<f64, ModelError> {
    resonant_onset_amplitude(
        &tip_geometry(&spec.frame.geometry()?)?,
        spec.frame_mass,
        spec.moving_mass,
        omega,
        spec.rest_point,
    )
}

/// The analytic curves of the figure: A_f(w) of the series labelled `name`.
pub(super) fn curve(name: &str) -> Option<Vec<(f64, f64)>> {
    let spec = SERIES.iter().find(|s| label(s) == name)?;
    (0..=40)
        .map(|i| {
            let w = 7.0 + 8.0 * i as f64 / 40.0;
            onset_amplitude(spec, w).ok().map(|a| (w, a))
        })
        .collect()
}

fn config(spec: Spec, amplitude: f64, mu: f64) -> Config {
    let [dx, dy] = spec.rest_point;
    let sprung = SprungMass {
        mass: spec.moving_mass,
        radius: MASS_RADIUS,
        stiffness: spec.moving_mass * spec.omega * spec.omega,
        damping: 0.0,
    };
    scenes::with_mass(
        spec.frame,
        spec.frame_mass,
        mu,
        sprung,
        scenes::step_drive([dx - amplitude, dy], amplitude, REST),
        REST + PERIODS * TAU / spec.omega,
    )
}

fn parameters(spec: Spec, a_f: f64, mu: f64) -> Result<serde_json::Value, ModelError> {
    let g = spec.frame.geometry()?;
    Ok(json!({
        "frame": spec.frame,
        "frame_mass_kg": spec.frame_mass,
        "moving_mass_kg": spec.moving_mass,
        "omega_rad_per_s": spec.omega,
        "spring_stiffness_n_per_m": spec.moving_mass * spec.omega * spec.omega,
        "rest_point_m": spec.rest_point,
        "front_edge_x_m": g.front_edge().0,
        "back_x_m": g.back_edge().0,
        "back_feature": g.back_feature().name(),
        "inradius_m": g.inradius(),
        "ground_friction": mu,
        "release_time_s": REST,
        "rollout_periods": PERIODS,
        "lift_threshold_m": LIFT_THRESHOLD,
        "analytic_amplitude_m": a_f,
        "varies": "the amplitude A = drive.r1 (m), with drive.offset[0] = d_x - A",
    }))
}

/// Whether a bottom-face vertex lifts within the rollout of `config`.
fn lifts(ctx: &mut Context, config: &Config) -> Result<bool, ModelError> {
    let robot = ctx.robot(config)?;
    let probe = Probe::new(&robot);
    let mut world = Probe::world(&robot)?;
    for _ in 0..ctx.steps(config.sim.duration) {
        ctx.step(&mut world)?;
        if probe.lift(world.state()) > LIFT_THRESHOLD {
            return Ok(true);
        }
    }
    Ok(false)
}

fn amplitude_case(spec: Spec) -> Result<Case, ModelError> {
    let a_f = onset_amplitude(&spec, spec.omega)?;
    let label = label(&spec);
    Ok(Case::new(
        Family::TipOnset,
        key(&spec),
        parameters(spec, a_f, MU)?,
        Some(config(spec, a_f, MU)),
        move |ctx| {
            let steps = match ctx.level {
                Level::Quick => 7,
                Level::Full => 9,
            };
            let b = bisect(BRACKET.0 * a_f, BRACKET.1 * a_f, steps, |a| {
                lifts(ctx, &config(spec, a, MU))
            })?;
            let check = Check::number(
                "oscillation amplitude A at which an edge lifts",
                "m",
                a_f,
                b.estimate.unwrap_or(f64::NAN),
                Tolerance::relative(0.02),
            )
            .plotted(PANEL, &label, spec.omega);
            Ok(vec![match b.estimate {
                Some(_) => check,
                None => check.noted(format!(
                    "outcome does not change in [{}, {}] A_f: lifts {} / {}",
                    BRACKET.0, BRACKET.1, b.outcome_at_lo, b.outcome_at_hi
                )),
            }])
        },
    ))
}

/// Which comes first in the rollout of `config`: "slides" (every bottom-face vertex moved
/// along the ground), "tips" (one lifted), or "neither".
fn first_event(ctx: &mut Context, config: &Config) -> Result<&'static str, ModelError> {
    let robot = ctx.robot(config)?;
    let probe = Probe::new(&robot);
    let mut world = Probe::world(&robot)?;
    for _ in 0..ctx.steps(config.sim.duration) {
        ctx.step(&mut world)?;
        let lift = probe.lift(world.state()) / LIFT_THRESHOLD;
        let slide = probe.slide(world.state()) / SLIDE_THRESHOLD;
        if lift > 1.0 || slide > 1.0 {
            return Ok(if lift >= slide { "tips" } else { "slides" });
        }
    }
    Ok("neither")
}

fn friction_case(spec: Spec) -> Result<Case, ModelError> {
    let mu_star = onset_friction(&tip_geometry(&spec.frame.geometry()?)?);
    let a_f = onset_amplitude(&spec, spec.omega)?;
    let amplitude = FRICTION_AMPLITUDE * a_f;
    let mu_needed =
        friction_needed_horizontal(spec.frame_mass, spec.moving_mass, spec.omega, amplitude);
    let mut parameters = parameters(spec, a_f, mu_needed)?;
    parameters["amplitude_m"] = json!(amplitude);
    parameters["onset_friction_mu_star"] = json!(mu_star);
    parameters["friction_needed_mu_n"] = json!(mu_needed);
    parameters["friction_ratios"] = json!(FRICTION_RATIOS.map(|(r, _)| r));
    parameters["slide_threshold_m"] = json!(SLIDE_THRESHOLD);
    parameters["varies"] = json!("ground.friction = ratio * mu_n");
    Ok(Case::new(
        Family::TipOnset,
        format!("{}_friction", key(&spec)),
        parameters,
        Some(config(spec, amplitude, mu_needed)),
        move |ctx| {
            let mut checks = Vec::new();
            for (ratio, expected) in FRICTION_RATIOS {
                let mu = ratio * mu_needed;
                let observed = first_event(ctx, &config(spec, amplitude, mu))?;
                checks.push(Check::outcome(
                    format!(
                        "first event at A = {FRICTION_AMPLITUDE} A_f, mu = {ratio} mu_n = {mu:.4} \
                         (mu_n = {FRICTION_AMPLITUDE} mu*, mu* = {mu_star:.4})"
                    ),
                    expected,
                    observed,
                ));
            }
            Ok(checks)
        },
    ))
}
